#pragma once
// Speed baseline for afsim_bench: the same Circulation integrated by the classical fixed-step
// RK4 of the SPEC prototype (SPEC section 7, "Prototype check"), not by CVODES.
//
// Valve hard stops are handled by clamping after each step, with no event location:
//   * before each step every leaflet's state is decided from the force at the start of the
//     step: held at theta_min if theta <= theta_min, omega <= 0 and the net acceleration
//     (at omega = 0) is <= 0 (it pushes into the stop); held at theta_max symmetrically;
//     free otherwise. A held leaflet has dtheta/dt = domega/dt = 0 for the whole step.
//   * after the step: theta < theta_min -> theta = theta_min, omega = max(omega, 0);
//     theta > theta_max -> theta = theta_max, omega = min(omega, 0).
// Each beat window [onset, onset + RR) is cut into ceil(RR / dt) equal steps, so a step never
// straddles a beat onset.
//
// Measured, only what afsim_bench compares with the CVODES reference:
//   * temporal (definition-free): beat integrals of P_lv, P_sas and V_lv by the RK4 stage
//     weights (h/6)(x1 + 2 x2 + 2 x3 + x4); means are time-weighted over the collected beats;
//   * per beat: SV = V_lved - V_lves and EF = SV / V_lved x 100, with the library's default
//     definitions (simulation.closure = "angle", end_diastole = "following"): end-systole is
//     the last arrival of the aortic leaflet at theta_min before the next aortic opening
//     (dP_ao = P_lv - P_sas turning positive), end-diastole the last arrival of the mitral
//     leaflet at theta_min before that opening. V_lv at an arrival is interpolated linearly
//     inside the step at the crossing of theta_min. Beats lacking either instant are left
//     out of the SV/EF means, as in the library.
// The beats and their RR come from the same BeatSchedule and seed as run_simulation, so the
// k-th collected beat here is the k-th collected beat of a run_simulation with that seed.
#include <cstdint>

#include "afsim/model/parameters.hpp"

namespace afsim::bench {

struct Rk4Result {
  double dt_s = 0;  ///< requested step (actual h = RR / ceil(RR / dt) <= dt)
  std::int64_t simulated_beats = 0;
  std::int64_t collected_beats = 0;
  std::int64_t steps = 0;
  std::int64_t rhs_evaluations = 0;
  double wall_seconds = 0;
  double mean_SV_ml = 0, mean_EF_pct = 0;  ///< over collected beats with es and ed
  std::int64_t sv_beats = 0;               ///< beats entering the SV/EF means
  double mean_P_lv_mmHg = 0, mean_P_sas_mmHg = 0, mean_V_lv_ml = 0;  ///< time-weighted
};

/// Runs p.simulation.transient_beats discarded beats, then `collected_beats` collected ones.
/// Throws std::invalid_argument unless p uses closure "angle" and end_diastole "following",
/// and std::runtime_error if the state becomes non-finite.
Rk4Result run_rk4_baseline(const Parameters& p, std::int64_t collected_beats, double dt_s);

}  // namespace afsim::bench
