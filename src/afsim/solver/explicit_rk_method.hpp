#pragma once
// Explicit embedded Runge-Kutta one-step method: Dormand-Prince 5(4) with FSAL, PI step-size
// control, dense output and stiffness detection, as in E. Hairer's dopri5.f. The same stepper
// runs Tsitouras 5(4) (Tsitouras5Tableau, Tsitouras5Stepper<N>): 7 stages, FSAL, c6 = c7 = 1,
// its own order-4 interpolant; controller, HINIT and stiffness test as for DP5 (the bound scaled
// to its larger stability boundary).
//
// Method (Dormand & Prince 1980, J Comput Appl Math 6:19; Hairer, Norsett & Wanner, Solving ODEs
// I, 2nd ed., Sec. II.5, Table 5.2): 7 stages, the 7th evaluated at the new solution, so it is the
// first stage of the next step (FSAL: 6 evaluations per attempted step).
//   k1 = f(t, y),  k_i = f(t + c_i h, y + h sum_j a_ij k_j)  (i = 2..6)
//   y1 = y + h (a71 k1 + a73 k3 + a74 k4 + a75 k5 + a76 k6)          (order 5, local extrapolation)
//   k7 = f(t + h, y1)
//   err = h (e1 k1 + e3 k3 + e4 k4 + e5 k5 + e6 k6 + e7 k7)            (y1 - order-4 solution)
// (The code reads the tableau as arrays c[7], a[7][7] (row 7 = b) and e[7]; for DP5 it performs
// dopri5.f's operations in dopri5.f's order: tests/solver/test_explicit_rk_method.cpp reproduces
// dopri5.f's published Arenstorf output to its 10 printed digits and its evaluation count.)
// Dense output (Shampine 1986, dopri5.f's CONTD5), order 4, theta = (t - t_old) / h:
//   y(theta) = r1 + theta (r2 + (1 - theta) (r3 + theta (r4 + (1 - theta) r5)))
//   r1 = y0, r2 = y1 - y0, r3 = h k1 - r2, r4 = r2 - h k7 - r3,
//   r5 = h (d1 k1 + d3 k3 + d4 k4 + d5 k5 + d6 k6 + d7 k7)
// Step-size control (dopri5.f DOPCOR, Lund stabilisation, Sec. IV.2): PiController<5> of
// step_size_control.hpp on the weighted RMS norm err of one_step_method.hpp (fac1 = 0.2,
// fac2 = 10, beta = 0.04, safe = 0.9, err_old >= 1e-4; a rejected step retries without the
// PI term); the step accepted right after a rejection may not propose a larger step than it took.
// First step (h_initial_s == 0): dopri5.f's HINIT (initial_step.hpp, one extra evaluation of f).
// Stiffness detection (dopri5.f, Sec. IV.2): h |lambda| ~ h ||k7 - k6|| / ||y1 - y6|| (both stages
// are at t + h); the stability boundary of DP5 on the negative real axis is ~3.3, and dopri5.f
// flags h |lambda| > 3.25. Every accepted step is tested (dopri5.f tests every 1000th step, then
// every step once one was flagged); a flagged step counts in counters().stiffness_detections and
// the integration goes on.
//
// Coefficients: dopri5.f (Hairer & Wanner, version of April 25 1996, latest correction August 8
// 2005, subroutine CDOPRI; https://www.unige.ch/~hairer/software.html), read from a public copy
// of that file and checked against mrc-ide/dde src/dopri5_constants.h (same rationals).
//
// Departures from dopri5.f, all on the boundary of the one_step_method.hpp shape:
//   - a step ending at t_limit (dopri5.f also stretches a step by up to 1% to land on it) ends at
//     exactly t_limit; the proposed next step is not shrunk by that shortening: if the shortened
//     step's error allows a step at least as long as it, the proposal is the larger of the
//     controller's new step and the step the controller had asked for;
//   - after a rejection the step does not grow beyond the step the controller asked for (dopri5.f:
//     beyond the step taken, which is the same unless the step was shortened to t_limit);
//   - reset() restarts the PI history (err_old = 1e-4) and recomputes f at the new state, keeping
//     the proposed step;
//   - an attempt whose stages or new state are not finite (f overflowed or is undefined at a
//     trial state of a too-long step) is rejected with the largest reduction, h / 5; when the
//     rejections of one step exceed max_rejections_per_step, the step fails with non_finite if
//     the last attempt was not finite, else too_many_rejections (as RosenbrockMethod). A
//     non-finite f at the state itself fails at once. A failed step leaves t() and y() alone;
//   - the rejected-step counter counts every rejection (dopri5.f skips those before the first
//     accepted step).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "afsim/solver/initial_step.hpp"
#include "afsim/solver/one_step_method.hpp"
#include "afsim/solver/step_size_control.hpp"

namespace afsim {

/// Dormand-Prince 5(4) coefficients (dopri5.f, CDOPRI).
struct DormandPrince5Tableau {
  static constexpr double c2 = 0.2, c3 = 0.3, c4 = 0.8, c5 = 8.0 / 9.0;
  static constexpr double a21 = 0.2;
  static constexpr double a31 = 3.0 / 40.0, a32 = 9.0 / 40.0;
  static constexpr double a41 = 44.0 / 45.0, a42 = -56.0 / 15.0, a43 = 32.0 / 9.0;
  static constexpr double a51 = 19372.0 / 6561.0, a52 = -25360.0 / 2187.0, a53 = 64448.0 / 6561.0,
                          a54 = -212.0 / 729.0;
  static constexpr double a61 = 9017.0 / 3168.0, a62 = -355.0 / 33.0, a63 = 46732.0 / 5247.0,
                          a64 = 49.0 / 176.0, a65 = -5103.0 / 18656.0;
  static constexpr double a71 = 35.0 / 384.0, a73 = 500.0 / 1113.0, a74 = 125.0 / 192.0,
                          a75 = -2187.0 / 6784.0, a76 = 11.0 / 84.0;
  static constexpr double e1 = 71.0 / 57600.0, e3 = -71.0 / 16695.0, e4 = 71.0 / 1920.0,
                          e5 = -17253.0 / 339200.0, e6 = 22.0 / 525.0, e7 = -1.0 / 40.0;
  // Dense output of Shampine (1986).
  static constexpr double d1 = -12715105075.0 / 11282082432.0, d3 = 87487479700.0 / 32700410799.0,
                          d4 = -10690763975.0 / 1880347072.0, d5 = 701980252875.0 / 199316789632.0,
                          d6 = -1453857185.0 / 822651844.0, d7 = 69997945.0 / 29380423.0;

  // The same, as the stepper reads them (row 7 of a is the solution weights b).
  static constexpr std::array<double, 7> c = {0.0, c2, c3, c4, c5, 1.0, 1.0};
  static constexpr std::array<std::array<double, 7>, 7> a = {{
      {},
      {a21},
      {a31, a32},
      {a41, a42, a43},
      {a51, a52, a53, a54},
      {a61, a62, a63, a64, a65},
      {a71, 0.0, a73, a74, a75, a76},
  }};
  static constexpr std::array<double, 7> e = {e1, 0.0, e3, e4, e5, e6, e7};
  static constexpr std::array<double, 7> d = {d1, 0.0, d3, d4, d5, d6, d7};
  static constexpr bool kShampineDense = true;
  /// dopri5.f's bound on h |lambda|; the stability boundary on the negative real axis is 3.3066.
  static constexpr double kStiffnessBound = 3.25;
};

/// Tsitouras 5(4) (Ch. Tsitouras, Runge-Kutta pairs of order 5(4) satisfying only the first
/// column simplifying assumption, Comput Math Appl 62 (2011) 770): 7 stages, FSAL, c6 = c7 = 1
/// as DP5, with its free order-4 interpolant y(theta) = y0 + h sum_i b_i(theta) k_i,
/// b_i(theta) = sum_j r_ij theta^j. Double-precision coefficients (a, c, the error weights
/// btilde = b_hat - b with the paper's sign slip on the 7th corrected, and r) as in
/// SciML/OrdinaryDiffEq.jl src/tableaus/low_order_rk_tableaus.jl (Tsit5ConstantCache,
/// Tsit5Interp), which also lists them to 80 digits.
struct Tsitouras5Tableau {
  static constexpr std::array<double, 7> c = {0.0, 0.161, 0.327, 0.9, 0.9800255409045097, 1.0, 1.0};
  static constexpr std::array<std::array<double, 7>, 7> a = {{
      {},
      {0.161},
      {-0.008480655492356989, 0.335480655492357},
      {2.8971530571054935, -6.359448489975075, 4.3622954328695815},
      {5.325864828439257, -11.748883564062828, 7.4955393428898365, -0.09249506636175525},
      {5.86145544294642, -12.92096931784711, 8.159367898576159, -0.071584973281401,
       -0.028269050394068383},
      {0.09646076681806523, 0.01, 0.4798896504144996, 1.379008574103742, -3.290069515436081,
       2.324710524099774},
  }};
  static constexpr std::array<double, 7> e = {-0.00178001105222577714,
                                              -0.0008164344596567469,
                                              0.007880878010261995,
                                              -0.1447110071732629,
                                              0.5823571654525552,
                                              -0.45808210592918697,
                                              1.0 / 66.0};
  /// r[i][j - 1]: coefficient of theta^j in b_i(theta).
  static constexpr std::array<std::array<double, 4>, 7> r = {{
      {1.0, -2.763706197274826, 2.9132554618219126, -1.0530884977290216},
      {0.0, 0.13169999999999998, -0.2234, 0.1017},
      {0.0, 3.9302962368947516, -5.941033872131505, 2.490627285651253},
      {0.0, -12.411077166933676, 30.33818863028232, -16.548102889244902},
      {0.0, 37.50931341651104, -88.1789048947664, 47.37952196281928},
      {0.0, -27.896526289197286, 65.09189467479366, -34.87065786149661},
      {0.0, 1.5, -4.0, 2.5},
  }};
  static constexpr bool kShampineDense = false;
  /// The stability boundary on the negative real axis is 3.5068 (computed from the tableau);
  /// the bound keeps dopri5.f's margin (3.25 / 3.3066 of DP5's boundary).
  static constexpr double kStiffnessBound = 3.45;
};

template <std::size_t N, class Tableau = DormandPrince5Tableau>
class ExplicitRkMethod;

template <std::size_t N>
using Tsitouras5Stepper = ExplicitRkMethod<N, Tsitouras5Tableau>;

template <std::size_t N, class Tableau>
class ExplicitRkMethod {
  static_assert(Tableau::c[5] == 1.0 && Tableau::c[6] == 1.0,
                "FSAL and the stiffness estimate need stages 6 and 7 at t + h");

 public:
  explicit ExplicitRkMethod(const OneStepSettings<N>& settings) : settings_(settings) {}

  /// Start (or restart after an event) at (t, y): f is recomputed at the next step, the PI
  /// history is cleared, the proposed step size (if any) is kept.
  void reset(double t, const double* y) {
    t_ = t;
    t_prev_ = t;
    h_last_ = 0;
    std::copy(y, y + N, y_.begin());
    k1_valid_ = false;
    controller_.reset();
    accepted_since_reset_ = 0;
    // Dense output on the empty step [t, t]: the constant y.
    for (std::size_t i = 0; i < N; ++i) {
      r_[0][i] = y_[i];
      for (std::size_t j = 1; j < 5; ++j) r_[j][i] = 0;
    }
  }

  /// One accepted step towards t_limit; rejected attempts are retried inside. t_limit <= t()
  /// is no step at all: StepStatus::step_too_small, nothing changes.
  template <OdeSystem S>
  StepStatus step(S& sys, double t_limit) {
    using T = Tableau;
    if (!(t_limit > t_)) return StepStatus::step_too_small;
    if (!k1_valid_) {
      sys.rhs(t_, y_.data(), k_[0].data());
      ++counters_.rhs_evaluations;
      if (!all_finite(k_[0])) return StepStatus::non_finite;
      k1_valid_ = true;
    }
    if (h_proposed_ <= 0) {
      // dopri5.f bounds HINIT by HMAX (default XEND - X); first_step by both.
      h_proposed_ = first_step<N>(sys, t_, y_, k_[0], settings_, 5, t_limit, ys_, k_[1], counters_);
      if (!std::isfinite(h_proposed_)) return StepStatus::non_finite;
    }
    if (settings_.h_max_s > 0) h_proposed_ = std::min(h_proposed_, settings_.h_max_s);

    bool rejected_before = false;
    std::int64_t rejections = 0;
    for (;;) {
      const double h_ctrl = h_proposed_;
      // 0.1 |h| <= |t| uround is dopri5.f's own "step size too small" test.
      if (h_ctrl < settings_.h_min_s || 0.1 * h_ctrl <= std::fabs(t_) * 2.3e-16) {
        return StepStatus::step_too_small;
      }
      double h = h_ctrl;
      bool last = false;
      if (t_ + 1.01 * h >= t_limit) {
        h = t_limit - t_;
        last = true;
      }
      const double t_new = last ? t_limit : t_ + h;

      // Stage 2 as dopri5.f writes it ((h a21) k1), the others as y + h (sum a_ij k_j), so that
      // the DP5 path reproduces dopri5.f's arithmetic (zero coefficients add exact zeros).
      for (std::size_t i = 0; i < N; ++i) ys_[i] = y_[i] + h * T::a[1][0] * k_[0][i];
      sys.rhs(t_ + T::c[1] * h, ys_.data(), k_[1].data());
      stage<2>(h, ys_);
      sys.rhs(t_ + T::c[2] * h, ys_.data(), k_[2].data());
      stage<3>(h, ys_);
      sys.rhs(t_ + T::c[3] * h, ys_.data(), k_[3].data());
      stage<4>(h, ys_);
      sys.rhs(t_ + T::c[4] * h, ys_.data(), k_[4].data());
      stage<5>(h, y6_);
      sys.rhs(t_new, y6_.data(), k_[5].data());
      stage<6>(h, y1_);
      sys.rhs(t_new, y1_.data(), k_[6].data());
      counters_.rhs_evaluations += 6;
      for (std::size_t i = 0; i < N; ++i) {
        double acc = T::e[0] * k_[0][i];
        for (std::size_t j = 1; j < 7; ++j) acc += T::e[j] * k_[j][i];
        err_[i] = h * acc;
      }
      const double err =
          error_norm<N>(err_.data(), y_.data(), y1_.data(), settings_.rtol, settings_.atol);
      // A NaN in any stage reaches err (every stage feeds y1 or err through later stages);
      // k7 and y1 are tested because a non-finite value there may leave err finite (inf/inf).
      const bool finite = std::isfinite(err) && all_finite(y1_) && all_finite(k_[6]);
      if (finite) last_error_norm_ = err;
      if (finite && err <= 1.0) {
        double h_new = controller_.accepted(err, h);
        ++counters_.accepted_steps;
        ++accepted_since_reset_;
        detect_stiffness(h);
        prepare_dense(h);
        y_ = y1_;
        k_[0] = k_[6];  // FSAL
        t_prev_ = t_;
        t_ = t_new;
        h_last_ = h;
        h_proposed_ = bounded_proposal(h_new, h, h_ctrl, last, rejected_before, settings_.h_max_s);
        return StepStatus::accepted;
      }
      ++counters_.rejected_steps;
      if (settings_.rejection_observer)
        settings_.rejection_observer->rejected(
            {t_, h, finite ? err : HUGE_VAL, accepted_since_reset_});
      rejected_before = true;
      h_proposed_ = controller_.rejected(err, finite, h);
      if (++rejections > settings_.max_rejections_per_step) {
        return finite ? StepStatus::too_many_rejections : StepStatus::non_finite;
      }
    }
  }

  double t() const { return t_; }
  double t_previous() const { return t_prev_; }
  const double* y() const { return y_.data(); }

  /// Interpolant of order 4 on [t_previous(), t()] (extrapolates outside it).
  void dense(double t, double* y_out) const {
    const double theta = h_last_ > 0 ? (t - t_prev_) / h_last_ : 0.0;
    if constexpr (Tableau::kShampineDense) {
      const double theta1 = 1.0 - theta;
      for (std::size_t i = 0; i < N; ++i) {
        y_out[i] =
            r_[0][i] +
            theta * (r_[1][i] + theta1 * (r_[2][i] + theta * (r_[3][i] + theta1 * r_[4][i])));
      }
    } else {
      for (std::size_t i = 0; i < N; ++i) {
        y_out[i] = r_[0][i] +
                   theta * (r_[1][i] + theta * (r_[2][i] + theta * (r_[3][i] + theta * r_[4][i])));
      }
    }
  }

  double proposed_step() const { return h_proposed_; }
  const OneStepCounters& counters() const { return counters_; }

  /// h |lambda| / Tableau::kStiffnessBound of the last accepted step (> 1: the step was
  /// stability-limited).
  double last_stiffness_ratio() const { return stiffness_ratio_; }

  /// Error norm (error_norm of one_step_method.hpp) of the last attempted step.
  double last_error_norm() const { return last_error_norm_; }

 private:
  static bool all_finite(const std::array<double, N>& v) {
    for (double x : v) {
      if (!std::isfinite(x)) return false;
    }
    return true;
  }

  /// out = y + h sum_{j < S} a_Sj k_j: the argument of stage S + 1 (0-based row S of a).
  template <std::size_t S>
  void stage(double h, std::array<double, N>& out) const {
    for (std::size_t i = 0; i < N; ++i) {
      double acc = Tableau::a[S][0] * k_[0][i];
      for (std::size_t j = 1; j < S; ++j) acc += Tableau::a[S][j] * k_[j][i];
      out[i] = y_[i] + h * acc;
    }
  }

  /// Coefficients of the interpolant of the step just accepted (y_ still the old state, y1_
  /// the new one, k_ the stages).
  void prepare_dense(double h) {
    if constexpr (Tableau::kShampineDense) {
      for (std::size_t i = 0; i < N; ++i) {
        const double ydiff = y1_[i] - y_[i];
        const double bspl = h * k_[0][i] - ydiff;
        double acc = Tableau::d[0] * k_[0][i];
        for (std::size_t j = 1; j < 7; ++j) acc += Tableau::d[j] * k_[j][i];
        r_[0][i] = y_[i];
        r_[1][i] = ydiff;
        r_[2][i] = bspl;
        r_[3][i] = -h * k_[6][i] + ydiff - bspl;
        r_[4][i] = h * acc;
      }
    } else {
      // Powers of theta: y(theta) = y0 + sum_p theta^p h sum_i r_ip k_i.
      for (std::size_t i = 0; i < N; ++i) {
        r_[0][i] = y_[i];
        for (std::size_t p = 0; p < 4; ++p) {
          double acc = Tableau::r[0][p] * k_[0][i];
          for (std::size_t j = 1; j < 7; ++j) acc += Tableau::r[j][p] * k_[j][i];
          r_[p + 1][i] = h * acc;
        }
      }
    }
  }

  void detect_stiffness(double h) {
    double num = 0;
    double den = 0;
    for (std::size_t i = 0; i < N; ++i) {
      num += (k_[6][i] - k_[5][i]) * (k_[6][i] - k_[5][i]);
      den += (y1_[i] - y6_[i]) * (y1_[i] - y6_[i]);
    }
    // den == 0 (y1 == y6, e.g. f independent of y): no information; the step is not tested
    // and the last estimate is kept, as in dopri5.f.
    if (!(den > 0)) return;
    stiffness_ratio_ = h * std::sqrt(num / den) / Tableau::kStiffnessBound;
    if (stiffness_ratio_ > 1.0) ++counters_.stiffness_detections;
  }

  OneStepSettings<N> settings_;
  OneStepCounters counters_{};
  double t_ = 0;
  double t_prev_ = 0;
  double h_last_ = 0;      ///< size of the last accepted step (dense output)
  double h_proposed_ = 0;  ///< 0: none yet
  PiController<5> controller_{};
  double stiffness_ratio_ = 0;
  double last_error_norm_ = 0;
  bool k1_valid_ = false;
  std::int64_t accepted_since_reset_ = 0;
  std::array<double, N> y_{}, y1_{}, y6_{}, ys_{}, err_{};
  std::array<std::array<double, N>, 7> k_{};  ///< stages k1..k7 (k_[0] = f(t, y), FSAL)
  std::array<std::array<double, N>, 5> r_{};
};

}  // namespace afsim
