// Index formulas (SPEC 7.1, analysis/beat_indexes.hpp) on hand-built pressure-volume loops, and
// the running statistics (analysis/running_stats.hpp) against independent computations.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>
#include <utility>
#include <vector>

#include "afsim/analysis/beat_indexes.hpp"
#include "afsim/analysis/index_catalog.hpp"
#include "afsim/analysis/running_stats.hpp"

namespace afsim {
namespace {

// The brief: index formulas exact to 1e-12 relative (each is a handful of roundings, ~1e-15).
constexpr double kRel = 1e-12;
constexpr double kV0 = 5.0;  // V0_lv of the presets (SPEC 2)
// 1 mmHg = 133.322387415 Pa (standard, 13.5951 g/cm^3 x 9.80665 m/s^2 x 1 mm); 1 ml = 1e-6 m^3.
constexpr double kJ = 1.33322387415e-4;

struct Vertex {
  double V, P;  // ml, mmHg
};
using Loop = std::vector<Vertex>;

/// Closed integral of P dV by the trapezoid rule along the polygon (exact for a polygon: P is
/// linear in V along each edge).
double trapezoid_P_dV(const Loop& loop) {
  double s = 0;
  for (std::size_t i = 0; i < loop.size(); ++i) {
    const Vertex& a = loop[i];
    const Vertex& b = loop[(i + 1) % loop.size()];
    s += 0.5 * (a.P + b.P) * (b.V - a.V);
  }
  return s;
}

/// Shoelace area (positive for a counter-clockwise loop in the (V, P) plane).
double shoelace_area(const Loop& loop) {
  double s = 0;
  for (std::size_t i = 0; i < loop.size(); ++i) {
    const Vertex& a = loop[i];
    const Vertex& b = loop[(i + 1) % loop.size()];
    s += a.V * b.P - b.V * a.P;
  }
  return 0.5 * s;
}

double idx(const BeatIndexes& b, Index i) { return b[static_cast<std::size_t>(i)]; }

void expect_rel(double actual, double expected, const char* what) {
  EXPECT_NEAR(actual, expected, kRel * std::fabs(expected)) << what;
}

/// A beat whose LV loop is `loop`, with end-diastole `ed` and end-systole `es` on it, and
/// given LA snapshots, extrema and temporal integrals.
BeatMeasurements make_beat(const Loop& loop, Vertex ed, Vertex es, double rr_s) {
  BeatMeasurements m;
  m.onset_s = 10.0;
  m.rr_s = rr_s;
  m.has_end_diastole = m.has_end_systole = true;
  m.end_diastole = {10.1, 11.5, 64.0, ed.P, ed.V};
  m.end_systole = {10.4, 10.25, 71.0, es.P, es.V};
  m.P_lv_max_mmHg = 0;
  m.P_lv_min_mmHg = 1e9;
  for (const Vertex& v : loop) {
    m.P_lv_max_mmHg = std::max(m.P_lv_max_mmHg, v.P);
    m.P_lv_min_mmHg = std::min(m.P_lv_min_mmHg, v.P);
  }
  m.P_sas_max_mmHg = 102.0;
  m.P_sas_min_mmHg = 71.0;
  m.P_pas_max_mmHg = 26.0;
  m.P_pas_min_mmHg = 13.0;
  m.integral_P_lv_dV_mmHg_ml = trapezoid_P_dV(loop);
  // Temporal integrals int x dt: beat means 9.5, 62, 40.5, 88, 95, 20, 10 (signal order
  // P_la, V_la, P_lv, V_lv, P_sas, P_pas, P_pvn).
  const double means[kSignalCount] = {9.5, 62.0, 40.5, 88.0, 95.0, 20.0, 10.0};
  for (std::size_t s = 0; s < kSignalCount; ++s) {
    m.integral_x[s] = means[s] * rr_s;
    m.integral_x2[s] = (means[s] * means[s] + 4.0) * rr_s;
  }
  return m;
}

/// Checks every index of `b` against the SPEC 7.1 formulas evaluated by hand here.
void expect_indexes(const BeatIndexes& b, const BeatMeasurements& m, double sw_mmHg_ml, Vertex ed,
                    Vertex es) {
  const double hr = 60.0 / m.rr_s;
  const double pe = es.P * (es.V - kV0) / 2.0 - ed.P * (ed.V - kV0) / 4.0;
  expect_rel(idx(b, Index::SW), sw_mmHg_ml * kJ, "SW");
  expect_rel(idx(b, Index::SV), ed.V - es.V, "SV");
  expect_rel(idx(b, Index::EF), (ed.V - es.V) / ed.V * 100.0, "EF");
  expect_rel(idx(b, Index::CO), (ed.V - es.V) * hr / 1000.0, "CO");
  expect_rel(idx(b, Index::RPP), m.P_sas_max_mmHg * hr, "RPP");
  expect_rel(idx(b, Index::TTI_min), 60.0 * 40.5, "TTI_min");  // 60 x beat-mean P_lv
  expect_rel(idx(b, Index::PVA_min), (pe + sw_mmHg_ml) * kJ * hr, "PVA_min");
  expect_rel(idx(b, Index::SW_PVA), sw_mmHg_ml / (pe + sw_mmHg_ml) * 100.0, "SW_PVA");
  expect_rel(idx(b, Index::P_lves), es.P, "P_lves");
  expect_rel(idx(b, Index::V_lves), es.V, "V_lves");
  expect_rel(idx(b, Index::P_lved), ed.P, "P_lved");
  expect_rel(idx(b, Index::V_lved), ed.V, "V_lved");
  expect_rel(idx(b, Index::P_laes), 10.25, "P_laes");
  expect_rel(idx(b, Index::V_laes), 71.0, "V_laes");
  expect_rel(idx(b, Index::P_laed), 11.5, "P_laed");
  expect_rel(idx(b, Index::V_laed), 64.0, "V_laed");
  expect_rel(idx(b, Index::P_lv_max), m.P_lv_max_mmHg, "P_lv_max");
  expect_rel(idx(b, Index::P_lv_min), m.P_lv_min_mmHg, "P_lv_min");
  expect_rel(idx(b, Index::P_sas_syst), 102.0, "P_sas_syst");
  expect_rel(idx(b, Index::P_sas_dias), 71.0, "P_sas_dias");
  expect_rel(idx(b, Index::P_pas_syst), 26.0, "P_pas_syst");
  expect_rel(idx(b, Index::P_pas_dias), 13.0, "P_pas_dias");
  // Temporal rows: the per-beat value is the beat mean int x dt / RR.
  expect_rel(idx(b, Index::P_la), 9.5, "P_la");
  expect_rel(idx(b, Index::V_la), 62.0, "V_la");
  expect_rel(idx(b, Index::P_lv), 40.5, "P_lv");
  expect_rel(idx(b, Index::V_lv), 88.0, "V_lv");
  expect_rel(idx(b, Index::P_sas), 95.0, "P_sas");
  expect_rel(idx(b, Index::P_pas), 20.0, "P_pas");
  expect_rel(idx(b, Index::P_pvn), 10.0, "P_pvn");
  for (std::size_t i = 0; i < kIndexCount; ++i)
    EXPECT_TRUE(std::isfinite(b[i])) << index_catalog()[i].key;
}

TEST(BeatIndexes, RectangularLoop) {
  // Counter-clockwise in the (V, P) plane, as a real ventricle: filling at 10 mmHg from 50 to
  // 120 ml, isovolumic contraction at 120 ml to 100 mmHg, ejection at 100 mmHg back to 50 ml,
  // isovolumic relaxation at 50 ml.
  const Loop loop = {{50, 10}, {120, 10}, {120, 100}, {50, 100}};
  const Vertex ed{120, 10}, es{50, 100};
  // closed int P dV = 10 x 70 + 0 - 100 x 70 + 0 = -6300 mmHg ml; area 90 x 70 = 6300.
  ASSERT_EQ(trapezoid_P_dV(loop), -6300.0);
  ASSERT_EQ(shoelace_area(loop), 6300.0);
  const BeatMeasurements m = make_beat(loop, ed, es, 0.8);
  const BeatIndexes b = compute_beat_indexes(m, kV0);
  expect_indexes(b, m, 6300.0, ed, es);
  // The same numbers written out (HR = 75 bpm):
  //   SW = 6300 x 1.33322387415e-4 = 0.839931040714 J
  //   PE = 100 x 45 / 2 - 10 x 115 / 4 = 2250 - 287.5 = 1962.5 mmHg ml
  //   PVA_min = 8262.5 x 1.33322387415e-4 x 75 = 82.6179858... J/min
  //   SW_PVA = 6300 / 8262.5 = 76.2481089...%, SV = 70 ml, EF = 58.333...%, CO = 5.25 l/min
  //   RPP = 102 x 75 = 7650 mmHg/min, TTI_min = 60 x 40.5 = 2430 mmHg s/min
  expect_rel(idx(b, Index::SW), 0.839931040714500, "SW literal");
  expect_rel(potential_energy_mmHg_ml(100, 50, 10, 120, kV0), 1962.5, "PE literal");
  expect_rel(idx(b, Index::PVA_min), 8262.5 * 1.33322387415e-4 * 75.0, "PVA_min literal");
  expect_rel(idx(b, Index::SW_PVA), 630000.0 / 8262.5, "SW_PVA literal");
  expect_rel(idx(b, Index::SV), 70.0, "SV literal");
  expect_rel(idx(b, Index::EF), 7000.0 / 120.0, "EF literal");
  expect_rel(idx(b, Index::CO), 5.25, "CO literal");
  expect_rel(idx(b, Index::RPP), 7650.0, "RPP literal");
  expect_rel(idx(b, Index::TTI_min), 2430.0, "TTI_min literal");
}

TEST(BeatIndexes, ClockwiseLoopGivesNegativeWork) {
  // A loop traversed the wrong way (a "pumping backwards" ventricle) has negative work: the
  // sign convention SW = -closed int P dV must not be lost in an absolute value.
  const Loop loop = {{50, 10}, {50, 100}, {120, 100}, {120, 10}};
  const BeatMeasurements m = make_beat(loop, {120, 10}, {50, 100}, 0.8);
  expect_rel(idx(compute_beat_indexes(m, kV0), Index::SW), -6300.0 * kJ, "SW");
}

TEST(BeatIndexes, PentagonLoop) {
  // Filling with rising pressure (50, 8) -> (120, 15), isovolumic contraction to 80 mmHg,
  // ejection rising to a peak (85, 110) then falling to (50, 95), isovolumic relaxation.
  const Loop loop = {{50, 8}, {120, 15}, {120, 80}, {85, 110}, {50, 95}};
  const Vertex ed{120, 15}, es{50, 95};
  // Shoelace by hand: (750 - 960) + (9600 - 1800) + (13200 - 6800) + (8075 - 5500)
  // + (400 - 4750) = 12215, area 6107.5 mmHg ml. Check: area under the top chain
  // 35 (95 + 110)/2 + 35 (110 + 80)/2 = 6912.5 minus under the filling line 70 (8 + 15)/2 = 805.
  ASSERT_DOUBLE_EQ(shoelace_area(loop), 6107.5);
  ASSERT_DOUBLE_EQ(trapezoid_P_dV(loop), -6107.5);
  const BeatMeasurements m = make_beat(loop, ed, es, 0.6);  // 100 bpm
  const BeatIndexes b = compute_beat_indexes(m, kV0);
  expect_indexes(b, m, 6107.5, ed, es);
  // PE = 95 x 45 / 2 - 15 x 115 / 4 = 2137.5 - 431.25 = 1706.25 mmHg ml.
  expect_rel(idx(b, Index::PVA_min), (1706.25 + 6107.5) * kJ * 100.0, "PVA_min literal");
  expect_rel(idx(b, Index::SW_PVA), 6107.5 / (1706.25 + 6107.5) * 100.0, "SW_PVA literal");
  expect_rel(idx(b, Index::CO), 70.0 * 100.0 / 1000.0, "CO literal");
}

TEST(BeatIndexes, SmoothManyVertexLoopMatchesShoelace) {
  // A realistic rounded loop sampled at 2000 points (like an integrator's output): the SW from
  // the trapezoid integral must equal the shoelace area computed independently.
  Loop loop;
  constexpr int kN = 2000;
  for (int i = 0; i < kN; ++i) {
    const double a = 2.0 * std::numbers::pi * i / kN;
    // Superellipse-like loop centred at (85 ml, 55 mmHg), counter-clockwise.
    const double c = std::cos(a), s = std::sin(a);
    loop.push_back({85.0 + 35.0 * std::copysign(std::pow(std::fabs(c), 0.6), c),
                    55.0 + 45.0 * std::copysign(std::pow(std::fabs(s), 0.6), s) + 5.0 * c});
  }
  const double area = shoelace_area(loop);
  ASSERT_GT(area, 0.85 * 70.0 * 90.0);  // close to the bounding rectangle
  const Vertex ed = loop[0];            // right end
  const Vertex es = loop[kN / 2];       // left end
  const BeatMeasurements m = make_beat(loop, ed, es, 0.75);
  const BeatIndexes b = compute_beat_indexes(m, kV0);
  // Trapezoid and shoelace sums differ only by round-off over 2000 terms: 1e-12 relative.
  EXPECT_NEAR(idx(b, Index::SW), area * kJ, 1e-12 * area * kJ);
}

TEST(BeatIndexes, SpecWorkedExampleAt50Bpm) {
  // SPEC 7.1: from Table 1's 50-bpm means, PE = 91.75 x 43.94/2 - 15.46 x 121.4/4 = 1546 mmHg ml
  // = 0.206 J, and SW_PVA = 0.88 / (0.88 + 0.206) = 81 % (Table 1: 80.91 %).
  const double pe = potential_energy_mmHg_ml(91.75, 48.94, 15.46, 126.4, kV0);
  // Exact value 2015.7475 - 469.211 = 1546.5365 mmHg ml.
  EXPECT_NEAR(pe, 1546.5365, 1546.5365 * kRel);
  EXPECT_NEAR(pe * kJ, 0.206, 0.0005);  // SPEC quotes 3 decimals
  BeatMeasurements m;
  m.rr_s = 1.2;  // 50 bpm
  m.has_end_systole = m.has_end_diastole = true;
  m.end_systole.P_lv_mmHg = 91.75;
  m.end_systole.V_lv_ml = 48.94;
  m.end_diastole.P_lv_mmHg = 15.46;
  m.end_diastole.V_lv_ml = 126.4;
  m.integral_P_lv_dV_mmHg_ml = -0.88 / kJ;  // SW = 0.88 J
  const BeatIndexes b = compute_beat_indexes(m, kV0);
  EXPECT_NEAR(idx(b, Index::SW), 0.88, 1e-12);
  // Ratio of the means 81.02 %; Table 1 reports the mean of per-beat ratios, 80.91 %.
  // "~ 81 %": +- 0.2 percentage points covers both.
  EXPECT_NEAR(idx(b, Index::SW_PVA), 81.0, 0.2);
  EXPECT_NEAR(idx(b, Index::SW_PVA), 0.88 / (0.88 + 1546.5365 * kJ) * 100.0, 1e-10);
  // SV = 126.4 - 48.94 = 77.46 ml (Table 1: 77.45), EF = 61.28 % (Table 1: 61.08 +- 4.40,
  // mean of ratios), CO = 77.46 x 50 / 1000 = 3.873 l/min (Table 1: 4.02, E[60/RR] > 60/E[RR]).
  EXPECT_NEAR(idx(b, Index::SV), 77.46, 1e-9);
  EXPECT_NEAR(idx(b, Index::EF), 77.46 / 126.4 * 100.0, 1e-10);
  EXPECT_NEAR(idx(b, Index::EF), 61.08, 0.3);
  EXPECT_NEAR(idx(b, Index::CO), 3.873, 1e-9);
  // PVA_min = (0.88 + 0.20619) J x 50 = 54.31 J/min (Table 1: 57.99, again mean of per-beat
  // HR-weighted values).
  EXPECT_NEAR(idx(b, Index::PVA_min), (0.88 + 1546.5365 * kJ) * 50.0, 1e-9);
}

TEST(BeatIndexes, MissingInstantsGiveNaNOnlyForTheIndexesThatNeedThem) {
  const Loop loop = {{50, 10}, {120, 10}, {120, 100}, {50, 100}};
  BeatMeasurements m = make_beat(loop, {120, 10}, {50, 100}, 0.8);
  m.has_end_systole = false;
  const BeatIndexes b = compute_beat_indexes(m, kV0);
  for (Index i : {Index::P_laes, Index::V_laes, Index::P_lves, Index::V_lves, Index::SV, Index::EF,
                  Index::CO, Index::PVA_min, Index::SW_PVA})
    EXPECT_TRUE(std::isnan(idx(b, i))) << index_info(i).key;
  for (Index i : {Index::P_laed, Index::V_laed, Index::P_lved, Index::V_lved, Index::SW, Index::RPP,
                  Index::TTI_min, Index::P_lv_max, Index::P_lv})
    EXPECT_TRUE(std::isfinite(idx(b, i))) << index_info(i).key;
  m.has_end_systole = true;
  m.has_end_diastole = false;
  const BeatIndexes c = compute_beat_indexes(m, kV0);
  for (Index i : {Index::P_laed, Index::V_laed, Index::P_lved, Index::V_lved, Index::SV, Index::EF,
                  Index::CO, Index::PVA_min, Index::SW_PVA})
    EXPECT_TRUE(std::isnan(idx(c, i))) << index_info(i).key;
  EXPECT_TRUE(std::isfinite(idx(c, Index::V_lves)));
}

// ---------------------------------------------------------------------------------------------
// RunningStats (Welford)

TEST(RunningStats, SmallExamples) {
  RunningStats s;
  EXPECT_EQ(s.count(), 0);
  EXPECT_TRUE(std::isnan(s.mean()));
  EXPECT_TRUE(std::isnan(s.sd()));
  s.add(1.0);
  EXPECT_EQ(s.mean(), 1.0);
  EXPECT_TRUE(std::isnan(s.sd()));  // sample SD needs two values
  for (double x : {2.0, 3.0, 4.0}) s.add(x);
  EXPECT_EQ(s.count(), 4);
  EXPECT_DOUBLE_EQ(s.mean(), 2.5);
  EXPECT_DOUBLE_EQ(s.sd(), std::sqrt(5.0 / 3.0));  // n - 1 denominator
}

TEST(RunningStats, StableForLargeOffset) {
  // 1e5 values 1e6 + N(0, 0.01^2): mean/SD ratio 1e8, where the textbook one-pass formula
  // sum(x^2) - n mean^2 cancels catastrophically.
  std::mt19937_64 gen(20150301);
  std::normal_distribution<double> noise(0.0, 0.01);
  std::vector<double> x(100000);
  for (double& v : x) v = 1e6 + noise(gen);

  RunningStats s;
  for (double v : x) s.add(v);

  // Reference: two-pass in long double (64-bit mantissa on x86-64, exact enough here).
  long double sum = 0;
  for (double v : x) sum += v;
  const long double m = sum / static_cast<long double>(x.size());
  long double q = 0;
  for (double v : x) q += (v - m) * (v - m);
  const double ref_mean = static_cast<double>(m);
  const double ref_sd = static_cast<double>(std::sqrt(q / static_cast<long double>(x.size() - 1)));

  EXPECT_EQ(s.count(), 100000);
  // Mean: a few roundings of a 1e6 value per step, averaged: 1e-13 relative.
  EXPECT_NEAR(s.mean(), ref_mean, 1e-13 * ref_mean);
  // SD: each Welford step perturbs the deviations by about one rounding of the running mean,
  // eps x 1e6 = 1.1e-10, i.e. 1.1e-8 of the 0.01 SD; these do not accumulate systematically, so
  // 1e-7 relative (10x that per-step level) bounds the error (measured: ~3e-9).
  EXPECT_NEAR(s.sd(), ref_sd, 1e-7 * ref_sd);

  // The data set really is hard: the naive one-pass variance is wrong by more than 100 %.
  double s1 = 0, s2 = 0;
  for (double v : x) {
    s1 += v;
    s2 += v * v;
  }
  const double n = static_cast<double>(x.size());
  const double naive_var = (s2 - s1 * s1 / n) / (n - 1);
  EXPECT_GT(std::fabs(naive_var - ref_sd * ref_sd), ref_sd * ref_sd);
}

// ---------------------------------------------------------------------------------------------
// TimeWeightedStats (Chan merge of per-interval integrals)

/// Piece i of the signal: x(s) = A + B sin(w s + phi) for s in [0, T).
struct Piece {
  double T, A, B, w, phi;
  double x(double s) const { return A + B * std::sin(w * s + phi); }
  double I1() const { return A * T + B / w * (std::cos(phi) - std::cos(w * T + phi)); }
  double I2() const {
    return A * A * T + 2.0 * A * B / w * (std::cos(phi) - std::cos(w * T + phi)) +
           0.5 * B * B * (T - (std::sin(2.0 * (w * T + phi)) - std::sin(2.0 * phi)) / (2.0 * w));
  }
};

std::vector<Piece> pieces() {
  // Intervals of different lengths (like AF beats), each with its own offset, amplitude,
  // frequency and phase, so that both the within- and between-interval variance matter.
  std::vector<Piece> out;
  for (int i = 0; i < 37; ++i) {
    const double T = 0.45 + 0.11 * (i % 7) + 0.031 * (i % 3);
    out.push_back({T, 100.0 + 8.0 * std::sin(1.3 * i), 20.0 + 5.0 * std::cos(0.7 * i),
                   2.0 * std::numbers::pi * (1.0 + 0.17 * (i % 4)) / T, 0.3 * i});
  }
  return out;
}

/// Composite Simpson rule of f over [0, T] with n (even) panels.
template <class F>
double simpson(F f, double T, int n) {
  const double h = T / n;
  double s = f(0.0) + f(T);
  for (int k = 1; k < n; ++k) s += (k % 2 ? 4.0 : 2.0) * f(k * h);
  return s * h / 3.0;
}

TEST(TimeWeightedStats, PiecewiseSinusoidMatchesDirectIntegration) {
  const std::vector<Piece> ps = pieces();
  TimeWeightedStats tw;
  double T = 0, S1 = 0, S2 = 0;
  for (const Piece& p : ps) {
    tw.add_interval(p.T, p.I1(), p.I2());
    T += p.T;
    S1 += p.I1();
    S2 += p.I2();
  }
  // Reference 1, analytic: mean = sum I1 / T, variance = sum I2 / T - mean^2 (x ~ 100, var ~ 250:
  // the difference loses ~2 digits, still 1e-13).
  const double mean_a = S1 / T;
  const double sd_a = std::sqrt(S2 / T - mean_a * mean_a);
  // Reference 2, direct two-pass numerical integration of the signal itself (Simpson, 4000
  // panels per piece: error ~ (h w)^4 / 180 ~ 1e-14 relative), independent of the I1/I2
  // formulas above.
  double num1 = 0;
  for (const Piece& p : ps) num1 += simpson([&](double s) { return p.x(s); }, p.T, 4000);
  const double mean_n = num1 / T;
  double num2 = 0;
  for (const Piece& p : ps)
    num2 += simpson([&](double s) { return (p.x(s) - mean_n) * (p.x(s) - mean_n); }, p.T, 4000);
  const double sd_n = std::sqrt(num2 / T);

  ASSERT_NEAR(mean_a, mean_n, 1e-11 * mean_n);  // the two references agree
  ASSERT_NEAR(sd_a, sd_n, 1e-10 * sd_n);
  EXPECT_NEAR(tw.duration_s(), T, 1e-13 * T);
  // 1e-10 relative: the merge is a few roundings per interval; the references agree to ~1e-12.
  EXPECT_NEAR(tw.mean(), mean_n, 1e-10 * mean_n);
  EXPECT_NEAR(tw.sd(), sd_n, 1e-10 * sd_n);
  // Population SD over time (not a per-interval sample SD): it must differ from the SD of the
  // interval means, which here is much smaller (offsets vary by +-8, amplitudes ~20).
  RunningStats interval_means;
  for (const Piece& p : ps) interval_means.add(p.I1() / p.T);
  EXPECT_GT(tw.sd(), 1.5 * interval_means.sd());
}

TEST(TimeWeightedStats, TimeWeightingOfUnequalIntervals) {
  // Two constant pieces: x = 0 for 3 s, x = 4 for 1 s. Time mean 1, time SD sqrt(3); an
  // unweighted mean of the two interval means would give 2.
  TimeWeightedStats tw;
  tw.add_interval(3.0, 0.0, 0.0);
  tw.add_interval(1.0, 4.0, 16.0);
  EXPECT_DOUBLE_EQ(tw.mean(), 1.0);
  EXPECT_DOUBLE_EQ(tw.sd(), std::sqrt(3.0));
  // Zero-length intervals are ignored; no interval gives NaN.
  tw.add_interval(0.0, 5.0, 25.0);
  EXPECT_DOUBLE_EQ(tw.duration_s(), 4.0);
  EXPECT_TRUE(std::isnan(TimeWeightedStats{}.mean()));
  EXPECT_TRUE(std::isnan(TimeWeightedStats{}.sd()));
}

}  // namespace
}  // namespace afsim
