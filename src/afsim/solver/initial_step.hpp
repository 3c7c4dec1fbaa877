#pragma once
// The first step of every one-step method of solver/ when settings.h_initial_s is 0: HINIT of
// E. Hairer's dopri5.f (Hairer, Norsett & Wanner, Solving ODEs I, 2nd ed., Sec. II.4), as that
// code writes it (weighted 2-norms, not the book's RMS norms), with sk = atol + rtol |y0|:
//   h0 = 0.01 ||y0|| / ||f0||  (1e-6 when either squared norm is <= 1e-10), h0 <= h_bound;
//   f1 = f(t + h0, y0 + h0 f0),  d2 = ||f1 - f0|| / h0  (one extra evaluation of f);
//   h1 = (0.01 / max(d2, ||f0||))^(1 / order)  (max(1e-6, 1e-3 h0) when that max is <= 1e-15);
//   h = min(100 h0, h1, h_bound).
// `order` is dopri5.f's IORD, the order of the method (5 for DP5; 4 for Rodas4, whose
// controller exponent 1 / (embedded order + 1) is the same 1/4). h_bound is the smaller of
// h_max (if any) and the distance to t_limit. The caller counts the evaluation; first_step()
// below is what the methods call.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>

#include "afsim/solver/one_step_method.hpp"

namespace afsim {

/// dopri5.f's HINIT at (t, y0) with f0 = f(t, y0); y_trial and f_trial are scratch (the Euler
/// state and f there on return).
template <std::size_t N, OdeSystem S>
double initial_step_estimate(S& sys, double t, const std::array<double, N>& y0,
                             const std::array<double, N>& f0, double rtol,
                             const std::array<double, N>& atol, int order, double h_bound,
                             std::array<double, N>& y_trial, std::array<double, N>& f_trial) {
  double dnf = 0;
  double dny = 0;
  for (std::size_t i = 0; i < N; ++i) {
    const double sk = atol[i] + rtol * std::fabs(y0[i]);
    dnf += (f0[i] / sk) * (f0[i] / sk);
    dny += (y0[i] / sk) * (y0[i] / sk);
  }
  double h = (dnf <= 1e-10 || dny <= 1e-10) ? 1e-6 : std::sqrt(dny / dnf) * 0.01;
  h = std::min(h, h_bound);
  for (std::size_t i = 0; i < N; ++i) y_trial[i] = y0[i] + h * f0[i];
  sys.rhs(t + h, y_trial.data(), f_trial.data());
  double der2 = 0;
  for (std::size_t i = 0; i < N; ++i) {
    const double sk = atol[i] + rtol * std::fabs(y0[i]);
    const double d = (f_trial[i] - f0[i]) / sk;
    der2 += d * d;
  }
  der2 = std::sqrt(der2) / h;
  const double der12 = std::max(std::fabs(der2), std::sqrt(dnf));
  const double h1 = der12 <= 1e-15 ? std::max(1e-6, h * 1e-3) : std::pow(0.01 / der12, 1.0 / order);
  return std::min({100 * h, h1, h_bound});
}

/// The first step of a one-step method at (t, y0), f0 = f(t, y0), towards t_limit:
/// settings.h_initial_s if set, else initial_step_estimate bounded by h_max (if any) and the
/// distance to t_limit, counting its evaluation of f in `counters`. Non-finite if f was.
template <std::size_t N, OdeSystem S>
double first_step(S& sys, double t, const std::array<double, N>& y0,
                  const std::array<double, N>& f0, const OneStepSettings<N>& settings, int order,
                  double t_limit, std::array<double, N>& y_trial, std::array<double, N>& f_trial,
                  OneStepCounters& counters) {
  if (settings.h_initial_s > 0) return settings.h_initial_s;
  const double h_bound =
      settings.h_max_s > 0 ? std::min(settings.h_max_s, t_limit - t) : t_limit - t;
  ++counters.rhs_evaluations;
  return initial_step_estimate<N>(sys, t, y0, f0, settings.rtol, settings.atol, order, h_bound,
                                  y_trial, f_trial);
}

}  // namespace afsim
