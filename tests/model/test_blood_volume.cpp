// Total blood volume (SPEC section 8): with no unstressed vessel volumes,
//   V_tot = sum(V_chambers) + C_sas P_sas + C_sat P_sat + C_svn P_svn + C_pas P_pas + C_pat P_pat
//           + C_pvn P_pvn
// is an exact invariant of the 22 ODEs (every flow leaves one compartment and enters the next).
// A BDF method preserves linear invariants exactly except for the Newton-iteration error (the
// finite-difference Jacobian conserves them only to round-off) and floating-point round-off;
// the leaflet resets at the stops touch only theta/omega. So the integrated solution must keep
// V_tot far below 1e-8 relative.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "afsim/input/config_loader.hpp"
#include "afsim/model/circulation.hpp"
#include "afsim/rhythm/beat_schedule.hpp"
#include "afsim/rhythm/rr_generator.hpp"
#include "afsim/simulation/heart_integrator.hpp"

namespace afsim {
namespace {

// Brief/issue requirement: conservation to 1e-8 relative. Measured: ~2-5e-9, all of it in beat
// 0 (see ConservedOver100AfBeatsAt75Bpm), then ~1e-12 over 100 beats. Any flow that is not
// routed to exactly one downstream compartment, or a state reset that moves volume (e.g.
// clamping V or P), breaks it by orders of magnitude more.
constexpr double kRelativeVolumeTolerance = 1e-8;

Parameters load(const std::string& preset, std::vector<std::string> overrides = {}) {
  ConfigRequest req;
  req.preset = preset;
  req.overrides.assign(overrides.begin(), overrides.end());
  return load_parameters(req);
}

struct VolumeRun {
  double initial_ml = 0;
  double max_relative_drift = 0;
  double max_relative_drift_after_beat0 = 0;  ///< relative to V_tot at the end of beat 0
  std::int64_t beats_checked = 0;
};

/// Runs `beats` beats and checks V_tot at the end of every beat.
VolumeRun run_and_check_volume(const Parameters& p, int beats) {
  BeatSchedule sched(p, make_rr_generator(p.rhythm, p.simulation.seed, 0));
  HeartIntegrator integ(p);
  VolumeRun out;
  out.initial_ml = integ.circulation().total_volume_ml(integ.state().data());
  std::vector<BeatMeasurements> done;
  double after_beat0 = 0;
  for (int b = 0; b < beats; ++b) {
    integ.run_beat(sched.next(), done);
    const double v = integ.circulation().total_volume_ml(integ.state().data());
    const double rel = std::fabs(v - out.initial_ml) / out.initial_ml;
    out.max_relative_drift = std::fmax(out.max_relative_drift, rel);
    if (b == 0) after_beat0 = v;
    out.max_relative_drift_after_beat0 =
        std::fmax(out.max_relative_drift_after_beat0, std::fabs(v - after_beat0) / after_beat0);
    ++out.beats_checked;
    EXPECT_LT(rel, kRelativeVolumeTolerance)
        << p.name << ": beat " << b << " ends with V_tot = " << v << " ml, initially "
        << out.initial_ml << " ml";
  }
  return out;
}

TEST(BloodVolume, InitialTotalOfSpecAfInitialConditionsIs1177_4ml) {
  // SPEC 7/8: for the Scarsoglio heart set, "the same [KS] initial conditions but V_lv(0) =
  // V_rv(0) = 425 ml" give ~1180 ml: 20 + 425 + 20 + 425 + 0.08*100 + 1.6*100 + 20.5*0
  // + 0.18*30 + 3.8*30 + 20.5*0 = 1177.4 ml. The initial conditions are set explicitly: the
  // shipped preset has been recalibrated (presets/anselmino2015-af.toml now starts from
  // V_lv = V_rv = 365 ml, 1057.4 ml, see the next test).
  const Parameters p =
      load("anselmino2015-af",
           {"initial.V_la_ml = 20.0", "initial.V_lv_ml = 425.0", "initial.V_ra_ml = 20.0",
            "initial.V_rv_ml = 425.0", "initial.P_sas_mmHg = 100.0", "initial.P_sat_mmHg = 100.0",
            "initial.P_svn_mmHg = 0.0", "initial.P_pas_mmHg = 30.0", "initial.P_pat_mmHg = 30.0",
            "initial.P_pvn_mmHg = 0.0"});
  const Circulation circ(p);
  const State y = circ.initial_state();
  // Only the decimal representation of the inputs limits this sum: 1e-12 relative.
  EXPECT_NEAR(circ.total_volume_ml(y.data()), 1177.4, 1177.4 * 1e-12);
}

TEST(BloodVolume, InitialTotalOfAnselminoPresetFollowsItsInitialConditions) {
  // Whatever the preset's calibration, its conserved total is fixed by its [initial] table and
  // the vessel compliances (SPEC 8): flows start at 0, so nothing else enters.
  const Parameters p = load("anselmino2015-af");
  const Circulation circ(p);
  const State y = circ.initial_state();
  const InitialConditions& i = p.initial;
  const double expected = i.V_la_ml + i.V_lv_ml + i.V_ra_ml + i.V_rv_ml +
                          p.systemic.sinus.C_ml_per_mmHg * i.P_sas_mmHg +
                          p.systemic.artery.C_ml_per_mmHg * i.P_sat_mmHg +
                          p.systemic.veins.C_ml_per_mmHg * i.P_svn_mmHg +
                          p.pulmonary.sinus.C_ml_per_mmHg * i.P_pas_mmHg +
                          p.pulmonary.artery.C_ml_per_mmHg * i.P_pat_mmHg +
                          p.pulmonary.veins.C_ml_per_mmHg * i.P_pvn_mmHg;
  EXPECT_NEAR(circ.total_volume_ml(y.data()), expected, expected * 1e-14);
  std::printf("  anselmino2015-af initial total: %.6f ml\n", circ.total_volume_ml(y.data()));
  // All flows zero and every leaflet at theta_min (SPEC 7).
  for (std::size_t k : {state::Q_sas, state::Q_sat, state::Q_pas, state::Q_pat})
    EXPECT_EQ(y[k], 0.0);
  for (std::size_t k = 0; k < kValveCount; ++k) {
    EXPECT_EQ(y[state::theta_mi + k], circ.leaflet(static_cast<ValveId>(k))->theta_min_rad);
    EXPECT_EQ(y[state::omega_mi + k], 0.0);
  }
}

TEST(BloodVolume, InitialTotalOfKorakianitisShiPresetIs1327_4ml) {
  // SPEC 7/8: KS initial conditions, V_lv = V_rv = 500 ml: 1040 + 287.4 = 1327.4 ml.
  const Parameters p = load("korakianitis-shi-2006");
  const Circulation circ(p);
  const State y = circ.initial_state();
  EXPECT_NEAR(circ.total_volume_ml(y.data()), 1327.4, 1327.4 * 1e-12);
}

TEST(BloodVolume, InitialTotalMatchesTheSpecFormulaForAnyState) {
  // total_volume_ml must be exactly the SPEC 8 sum, whatever the state: use an arbitrary state
  // with distinct values so that a missing or swapped compliance is detected.
  const Parameters p = load("anselmino2015-af");
  const Circulation circ(p);
  State y{};
  for (std::size_t i = 0; i < kStateCount; ++i) y[i] = 3.0 + 1.7 * static_cast<double>(i);
  namespace s = state;
  const double expected =
      y[s::V_la] + y[s::V_lv] + y[s::V_ra] + y[s::V_rv] +
      p.systemic.sinus.C_ml_per_mmHg * y[s::P_sas] + p.systemic.artery.C_ml_per_mmHg * y[s::P_sat] +
      p.systemic.veins.C_ml_per_mmHg * y[s::P_svn] + p.pulmonary.sinus.C_ml_per_mmHg * y[s::P_pas] +
      p.pulmonary.artery.C_ml_per_mmHg * y[s::P_pat] +
      p.pulmonary.veins.C_ml_per_mmHg * y[s::P_pvn];
  EXPECT_NEAR(circ.total_volume_ml(y.data()), expected, std::fabs(expected) * 1e-14);
}

TEST(BloodVolume, RightHandSideConservesVolumeExactly) {
  // d V_tot / dt = sum(dV_ch/dt) + sum(C dP/dt) must vanish identically (up to round-off of the
  // flows, ~1e-13 of a few-hundred ml/s flow) at an arbitrary state, for every valve state.
  const Parameters p = load("anselmino2015-af");
  const Circulation circ(p);
  BeatSchedule sched(p, make_rr_generator(p.rhythm, p.simulation.seed, 0));
  const Beat beat = sched.next();
  State y = circ.initial_state();
  y[state::V_lv] = 130.0;
  y[state::Q_sas] = 40.0;
  y[state::Q_sat] = 70.0;
  y[state::P_svn] = 6.0;
  y[state::P_pvn] = 9.0;
  y[state::Q_pas] = 30.0;
  y[state::Q_pat] = 60.0;
  y[state::theta_mi] = 1.0;
  y[state::theta_ao] = 0.6;
  y[state::omega_ao] = 3.0;
  const LeafletState all_states[] = {LeafletState::free, LeafletState::at_min,
                                     LeafletState::at_max};
  for (double t : {0.01, 0.1, 0.25, 0.5}) {
    for (LeafletState ls : all_states) {
      std::array<LeafletState, kValveCount> leaflets{};
      leaflets.fill(ls);
      State dy{};
      circ.derivatives(beat.onset_s + t, y.data(), dy.data(), beat.drive, leaflets);
      namespace s = state;
      const double dVdt = dy[s::V_la] + dy[s::V_lv] + dy[s::V_ra] + dy[s::V_rv] +
                          p.systemic.sinus.C_ml_per_mmHg * dy[s::P_sas] +
                          p.systemic.artery.C_ml_per_mmHg * dy[s::P_sat] +
                          p.systemic.veins.C_ml_per_mmHg * dy[s::P_svn] +
                          p.pulmonary.sinus.C_ml_per_mmHg * dy[s::P_pas] +
                          p.pulmonary.artery.C_ml_per_mmHg * dy[s::P_pat] +
                          p.pulmonary.veins.C_ml_per_mmHg * dy[s::P_pvn];
      // Flows here are O(1e3) ml/s; 1e-9 ml/s is ~1e-12 relative.
      EXPECT_NEAR(dVdt, 0.0, 1e-9) << "t = " << t;
    }
  }
}

TEST(BloodVolume, ConservedOver100AfBeatsAt75Bpm) {
  // The issue: AF preset, 75 bpm, 100 beats, checked at every beat end.
  const Parameters p = load("anselmino2015-af", {"rhythm.hr_bpm = 75.0"});
  const VolumeRun r = run_and_check_volume(p, 100);
  EXPECT_EQ(r.beats_checked, 100);
  // Practically all of the drift (~3e-9) arises in beat 0, where the overfilled ventricles
  // eject at thousands of ml/s and the Newton corrections are large. The 99 ordinary beats
  // after it must conserve V_tot to round-off: measured ~1e-12, bound 1e-10.
  EXPECT_LT(r.max_relative_drift_after_beat0, 1e-10);
  std::printf("  max relative drift of V_tot: %.3e (after beat 0: %.3e)\n", r.max_relative_drift,
              r.max_relative_drift_after_beat0);
}

TEST(BloodVolume, ConservedOverNsrBeats) {
  // Active atria add the atrial activation terms; volume must still be conserved.
  const Parameters p = load("nsr");
  const VolumeRun r = run_and_check_volume(p, 40);
  EXPECT_EQ(r.beats_checked, 40);
  std::printf("  max relative drift of V_tot: %.3e (after beat 0: %.3e)\n", r.max_relative_drift,
              r.max_relative_drift_after_beat0);
}

TEST(BloodVolume, ConservedOverKorakianitisShiBeats) {
  // KS heart, chamber offset p0 = 1 mmHg, 1327.4 ml.
  const Parameters p = load("korakianitis-shi-2006");
  const VolumeRun r = run_and_check_volume(p, 40);
  EXPECT_EQ(r.beats_checked, 40);
  EXPECT_NEAR(r.initial_ml, 1327.4, 1e-9);
  std::printf("  max relative drift of V_tot: %.3e (after beat 0: %.3e)\n", r.max_relative_drift,
              r.max_relative_drift_after_beat0);
}

}  // namespace
}  // namespace afsim
