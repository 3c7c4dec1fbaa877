// RunOptions::on_simulated_beat: called with 0 and the initial volume, then once per simulated
// beat in order, with the volume whose maximum deviation RunSummary reports.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "afsim/input/config_loader.hpp"
#include "afsim/simulation/run.hpp"

namespace afsim {
namespace {

TEST(RunHooks, OnSimulatedBeatReportsEveryBeatAndTheVolume) {
  ConfigRequest req;
  req.overrides = {"simulation.beats = 3", "simulation.transient_beats = 2"};
  const Parameters p = load_parameters(req);
  std::vector<std::int64_t> beats;
  std::vector<double> volumes;
  std::int64_t collected = 0;
  RunOptions opt;
  opt.on_simulated_beat = [&](std::int64_t n, double v) {
    beats.push_back(n);
    volumes.push_back(v);
  };
  opt.on_beat = [&](const BeatRecord&) { ++collected; };
  const RunSummary s = run_simulation(p, opt);

  ASSERT_GE(beats.size(), 6u);  // 0, then 2 transient + 3 collected + the 1-2 closing beats
  ASSERT_LE(beats.size(), 8u);
  for (std::size_t i = 0; i < beats.size(); ++i) EXPECT_EQ(beats[i], static_cast<std::int64_t>(i));
  EXPECT_EQ(collected, 3);
  EXPECT_EQ(volumes.front(), s.volume_initial_ml);
  EXPECT_EQ(volumes.back(), s.volume_final_ml);
  double max_drift = 0;
  for (double v : volumes) max_drift = std::fmax(max_drift, std::fabs(v - volumes.front()));
  EXPECT_EQ(max_drift, s.volume_max_drift_ml);
  EXPECT_LT(max_drift / s.volume_initial_ml, 1e-6);
}

// A case of the parameter-space bench (bench/parameter-space.py, docs/reliability.md): a heart
// whose beats eject without a mitral closure, so that one ejection completes two beats. The last
// batch held a 21st beat of a 20-beat run: it was collected (21 rows in beats.csv), counted among
// 21 incomplete beats of 20, and the run "succeeded" with every end-diastolic index undefined
// instead of failing with "no collected beat is complete".
TEST(RunHooks, CollectsNoBeatPastTheRunWhenOneEjectionCompletesTwo) {
  ConfigRequest req;
  req.overrides = {
      "simulation.beats = 20",
      "simulation.transient_beats = 0",
      R"(rhythm.af_law = "exponential_share")",
      "heart.pressure_offset_mmHg = -10.250445087658747",
      "heart.la.E_passive_mmHg_per_ml = 0.23289212937154033",
      "heart.la.V0_ml = 8.303828046403417",
      "heart.lv.E_active_mmHg_per_ml = 21.227984544047093",
      "heart.lv.E_passive_mmHg_per_ml = 0.03648021214835477",
      "heart.lv.V0_ml = 48.701478357116166",
      "heart.ra.E_passive_mmHg_per_ml = 0.14687303021203424",
      "heart.ra.V0_ml = 39.05777309796808",
      "heart.rv.E_active_mmHg_per_ml = 5.294099977551463",
      "heart.rv.E_passive_mmHg_per_ml = 0.1394866241182353",
      "activation.T_vcp_at_1s_s = 0.8442451077479359",
      "valves.mitral.CQ_ml_per_s_per_sqrt_mmHg = 2875.450260007162",
      "valves.mitral.Kp_rad_per_s2_per_mmHg = 51903.045829880415",
      "valves.mitral.Kf_per_s = 36.58461492857992",
      "valves.mitral.Kb_rad_per_s_per_ml = 10.604318774363898",
      "valves.mitral.Kv_rad_per_s_per_ml = 18.05287465264071",
      "valves.mitral.theta_min_deg = 29.123714294998948",
      "valves.mitral.theta_max_deg = 65.13720178283505",
      "valves.aortic.CQ_ml_per_s_per_sqrt_mmHg = 1503.8239145734178",
      "valves.aortic.Kf_per_s = 396.71524581342743",
      "valves.aortic.Kb_rad_per_s_per_ml = 14.601571335775422",
      "valves.aortic.Kv_rad_per_s_per_ml = 69.59055882940011",
      "valves.aortic.theta_min_deg = 0.8249939088507918",
      "valves.tricuspid.CQ_ml_per_s_per_sqrt_mmHg = 51.85092236969591",
      "valves.tricuspid.Kp_rad_per_s2_per_mmHg = 8888.899792927483",
      "valves.tricuspid.Kf_per_s = 171.43349278087646",
      "valves.tricuspid.Kb_rad_per_s_per_ml = 9.046489520283988",
      "valves.tricuspid.theta_min_deg = 6.216696683677119",
      "valves.tricuspid.theta_max_deg = 42.40511566959278",
      "valves.pulmonary.CQ_ml_per_s_per_sqrt_mmHg = 194.9774143305465",
      "valves.pulmonary.Kb_rad_per_s_per_ml = 1.0375114601743471",
      "valves.pulmonary.Kv_rad_per_s_per_ml = 18.59337878421516",
      "valves.pulmonary.theta_min_deg = 5.71793498037881",
      "systemic.sinus.C_ml_per_mmHg = 0.13158123238909317",
      "systemic.sinus.L_mmHg_s2_per_ml = 1.7562099929104e-05",
      "systemic.artery.R_mmHg_s_per_ml = 0.3918666049813278",
      "systemic.veins.R_mmHg_s_per_ml = 0.612130274173322",
      "systemic.veins.C_ml_per_mmHg = 42.828380377649",
      "pulmonary.sinus.C_ml_per_mmHg = 0.10849075269461747",
      "pulmonary.sinus.L_mmHg_s2_per_ml = 2.764911629316898e-05",
      "pulmonary.artery.C_ml_per_mmHg = 8.276106906526543",
      "pulmonary.artery.L_mmHg_s2_per_ml = 0.006445100061720953",
      "pulmonary.arterioles_R_mmHg_s_per_ml = 0.03630350862810626",
      "pulmonary.capillaries_R_mmHg_s_per_ml = 0.21314537735164313",
      "rhythm.hr_bpm = 214.91878822792634",
      "rhythm.af_cv = 0.6654606801369031",
      "rhythm.af_exponential_variance_share = 0.018215448918168013",
      "rhythm.rr_min_s = 0.1422928707481488",
      "initial.V_lv_ml = 3359.1847110549143",
      "initial.V_ra_ml = 15.733558675832487",
      "initial.V_rv_ml = 2659.3654368426805",
      "initial.P_sas_mmHg = 291.2033412204358",
      "initial.P_pas_mmHg = 165.5555870147351",
      "initial.P_pat_mmHg = 12.977302740365559",
      "initial.P_pvn_mmHg = 313.2518746692996",
      "solver.atol = 0.2060031259955355",
      "solver.state_scale.volume_ml = 45.496391316083354",
  };
  const Parameters p = load_parameters(req);
  std::int64_t collected = 0;
  RunOptions opt;
  opt.on_beat = [&](const BeatRecord& b) {
    ++collected;
    EXPECT_LE(b.beat, 20);
  };
  try {
    const RunSummary s = run_simulation(p, opt);
    EXPECT_EQ(collected, 20);
    EXPECT_LT(s.incomplete_beats, 20);
  } catch (const NoCompleteBeat& e) {
    EXPECT_EQ(collected, 20);
    EXPECT_EQ(std::string(e.what()).rfind("no collected beat is complete: of 20 beats, ", 0), 0u)
        << e.what();
  }
}

}  // namespace
}  // namespace afsim
