#pragma once
// RosenbrockMethod: a linearly implicit (Rosenbrock) one-step method with an embedded error
// estimate and a dense output, for stiff non-autonomous systems y' = f(t, y) with an exact
// Jacobian. Its shape is that of one_step_method.hpp (OneStepMethod).
//
// Method: RODAS4 of E. Hairer & G. Wanner, "Solving Ordinary Differential Equations II. Stiff
// and Differential-Algebraic Problems", 2nd ed., Springer 1996, Sec. IV.7 (Table 7.1 method,
// pp. 420-426), in the transformed variables U_i of Hairer's Fortran code rodas.f (version of
// October 28, 1996; http://www.unige.ch/~hairer/prog/stiff/rodas.f), whose subroutine ROCOE
// with METH = 1 ("COEFFICIENTS FOR RODAS4") gives every coefficient below, digit for digit
// (checked against the f2c translation of rodas.f and against the Boost.Odeint and Numerical
// Recipes 3 ports, which carry the same numbers). With J = df/dy(t0, y0), gamma = 0.25, each
// of the s = 6 stages solves
//
//   (I / (gamma h) - J) U_i = f(t0 + c_i h, y0 + sum_{j<i} a_ij U_j)
//                             + sum_{j<i} (C_ij / h) U_j + d_i h df/dt(t0, y0).
//
// The method is stiffly accurate: y1 = y0 + sum_{j<6} a_6j U_j + U_6, and the argument of the
// last stage, yhat = y0 + sum_{j<6} a_6j U_j, is the embedded order-3 solution, so the error
// estimate is y1 - yhat = U_6 (rodas.f: ERR from AK6). Order 4, embedded order 3, L-stable.
//
// Dense output on [t0, t0 + h] (rodas.f's CONTRO, order 3), s = (t - t0) / h:
//   y(t) = (1 - s) y0 + s (y1 + (1 - s) (q1 + s q2)),   q_k = sum_{j<=5} D_kj U_j.
//
// Step control (rodas.f): err = error_norm (weighted RMS of U_6, one_step_method.hpp), and
// PredictiveController<embedded order> of step_size_control.hpp (Gustafsson's, rodas.f's
// constants: 0.2 <= h_new / h <= 6), its proposals bounded by bounded_proposal() there (after a
// rejection no growth beyond the step asked; not shrunk by a landing on t_limit; h_max).
// A rejected step is retried from (t0, y0) with h_new and
// the same Jacobian (only I / (gamma h) - J is refactored). A singular matrix halves h (five
// times at most, as rodas.f). A step attempt whose stages are not finite (f overflowed at a
// trial state) is rejected with the largest reduction, 1/5.
// A step that would end within 1.0001 h of t_limit ends exactly at t_limit (rodas.f's 1.0001);
// the step proposed after such a truncated step is the controller's proposal from before the
// truncation (rodas.f's HOPT), or larger if the truncated step's error allows it, or smaller
// if that error asks for a step shorter than the truncated one.
// First step: settings.h_initial_s, else dopri5.f's HINIT with the method's order
// (initial_step.hpp, shared with ExplicitRkMethod), which costs one extra f evaluation.
//
// Linear algebra: fixed size, no heap. NewtonMatrix is one of
//   StaticSparseNewtonMatrix<N, Pattern>  a Jacobian pattern known when compiling (the
//       circulation's, model/jacobian_pattern.hpp): the elimination of SparseNewtonMatrix
//       expanded into straight-line code (static_sparse_newton_matrix.hpp);
//   SparseNewtonMatrix<N>  the default for 8 <= N <= 64: the pattern analysed at run time, an
//       order with short dependency chains, static pivots, a growth check and DenseLu as the
//       fallback (sparse_newton_matrix.hpp);
//   DenseLuNewtonMatrix<N>, EigenNewtonMatrix<N>  partial pivoting (dense_lu_newton_matrix.hpp,
//       eigen_newton_matrix.hpp).
// Form + factor + 6 solves (one Rodas4 attempt) on the circulation's Jacobian at mid-systole
// (40 of 484 entries non-zero), gamma h = 0.25e-3 s, CPU time, median of 5, one run
// (2026-12-25, GCC 12 -O3, shared 2-core machine, load ~3.5; build/bench/bench_linear_algebra
// --benchmark_repetitions=5 --benchmark_report_aggregates_only=true): static sparse 267 ns,
// sparse 601 ns, DenseLu 959 ns, Eigen 3920 ns. BENCHMARKS.md has the whole-run effect.
// Tableau: the Method template argument, Rodas4 (default) or Rodas5P (Steinebach 2023; 8
// stages, order 5(4), dense output of order 4 (3 on a stiff Prothero-Robinson component,
// where Rodas4's drops to 2), see struct Rodas5P); any stiffly accurate tableau of this form
// works (the stage loop, error estimate, controller exponent and dense output are generic).
// Cost per step attempt: s - 1 f evaluations, s solves, one LU; per step one f, one J, one
// df/dt (s = 6 for Rodas4, 8 for Rodas5P).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "afsim/solver/dense_lu_newton_matrix.hpp"
#include "afsim/solver/eigen_newton_matrix.hpp"
#include "afsim/solver/initial_step.hpp"
#include "afsim/solver/one_step_method.hpp"
#include "afsim/solver/rosenbrock_tableaus.hpp"
#include "afsim/solver/sparse_newton_matrix.hpp"
#include "afsim/solver/step_size_control.hpp"

namespace afsim {

/// The default Newton-matrix solver: SparseNewtonMatrix (sparse_newton_matrix.hpp: the
/// analysed sparsity pattern, diagonal pivots, partial pivoting as the fallback) for
/// 8 <= N <= 64, else DenseLu (see the top of the file).
template <std::size_t N>
using DefaultNewtonMatrix =
    std::conditional_t<(N >= 8 && N <= 64), SparseNewtonMatrix<N>, DenseLuNewtonMatrix<N>>;

template <std::size_t N, class Method = Rodas4, class NewtonMatrix = DefaultNewtonMatrix<N>>
class RosenbrockMethod {
  static constexpr const auto& kTab = Method::tableau;
  static constexpr std::size_t kStages = std::remove_cvref_t<decltype(kTab)>::stages;
  static constexpr std::size_t kDense = std::remove_cvref_t<decltype(kTab)>::dense_terms;
  static constexpr int kMaxSingular = 5;  // rodas.f NSING.GE.5

 public:
  explicit RosenbrockMethod(const OneStepSettings<N>& settings) : settings_(settings) {}

  void set_settings(const OneStepSettings<N>& settings) { settings_ = settings; }
  const OneStepSettings<N>& settings() const { return settings_; }

  /// Starts (or restarts after an event) at (t, y). The proposed step is kept; the
  /// controller's history (Gustafsson) is not, since it belongs to the system before.
  void reset(double t, const double* y) {
    t_ = t_prev_ = t;
    h_last_ = 0;
    std::copy(y, y + N, y_.begin());
    y0_ = y_;
    controller_.reset();
    accepted_since_reset_ = 0;
  }

  /// One accepted step from t() towards t_limit (> t()), ending exactly at t_limit if it
  /// reaches it. On failure the state stays at t() and the status says why.
  template <OdeSystemWithJacobian Sys>
  StepStatus step(Sys& sys, double t_limit) {
    if (!(t_limit > t_)) return StepStatus::step_too_small;
    if constexpr (OdeSystemWithLinearisation<Sys>) {
      sys.linearise(t_, y_.data(), f0_.data(), jac_.data(), ft_.data());
    } else {
      sys.rhs(t_, y_.data(), f0_.data());
      sys.jacobian(t_, y_.data(), jac_.data());
      sys.time_derivative(t_, y_.data(), ft_.data());
    }
    ++counters_.rhs_evaluations;
    ++counters_.jacobian_evaluations;
    if (!all_finite(f0_) || !all_finite(jac_) || !all_finite(ft_)) return StepStatus::non_finite;

    double h = h_;
    if (!(h > 0)) {
      h = first_step<N>(sys, t_, y_, f0_, settings_, kTab.order, t_limit, arg_, fi_, counters_);
      if (!std::isfinite(h)) return StepStatus::non_finite;
    }
    if (settings_.h_max_s > 0) h = std::min(h, settings_.h_max_s);
    bool rejected = false;
    bool failed_non_finite = false;
    std::int64_t rejections = 0;
    int singular = 0;
    for (;;) {
      if (!(h >= settings_.h_min_s) || t_ + 0.1 * h == t_) {
        h_ = h;
        return failed_non_finite ? StepStatus::non_finite : StepStatus::step_too_small;
      }
      const bool reaches = t_ + 1.0001 * h >= t_limit;
      const double h_step = reaches ? t_limit - t_ : h;
      ++counters_.lu_decompositions;
      if (!newton_.factor(jac_.data(), 1.0 / (kTab.gamma * h_step))) {
        if (++singular >= kMaxSingular) {
          h_ = h;
          return StepStatus::singular_matrix;
        }
        h = 0.5 * h_step;
        rejected = true;
        continue;
      }
      const double err = attempt(sys, h_step);
      const bool finite = std::isfinite(err) && all_finite(y_new_);
      if (finite && err <= 1.0) {
        const double h_new = controller_.accepted(err, h_step);
        accept(h_step, reaches ? t_limit : t_ + h_step);
        h_ = bounded_proposal(h_new, h_step, h, reaches, rejected, settings_.h_max_s);
        ++counters_.accepted_steps;
        ++accepted_since_reset_;
        return StepStatus::accepted;
      }
      ++counters_.rejected_steps;
      if (settings_.rejection_observer)
        settings_.rejection_observer->rejected(
            {t_, h_step, finite ? err : HUGE_VAL, accepted_since_reset_});
      rejected = true;
      failed_non_finite = !finite;
      h = controller_.rejected(err, finite, h_step);
      if (++rejections > settings_.max_rejections_per_step) {
        h_ = h;
        return failed_non_finite ? StepStatus::non_finite : StepStatus::too_many_rejections;
      }
    }
  }

  double t() const { return t_; }
  double t_previous() const { return t_prev_; }
  const double* y() const { return y_.data(); }

  /// The interpolant of the last accepted step at t in [t_previous(), t()] (y() before any).
  void dense(double t, double* y_out) const {
    if (h_last_ == 0.0) {
      std::copy(y_.begin(), y_.end(), y_out);
      return;
    }
    const double s = (t - t_prev_) / h_last_;
    for (std::size_t k = 0; k < N; ++k) {
      double inner = q_[kDense - 1][k];
      for (std::size_t r = kDense - 1; r-- > 0;) inner = q_[r][k] + s * inner;
      // = (1 - s) y0 + s (y1 + (1 - s) inner), written so that a component that did not move
      // (y1 == y0, inner == 0: a held leaflet) is returned exactly.
      y_out[k] = y0_[k] + s * ((y_[k] - y0_[k]) + (1.0 - s) * inner);
    }
  }

  double proposed_step() const { return h_; }
  const OneStepCounters& counters() const { return counters_; }

  /// y1 - yhat of the last accepted step (the embedded solution is y() - error_estimate()).
  const double* error_estimate() const { return u_[kStages - 1].data(); }

 private:
  template <std::size_t M>
  static bool all_finite(const std::array<double, M>& v) {
    // v * 0 is 0 for finite v and NaN otherwise; four independent sums (any order gives the
    // same answer) let the loop run at the machine's width instead of one add latency apart.
    std::array<double, 4> sum{};
    for (std::size_t i = 0; i + 4 <= M; i += 4)
      for (std::size_t l = 0; l < 4; ++l) sum[l] += v[i + l] * 0.0;
    for (std::size_t i = M - M % 4; i < M; ++i) sum[0] += v[i] * 0.0;
    return (sum[0] + sum[1]) + (sum[2] + sum[3]) == 0.0;
  }

  /// One attempt with the factored matrix: the stages U_i, y_new_ = y1, returns the error norm.
  template <class Sys>
  double attempt(Sys& sys, double h) {
    for (std::size_t i = 0; i < kStages; ++i) {
      const double* fi = f0_.data();
      // The sums over j run as whole-vector updates (vectorised over k), each component's
      // terms added in the same order (j ascending) as a sum per component.
      if (i > 0) {
        arg_ = y_;
        for (std::size_t j = 0; j < i; ++j) {
          const double aij = kTab.a[i][j];
          for (std::size_t k = 0; k < N; ++k) arg_[k] += aij * u_[j][k];
        }
        sys.rhs(t_ + kTab.alpha[i] * h, arg_.data(), fi_.data());
        ++counters_.rhs_evaluations;
        fi = fi_.data();
      }
      std::array<double, kStages> hc{};
      for (std::size_t j = 0; j < i; ++j) hc[j] = kTab.c[i][j] / h;
      const double hd = h * kTab.d[i];
      double* b = u_[i].data();
      for (std::size_t k = 0; k < N; ++k) b[k] = fi[k] + hd * ft_[k];
      for (std::size_t j = 0; j < i; ++j) {
        const double hcj = hc[j];
        const double* uj = u_[j].data();
        for (std::size_t k = 0; k < N; ++k) b[k] += hcj * uj[k];
      }
      newton_.solve(b);
    }
    // Stiffly accurate: the last stage's argument is the embedded solution, U_s the estimate.
    const double* u_last = u_[kStages - 1].data();
    for (std::size_t k = 0; k < N; ++k) y_new_[k] = arg_[k] + u_last[k];
    return error_norm<N>(u_last, y_.data(), y_new_.data(), settings_.rtol, settings_.atol);
  }

  /// The dense-output coefficients q_k = sum_j D_kj U_j of the stages just computed.
  void dense_coefficients() {
    for (std::size_t r = 0; r < kDense; ++r) {
      q_[r].fill(0.0);
      for (std::size_t j = 0; j < kStages; ++j) {
        const double drj = kTab.dense[r][j];
        for (std::size_t k = 0; k < N; ++k) q_[r][k] += drj * u_[j][k];
      }
    }
  }

  void accept(double h_step, double t_end) {
    dense_coefficients();
    y0_ = y_;
    y_ = y_new_;
    t_prev_ = t_;
    t_ = t_end;
    h_last_ = h_step;
  }

  OneStepSettings<N> settings_;
  OneStepCounters counters_{};
  double t_ = 0;
  double t_prev_ = 0;
  double h_ = 0;       // proposed next step (0: none yet)
  double h_last_ = 0;  // length of the last accepted step (0: none since reset)
  PredictiveController<kTab.embedded_order> controller_{};
  std::int64_t accepted_since_reset_ = 0;
  std::array<double, N> y_{};
  std::array<double, N> y0_{};  // state at t_prev_ (dense output)
  std::array<double, N> y_new_{};
  std::array<double, N> f0_{};
  std::array<double, N> fi_{};
  std::array<double, N> ft_{};
  std::array<double, N> arg_{};
  std::array<double, N * N> jac_{};  // row-major, at the start of the current step
  std::array<std::array<double, N>, kStages> u_{};
  std::array<std::array<double, N>, kDense> q_{};
  NewtonMatrix newton_;
};

}  // namespace afsim
