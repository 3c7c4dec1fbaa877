#pragma once
// Chamber activation functions e(t) in [0, 1] (docs/model.md sections 2.2 and 2.3).
//
// Ventricles, tau = time since the onset of the current beat:
//   e_v = 1/2 [1 - cos(pi tau / T_vcp)]                 0 <= tau < T_vcp
//   e_v = 1/2 [1 + cos(pi (tau - T_vcp) / T_vrp)]       T_vcp <= tau < T_vcp + T_vrp
//   e_v = 0                                             otherwise
// Atria (sinus rhythm only), one raised-cosine bump of width T_a starting at t_ac:
//   e_a = 1/2 [1 - cos(2 pi (t - t_ac) / T_a)]          t_ac <= t < t_ac + T_a
// Each function also returns de/dt [1/s], needed for dP/dt (extremum events).
#include <cmath>
#include <numbers>

namespace afsim {

struct Activation {
  double e = 0;            ///< activation [-]
  double de_dt_per_s = 0;  ///< its time derivative
};

/// Ventricular contraction/relaxation of one beat.
struct VentricularTiming {
  double onset_s = 0;
  double T_vcp_s = 0;  ///< contraction duration
  double T_vrp_s = 0;  ///< relaxation duration
};

inline Activation ventricular_activation(const VentricularTiming& v, double t_s) {
  constexpr double pi = std::numbers::pi;
  const double tau = t_s - v.onset_s;
  if (tau < 0) return {};
  if (tau < v.T_vcp_s) {
    const double w = pi / v.T_vcp_s;
    return {0.5 * (1.0 - std::cos(w * tau)), 0.5 * w * std::sin(w * tau)};
  }
  const double tr = tau - v.T_vcp_s;
  if (tr < v.T_vrp_s) {
    const double w = pi / v.T_vrp_s;
    return {0.5 * (1.0 + std::cos(w * tr)), -0.5 * w * std::sin(w * tr)};
  }
  return {};
}

/// One atrial contraction bump; duration 0 means none.
struct AtrialBump {
  double start_s = 0;
  double duration_s = 0;
};

inline Activation atrial_activation(const AtrialBump& b, double t_s) {
  constexpr double pi = std::numbers::pi;
  const double tau = t_s - b.start_s;
  if (b.duration_s <= 0 || tau < 0 || tau >= b.duration_s) return {};
  const double w = 2.0 * pi / b.duration_s;
  return {0.5 * (1.0 - std::cos(w * tau)), 0.5 * w * std::sin(w * tau)};
}

}  // namespace afsim
