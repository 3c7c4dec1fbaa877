#pragma once
// Speed baseline of afsim_bench: the classical fixed-step Runge-Kutta method of order 4 (Kutta
// 1901; Hairer, Norsett & Wanner, Solving ODEs I, 2nd ed., Sec. II.1, Table 1.2), as the SPEC
// prototype integrates the circulation, in the one-step method shape of
// src/afsim/solver/one_step_method.hpp, so that OneStepStepper locates its events and integrates
// the recorder's integrands exactly as for every other method (same BeatRecorder, same indexes).
//
//   k1 = f(t, y),  k2 = f(t + h/2, y + h/2 k1),  k3 = f(t + h/2, y + h/2 k2),  k4 = f(t + h, y + h
//   k3) y1 = y + h/6 (k1 + 2 k2 + 2 k3 + k4)
// Dense output: the cubic Hermite interpolant of (y0, f0) and (y1, f1), theta = (t - t0) / h,
//   y(theta) = (1 - theta) y0 + theta y1
//              + theta (1 - theta) ((2 theta - 1) (y1 - y0) + (1 - theta) h f0 - theta h f1),
// of local order 4 (error h^4 max|y''''| / 384), enough for events of an order-4 method.
// f1 = f(t1, y1) is the k1 of the next step (4 evaluations per step; one more after a reset).
//
// Step size: OneStepSettings::h_max_s is THE step dt (> 0 required; rtol and atol are not
// used: there is no error control). The stretch from t to t_limit is cut into
// ceil((t_limit - t) / dt) equal steps, so a step never ends short of t_limit by a sliver and
// the last one ends exactly at t_limit; after a reset (an event) the grid restarts there.
// A non-finite stage or new state fails the step (StepStatus::non_finite) and leaves t(), y().
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <stdexcept>

#include "afsim/solver/one_step_method.hpp"

namespace afsim::bench {

template <std::size_t N>
class ClassicalRk4Method {
 public:
  explicit ClassicalRk4Method(const OneStepSettings<N>& settings) : dt_s_(settings.h_max_s) {
    if (!(dt_s_ > 0)) throw std::invalid_argument("RK4: the step (h_max_s) must be positive");
  }

  void reset(double t, const double* y) {
    t_ = t;
    t_prev_ = t;
    h_last_ = 0;
    std::copy(y, y + N, y_.begin());
    y0_ = y_;
    f_valid_ = false;
  }

  template <OdeSystem S>
  StepStatus step(S& sys, double t_limit) {
    if (!(t_limit > t_)) return StepStatus::step_too_small;
    if (!f_valid_) {
      sys.rhs(t_, y_.data(), f_.data());
      ++counters_.rhs_evaluations;
      if (!all_finite(f_)) return StepStatus::non_finite;
      f_valid_ = true;
    }
    const double remaining = t_limit - t_;
    // 1e-9: a stretch of exactly n steps (up to rounding) is n steps, not n + 1.
    const double n = std::max(1.0, std::ceil(remaining / dt_s_ - 1e-9));
    const bool last = n <= 1.0;
    const double h = last ? remaining : remaining / n;
    const double t_new = last ? t_limit : t_ + h;
    const double th = t_ + 0.5 * h;

    for (std::size_t i = 0; i < N; ++i) yt_[i] = y_[i] + 0.5 * h * f_[i];
    sys.rhs(th, yt_.data(), k2_.data());
    for (std::size_t i = 0; i < N; ++i) yt_[i] = y_[i] + 0.5 * h * k2_[i];
    sys.rhs(th, yt_.data(), k3_.data());
    for (std::size_t i = 0; i < N; ++i) yt_[i] = y_[i] + h * k3_[i];
    sys.rhs(t_new, yt_.data(), k4_.data());
    const double w = h / 6.0;
    for (std::size_t i = 0; i < N; ++i)
      y1_[i] = y_[i] + w * (f_[i] + 2.0 * k2_[i] + 2.0 * k3_[i] + k4_[i]);
    sys.rhs(t_new, y1_.data(), f1_.data());
    counters_.rhs_evaluations += 4;
    if (!all_finite(y1_) || !all_finite(f1_)) return StepStatus::non_finite;

    y0_ = y_;
    f0_ = f_;
    y_ = y1_;
    f_ = f1_;
    t_prev_ = t_;
    t_ = t_new;
    h_last_ = h;
    ++counters_.accepted_steps;
    return StepStatus::accepted;
  }

  double t() const { return t_; }
  double t_previous() const { return t_prev_; }
  const double* y() const { return y_.data(); }

  /// Cubic Hermite interpolant on [t_previous(), t()] (the constant y right after a reset).
  void dense(double t, double* y_out) const {
    if (!(h_last_ > 0)) {
      std::copy(y0_.begin(), y0_.end(), y_out);
      return;
    }
    const double s = (t - t_prev_) / h_last_;
    const double s1 = 1.0 - s;
    for (std::size_t i = 0; i < N; ++i) {
      const double dy = y_[i] - y0_[i];
      y_out[i] = s1 * y0_[i] + s * y_[i] +
                 s * s1 * ((2.0 * s - 1.0) * dy + s1 * h_last_ * f0_[i] - s * h_last_ * f_[i]);
    }
  }

  double proposed_step() const { return dt_s_; }
  const OneStepCounters& counters() const { return counters_; }

 private:
  static bool all_finite(const std::array<double, N>& v) {
    for (double x : v)
      if (!std::isfinite(x)) return false;
    return true;
  }

  double dt_s_;
  OneStepCounters counters_{};
  double t_ = 0, t_prev_ = 0, h_last_ = 0;
  bool f_valid_ = false;
  std::array<double, N> y_{}, y0_{}, f_{}, f0_{}, y1_{}, f1_{}, yt_{}, k2_{}, k3_{}, k4_{};
};

}  // namespace afsim::bench
