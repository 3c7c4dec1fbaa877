#pragma once
// Step-size control of the one-step methods (one_step_method.hpp), kept apart from the methods
// as in odeint and OrdinaryDiffEq. After each attempt of length h a method passes its
// controller the error norm err (<= 1: accept) and takes back the next step length. The
// controllers know nothing of t_limit or h_max: bounded_proposal() applies those rules, the
// same for every method.
//
// PredictiveController<q_hat> (rodas.f; Hairer & Wanner, Solving ODEs II, Sec. IV.8, (8.21),
// Gustafsson's predictive control), q = 1 / (q_hat + 1), q_hat the embedded order:
//   fac = clamp(err^q / safe, 1/6, 5),  h_new = h / fac       (every attempt)
//   after an accepted step, an accepted attempt also takes
//   fac_g = clamp((h_acc / h) (err^2 / err_acc)^q / safe, 1/6, 5),  fac = max(fac, fac_g)
//   and then records h_acc = h, err_acc = max(1e-2, err).
//   A non-finite attempt gives h / 5. Constants: rodas.f SAFE = 0.9, FAC1 = 5, FAC2 = 1/6,
//   ERRACC = MAX(1.0D-2, ERR).
// PiController<p> (dopri5.f DOPCOR; Hairer, Norsett & Wanner, Solving ODEs I, Sec. IV.2, Lund
// stabilisation), p the order of the error estimate's exponent (5 for DP5):
//   fac11 = err^(1/p - 0.75 beta)
//   accepted: fac = clamp(fac11 / err_old^beta / safe, 1/10, 5),  h_new = h / fac,
//             err_old = max(err, 1e-4)
//   rejected: h_new = h / min(5, fac11 / safe)  (no PI term; non-finite: 0.2 h)
//   beta = 0.04, safe = 0.9: dopri5.f's WORK(2..5) defaults. err_old starts at 1e-4.
// reset() forgets the history (a restart after an event: the system before is another).
#include <algorithm>
#include <cmath>

namespace afsim {

template <int EmbeddedOrder>
class PredictiveController {
 public:
  static constexpr double kSafety = 0.9;      // rodas.f SAFE
  static constexpr double kMaxShrink = 5.0;   // rodas.f FAC1: h_new >= h / 5
  static constexpr double kMaxGrowth = 6.0;   // rodas.f FAC2 = 1 / 6: h_new <= 6 h
  static constexpr double kErrAccMin = 1e-2;  // rodas.f ERRACC = MAX(1.0D-2, ERR)
  static constexpr double kExponent = 1.0 / (EmbeddedOrder + 1);

  void reset() { have_history_ = false; }

  /// The next step after an accepted attempt of length h with error norm err (<= 1).
  double accepted(double err, double h) {
    double fac = std::clamp(std::pow(err, kExponent) / kSafety, 1.0 / kMaxGrowth, kMaxShrink);
    if (have_history_) {
      const double fac_g =
          std::clamp((h_acc_ / h) * std::pow(err * err / err_acc_, kExponent) / kSafety,
                     1.0 / kMaxGrowth, kMaxShrink);
      fac = std::max(fac, fac_g);
    }
    h_acc_ = h;
    err_acc_ = std::max(kErrAccMin, err);
    have_history_ = true;
    return h / fac;
  }

  /// The step to retry with after a rejected attempt of length h (err > 1, or not finite).
  double rejected(double err, bool finite, double h) const {
    const double fac =
        finite ? std::clamp(std::pow(err, kExponent) / kSafety, 1.0 / kMaxGrowth, kMaxShrink)
               : kMaxShrink;
    return h / fac;
  }

 private:
  double h_acc_ = 0;
  double err_acc_ = 0;
  bool have_history_ = false;
};

template <int Order>
class PiController {
 public:
  static constexpr double kSafety = 0.9;
  static constexpr double kMinRatio = 0.2;   ///< dopri5.f fac1: h_new / h >= 0.2
  static constexpr double kMaxRatio = 10.0;  ///< dopri5.f fac2: h_new / h <= 10
  static constexpr double kBeta = 0.04;      ///< Lund stabilisation exponent
  static constexpr double kErrOldMin = 1e-4;

  void reset() { err_old_ = kErrOldMin; }

  double accepted(double err, double h) {
    double fac = fac11(err) / std::pow(err_old_, kBeta);
    fac = std::clamp(fac / kSafety, 1.0 / kMaxRatio, 1.0 / kMinRatio);
    err_old_ = std::max(err, kErrOldMin);
    return h / fac;
  }

  double rejected(double err, bool finite, double h) const {
    return finite ? h / std::min(1.0 / kMinRatio, fac11(err) / kSafety) : h * kMinRatio;
  }

 private:
  static double fac11(double err) { return std::pow(err, 1.0 / Order - 0.75 * kBeta); }

  double err_old_ = kErrOldMin;
};

/// The proposal after an accepted step, bounded as every one-step method bounds it:
/// - a step shortened to land on t_limit (h_taken < h_asked) does not shrink the proposal when
///   its own error allowed at least its length: the proposal is then at least h_asked;
/// - the step accepted right after a rejection proposes no more than the step it was asked to
///   take (Hairer: no growth after a rejection);
/// - never above h_max_s (0: unlimited).
inline double bounded_proposal(double h_new, double h_taken, double h_asked, bool landed,
                               bool after_rejection, double h_max_s) {
  if (landed && h_taken < h_asked && h_new >= h_taken) h_new = std::max(h_new, h_asked);
  if (after_rejection) h_new = std::min(h_new, std::max(h_taken, h_asked));
  if (h_max_s > 0) h_new = std::min(h_new, h_max_s);
  return h_new;
}

}  // namespace afsim
