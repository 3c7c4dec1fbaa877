// Sinus rhythm at a fixed RR reaches a periodic steady state with physiological values.
//
// (1) The nsr preset (SPEC 6: Scarsoglio heart, active atria) with rhythm.kind = "fixed" at
//     75 bpm, compared with SPEC 6's prototype NSR run at 75 bpm (SV ~ 68 ml, EF ~ 0.54 with
//     EF = SV / max V_lv, mean P_sat ~ 105 mmHg) and with normal adult resting physiology.
// (2) The korakianitis-shi-2006 preset (SPEC 10.3: the original healthy KS 2006 configuration,
//     fixed RR = 1 s), compared with the healthy adult state KS 2006 reproduces: CO ~ 5 l/min,
//     aortic pressure ~ 120/80 mmHg.
// Steady state: RunSummary.steady_state_beat, the first beat whose onset state differs from the
// previous one by less than simulation.steady_state_tolerance (1e-4 in the presets), relative to
// each state or, when smaller, its kind's typical magnitude (solver.state_scale).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "afsim/analysis/index_catalog.hpp"
#include "afsim/input/config_loader.hpp"
#include "afsim/simulation/heart_integrator.hpp"
#include "afsim/simulation/run.hpp"

namespace afsim {
namespace {

constexpr std::int64_t kTransient = 20;
constexpr std::int64_t kCollected = 40;
// The brief: steady state must be reached within the run, "below e.g. 60 beats". SPEC 7 reports
// periodicity to < 0.1 % after ~12 beats from these initial conditions; 1e-4 needs somewhat more.
constexpr std::int64_t kMaxSteadyStateBeat = kTransient + kCollected;

Parameters load(const std::string& preset, std::vector<std::string> overrides) {
  ConfigRequest req;
  req.preset = preset;
  req.overrides.assign(overrides.begin(), overrides.end());
  req.overrides.push_back("simulation.transient_beats = " + std::to_string(kTransient));
  req.overrides.push_back("simulation.beats = " + std::to_string(kCollected));
  return load_parameters(req);
}

/// Integrates flows over the traced (steady-state) beats.
class FlowIntegrator final : public TraceSink {
 public:
  /// Integrates over window_s from the first sample (whole beats).
  FlowIntegrator(double dt, double window_s) : dt_(dt), window_s_(window_s) {}
  void sample(double t_s, const State& y, const AlgebraicQuantities& d) override {
    // The integrator accumulates its sample times (t += dt), so the last sample of a beat can
    // fall a few 1e-14 s before the end of the beat and repeat the next beat's first sample
    // (see tests/solver/test_trace_sampling.cpp). Skip such repeats: the rectangle rule below
    // needs one sample per dt.
    if (n_ > 0 && t_s - last_t_ < 0.5 * dt_) return;
    if (n_ == 0) first_t_ = t_s;
    if (t_s - first_t_ > window_s_ - 0.5 * dt_) return;  // a repeat at the end of the window
    last_t_ = t_s;
    ++n_;
    Q_ao_ += d.Q_ao * dt_;
    Q_sat_ += y[state::Q_sat] * dt_;
    V_lv_max_ = std::max(V_lv_max_, y[state::V_lv]);
  }
  double duration_s() const { return static_cast<double>(n_) * dt_; }
  double aortic_volume_ml() const { return Q_ao_; }
  double mean_systemic_flow_ml_per_s() const { return Q_sat_ / duration_s(); }
  double V_lv_max_ml() const { return V_lv_max_; }

 private:
  double dt_;
  double window_s_;
  double first_t_ = 0, last_t_ = 0;
  std::int64_t n_ = 0;
  double Q_ao_ = 0, Q_sat_ = 0, V_lv_max_ = 0;
};

double mean(const RunSummary& s, Index i) { return s.indexes[static_cast<std::size_t>(i)].mean; }
double sd(const RunSummary& s, Index i) { return s.indexes[static_cast<std::size_t>(i)].sd; }

void print_summary(const char* label, const RunSummary& s) {
  std::printf(
      "  %s: steady_state_beat %lld; SV %.2f ml, EF %.2f %%, CO %.3f l/min, P_sas %.2f "
      "(%.2f/%.2f) mmHg, P_lv_max %.2f, V_lved %.2f ml, P_la %.2f, P_lved %.2f mmHg\n",
      label, static_cast<long long>(s.steady_state_beat), mean(s, Index::SV), mean(s, Index::EF),
      mean(s, Index::CO), mean(s, Index::P_sas), mean(s, Index::P_sas_syst),
      mean(s, Index::P_sas_dias), mean(s, Index::P_lv_max), mean(s, Index::V_lved),
      mean(s, Index::P_la), mean(s, Index::P_lved));
}

/// Every per-beat index of a periodic solution has a beat-to-beat SD that is negligible
/// compared with its mean: 1e-3 relative (the steady-state tolerance is 1e-4 per state).
void expect_periodic(const RunSummary& s, const char* label) {
  for (std::size_t i = 0; i < kIndexCount; ++i) {
    if (index_catalog()[i].kind != IndexKind::per_beat) continue;
    const IndexStatistic& st = s.indexes[i];
    EXPECT_EQ(st.count, kCollected) << label << " " << index_catalog()[i].key;
    EXPECT_LT(st.sd, 1e-3 * std::fabs(st.mean) + 1e-9)
        << label << " " << index_catalog()[i].key << ": mean " << st.mean << " sd " << st.sd;
  }
  EXPECT_EQ(s.incomplete_beats, 0) << label;
}

TEST(NsrSteadyState, FixedRr75BpmReachesPeriodicSteadyStateWithPhysiologicalValues) {
  const Parameters p = load("nsr", {"rhythm.kind = \"fixed\"", "rhythm.hr_bpm = 75.0"});
  ASSERT_EQ(p.rhythm.kind, RhythmKind::fixed);
  ASSERT_TRUE(p.activation.atria_active);
  constexpr double kDt = 1e-4;
  FlowIntegrator flows(kDt, 2 * 0.8);
  RunOptions opt;
  opt.trace = &flows;
  opt.trace_beats = 2;  // two steady-state beats, from the first collected one
  opt.trace_dt_s = kDt;
  const RunSummary s = run_simulation(p, opt);
  print_summary("nsr fixed 75 bpm", s);

  // Steady state reached, within the run (and not trivially at the first beat: the initial
  // state, V_lv = V_rv = 425 ml, is far from the periodic orbit).
  EXPECT_GE(s.steady_state_beat, 2);
  EXPECT_LT(s.steady_state_beat, kMaxSteadyStateBeat);
  expect_periodic(s, "nsr");

  // --- Comparison with SPEC 6 (prototype NSR run at 75 bpm) ---
  // Net ejected volume per beat from the trace: integral of Q_ao over 2 beats / 2.
  ASSERT_NEAR(flows.duration_s(), 1.6, 1e-9);
  const double net_sv = flows.aortic_volume_ml() / 2.0;
  std::printf("  net aortic ejection %.3f ml/beat, mean Q_sat %.3f ml/s, max V_lv %.2f ml\n",
              net_sv, flows.mean_systemic_flow_ml_per_s(), flows.V_lv_max_ml());
  // Tolerance of the SPEC 6 comparisons: 10 %. SPEC 6's numbers come from a prototype with the
  // Scarsoglio heart set (E_lv,A = 2.75, E_la,B = 0.09, p0 = 0, ~1180 ml), Gaussian RR
  // (0.8 +- 0.06 s) and RK4; presets/anselmino2015-af.toml (which nsr builds on) has since been
  // recalibrated to Anselmino's Table 1 (E_lv,A = 2.42, E_la,B = 0.15, p0 = 1 mmHg, less blood),
  // which moves these values by a few per cent. A broken pump (e.g. a valve that does not open,
  // or SV measured as the gross max - min volume, ~12 ml more) is far outside 10 %.
  // SPEC 6: SV ~ 68 ml.
  EXPECT_NEAR(net_sv, 68.0, 0.10 * 68.0);
  EXPECT_NEAR(mean(s, Index::SV), 68.0, 0.10 * 68.0);
  // SPEC 6: EF ~ 0.54, with EF = SV / max(V_lv) (SPEC 9 "EF (SV/EDV_max)"). Our EF index is
  // SV / V_lved per SPEC 7.1 (V_lved at the mitral closure, which is <= max V_lv by the
  // closing back-flow), so compare the SPEC 6 definition here.
  EXPECT_NEAR(mean(s, Index::SV) / flows.V_lv_max_ml(), 0.54, 0.10 * 0.54);
  // SPEC 6: mean P_sat ~ 105 mmHg; P_sas exceeds it by R_sas Q_sas ~ 0.003 * 85 = 0.3 mmHg.
  EXPECT_NEAR(mean(s, Index::P_sas), 105.0, 0.10 * 105.0);

  // --- Internal consistency of the flow indexes ---
  // In a periodic state the mean systemic flow equals the cardiac output; CO is SV x HR.
  // SV measured between valve closures differs from the net ejection by the leaks through the
  // closed valves (~0.1 ml/s, SPEC 3) and the sampling of the integral: allow 1 %.
  const double co_from_flow = flows.mean_systemic_flow_ml_per_s() * 60.0 / 1000.0;
  EXPECT_NEAR(mean(s, Index::CO), co_from_flow, 0.01 * co_from_flow);
  EXPECT_NEAR(mean(s, Index::SV), net_sv, 0.01 * net_sv);
  // CO = SV x HR_n / 1000 exactly when every beat has the same RR.
  EXPECT_NEAR(mean(s, Index::CO), mean(s, Index::SV) * 75.0 / 1000.0, 1e-9);

  // --- Normal adult resting physiology (textbook ranges, e.g. Guyton & Hall; ASE/EACVI 2015
  // chamber quantification for LV volumes and EF) ---
  EXPECT_GT(mean(s, Index::SV), 55.0);  // resting SV 55-100 ml
  EXPECT_LT(mean(s, Index::SV), 100.0);
  EXPECT_GT(mean(s, Index::EF), 50.0);  // normal LVEF 52-72 % (ASE): 50-72 %
  EXPECT_LT(mean(s, Index::EF), 72.0);
  EXPECT_GT(mean(s, Index::CO), 4.0);  // resting CO 4-8 l/min
  EXPECT_LT(mean(s, Index::CO), 8.0);
  EXPECT_GT(mean(s, Index::P_sas), 70.0);  // mean arterial pressure 70-110 mmHg
  EXPECT_LT(mean(s, Index::P_sas), 110.0);
  EXPECT_GT(mean(s, Index::P_sas_syst), 100.0);  // systolic 100-140 mmHg
  EXPECT_LT(mean(s, Index::P_sas_syst), 140.0);
  EXPECT_GT(mean(s, Index::P_sas_dias), 60.0);  // diastolic 60-90 mmHg
  EXPECT_LT(mean(s, Index::P_sas_dias), 90.0);
  EXPECT_GT(mean(s, Index::P_sas_syst) - mean(s, Index::P_sas_dias), 25.0);  // pulse pressure
  EXPECT_LT(mean(s, Index::P_sas_syst) - mean(s, Index::P_sas_dias), 60.0);  // 25-60 mmHg
  EXPECT_GT(mean(s, Index::P_lv_max), 100.0);  // peak LV pressure = systolic, 100-140 mmHg
  EXPECT_LT(mean(s, Index::P_lv_max), 140.0);
  // No stenosis: peak LV-aortic gradient < 10 mmHg in a normal heart.
  EXPECT_LT(mean(s, Index::P_lv_max) - mean(s, Index::P_sas_syst), 10.0);
  EXPECT_GT(mean(s, Index::V_lved), 90.0);   // LVEDV ~ 60-160 ml; with SV 68 and EF > 50 %
  EXPECT_LT(mean(s, Index::V_lved), 160.0);  // it must be below 136 ml, above 90 ml
  EXPECT_GT(mean(s, Index::P_la), 4.0);      // mean LA pressure 4-12 mmHg
  EXPECT_LT(mean(s, Index::P_la), 12.0);
  // LVEDP: normal ~3-12 mmHg, "elevated filling pressure" above 15-16 mmHg (ASE/EACVI 2016
  // diastolic-function recommendations); accept up to 16.
  EXPECT_GT(mean(s, Index::P_lved), 3.0);
  EXPECT_LT(mean(s, Index::P_lved), 16.0);
  // Temporal SD of P_lv exceeds its mean in a beating ventricle (SPEC 7.1's evidence).
  EXPECT_GT(sd(s, Index::P_lv), 0.8 * mean(s, Index::P_lv));
  // Volume is conserved along the run (SPEC 8).
  EXPECT_LT(s.volume_max_drift_ml, 1e-8 * s.volume_initial_ml);
}

TEST(NsrSteadyState, KorakianitisShi2006ReachesSteadyStateWithHealthyValues) {
  const Parameters p = load("korakianitis-shi-2006", {});
  ASSERT_EQ(p.rhythm.kind, RhythmKind::fixed);
  ASSERT_DOUBLE_EQ(p.rhythm.hr_bpm, 60.0);
  const RunSummary s = run_simulation(p);
  print_summary("korakianitis-shi-2006", s);

  EXPECT_GE(s.steady_state_beat, 2);
  EXPECT_LT(s.steady_state_beat, kMaxSteadyStateBeat);
  expect_periodic(s, "korakianitis-shi-2006");

  // KS 2006 healthy adult at 60 bpm: CO ~ 5 l/min, aortic pressure ~ 120/80 mmHg (the brief;
  // SPEC 9 notes the KS heart set runs 8-10 % higher in pressure than the Scarsoglio set).
  // Ranges: CO 5 l/min +- 20 % (so SV = CO / HR 67-100 ml at 60 bpm), systolic 120 +- 15 %,
  // diastolic 80 +- 15 %, time-mean aortic pressure between 80 and 120, normal EF 50-75 %, mean
  // LA pressure 4-15 mmHg (normal PCWP, upper limit 15).
  EXPECT_GT(mean(s, Index::CO), 4.0);
  EXPECT_LT(mean(s, Index::CO), 6.0);
  EXPECT_GT(mean(s, Index::SV), 67.0);
  EXPECT_LT(mean(s, Index::SV), 100.0);
  EXPECT_GT(mean(s, Index::EF), 50.0);
  EXPECT_LT(mean(s, Index::EF), 75.0);
  EXPECT_GT(mean(s, Index::P_sas_syst), 102.0);
  EXPECT_LT(mean(s, Index::P_sas_syst), 138.0);
  EXPECT_GT(mean(s, Index::P_sas_dias), 68.0);
  EXPECT_LT(mean(s, Index::P_sas_dias), 92.0);
  EXPECT_GT(mean(s, Index::P_sas), 80.0);
  EXPECT_LT(mean(s, Index::P_sas), 120.0);
  // Peak LV pressure = systolic pressure in a normal heart (no stenosis, < 10 mmHg gradient).
  EXPECT_GT(mean(s, Index::P_lv_max), 102.0);
  EXPECT_LT(mean(s, Index::P_lv_max) - mean(s, Index::P_sas_syst), 10.0);
  EXPECT_GT(mean(s, Index::P_la), 4.0);
  EXPECT_LT(mean(s, Index::P_la), 15.0);
  // Pulmonary artery: the right ventricle must eject into it. Normal mean PA pressure is 10-20
  // mmHg; the KS vessel set gives ~30-35 mmHg in the AF/NSR presets, hence the upper bound 40.
  // A pulse pressure of at least 5 mmHg (normal ~15) shows that the pulmonary valve ejects.
  EXPECT_GT(mean(s, Index::P_pas), 10.0);
  EXPECT_LT(mean(s, Index::P_pas), 40.0);
  EXPECT_GT(mean(s, Index::P_pas_syst) - mean(s, Index::P_pas_dias), 5.0);
  EXPECT_LT(s.volume_max_drift_ml, 1e-8 * s.volume_initial_ml);
}

}  // namespace
}  // namespace afsim
