// BeatRecorder (analysis/beat_recorder.hpp) driven directly, without an ODE solve: a synthetic
// sequence of beat windows, located roots, leaflet closures and integrals, fed through the same
// calls and in the same order as HeartIntegrator (simulation/heart_integrator.cpp):
//   begin_beat at each onset; at a root, leaflet_closed (valves that arrived at theta_min) then
//   events(directions of the 5 recorder event functions); add_integrals for each integrated
//   stretch; end_beat at the end of the window; finish at the end of the run.
// The states are made up: only the fields the recorder reads are set (P_la, P_lv, the flows and
// dP of the derived quantities; V_la, V_lv, P_sas, P_pas, P_pvn, Q_sas, Q_pas of the state).
//
// What is checked, with the numbers worked by hand in the comments of each test:
//   - the pairing of end-systole (last aortic closure before the next aortic opening) and
//     end-diastole ("following": the last mitral closure before the next aortic opening;
//     "preceding": the last mitral closure before the beat's own opening), docs/model.md 10.1
//     and docs/model-choices.md item 2, and when each beat is reported;
//   - the closure definitions (flow: falling zeros of dP; angle: leaflet arrivals at theta_min);
//   - the extrema of P_lv, P_sas, P_pas over the window (onset, extremum roots, end only);
//   - the integrals: stroke work = area of a rectangular and a triangular PV loop, beat means,
//     integrated here with Simpson's rule from BeatRecorder::integrands (exact: each integrand
//     is at most quadratic in t on each stretch);
//   - incomplete beats (no ejection; an ejection that never ends; a next window without one).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstddef>
#include <vector>

#include "afsim/analysis/beat_indexes.hpp"
#include "afsim/analysis/beat_recorder.hpp"
#include "afsim/analysis/index_catalog.hpp"
#include "afsim/model/circulation.hpp"

namespace afsim {
namespace {

constexpr double kV0 = 5.0;              // V0_lv of the presets
constexpr double kRel = 1e-12;           // a handful of roundings
constexpr double kJ = 1.33322387415e-4;  // J per mmHg ml (133.322387415 Pa x 1e-6 m^3)

/// The quantities the recorder reads at one instant.
struct Instant {
  double P_la = 8, V_la = 60, P_lv = 10, V_lv = 100, P_sas = 90, P_pas = 18, P_pvn = 7;
  double Q_mi = 0, Q_ao = 0;
};

Instant lv(double V_lv, double P_lv = 10) {
  Instant s;
  s.V_lv = V_lv;
  s.P_lv = P_lv;
  return s;
}

void to_state(const Instant& s, State& y, AlgebraicQuantities& d) {
  y = State{};
  d = AlgebraicQuantities{};
  y[state::V_la] = s.V_la;
  y[state::V_lv] = s.V_lv;
  y[state::P_sas] = s.P_sas;
  y[state::P_pas] = s.P_pas;
  y[state::P_pvn] = s.P_pvn;
  d.P_la = s.P_la;
  d.P_lv = s.P_lv;
  d.Q_mi = s.Q_mi;
  d.Q_ao = s.Q_ao;
  d.dP[static_cast<std::size_t>(ValveId::mitral)] = s.P_la - s.P_lv;
  d.dP[static_cast<std::size_t>(ValveId::aortic)] = s.P_lv - s.P_sas;
}

/// Root directions of the recorder's event functions (0 dP_ao, 1 dP_mi, 2-4 extrema).
enum Root : std::size_t { kAo = 0, kMi = 1, kLvExtremum = 2, kSasExtremum = 3, kPasExtremum = 4 };

/// Feeds a BeatRecorder the way HeartIntegrator does.
class Feed {
 public:
  Feed(ClosureDefinition closure, EndDiastolePairing pairing) : rec_(closure, pairing) {}

  void begin(double onset_s, double rr_s, const Instant& s = {}) {
    to_state(s, y_, d_);
    rec_.begin_beat(onset_s, rr_s, y_.data(), d_);
  }
  /// A root at t of event function `which` in direction `dir`.
  void root(double t_s, Root which, int dir, const Instant& s) {
    std::array<int, BeatRecorder::kEventCount> r{};
    r[which] = dir;
    to_state(s, y_, d_);
    rec_.events(r.data(), t_s, y_.data(), d_, done);
  }
  void aortic_opens(double t_s, const Instant& s = {}) { root(t_s, kAo, +1, s); }
  void aortic_flow_ends(double t_s, const Instant& s) { root(t_s, kAo, -1, s); }
  void mitral_flow_ends(double t_s, const Instant& s) { root(t_s, kMi, -1, s); }
  /// A leaflet arrives at theta_min: leaflet_closed, then the root's events (none of the
  /// recorder's functions crossed, as at an impact root).
  void leaflet_closes(ValveId v, double t_s, const Instant& s) {
    to_state(s, y_, d_);
    rec_.leaflet_closed(v, t_s, y_.data(), d_);
    const std::array<int, BeatRecorder::kEventCount> r{};
    rec_.events(r.data(), t_s, y_.data(), d_, done);
  }
  void integrals(const std::array<double, BeatRecorder::kIntegrandCount>& q) {
    rec_.add_integrals(q.data());
  }
  void end(const Instant& s = {}) {
    to_state(s, y_, d_);
    rec_.end_beat(y_.data(), d_, done);
  }
  void finish() { rec_.finish(done); }
  /// Window 0 of 1 s ejects: mitral closure 0.02 (V 120), aortic opening 0.05, end of the
  /// aortic forward flow 0.35 (V 50, P 95), end of the window.
  void window_0_ejects() {
    begin(0.0, 1.0);
    mitral_flow_ends(0.02, lv(120));
    aortic_opens(0.05);
    aortic_flow_ends(0.35, lv(50, 95));
    end();
  }

  std::vector<BeatMeasurements> done;

 private:
  BeatRecorder rec_;
  State y_{};
  AlgebraicQuantities d_{};
};

double idx(const BeatIndexes& b, Index i) { return b[static_cast<std::size_t>(i)]; }

void expect_snapshot(const LeftHeartSnapshot& s, double t_s, double V_lv, const char* what) {
  EXPECT_EQ(s.t_s, t_s) << what;
  EXPECT_EQ(s.V_lv_ml, V_lv) << what;
}

// ---------------------------------------------------------------------------------------------
// Pairing. Four windows, each with a mitral closure (MC), an aortic opening (AO) and an aortic
// closure (AC), flow closure (falling zeros of dP):
//   window  onset  RR    MC (t, V_lv)   AO     AC (t, V_lv)
//   0       0.0    1.0   0.02, 120      0.05   0.35, 50
//   1       1.0    0.8   1.02, 125      1.05   1.33, 52
//   2       1.8    0.9   1.82, 118      1.85   2.12, 49
//   3       2.7    0.6   2.72, 121      2.75   3.00, 51
// "following": ED_n = MC_{n+1}: SV = 125-50 = 75, 118-52 = 66, 121-49 = 72; beat 3 has no
// next opening: no ED. "preceding": ED_n = MC_n: SV = 120-50 = 70, 125-52 = 73, 118-49 = 69,
// 121-51 = 70. Either way beat n is reported at AO_{n+1}, beat 3 at finish().

struct Window {
  double onset, rr, t_mc, V_mc, t_ao, t_ac, V_ac;
};
constexpr std::array<Window, 4> kWindows = {{{0.0, 1.0, 0.02, 120, 0.05, 0.35, 50},
                                             {1.0, 0.8, 1.02, 125, 1.05, 1.33, 52},
                                             {1.8, 0.9, 1.82, 118, 1.85, 2.12, 49},
                                             {2.7, 0.6, 2.72, 121, 2.75, 3.00, 51}}};

/// Runs the four windows; reported[k] = beats reported after each call, in the order
/// begin, MC, AO, AC, end of each window, then finish.
std::vector<std::size_t> run_four_windows(Feed& f) {
  std::vector<std::size_t> reported;
  for (const Window& w : kWindows) {
    f.begin(w.onset, w.rr);
    reported.push_back(f.done.size());
    f.mitral_flow_ends(w.t_mc, lv(w.V_mc));
    reported.push_back(f.done.size());
    f.aortic_opens(w.t_ao);
    reported.push_back(f.done.size());
    f.aortic_flow_ends(w.t_ac, lv(w.V_ac, 95));
    reported.push_back(f.done.size());
    f.end();
    reported.push_back(f.done.size());
  }
  f.finish();
  reported.push_back(f.done.size());
  return reported;
}

// A beat is reported once the next ejection has begun (at AO of the next window), the last at
// finish(): 0 until window 1's AO, then one more at each AO, the fourth at finish.
const std::vector<std::size_t> kReportedAfterEachCall = {0, 0, 0, 0, 0,  //
                                                         0, 0, 1, 1, 1,  //
                                                         1, 1, 2, 2, 2,  //
                                                         2, 2, 3, 3, 3,  //
                                                         4};

TEST(BeatRecorderPairing, FollowingTakesTheMitralClosureThatEndsTheBeatsFilling) {
  Feed f(ClosureDefinition::flow, EndDiastolePairing::following);
  EXPECT_EQ(run_four_windows(f), kReportedAfterEachCall);
  ASSERT_EQ(f.done.size(), 4u);
  for (std::size_t n = 0; n < 4; ++n) {
    const BeatMeasurements& m = f.done[n];
    EXPECT_EQ(m.onset_s, kWindows[n].onset);
    EXPECT_EQ(m.rr_s, kWindows[n].rr);
    ASSERT_TRUE(m.has_end_systole) << n;
    expect_snapshot(m.end_systole, kWindows[n].t_ac, kWindows[n].V_ac, "ES");
    EXPECT_EQ(m.end_systole.P_lv_mmHg, 95.0);
    EXPECT_EQ(m.end_systole.P_la_mmHg, 8.0);
    EXPECT_EQ(m.end_systole.V_la_ml, 60.0);
  }
  // ED_n = MC_{n+1}, which falls after onset n+1.
  const double expected_sv[3] = {75, 66, 72};
  for (std::size_t n = 0; n < 3; ++n) {
    const BeatMeasurements& m = f.done[n];
    ASSERT_TRUE(m.has_end_diastole) << n;
    expect_snapshot(m.end_diastole, kWindows[n + 1].t_mc, kWindows[n + 1].V_mc, "ED");
    EXPECT_GT(m.end_diastole.t_s, m.onset_s + m.rr_s);
    const BeatIndexes b = compute_beat_indexes(m, kV0);
    EXPECT_EQ(idx(b, Index::SV), expected_sv[n]);
    // CO = SV x 60 / RR / 1000: 75 x 60 / 1.0 = 4.5, 66 x 75 = 4.95, 72 x 66.67 = 4.8 l/min.
    const double expected_co[3] = {4.5, 4.95, 4.8};
    EXPECT_NEAR(idx(b, Index::CO), expected_co[n], kRel * 5);
  }
  // Beat 3: no later opening, so no end-diastole: SV is missing (an incomplete beat).
  EXPECT_FALSE(f.done[3].has_end_diastole);
  EXPECT_TRUE(std::isnan(idx(compute_beat_indexes(f.done[3], kV0), Index::SV)));
}

TEST(BeatRecorderPairing, PrecedingTakesTheMitralClosureBeforeTheBeatsOwnOpening) {
  Feed f(ClosureDefinition::flow, EndDiastolePairing::preceding);
  EXPECT_EQ(run_four_windows(f), kReportedAfterEachCall);
  ASSERT_EQ(f.done.size(), 4u);
  const double expected_sv[4] = {70, 73, 69, 70};
  for (std::size_t n = 0; n < 4; ++n) {
    const BeatMeasurements& m = f.done[n];
    ASSERT_TRUE(m.has_end_systole && m.has_end_diastole) << n;
    expect_snapshot(m.end_systole, kWindows[n].t_ac, kWindows[n].V_ac, "ES");
    expect_snapshot(m.end_diastole, kWindows[n].t_mc, kWindows[n].V_mc, "ED");
    EXPECT_EQ(idx(compute_beat_indexes(m, kV0), Index::SV), expected_sv[n]);
  }
}

TEST(BeatRecorderPairing, EndSystoleAfterTheNextOnsetBelongsToTheBeatStillEjecting) {
  // RR_0 = 0.3 s: beat 0 opens at 0.05 and is still ejecting at its window's end (0.3); its
  // aortic closure falls at 0.32, in window 1. Window 1: MC 0.36 (V 80), AO 0.40, AC 0.60
  // (V 40). ES_0 = (0.32, 60). following: ED_0 = MC at 0.36 (V 80), SV_0 = 80 - 60 = 20;
  // preceding: ED_0 = MC at 0.02 (V 120), SV_0 = 120 - 60 = 60.
  for (const auto pairing : {EndDiastolePairing::following, EndDiastolePairing::preceding}) {
    Feed f(ClosureDefinition::flow, pairing);
    f.begin(0.0, 0.3);
    f.mitral_flow_ends(0.02, lv(120));
    f.aortic_opens(0.05);
    f.end();
    EXPECT_EQ(f.done.size(), 0u) << "beat 0 still ejecting waits";
    f.begin(0.3, 0.7);
    f.aortic_flow_ends(0.32, lv(60, 90));
    EXPECT_EQ(f.done.size(), 0u) << "reported at the next opening, not at its closure";
    f.mitral_flow_ends(0.36, lv(80));
    f.aortic_opens(0.40);
    ASSERT_EQ(f.done.size(), 1u);
    f.aortic_flow_ends(0.60, lv(40, 90));
    f.end();
    f.finish();
    ASSERT_EQ(f.done.size(), 2u);
    const BeatMeasurements& b0 = f.done[0];
    ASSERT_TRUE(b0.has_end_systole && b0.has_end_diastole);
    expect_snapshot(b0.end_systole, 0.32, 60, "ES_0 after onset 1");
    const bool following = pairing == EndDiastolePairing::following;
    expect_snapshot(b0.end_diastole, following ? 0.36 : 0.02, following ? 80 : 120, "ED_0");
    EXPECT_EQ(idx(compute_beat_indexes(b0, kV0), Index::SV), following ? 20.0 : 60.0);
    // Beat 1's own closure, not beat 0's.
    ASSERT_TRUE(f.done[1].has_end_systole);
    expect_snapshot(f.done[1].end_systole, 0.60, 40, "ES_1");
    EXPECT_EQ(f.done[1].has_end_diastole, !following);
  }
}

TEST(BeatRecorderPairing, TheLastClosureBeforeTheNextOpeningCounts) {
  // Window 0: AC at 0.30 (V 55), the valve reopens at 0.31 (the same ejection: no new beat),
  // AC again at 0.35 (V 50): ES_0 = (0.35, 50). Window 1: MC at 1.01 (V 124) and 1.02 (V 125)
  // before AO 1.05: ED_0 ("following") = (1.02, 125), SV = 75.
  Feed f(ClosureDefinition::flow, EndDiastolePairing::following);
  f.begin(0.0, 1.0);
  f.mitral_flow_ends(0.02, lv(120));
  f.aortic_opens(0.05);
  f.aortic_flow_ends(0.30, lv(55, 95));
  f.aortic_opens(0.31);
  f.aortic_flow_ends(0.35, lv(50, 95));
  f.end();
  f.begin(1.0, 1.0);
  f.mitral_flow_ends(1.01, lv(124));
  f.mitral_flow_ends(1.02, lv(125));
  EXPECT_EQ(f.done.size(), 0u);
  f.aortic_opens(1.05);
  ASSERT_EQ(f.done.size(), 1u);
  expect_snapshot(f.done[0].end_systole, 0.35, 50, "ES");
  expect_snapshot(f.done[0].end_diastole, 1.02, 125, "ED");
  EXPECT_EQ(idx(compute_beat_indexes(f.done[0], kV0), Index::SV), 75.0);
}

TEST(BeatRecorderPairing, AngleClosureUsesLeafletArrivalsAndIgnoresFlowZeros) {
  // The same instants fed both ways: flow zeros at 0.33 (aortic, V 55) and 1.015 (mitral,
  // V 126); leaflet arrivals at 0.35 (aortic, V 50) and 1.02 (mitral, V 125). An aortic leaflet
  // arrival before any ejection (0.01) and the right-heart leaflets are ignored.
  for (const auto closure : {ClosureDefinition::angle, ClosureDefinition::flow}) {
    Feed f(closure, EndDiastolePairing::following);
    f.begin(0.0, 1.0);
    f.leaflet_closes(ValveId::aortic, 0.01, lv(999));
    f.aortic_opens(0.05);
    f.aortic_flow_ends(0.33, lv(55, 95));
    f.leaflet_closes(ValveId::aortic, 0.35, lv(50, 95));
    f.leaflet_closes(ValveId::pulmonary, 0.36, lv(1));
    f.end();
    f.begin(1.0, 1.0);
    f.mitral_flow_ends(1.015, lv(126));
    f.leaflet_closes(ValveId::mitral, 1.02, lv(125));
    f.leaflet_closes(ValveId::tricuspid, 1.03, lv(2));
    f.aortic_opens(1.05);
    ASSERT_EQ(f.done.size(), 1u);
    const BeatMeasurements& m = f.done[0];
    ASSERT_TRUE(m.has_end_systole && m.has_end_diastole);
    if (closure == ClosureDefinition::angle) {
      expect_snapshot(m.end_systole, 0.35, 50, "ES (angle)");
      expect_snapshot(m.end_diastole, 1.02, 125, "ED (angle)");
      EXPECT_EQ(idx(compute_beat_indexes(m, kV0), Index::SV), 75.0);
    } else {
      expect_snapshot(m.end_systole, 0.33, 55, "ES (flow)");
      expect_snapshot(m.end_diastole, 1.015, 126, "ED (flow)");
      EXPECT_EQ(idx(compute_beat_indexes(m, kV0), Index::SV), 71.0);
    }
  }
}

TEST(BeatRecorderPairing, WithoutAMitralClosureInBetweenTheBeatHasNoEndDiastole) {
  // The mitral valve does not close between two ejections (no filling ended in RR_0). The
  // closure at 0.02 (V 120) ended the filling before beat 0's own opening and is used there
  // once: "following" gives beat 0 no end-diastole (its SV is undefined, not 120 - 50 from an
  // earlier filling); "preceding" pairs beat 0 with it (SV_0 = 70) and beat 1 with none.
  for (const auto pairing : {EndDiastolePairing::following, EndDiastolePairing::preceding}) {
    Feed f(ClosureDefinition::flow, pairing);
    f.window_0_ejects();
    f.begin(1.0, 1.0);
    f.aortic_opens(1.05);
    f.aortic_flow_ends(1.35, lv(45, 95));
    f.end();
    f.begin(2.0, 1.0);
    f.mitral_flow_ends(2.02, lv(118));
    f.aortic_opens(2.05);
    ASSERT_EQ(f.done.size(), 2u);
    EXPECT_TRUE(f.done[0].has_end_systole);
    EXPECT_TRUE(f.done[1].has_end_systole);
    if (pairing == EndDiastolePairing::following) {
      EXPECT_FALSE(f.done[0].has_end_diastole);
      EXPECT_TRUE(std::isnan(idx(compute_beat_indexes(f.done[0], kV0), Index::SV)));
      ASSERT_TRUE(f.done[1].has_end_diastole);
      expect_snapshot(f.done[1].end_diastole, 2.02, 118, "ED of beat 1 (following)");
      EXPECT_EQ(idx(compute_beat_indexes(f.done[1], kV0), Index::SV), 73.0);
    } else {
      ASSERT_TRUE(f.done[0].has_end_diastole);
      expect_snapshot(f.done[0].end_diastole, 0.02, 120, "ED of beat 0 (preceding)");
      EXPECT_EQ(idx(compute_beat_indexes(f.done[0], kV0), Index::SV), 70.0);
      EXPECT_FALSE(f.done[1].has_end_diastole);
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Incomplete beats

TEST(BeatRecorderIncomplete, ABeatWithoutEjectionHasNeitherAndIsReportedAtItsEnd) {
  // Window 0 ejects (MC 0.02 V 120, AO 0.05, AC 0.35 V 50); window 1 (onset 1.0) has a mitral
  // closure (1.5, V 110) but no aortic opening; window 2 ejects (AO 2.05).
  for (const auto pairing : {EndDiastolePairing::following, EndDiastolePairing::preceding}) {
    Feed f(ClosureDefinition::flow, pairing);
    f.window_0_ejects();
    f.begin(1.0, 1.0);
    f.mitral_flow_ends(1.5, lv(110));
    EXPECT_EQ(f.done.size(), 0u);
    f.end();
    // Both are reported at the end of window 1: beat 0 (no next ejection in window 1) and
    // beat 1 (nothing to wait for).
    ASSERT_EQ(f.done.size(), 2u);
    f.begin(2.0, 1.0);
    f.aortic_opens(2.05);
    EXPECT_EQ(f.done.size(), 2u) << "nothing awaits this opening";
    const BeatMeasurements& b0 = f.done[0];
    const BeatMeasurements& b1 = f.done[1];
    EXPECT_EQ(b0.onset_s, 0.0);
    EXPECT_EQ(b1.onset_s, 1.0);
    EXPECT_TRUE(b0.has_end_systole);
    // "preceding": ED_0 = MC at 0.02, complete (SV 70). "following": its filling would end at
    // the closure before the next opening, which window 1 does not have: no ED (the code
    // gives up at the end of the next window rather than waiting for window 2's opening).
    if (pairing == EndDiastolePairing::preceding) {
      ASSERT_TRUE(b0.has_end_diastole);
      EXPECT_EQ(idx(compute_beat_indexes(b0, kV0), Index::SV), 70.0);
    } else {
      EXPECT_FALSE(b0.has_end_diastole);
    }
    EXPECT_FALSE(b1.has_end_systole);
    EXPECT_FALSE(b1.has_end_diastole);
    const BeatIndexes i1 = compute_beat_indexes(b1, kV0);
    for (const Index i : {Index::SV, Index::EF, Index::CO, Index::PVA_min, Index::SW_PVA,
                          Index::V_lves, Index::V_lved})
      EXPECT_TRUE(std::isnan(idx(i1, i))) << index_catalog()[static_cast<std::size_t>(i)].key;
    // Its window indexes are still there: RR 1.0, extrema of the states it was fed.
    EXPECT_EQ(idx(i1, Index::P_lv_max), 10.0);
  }
}

TEST(BeatRecorderIncomplete, AnEjectionThatNeverEndsLeavesNoEndSystole) {
  // The run ends (finish) while beat 0 is still ejecting: finish() reports it, with its ED
  // ("preceding": MC at 0.02) but no ES (the aortic valve never closed).
  Feed f(ClosureDefinition::flow, EndDiastolePairing::preceding);
  f.begin(0.0, 0.5);
  f.mitral_flow_ends(0.02, lv(120));
  f.aortic_opens(0.05);
  f.end();
  f.finish();
  ASSERT_EQ(f.done.size(), 1u);
  EXPECT_FALSE(f.done[0].has_end_systole);
  EXPECT_TRUE(f.done[0].has_end_diastole);
  EXPECT_TRUE(std::isnan(idx(compute_beat_indexes(f.done[0], kV0), Index::SV)));
  f.finish();
  EXPECT_EQ(f.done.size(), 1u) << "finish reports a beat once";
}

// ---------------------------------------------------------------------------------------------
// Extrema

TEST(BeatRecorderExtrema, MaxAndMinOverTheWindowAtOnsetExtremumRootsAndEnd) {
  // Window 0 (onset 0, RR 1.0): onset P_lv 8, P_sas 78, P_pas 12; AO at 0.05 with P_lv 200 (not
  // an extremum root: ignored); extremum roots at 0.2 (P_lv 120, P_sas 118, P_pas 28) and 0.6
  // (P_lv 3, P_sas 70, P_pas 9); end P_lv 6, P_sas 72, P_pas 8. Window 1 (RR 0.8): onset P_lv
  // 6, P_sas 72, P_pas 8; an extremum root at 1.1 with P_lv 150, before AO 1.2 reports beat 0.
  // Beat 0: P_lv 120 / 3, P_sas 118 / 70, P_pas 28 / 8; RPP = 118 x 60 = 7080.
  // Beat 1: P_lv 150 / 6, P_sas 72 / 72, P_pas 8 / 8.
  auto at = [](double P_lv, double P_sas, double P_pas) {
    Instant s;
    s.P_lv = P_lv;
    s.P_sas = P_sas;
    s.P_pas = P_pas;
    return s;
  };
  Feed f(ClosureDefinition::flow, EndDiastolePairing::following);
  f.begin(0.0, 1.0, at(8, 78, 12));
  f.aortic_opens(0.05, at(200, 190, 100));
  f.root(0.2, kLvExtremum, -1, at(120, 118, 28));
  f.aortic_flow_ends(0.35, at(95, 100, 20));
  f.root(0.6, kSasExtremum, +1, at(3, 70, 9));
  f.end(at(6, 72, 8));
  f.begin(1.0, 0.8, at(6, 72, 8));
  f.root(1.1, kPasExtremum, -1, at(150, 72, 8));
  f.aortic_opens(1.2, at(200, 190, 100));
  f.end(at(7, 72, 8));
  f.finish();
  ASSERT_EQ(f.done.size(), 2u);
  const BeatMeasurements& b0 = f.done[0];
  EXPECT_EQ(b0.P_lv_max_mmHg, 120.0);
  EXPECT_EQ(b0.P_lv_min_mmHg, 3.0);
  EXPECT_EQ(b0.P_sas_max_mmHg, 118.0);
  EXPECT_EQ(b0.P_sas_min_mmHg, 70.0);
  EXPECT_EQ(b0.P_pas_max_mmHg, 28.0);
  EXPECT_EQ(b0.P_pas_min_mmHg, 8.0);
  const BeatIndexes i0 = compute_beat_indexes(b0, kV0);
  EXPECT_EQ(idx(i0, Index::P_sas_syst), 118.0);
  EXPECT_EQ(idx(i0, Index::P_sas_dias), 70.0);
  EXPECT_EQ(idx(i0, Index::RPP), 7080.0);
  const BeatMeasurements& b1 = f.done[1];
  EXPECT_EQ(b1.P_lv_max_mmHg, 150.0);
  EXPECT_EQ(b1.P_lv_min_mmHg, 6.0);
  EXPECT_EQ(b1.P_sas_max_mmHg, 72.0);
  EXPECT_EQ(b1.P_sas_min_mmHg, 72.0);
  EXPECT_EQ(b1.P_pas_max_mmHg, 8.0);
  EXPECT_EQ(b1.P_pas_min_mmHg, 8.0);
  // RPP of beat 1 = 72 x 75.
  EXPECT_NEAR(idx(compute_beat_indexes(b1, kV0), Index::RPP), 72.0 * 75.0, kRel * 5400);
}

// ---------------------------------------------------------------------------------------------
// Integrals

/// A stretch of `dt` seconds from `a` to `b`, every quantity linear in t between them.
struct Stretch {
  Instant a, b;
  double dt;
};

Instant lerp(const Instant& a, const Instant& b, double u) {
  auto l = [u](double x, double y) { return x + u * (y - x); };
  Instant s;
  s.P_la = l(a.P_la, b.P_la);
  s.V_la = l(a.V_la, b.V_la);
  s.P_lv = l(a.P_lv, b.P_lv);
  s.V_lv = l(a.V_lv, b.V_lv);
  s.P_sas = l(a.P_sas, b.P_sas);
  s.P_pas = l(a.P_pas, b.P_pas);
  s.P_pvn = l(a.P_pvn, b.P_pvn);
  s.Q_mi = l(a.Q_mi, b.Q_mi);
  s.Q_ao = l(a.Q_ao, b.Q_ao);
  return s;
}

/// int q dt over the stretch by Simpson's rule on BeatRecorder::integrands (exact for
/// integrands of degree <= 3 in t; here x, x^2 and P_lv dV/dt are of degree <= 2).
std::array<double, BeatRecorder::kIntegrandCount> integrate(const Stretch& s) {
  std::array<double, BeatRecorder::kIntegrandCount> out{}, q{};
  const double w[3] = {1, 4, 1};
  for (int k = 0; k < 3; ++k) {
    State y;
    AlgebraicQuantities d;
    to_state(lerp(s.a, s.b, 0.5 * k), y, d);
    BeatRecorder::integrands(y.data(), d, q.data());
    for (std::size_t i = 0; i < q.size(); ++i) out[i] += s.dt / 6.0 * w[k] * q[i];
  }
  return out;
}

/// The left-heart part of an Instant: P_lv, V_lv and the flows (others at their defaults).
Instant pv(double P_lv, double V_lv, double Q_mi, double Q_ao) {
  Instant s = lv(V_lv, P_lv);
  s.Q_mi = Q_mi;
  s.Q_ao = Q_ao;
  return s;
}

/// Feeds window [onset, onset + sum dt) stretch by stretch with flow closure: MC at the onset
/// (the first stretch's start), AO at the start of stretch `ejection_starts`, AC at the end of
/// stretch `ejection_ends`.
void feed_loop(Feed& f, double onset, const std::vector<Stretch>& loop, std::size_t ejection_starts,
               std::size_t ejection_ends) {
  double rr = 0;
  for (const Stretch& s : loop) rr += s.dt;
  f.begin(onset, rr, loop.front().a);
  f.mitral_flow_ends(onset, loop.front().a);
  double t = onset;
  for (std::size_t k = 0; k < loop.size(); ++k) {
    if (k == ejection_starts) f.aortic_opens(t, loop[k].a);
    f.integrals(integrate(loop[k]));  // as take_integrals at a restart
    t += loop[k].dt;
    if (k == ejection_ends) f.aortic_flow_ends(t, loop[k].b);
  }
  f.end(loop.back().b);
}

TEST(BeatRecorderIntegrals, RectangularLoopStrokeWorkAndBeatMeans) {
  // RR = 1.0 s in four stretches (P_lv constant on each, V_lv linear):
  //   A isovolumic contraction 0.05 s  P 50   V 120
  //   B ejection               0.30 s  P 100  V 120 -> 50   Q_ao = 70 / 0.3 ml/s
  //   C isovolumic relaxation  0.15 s  P 40   V 50
  //   D filling                0.50 s  P 10   V 50 -> 120  Q_mi = 70 / 0.5 = 140 ml/s
  // int P dV = 100 x (-70) + 10 x 70 = -6300 mmHg ml: SW = 6300 mmHg ml = 0.839931040715 J, the
  // area of the 70 ml x 90 mmHg rectangle.
  // int P_lv dt = 50 x .05 + 100 x .3 + 40 x .15 + 10 x .5 = 43.5: mean 43.5, TTI = 2610.
  // int P_lv^2 dt = 2500 x .05 + 1e4 x .3 + 1600 x .15 + 100 x .5 = 3415.
  // int V_lv dt = 120 x .05 + 85 x .3 + 50 x .15 + 85 x .5 = 81.5: mean 81.5 ml.
  // int V_lv^2 dt = 720 + .3 (120^2 + 120 x 50 + 50^2)/3 + 375 + .5 x 22900/3 = 7201.6667.
  // ES (0.35: P 100, V 50), ED "following" (1.0: P 50, V 120): SV 70, EF 58.333 %,
  // PE = 100 x 45/2 - 50 x 115/4 = 812.5, SW/PVA = 6300/7112.5 = 88.576 %.
  const double Q_ej = 70.0 / 0.3, Q_fill = 70.0 / 0.5;
  const std::vector<Stretch> loop = {
      {pv(50, 120, 0, 0), pv(50, 120, 0, 0), 0.05},
      {pv(100, 120, 0, Q_ej), pv(100, 50, 0, Q_ej), 0.30},
      {pv(40, 50, 0, 0), pv(40, 50, 0, 0), 0.15},
      {pv(10, 50, Q_fill, 0), pv(10, 120, Q_fill, 0), 0.50},
  };
  Feed f(ClosureDefinition::flow, EndDiastolePairing::following);
  feed_loop(f, 0.0, loop, 1, 1);
  feed_loop(f, 1.0, loop, 1, 1);
  ASSERT_EQ(f.done.size(), 1u);
  const BeatMeasurements& m = f.done[0];
  EXPECT_NEAR(m.integral_P_lv_dV_mmHg_ml, -6300.0, kRel * 6300);
  const auto P_lv = static_cast<std::size_t>(Signal::P_lv);
  const auto V_lv = static_cast<std::size_t>(Signal::V_lv);
  EXPECT_NEAR(m.integral_x[P_lv], 43.5, kRel * 43.5);
  EXPECT_NEAR(m.integral_x2[P_lv], 3415.0, kRel * 3415);
  EXPECT_NEAR(m.integral_x[V_lv], 81.5, kRel * 81.5);
  EXPECT_NEAR(m.integral_x2[V_lv], 7201.0 + 2.0 / 3.0, kRel * 7202);
  const BeatIndexes b = compute_beat_indexes(m, kV0);
  EXPECT_NEAR(idx(b, Index::SW), 6300.0 * kJ, kRel);
  EXPECT_NEAR(idx(b, Index::SW), 0.839931040715, 1e-12);
  EXPECT_NEAR(idx(b, Index::P_lv), 43.5, kRel * 43.5);
  EXPECT_NEAR(idx(b, Index::TTI_min), 2610.0, kRel * 2610);
  EXPECT_NEAR(idx(b, Index::V_lv), 81.5, kRel * 81.5);
  // The constant signals: beat mean = the value (8, 60, 90, 18, 7).
  EXPECT_NEAR(idx(b, Index::P_la), 8.0, kRel * 8);
  EXPECT_NEAR(idx(b, Index::V_la), 60.0, kRel * 60);
  EXPECT_NEAR(idx(b, Index::P_sas), 90.0, kRel * 90);
  EXPECT_NEAR(idx(b, Index::P_pas), 18.0, kRel * 18);
  EXPECT_NEAR(idx(b, Index::P_pvn), 7.0, kRel * 7);
  EXPECT_EQ(idx(b, Index::SV), 70.0);
  EXPECT_NEAR(idx(b, Index::EF), 70.0 / 120.0 * 100.0, kRel * 100);
  EXPECT_NEAR(idx(b, Index::SW_PVA), 6300.0 / 7112.5 * 100.0, kRel * 100);
  EXPECT_NEAR(idx(b, Index::PVA_min), 7112.5 * kJ * 60.0, kRel * 100);
}

TEST(BeatRecorderIntegrals, TriangularLoopStrokeWorkIsItsArea) {
  // Ejection from (V 120, P 10) to (90, 130) in 0.15 s, then to (50, 10) in 0.15 s (P and V
  // linear in t on each edge), filling at 10 mmHg back to 120 ml in 0.6 s.
  // int P dV = 70 x (-30) + 70 x (-40) + 10 x 70 = -4200 mmHg ml: the triangle's area
  // 70 x 120 / 2 = 4200, SW = 0.559954027143 J. int P_lv dt = 70 x .3 + 10 x .6 = 27 over
  // RR = 0.9 s: mean 30 mmHg, TTI = 60 x 30 = 1800.
  const std::vector<Stretch> loop = {
      {pv(10, 120, 0, 200), pv(130, 90, 0, 200), 0.15},
      {pv(130, 90, 0, 40.0 / 0.15), pv(10, 50, 0, 40.0 / 0.15), 0.15},
      {pv(10, 50, 70.0 / 0.6, 0), pv(10, 120, 70.0 / 0.6, 0), 0.6},
  };
  Feed f(ClosureDefinition::flow, EndDiastolePairing::preceding);
  feed_loop(f, 0.0, loop, 0, 1);
  f.finish();
  ASSERT_EQ(f.done.size(), 1u);
  const BeatMeasurements& m = f.done[0];
  EXPECT_NEAR(m.integral_P_lv_dV_mmHg_ml, -4200.0, kRel * 4200);
  const BeatIndexes b = compute_beat_indexes(m, kV0);
  EXPECT_NEAR(idx(b, Index::SW), 0.559954027143, 1e-12);
  EXPECT_NEAR(idx(b, Index::P_lv), 30.0, kRel * 30);
  EXPECT_NEAR(idx(b, Index::TTI_min), 1800.0, kRel * 1800);
  EXPECT_EQ(idx(b, Index::SV), 70.0);  // ED (0.0, V 120), ES (0.3, V 50)
}

TEST(BeatRecorderIntegrals, StretchesAddUpAndStayInTheirWindow) {
  // Two calls of add_integrals in window 0 (1 and 2 in every integrand) sum to 3; window 1
  // starts from 0 (its 10 is not added to beat 0, still waiting for its report).
  Feed f(ClosureDefinition::flow, EndDiastolePairing::following);
  std::array<double, BeatRecorder::kIntegrandCount> ones{}, twos{}, tens{};
  ones.fill(1);
  twos.fill(2);
  tens.fill(10);
  f.begin(0.0, 1.0);
  f.aortic_opens(0.05);
  f.integrals(ones);
  f.aortic_flow_ends(0.3, lv(50, 95));
  f.integrals(twos);
  f.end();
  f.begin(1.0, 1.0);
  f.integrals(tens);
  f.aortic_opens(1.05);
  f.end();
  f.finish();
  ASSERT_EQ(f.done.size(), 2u);
  for (std::size_t s = 0; s < kSignalCount; ++s) {
    EXPECT_EQ(f.done[0].integral_x[s], 3.0);
    EXPECT_EQ(f.done[0].integral_x2[s], 3.0);
    EXPECT_EQ(f.done[1].integral_x[s], 10.0);
  }
  EXPECT_EQ(f.done[0].integral_P_lv_dV_mmHg_ml, 3.0);
  EXPECT_EQ(f.done[1].integral_P_lv_dV_mmHg_ml, 10.0);
}

TEST(BeatRecorderFunctions, EventFunctionsAndIntegrandsAtAState) {
  // dP_ao = 92 - 95 = -3, dP_mi = 12 - 10 = 2, dP_lv/dt = 500, Q_ao - Q_sas = 300 - 250 = 50,
  // Q_po - Q_pas = 40 - 60 = -20, each + 1e-10 (the offset off exact zeros).
  State y{};
  AlgebraicQuantities d;
  d.dP[static_cast<std::size_t>(ValveId::aortic)] = -3;
  d.dP[static_cast<std::size_t>(ValveId::mitral)] = 2;
  d.dP_lv_dt = 500;
  d.Q_ao = 300;
  y[state::Q_sas] = 250;
  d.Q_po = 40;
  y[state::Q_pas] = 60;
  std::array<double, BeatRecorder::kEventCount> g{};
  BeatRecorder::event_functions(y.data(), d, g.data());
  EXPECT_EQ(g[0], -3 + 1e-10);
  EXPECT_EQ(g[1], 2 + 1e-10);
  EXPECT_EQ(g[2], 500 + 1e-10);
  EXPECT_EQ(g[3], 50 + 1e-10);
  EXPECT_EQ(g[4], -20 + 1e-10);
  // A closed valve with equal pressures (dP exactly 0) is off its root: g = +1e-10.
  d.dP.fill(0);
  BeatRecorder::event_functions(y.data(), d, g.data());
  EXPECT_EQ(g[0], 1e-10);
  EXPECT_EQ(g[1], 1e-10);
  // Integrands: x, x^2 per signal (P_la 8 -> 8, 64; V_lv 100 -> 100, 1e4) and
  // P_lv (Q_mi - Q_ao) = 10 x (140 - 0) = 1400.
  State y2;
  AlgebraicQuantities d2;
  to_state(pv(10, 100, 140, 0), y2, d2);
  std::array<double, BeatRecorder::kIntegrandCount> q{};
  BeatRecorder::integrands(y2.data(), d2, q.data());
  EXPECT_EQ(q[0], 8.0);
  EXPECT_EQ(q[1], 64.0);
  EXPECT_EQ(q[2 * static_cast<std::size_t>(Signal::V_lv)], 100.0);
  EXPECT_EQ(q[2 * static_cast<std::size_t>(Signal::V_lv) + 1], 1e4);
  EXPECT_EQ(q[2 * static_cast<std::size_t>(Signal::P_sas)], 90.0);
  EXPECT_EQ(q[2 * kSignalCount], 1400.0);
}

}  // namespace
}  // namespace afsim
