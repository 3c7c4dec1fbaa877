// Tests of the heart valves (SPEC section 3, model/valve.hpp):
//   (a) unit tests of the valve laws (DynamicValve, IdealValve): flow law, area ratio, regularised
//   signed sqrt, leaflet
//       acceleration, ideal orifice;
//   (b) integration tests: the four leaflet angles stay within their stops, a leaflet held at
//       theta_min lets no forward flow through, a held leaflet is pressed against its stop,
//       every valve opens fully in every beat, and the ideal model gives Q = 0 for dP <= 0.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "afsim/input/config_loader.hpp"
#include "afsim/model/circulation.hpp"
#include "afsim/model/valve.hpp"
#include "afsim/rhythm/beat_schedule.hpp"
#include "afsim/rhythm/rr_generator.hpp"
#include "afsim/simulation/heart_integrator.hpp"

namespace afsim {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// SPEC 3 mitral valve: CQ 400, Kp 5500, Kf 50, Kb 2, Kv 3.5, theta 5..75 deg.
ValveParameters mitral_parameters() {
  ValveParameters v;
  v.CQ_ml_per_s_per_sqrt_mmHg = 400.0;
  v.Kp_rad_per_s2_per_mmHg = 5500.0;
  v.Kf_per_s = 50.0;
  v.Kb_rad_per_s_per_ml = 2.0;
  v.Kv_rad_per_s_per_ml = 3.5;
  v.theta_min_deg = 5.0;
  v.theta_max_deg = 75.0;
  return v;
}

constexpr double kDelta = 1e-3;  // presets: valves.sqrt_regularisation_dP_mmHg

DynamicValve dynamic_valve() { return DynamicValve::from(mitral_parameters(), kDelta); }
IdealValve ideal_valve() { return IdealValve::from(mitral_parameters(), kDelta); }

Parameters load(const std::string& preset, std::vector<std::string> overrides = {}) {
  ConfigRequest req;
  req.preset = preset;
  req.overrides.assign(overrides.begin(), overrides.end());
  return load_parameters(req);
}

// ---------------------------------------------------------------------------------------------
// (a) Unit tests of the valve laws

TEST(ValveUnit, ConvertsDegreesToRadians) {
  const DynamicValve v = dynamic_valve();
  EXPECT_DOUBLE_EQ(v.theta_min_rad, 5.0 * kDeg);
  EXPECT_DOUBLE_EQ(v.theta_max_rad, 75.0 * kDeg);
  // valves.model chooses the law; only the dynamic one has a leaflet.
  EXPECT_NE(leaflet_of(make_valve_law(mitral_parameters(), ValveModel::dynamic, kDelta)), nullptr);
  EXPECT_EQ(leaflet_of(make_valve_law(mitral_parameters(), ValveModel::ideal, kDelta)), nullptr);
}

TEST(ValveUnit, AreaRatioIsOneFullyOpen) {
  const DynamicValve v = dynamic_valve();
  // AR(theta_max) = (1 - cos theta_max)^2 / (1 - cos theta_max)^2 = 1 up to one rounding.
  EXPECT_NEAR(v.area_ratio(v.theta_max_rad), 1.0, 4e-16);
}

TEST(ValveUnit, AreaRatioClosedIsAbout2_6e_5) {
  const DynamicValve v = dynamic_valve();
  const double c_min = 1.0 - std::cos(5.0 * kDeg);
  const double c_max = 1.0 - std::cos(75.0 * kDeg);
  const double expected = (c_min / c_max) * (c_min / c_max);
  // The formula, evaluated independently: a few roundings, 1e-13 relative.
  EXPECT_NEAR(v.area_ratio(v.theta_min_rad), expected, expected * 1e-13);
  // SPEC 3: "At theta_min, AR ~ 2.6e-5" (quoted to 2 significant figures: 2.55e-5..2.65e-5).
  EXPECT_GT(v.area_ratio(v.theta_min_rad), 2.55e-5);
  EXPECT_LT(v.area_ratio(v.theta_min_rad), 2.65e-5);
  // SPEC 3: "a closed valve leaks about 0.1 ml/s at 80 mmHg" (order of magnitude: 0.05..0.15).
  const double leak = std::fabs(v.flow_ml_per_s(v.theta_min_rad, -80.0));
  EXPECT_GT(leak, 0.05);
  EXPECT_LT(leak, 0.15);
}

TEST(ValveUnit, AreaRatioIncreasesMonotonicallyBetweenTheStops) {
  const DynamicValve v = dynamic_valve();
  double prev = v.area_ratio(v.theta_min_rad);
  for (int i = 1; i <= 700; ++i) {
    const double th = v.theta_min_rad + (v.theta_max_rad - v.theta_min_rad) * i / 700.0;
    const double ar = v.area_ratio(th);
    EXPECT_GT(ar, prev) << "theta = " << th;
    prev = ar;
  }
}

TEST(ValveUnit, FlowSignFollowsPressureDifference) {
  const DynamicValve v = dynamic_valve();
  const double dPs[] = {-80.0, -1.0, -2e-3, -1e-3, -5e-4, -1e-9, 0.0,
                        1e-9,  5e-4, 1e-3,  2e-3,  1.0,   80.0};
  for (double th : {v.theta_min_rad, 0.5, 1.0, v.theta_max_rad}) {
    for (double dP : dPs) {
      const double Q = v.flow_ml_per_s(th, dP);
      if (dP > 0) {
        EXPECT_GT(Q, 0.0) << "theta " << th << " dP " << dP;
      } else if (dP < 0) {
        EXPECT_LT(Q, 0.0) << "theta " << th << " dP " << dP;
      } else {
        EXPECT_EQ(Q, 0.0);
      }
      // Odd in dP: Q(-dP) = -Q(dP) exactly (the formula is symmetric).
      EXPECT_EQ(v.flow_ml_per_s(th, -dP), -Q);
    }
  }
}

TEST(ValveUnit, FlowIsCqTimesAreaRatioTimesSqrtOutsideRegularisation) {
  const DynamicValve v = dynamic_valve();
  for (double th : {v.theta_min_rad, 0.3, 0.9, v.theta_max_rad}) {
    for (double dP : {1e-3, 0.01, 2.5, 16.0, 120.0}) {
      const double c = (1.0 - std::cos(th)) / (1.0 - std::cos(75.0 * kDeg));
      const double expected = 400.0 * c * c * std::sqrt(dP);
      // Independent evaluation of SPEC 3 "Q = CQ AR sign(dP) sqrt|dP|": 1e-13 relative.
      EXPECT_NEAR(v.flow_ml_per_s(th, dP), expected, expected * 1e-13);
      EXPECT_NEAR(v.flow_ml_per_s(th, -dP), -expected, expected * 1e-13);
    }
  }
}

TEST(ValveUnit, SignedSqrtMatchesSqrtOutsideDelta) {
  const DynamicValve v = dynamic_valve();
  for (double dP : {kDelta, 1.0000001 * kDelta, 0.01, 0.37, 1.0, 42.0, 1e4}) {
    // valve.hpp: unchanged for |dP| >= delta, i.e. bit-identical to std::sqrt.
    EXPECT_EQ(v.root.value(dP), std::sqrt(dP)) << dP;
    EXPECT_EQ(v.root.value(-dP), -std::sqrt(dP)) << dP;
  }
}

TEST(ValveUnit, SignedSqrtIsTheDocumentedCubicInsideDelta) {
  const DynamicValve v = dynamic_valve();
  // valve.hpp: sqrt(delta) (5u - u^3)/4, u = dP/delta. At u = 1/2: sqrt(delta) * 0.59375.
  EXPECT_NEAR(v.root.value(0.5 * kDelta), std::sqrt(kDelta) * 0.59375, 1e-16);
  EXPECT_NEAR(v.root.value(-0.5 * kDelta), -std::sqrt(kDelta) * 0.59375, 1e-16);
  EXPECT_EQ(v.root.value(0.0), 0.0);
  // Odd, monotonically increasing, and never larger in magnitude than sqrt|dP| (so the closed
  // valve's leak bound CQ AR sqrt|dP| also holds inside the band).
  double prev = -std::numeric_limits<double>::infinity();
  for (int i = -1000; i <= 1000; ++i) {
    const double dP = kDelta * i / 1000.0;
    const double s = v.root.value(dP);
    EXPECT_GT(s, prev) << dP;
    EXPECT_EQ(v.root.value(-dP), -s);
    EXPECT_LE(std::fabs(s), std::sqrt(std::fabs(dP)) * (1.0 + 1e-15)) << dP;
    prev = s;
  }
}

TEST(ValveUnit, SignedSqrtIsContinuousWithContinuousSlopeAtDelta) {
  const DynamicValve v = dynamic_valve();
  const double h = 1e-9 * kDelta;
  for (double sgn : {1.0, -1.0}) {
    const double x = sgn * kDelta;
    // Value: the cubic and sqrt agree at |dP| = delta; a jump would be O(sqrt(delta)) = 0.03.
    const double inside = v.root.value(x - sgn * h);
    const double outside = v.root.value(x + sgn * h);
    EXPECT_NEAR(inside, outside, 1e-9);
    EXPECT_NEAR(v.root.value(x), sgn * std::sqrt(kDelta), 1e-15);
    // Slope: d/dx sqrt(x) = 1/(2 sqrt(delta)) = 15.8 at delta; one-sided differences over
    // 1e-6 delta agree with it to O(1e-6) relative (the curvature term).
    const double slope = 0.5 / std::sqrt(kDelta);
    const double hs = 1e-6 * kDelta;
    const double left = (v.root.value(x) - v.root.value(x - sgn * hs)) / (sgn * hs);
    const double right = (v.root.value(x + sgn * hs) - v.root.value(x)) / (sgn * hs);
    EXPECT_NEAR(left, slope, slope * 1e-5);
    EXPECT_NEAR(right, slope, slope * 1e-5);
  }
  // Finite slope at 0: 5 sqrt(delta) / (4 delta) (the point of the regularisation).
  const double s0 = v.root.value(1e-12) / 1e-12;
  EXPECT_NEAR(s0, 1.25 / std::sqrt(kDelta), 1e-6);
}

TEST(ValveUnit, AccelerationFollowsTheLeafletEquation) {
  const DynamicValve v = dynamic_valve();
  // d2theta/dt2 = Kp dP cos(theta) - Kf omega + Kb Q cos(theta) - Kv Q sin(2 theta) [Q > 0]
  struct Case {
    double theta, omega, dP, Q;
  };
  const Case cases[] = {{0.3, 12.0, 4.0, 250.0},     {1.1, -40.0, 2.0, 600.0},
                        {0.6, 5.0, -3.0, -150.0},    {1.2, -80.0, -10.0, -400.0},
                        {5.0 * kDeg, 0.0, 0.0, 0.0}, {0.9, 0.0, 0.5, 0.0}};
  for (const Case& c : cases) {
    double expected =
        5500.0 * c.dP * std::cos(c.theta) - 50.0 * c.omega + 2.0 * c.Q * std::cos(c.theta);
    if (c.Q > 0) expected -= 3.5 * c.Q * std::sin(2.0 * c.theta);
    // Same terms in a different order: 1e-12 of the largest term.
    const double scale =
        5500.0 * std::fabs(c.dP) + 50.0 * std::fabs(c.omega) + 5.5 * std::fabs(c.Q) + 1.0;
    EXPECT_NEAR(v.acceleration(c.theta, c.omega, c.dP, c.Q), expected, scale * 1e-12)
        << "theta " << c.theta << " omega " << c.omega << " dP " << c.dP << " Q " << c.Q;
  }
  // The vortex term acts only for forward flow: with Q < 0 the result is linear in Q with
  // slope Kb cos(theta), without the -Kv sin(2 theta) contribution.
  const double th = 0.8;
  const double a1 = v.acceleration(th, 0.0, 0.0, -100.0);
  EXPECT_NEAR(a1, -200.0 * std::cos(th), 1e-10);
  const double a2 = v.acceleration(th, 0.0, 0.0, 100.0);
  EXPECT_NEAR(a2, 200.0 * std::cos(th) - 350.0 * std::sin(2.0 * th), 1e-10);
}

TEST(ValveUnit, IdealOrificeHasNoBackflowAndNoAngleDependence) {
  const IdealValve v = ideal_valve();
  for (double dP : {-100.0, -1.0, -1e-4, -1e-12, 0.0}) {
    EXPECT_EQ(v.flow_ml_per_s(dP), 0.0);
    EXPECT_EQ(v.flow_slope(dP), 0.0);
  }
  for (double dP : {1e-3, 0.04, 9.0, 100.0}) {
    // docs/model.md 3.4: Q = CQ sqrt(dP) for dP > 0 (1 ulp of sqrt), dQ/d(dP) = CQ / (2 sqrt(dP)).
    EXPECT_NEAR(v.flow_ml_per_s(dP), 400.0 * std::sqrt(dP), 400.0 * std::sqrt(dP) * 1e-15);
    EXPECT_NEAR(v.flow_slope(dP), 200.0 / std::sqrt(dP), 200.0 / std::sqrt(dP) * 1e-15);
  }
  EXPECT_GT(v.flow_ml_per_s(1e-5), 0.0);
}

// ---------------------------------------------------------------------------------------------
// (b) Integration tests

// Tolerance of the angle bounds (the brief): the solver resets theta to the stop exactly on
// arrival; between events theta overshoots a stop by at most the root-location error.
// A free leaflet may pass a stop by the impact tolerance before the impact is counted
// (LeafletStops: solver.atol x state_scale.angle_rad), plus round-off.
constexpr double kAngleRoundOff_rad = 1e-9;
constexpr double kTraceDt_s = 5e-4;
constexpr const char* kValveNames[] = {"mitral", "aortic", "tricuspid", "pulmonary"};

/// Samples the solution every 0.5 ms and checks the valves at each sample.
class ValveChecker final : public TraceSink {
 public:
  ValveChecker(const HeartIntegrator& integ, std::string label)
      : integ_(integ), circ_(integ.circulation()), label_(std::move(label)) {}

  void start_beat(std::int64_t index) {
    beat_ = index;
    max_theta_.fill(-1.0);
    max_dP_.fill(-std::numeric_limits<double>::infinity());
  }
  std::array<double, kValveCount> max_theta() const { return max_theta_; }
  std::array<double, kValveCount> max_dP() const { return max_dP_; }

  void sample(double t_s, const State& y, const AlgebraicQuantities& d) override {
    ++samples_;
    const std::array<double, kValveCount> Q = {d.Q_mi, d.Q_ao, d.Q_ti, d.Q_po};
    const auto& leaflets = integ_.leaflets();
    for (std::size_t k = 0; k < kValveCount; ++k) {
      const DynamicValve& v = *circ_.leaflet(static_cast<ValveId>(k));
      const double th = y[state::theta_mi + k];
      const double om = y[state::omega_mi + k];
      max_theta_[k] = std::max(max_theta_[k], th);
      max_dP_[k] = std::max(max_dP_[k], d.dP[k]);
      const double past_stop = integ_.impact_tolerance_rad() + kAngleRoundOff_rad;
      if (th < v.theta_min_rad - past_stop || th > v.theta_max_rad + past_stop)
        fail(k, t_s, "angle outside [theta_min, theta_max]: theta = " + std::to_string(th));

      if (leaflets[k] == LeafletState::at_min || leaflets[k] == LeafletState::at_max) {
        const double stop = leaflets[k] == LeafletState::at_min ? v.theta_min_rad : v.theta_max_rad;
        // Held on a stop: exactly there and at rest (SPEC 3: "set theta to the limit, omega 0").
        if (th != stop || om != 0.0)
          fail(k, t_s,
               "held leaflet not at rest on its stop: theta-stop = " + std::to_string(th - stop) +
                   ", omega = " + std::to_string(om));
        // SPEC 3: a leaflet is held only "while the net force pushes outwards". The release
        // root (heart_integrator.hpp) is the sign change of the net force, so at a sample the
        // force may point away from the stop only by what a root-location error allows. Bound:
        // the force of a 1e-3 mmHg gradient (the sqrt regularisation width), Kp * 1e-3.
        const double a = v.acceleration(th, 0.0, d.dP[k], Q[k]);
        const double tol = v.Kp * 1e-3;
        const bool pushes_away = leaflets[k] == LeafletState::at_min ? a > tol : a < -tol;
        if (pushes_away) {
          ++held_against_force_[k];
          if (held_against_force_[k] <= 3)
            fail(k, t_s,
                 std::string("held at ") +
                     (leaflets[k] == LeafletState::at_min ? "theta_min" : "theta_max") +
                     " although the net force pushes it off the stop: accel = " +
                     std::to_string(a) + " rad/s^2, dP = " + std::to_string(d.dP[k]) + " mmHg");
        }
      }
      if (leaflets[k] == LeafletState::at_min && d.dP[k] < 0) {
        ++closed_adverse_samples_[k];
        // Closed valve under an adverse gradient: no forward flow, only the leak through
        // AR(theta_min) (SPEC 3), |Q| <= CQ AR(theta_min) sqrt|dP| (the regularised sqrt is
        // never larger than sqrt, see ValveUnit.SignedSqrtIsTheDocumentedCubicInsideDelta).
        const double bound =
            v.CQ * v.area_ratio(v.theta_min_rad) * std::sqrt(std::fabs(d.dP[k])) * (1.0 + 1e-12);
        if (Q[k] > 0.0 || std::fabs(Q[k]) > bound)
          fail(k, t_s,
               "closed valve: Q = " + std::to_string(Q[k]) + " ml/s, leak bound " +
                   std::to_string(bound));
      }
    }
  }

  std::int64_t samples() const { return samples_; }
  std::array<std::int64_t, kValveCount> closed_adverse_samples() const {
    return closed_adverse_samples_;
  }
  std::array<std::int64_t, kValveCount> held_against_force() const { return held_against_force_; }

 private:
  void fail(std::size_t k, double t_s, const std::string& what) {
    ADD_FAILURE() << label_ << ", beat " << beat_ << ", t = " << t_s << " s, " << kValveNames[k]
                  << " valve: " << what;
  }
  const HeartIntegrator& integ_;
  const Circulation& circ_;
  std::string label_;
  std::int64_t beat_ = 0;
  std::int64_t samples_ = 0;
  std::array<double, kValveCount> max_theta_{};
  std::array<double, kValveCount> max_dP_{};
  std::array<std::int64_t, kValveCount> closed_adverse_samples_{};
  std::array<std::int64_t, kValveCount> held_against_force_{};
};

struct ValveRun {
  std::int64_t samples = 0;
  std::array<std::int64_t, kValveCount> closed_adverse_samples{};
  std::array<std::int64_t, kValveCount> beats_not_opening{};
  std::array<std::int64_t, kValveCount> held_against_force{};
};

/// Beats before this one are exempt from the opening check: the initial state has both
/// ventricles at 365-500 ml (SPEC 7 and the presets), so in beat 0 the ventricular pressure stays
/// above the atrial pressure throughout and the AV valves legitimately stay closed (AF preset when
/// written: max mitral/tricuspid dP in beat 0 = -2.6/-5.0 mmHg). From beat 1 on the heart pumps.
constexpr int kFirstCheckedBeat = 1;

/// Runs `beats` beats with the checker; from kFirstCheckedBeat on, every valve must see a forward
/// gradient and open past theta_max - 1 deg in every beat.
ValveRun run_with_checker(const Parameters& p, int beats, const std::string& label) {
  BeatSchedule sched(p, make_rr_generator(p.rhythm, p.simulation.seed, 0));
  HeartIntegrator integ(p);
  ValveChecker checker(integ, label);
  std::vector<BeatMeasurements> done;
  ValveRun out;
  for (int b = 0; b < beats; ++b) {
    const Beat beat = sched.next();
    checker.start_beat(beat.index);
    integ.run_beat(beat, done, &checker, kTraceDt_s);
    if (b < kFirstCheckedBeat) continue;
    const auto th = checker.max_theta();
    const auto dP = checker.max_dP();
    for (std::size_t k = 0; k < kValveCount; ++k) {
      const DynamicValve& v = *integ.circulation().leaflet(static_cast<ValveId>(k));
      // "Opens": the brief's criterion theta > theta_max - 1 deg. With Kp = 5500 rad/(s^2 mmHg)
      // a gradient of a few mmHg drives the leaflet to the open stop in a few ms, so a valve
      // that ejects or fills at all reaches it.
      const bool opened = th[k] > v.theta_max_rad - 1.0 * kDeg;
      // Every valve must also have had a forward gradient in every beat (ejection/filling).
      const bool forward = dP[k] > 0.0;
      if (!opened || !forward) {
        ++out.beats_not_opening[k];
        if (out.beats_not_opening[k] <= 3)  // the first few, then only the count below
          ADD_FAILURE() << label << ", beat " << b << ": " << kValveNames[k]
                        << " valve did not open; max theta = " << th[k] / kDeg
                        << " deg, max forward dP = " << dP[k] << " mmHg";
      }
    }
  }
  for (std::size_t k = 0; k < kValveCount; ++k) {
    EXPECT_EQ(out.beats_not_opening[k], 0)
        << label << ": beats (of " << beats - kFirstCheckedBeat << " checked) in which the "
        << kValveNames[k] << " valve did not open under a forward gradient";
    EXPECT_EQ(checker.held_against_force()[k], 0)
        << label << ": samples with the " << kValveNames[k]
        << " leaflet held on a stop against the net force";
  }
  out.samples = checker.samples();
  out.closed_adverse_samples = checker.closed_adverse_samples();
  out.held_against_force = checker.held_against_force();
  std::printf(
      "  %s: %lld samples; held-at-theta_min samples with dP < 0 (mi ao ti po): %lld %lld "
      "%lld %lld\n",
      label.c_str(), static_cast<long long>(out.samples),
      static_cast<long long>(out.closed_adverse_samples[0]),
      static_cast<long long>(out.closed_adverse_samples[1]),
      static_cast<long long>(out.closed_adverse_samples[2]),
      static_cast<long long>(out.closed_adverse_samples[3]));
  return out;
}

void expect_checks_were_exercised(const ValveRun& r, int beats, double mean_rr_s) {
  // ~RR / 0.5 ms samples per beat; fewer means the sink was not called as documented.
  EXPECT_GT(static_cast<double>(r.samples), 0.9 * beats * mean_rr_s / kTraceDt_s);
  // Each valve is closed under an adverse gradient for a large part of every beat (the
  // semilunar valves in diastole, the AV valves in systole), so the leak check must have run on
  // many samples: at least 10 % of them.
  for (std::size_t k = 0; k < kValveCount; ++k)
    EXPECT_GT(r.closed_adverse_samples[k], r.samples / 10) << kValveNames[k];
}

TEST(ValveIntegration, AfPresetLeafletsStayWithinStopsAndOpenEveryBeat) {
  const Parameters p = load("anselmino2015-af", {"rhythm.hr_bpm = 75.0"});
  const ValveRun r = run_with_checker(p, 20, "anselmino2015-af 75 bpm");
  expect_checks_were_exercised(r, 20, 0.8);
}

TEST(ValveIntegration, NsrPresetLeafletsStayWithinStopsAndOpenEveryBeat) {
  const Parameters p = load("nsr", {"rhythm.hr_bpm = 75.0"});
  const ValveRun r = run_with_checker(p, 20, "nsr 75 bpm");
  expect_checks_were_exercised(r, 20, 0.8);
}

TEST(ValveIntegration, KorakianitisShiPresetLeafletsStayWithinStopsAndOpenEveryBeat) {
  // KS initial conditions have P_rv(0) = 1 + 0.1 (500 - 10) = 50 mmHg > P_pas(0) = 30 mmHg: the
  // pulmonary valve starts under a forward gradient.
  const Parameters p = load("korakianitis-shi-2006");
  const ValveRun r = run_with_checker(p, 20, "korakianitis-shi-2006");
  expect_checks_were_exercised(r, 20, 1.0);
}

TEST(ValveIntegration, LeafletStartingUnderForwardGradientIsNotHeldClosed) {
  // Minimal reproduction of the case above: at t = 0 every leaflet is at theta_min with omega 0;
  // one whose net force points into the valve opening must be free, i.e. open within the first
  // beat while the gradient stays forward.
  const Parameters p = load("korakianitis-shi-2006");
  HeartIntegrator integ(p);
  const Circulation& circ = integ.circulation();
  BeatSchedule sched(p, make_rr_generator(p.rhythm, p.simulation.seed, 0));
  const Beat beat = sched.next();
  const AlgebraicQuantities d0 = circ.derived(0.0, integ.state().data(), beat.drive);
  const std::size_t po = static_cast<std::size_t>(ValveId::pulmonary);
  ASSERT_GT(d0.dP[po], 10.0) << "precondition: forward pulmonary gradient at t = 0";
  ASSERT_GT(d0.accel[po], 0.0) << "precondition: opening force at t = 0";
  ValveChecker checker(integ, "korakianitis-shi-2006 beat 0");
  checker.start_beat(0);
  std::vector<BeatMeasurements> done;
  integ.run_beat(beat, done, &checker, kTraceDt_s);
  EXPECT_GT(checker.max_theta()[po], circ.leaflet(ValveId::pulmonary)->theta_max_rad - kDeg)
      << "pulmonary valve never opened in beat 0 despite dP(0) = " << d0.dP[po] << " mmHg";
}

/// Checks the ideal-orifice flows at every sample.
class IdealFlowChecker final : public TraceSink {
 public:
  explicit IdealFlowChecker(const Circulation& c) : circ_(c) {}
  void sample(double t_s, const State&, const AlgebraicQuantities& d) override {
    const std::array<double, kValveCount> Q = {d.Q_mi, d.Q_ao, d.Q_ti, d.Q_po};
    for (std::size_t k = 0; k < kValveCount; ++k) {
      const IdealValve& v = std::get<IdealValve>(circ_.valve(static_cast<ValveId>(k)));
      if (d.dP[k] <= 0) {
        ++nonpositive_[k];
        EXPECT_EQ(Q[k], 0.0) << kValveNames[k] << " t = " << t_s << " dP = " << d.dP[k];
      } else {
        ++positive_[k];
        // Q = CQ sqrt(dP) (regularised sqrt below 1e-3 mmHg, which is <= sqrt).
        const double full = v.CQ * std::sqrt(d.dP[k]);
        if (d.dP[k] >= v.root.delta_mmHg) {
          EXPECT_NEAR(Q[k], full, full * 1e-14) << kValveNames[k] << " t = " << t_s;
        } else {
          EXPECT_TRUE(Q[k] > 0 && Q[k] <= full) << kValveNames[k] << " t = " << t_s;
        }
      }
    }
  }
  std::array<std::int64_t, kValveCount> nonpositive_{}, positive_{};

 private:
  const Circulation& circ_;
};

// The ideal orifice has no leaflet angle, so it needs the "flow" closure definition (the
// config loader rejects "angle" with ideal valves).
const std::vector<std::string> kIdealOverrides = {"valves.model = \"ideal\"",
                                                  "simulation.closure = \"flow\""};

TEST(ValveIntegration, IdealValveModelGivesNoFlowForNonPositiveGradient) {
  // SPEC 10.3: the KS preset with the ideal orifice, Q = CQ sqrt(dP) for dP > 0, else 0.
  const Parameters p = load("korakianitis-shi-2006", kIdealOverrides);
  ASSERT_EQ(p.valves.model, ValveModel::ideal);
  BeatSchedule sched(p, make_rr_generator(p.rhythm, p.simulation.seed, 0));
  HeartIntegrator integ(p);
  ASSERT_FALSE(integ.circulation().has_leaflets());
  IdealFlowChecker checker(integ.circulation());
  std::vector<BeatMeasurements> done;
  constexpr int kBeats = 10;
  int beats_run = 0;
  try {
    for (; beats_run < kBeats; ++beats_run)
      integ.run_beat(sched.next(), done, &checker, kTraceDt_s);
  } catch (const SolverError& e) {
    ADD_FAILURE() << "ideal-valve run failed in beat " << beats_run << ": " << e.what();
  }
  EXPECT_EQ(beats_run, kBeats);
  // Both branches must have been exercised for every valve (each is closed and open each beat).
  for (std::size_t k = 0; k < kValveCount; ++k) {
    EXPECT_GT(checker.nonpositive_[k], 0) << kValveNames[k];
    EXPECT_GT(checker.positive_[k], 0) << kValveNames[k];
  }
}

TEST(ValveIntegration, IdealValveCirculationFlowsAtArbitraryStates) {
  // The same law through Circulation::derived (no integration): for states giving every sign of
  // the four gradients, Q_k = 0 when dP_k <= 0 and CQ sqrt(dP_k) otherwise.
  const Parameters p = load("korakianitis-shi-2006", kIdealOverrides);
  const Circulation circ(p);
  BeatSchedule sched(p, make_rr_generator(p.rhythm, p.simulation.seed, 0));
  const Beat beat = sched.next();
  int checked_closed = 0, checked_open = 0;
  for (double V_lv : {20.0, 60.0, 120.0, 400.0}) {
    for (double P_sas : {10.0, 80.0, 200.0}) {
      for (double t : {0.05, 0.15, 0.6, 0.95}) {
        State y = circ.initial_state();
        y[state::V_lv] = V_lv;
        y[state::V_rv] = V_lv;
        y[state::P_sas] = P_sas;
        y[state::P_pas] = P_sas / 4.0;
        const AlgebraicQuantities d = circ.derived(beat.onset_s + t, y.data(), beat.drive);
        const std::array<double, kValveCount> Q = {d.Q_mi, d.Q_ao, d.Q_ti, d.Q_po};
        for (std::size_t k = 0; k < kValveCount; ++k) {
          const double CQ = std::get<IdealValve>(circ.valve(static_cast<ValveId>(k))).CQ;
          if (d.dP[k] <= 0) {
            EXPECT_EQ(Q[k], 0.0);
            ++checked_closed;
          } else if (d.dP[k] >= 1e-3) {
            EXPECT_NEAR(Q[k], CQ * std::sqrt(d.dP[k]), CQ * std::sqrt(d.dP[k]) * 1e-14);
            ++checked_open;
          }
        }
      }
    }
  }
  EXPECT_GT(checked_closed, 20);
  EXPECT_GT(checked_open, 20);
}

}  // namespace
}  // namespace afsim
