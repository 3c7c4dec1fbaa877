// LeafletStops (model/leaflet_stops.hpp, docs/model.md section 4): the hard stops of the dynamic
// leaflets as a hybrid system, on hand-made states and derived quantities (no ODE solve):
//   - the event functions of each mode, the free ones offset by the impact tolerance
//     (solver.atol x solver.state_scale.angle_rad: 1e-4 rad with the AF preset), so an impact
//     counts one tolerance past the stop;
//   - an impact (a free function falling through 0) puts theta exactly on the stop and omega to
//     0, and holds the leaflet only if the net force at rest presses it against the stop,
//     otherwise frees it at once (grazing); only arrivals at theta_min count as closures;
//   - a release (the held function rising through 0) frees the leaflet without moving it;
//   - re-impact after a release; directions that do not switch the current mode do nothing;
//   - release_pushed at t = 0, and ideal valves (no leaflet: nothing to switch).
// Valves of the AF preset (anselmino2015-af.toml): theta 5..75 deg = 0.0872664625997165 ..
// 1.3089969389957472 rad; mitral CQ 400, Kp 5500, Kb 2, Kv 3.5; aortic CQ 350, Kv 7.
// The force at rest, a0 = Kp dP cos(theta) + Kb Q cos(theta) - Kv Q sin(2 theta) [Q > 0],
// Q = CQ AR(theta) sqrt|dP| sign(dP), evaluated by hand (Python) for the comments below:
//   mitral at theta_min, AR = ((1 - cos 5)/(1 - cos 75))^2 = 2.6359e-5:
//     dP = -2: Q = -0.014911, a0 = -10958.17 (pressed shut: held)
//     dP = +2: Q = +0.014911, a0 = +10958.16 (opening: grazing, freed at once)
//     dP = 0: Q = 0, a0 = 0 (held: the rule is a0 <= 0)
//   aortic at theta_max (AR = 1): dP = +10: Q = 1106.8, a0 = +10934.18 (held open);
//     dP = -10: a0 = -14807.97 (closing: not held).
#include <gtest/gtest.h>

#include <array>
#include <cstddef>
#include <numbers>
#include <string>
#include <vector>

#include "afsim/input/config_loader.hpp"
#include "afsim/model/circulation.hpp"
#include "afsim/model/leaflet_stops.hpp"
#include "afsim/model/parameters.hpp"
#include "afsim/simulation/heart_integrator.hpp"

namespace afsim {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kThetaMin = 5.0 * kDeg;   // 0.0872664625997165 rad
constexpr double kThetaMax = 75.0 * kDeg;  // 1.3089969389957472 rad
constexpr double kTol = 1e-4;              // atol 1e-4 x angle_rad 1.0 (AF preset)

constexpr std::size_t kMi = static_cast<std::size_t>(ValveId::mitral);
constexpr std::size_t kAo = static_cast<std::size_t>(ValveId::aortic);
constexpr std::size_t kTi = static_cast<std::size_t>(ValveId::tricuspid);
constexpr std::size_t kPo = static_cast<std::size_t>(ValveId::pulmonary);

Parameters load(std::vector<std::string> overrides = {}) {
  ConfigRequest req;
  req.preset = "anselmino2015-af";
  req.overrides.assign(overrides.begin(), overrides.end());
  return load_parameters(req);
}

const Circulation& af_circulation() {
  static const Circulation c(load());
  return c;
}

using Directions = std::array<int, LeafletStops::kEventCount>;
int& lo(Directions& r, std::size_t k) { return r[2 * k]; }
int& hi(Directions& r, std::size_t k) { return r[2 * k + 1]; }

double& theta(State& y, std::size_t k) { return y[state::theta_mi + k]; }
double& omega(State& y, std::size_t k) { return y[state::omega_mi + k]; }

TEST(LeafletStops, TheValvesOfThePresetAreTheHandNumbers) {
  const DynamicValve* mi = af_circulation().leaflet(ValveId::mitral);
  ASSERT_NE(mi, nullptr);
  EXPECT_DOUBLE_EQ(mi->theta_min_rad, 0.0872664625997165);
  EXPECT_DOUBLE_EQ(mi->theta_max_rad, 1.3089969389957472);
  EXPECT_EQ(mi->Kp, 5500.0);
  EXPECT_EQ(mi->Kb, 2.0);
  EXPECT_EQ(mi->CQ, 400.0);
  EXPECT_EQ(af_circulation().leaflet(ValveId::aortic)->Kv, 7.0);
  // Every leaflet starts held at theta_min.
  for (const LeafletState s : LeafletStops::initial_modes(af_circulation()))
    EXPECT_EQ(s, LeafletState::at_min);
}

TEST(LeafletStops, TheImpactToleranceIsAtolTimesTheAngleScale) {
  // HeartProblem passes solver.atol x solver.state_scale.angle_rad: 1e-4 x 1 with the preset,
  // 3e-6 x 0.5 = 1.5e-6 with both overridden.
  EXPECT_DOUBLE_EQ(HeartProblem(load()).impact_tolerance_rad, 1e-4);
  EXPECT_DOUBLE_EQ(HeartProblem(load({"solver.atol = 3e-6", "solver.state_scale.angle_rad = 0.5"}))
                       .impact_tolerance_rad,
                   1.5e-6);
}

TEST(LeafletStops, EventFunctionsOfEachMode) {
  // mitral free at 0.5 rad:   lo = 0.5 - 0.0872664626 + 1e-4 = 0.4128335374002835
  //                           hi = 1.3089969390 - 0.5 + 1e-4 = 0.8090969389957472
  // aortic at_min, a0 = -250: lo = -250, hi = 1 (inactive)
  // tricuspid at_max, a0 = 30: lo = 1 (inactive), hi = -30
  // pulmonary free exactly at theta_min: lo = 1e-4 (the offset keeps it off a zero),
  //                           hi = 70 deg + 1e-4 = 1.2218304763960308
  const LeafletModes modes = {LeafletState::free, LeafletState::at_min, LeafletState::at_max,
                              LeafletState::free};
  State y{};
  theta(y, kMi) = 0.5;
  theta(y, kAo) = kThetaMin;
  theta(y, kTi) = kThetaMax;
  theta(y, kPo) = kThetaMin;
  AlgebraicQuantities d;
  d.accel = {1e6, -250.0, 30.0, 1e6};
  std::array<double, LeafletStops::kEventCount> g{};
  LeafletStops::event_functions(af_circulation(), modes, y.data(), d, kTol, g.data());
  EXPECT_NEAR(g[0], 0.4128335374002835, 1e-15);
  EXPECT_NEAR(g[1], 0.8090969389957472, 1e-15);
  EXPECT_EQ(g[2], -250.0);
  EXPECT_EQ(g[3], 1.0);
  EXPECT_EQ(g[4], 1.0);
  EXPECT_EQ(g[5], -30.0);
  EXPECT_NEAR(g[6], 1e-4, 1e-17);
  EXPECT_NEAR(g[7], 1.2218304763960308, 1e-15);
}

TEST(LeafletStops, AnImpactCountsOneTolerancePastTheStop) {
  // A free mitral leaflet 0.5 tolerance past theta_min has lo = +0.5e-4 (no impact yet); 1.5
  // tolerances past it has lo = -0.5e-4 (the impact root lies between). Same at theta_max.
  const LeafletModes modes = {LeafletState::free, LeafletState::free, LeafletState::free,
                              LeafletState::free};
  AlgebraicQuantities d;
  std::array<double, LeafletStops::kEventCount> g{};
  for (const double past : {0.5, 1.5}) {
    State y{};
    theta(y, kMi) = kThetaMin - past * kTol;
    theta(y, kAo) = kThetaMax + past * kTol;
    LeafletStops::event_functions(af_circulation(), modes, y.data(), d, kTol, g.data());
    const double expected = (1.0 - past) * kTol;
    EXPECT_NEAR(g[2 * kMi], expected, 1e-15) << past;
    EXPECT_NEAR(g[2 * kAo + 1], expected, 1e-15) << past;
  }
  // Without the tolerance the leaflet resting exactly on its stop is on a zero.
  State y{};
  theta(y, kMi) = kThetaMin;
  LeafletStops::event_functions(af_circulation(), modes, y.data(), d, 0.0, g.data());
  EXPECT_EQ(g[2 * kMi], 0.0);
}

/// A mitral leaflet 1.5 tolerances past theta_min, closing at 4 rad/s, with dP_mi given.
struct MitralImpact {
  LeafletModes modes = {LeafletState::free, LeafletState::free, LeafletState::free,
                        LeafletState::free};
  State y{};
  AlgebraicQuantities d;
  explicit MitralImpact(double dP_mmHg) {
    theta(y, kMi) = kThetaMin - 1.5 * kTol;
    omega(y, kMi) = -4.0;
    theta(y, kAo) = 0.7;
    omega(y, kAo) = 2.5;
    d.dP[kMi] = dP_mmHg;
  }
  LeafletTransitions impact() {
    Directions r{};
    lo(r, kMi) = -1;
    return LeafletStops::apply(af_circulation(), modes, r.data(), y.data(), d);
  }
};

TEST(LeafletStops, ALeafletDrivenIntoItsClosedStopIsHeldThere) {
  // dP_mi = -2 mmHg: a0 = -10958 at rest, pressed shut.
  MitralImpact m(-2.0);
  const LeafletTransitions t = m.impact();
  EXPECT_TRUE(t.any);
  EXPECT_TRUE(t.closed[kMi]);
  EXPECT_EQ(m.modes[kMi], LeafletState::at_min);
  EXPECT_EQ(theta(m.y, kMi), kThetaMin) << "put exactly on the stop";
  EXPECT_EQ(omega(m.y, kMi), 0.0) << "inelastic stop";
  // The other leaflets are untouched.
  EXPECT_EQ(m.modes[kAo], LeafletState::free);
  EXPECT_EQ(theta(m.y, kAo), 0.7);
  EXPECT_EQ(omega(m.y, kAo), 2.5);
  EXPECT_FALSE(t.closed[kAo]);
  // dP = 0 exactly: a0 = 0, still held (a0 <= 0).
  MitralImpact z(0.0);
  z.impact();
  EXPECT_EQ(z.modes[kMi], LeafletState::at_min);
}

TEST(LeafletStops, AGrazingImpactIsFreedAtOnce) {
  // dP_mi = +2 mmHg: a0 = +10958 at rest, the net force opens it: theta and omega are still
  // reset (the impact happened, a closure for the recorder) but the leaflet is free, and its
  // lo function is then the tolerance, +1e-4, not 0 (no new root at the same instant). The
  // threshold is a0 = 0: dP = +1e-6 mmHg (a0 = 5.5e-3) also grazes.
  for (const double dP : {2.0, 1e-6}) {
    MitralImpact m(dP);
    const LeafletTransitions t = m.impact();
    EXPECT_TRUE(t.any) << dP;
    EXPECT_TRUE(t.closed[kMi]) << dP;
    EXPECT_EQ(m.modes[kMi], LeafletState::free) << dP;
    EXPECT_EQ(theta(m.y, kMi), kThetaMin);
    EXPECT_EQ(omega(m.y, kMi), 0.0);
    std::array<double, LeafletStops::kEventCount> g{};
    LeafletStops::event_functions(af_circulation(), m.modes, m.y.data(), m.d, kTol, g.data());
    EXPECT_NEAR(g[2 * kMi], kTol, 1e-17);
  }
}

TEST(LeafletStops, AnImpactAtTheOpenStopIsNotAClosure) {
  // Aortic leaflet 1.5 tolerances past theta_max opening at 5 rad/s, hi falls through 0.
  // dP_ao = +10: a0 = +10934, held open (at_max); dP_ao = -10: a0 = -14808, freed.
  for (const double dP : {10.0, -10.0}) {
    LeafletModes modes = {LeafletState::at_min, LeafletState::free, LeafletState::at_min,
                          LeafletState::at_min};
    State y{};
    theta(y, kAo) = kThetaMax + 1.5 * kTol;
    omega(y, kAo) = 5.0;
    AlgebraicQuantities d;
    d.dP[kAo] = dP;
    Directions r{};
    hi(r, kAo) = -1;
    const LeafletTransitions t =
        LeafletStops::apply(af_circulation(), modes, r.data(), y.data(), d);
    EXPECT_TRUE(t.any);
    EXPECT_FALSE(t.closed[kAo]);
    EXPECT_EQ(theta(y, kAo), kThetaMax);
    EXPECT_EQ(omega(y, kAo), 0.0);
    EXPECT_EQ(modes[kAo], dP > 0 ? LeafletState::at_max : LeafletState::free) << dP;
    EXPECT_EQ(modes[kMi], LeafletState::at_min);
  }
}

TEST(LeafletStops, AForceAwayFromTheStopReleasesTheLeafletWhereItIs) {
  // at_min: lo = a0 rising through 0 frees it; at_max: hi = -a0 rising (a0 turning closing)
  // frees it. theta and omega are not touched (it leaves the stop from rest).
  LeafletModes modes = {LeafletState::at_min, LeafletState::at_max, LeafletState::at_min,
                        LeafletState::at_max};
  State y{};
  theta(y, kMi) = kThetaMin;
  theta(y, kAo) = kThetaMax;
  theta(y, kTi) = kThetaMin;
  theta(y, kPo) = kThetaMax;
  const State before = y;
  AlgebraicQuantities d;
  Directions r{};
  lo(r, kMi) = +1;
  hi(r, kAo) = +1;
  // Crossings that do not release: an at_min leaflet's lo falling (more pressed), an at_max
  // leaflet's inactive lo.
  lo(r, kTi) = -1;
  lo(r, kPo) = +1;
  const LeafletTransitions t = LeafletStops::apply(af_circulation(), modes, r.data(), y.data(), d);
  EXPECT_TRUE(t.any);
  EXPECT_EQ(modes[kMi], LeafletState::free);
  EXPECT_EQ(modes[kAo], LeafletState::free);
  EXPECT_EQ(modes[kTi], LeafletState::at_min);
  EXPECT_EQ(modes[kPo], LeafletState::at_max);
  for (std::size_t i = 0; i < kStateCount; ++i) EXPECT_EQ(y[i], before[i]) << i;
  for (const bool c : t.closed) EXPECT_FALSE(c);
  // No crossing of a switching function: nothing changes, no restart.
  LeafletModes held = {LeafletState::at_min, LeafletState::at_max, LeafletState::free,
                       LeafletState::free};
  Directions none{};
  hi(none, kMi) = +1;  // inactive for at_min
  lo(none, kTi) = +1;  // a free leaflet coming back inside from past theta_min
  EXPECT_FALSE(LeafletStops::apply(af_circulation(), held, none.data(), y.data(), d).any);
  EXPECT_EQ(held[kMi], LeafletState::at_min);
  EXPECT_EQ(held[kTi], LeafletState::free);
}

TEST(LeafletStops, AReleasedLeafletThatComesBackImpactsAgain) {
  // Held shut (dP -2), released (a0 rises through 0), moves to theta_min + 0.02 opening at
  // 3 rad/s (lo = 0.0201), swings back to 2 tolerances past the stop at -6 rad/s (lo = -1e-4),
  // impacts again: on the stop, omega 0, held, a second closure.
  LeafletModes modes = LeafletStops::initial_modes(af_circulation());
  State y{};
  for (std::size_t k = 0; k < kValveCount; ++k) theta(y, k) = kThetaMin;
  AlgebraicQuantities d;
  Directions r{};
  lo(r, kMi) = +1;
  ASSERT_TRUE(LeafletStops::apply(af_circulation(), modes, r.data(), y.data(), d).any);
  ASSERT_EQ(modes[kMi], LeafletState::free);

  std::array<double, LeafletStops::kEventCount> g{};
  theta(y, kMi) = kThetaMin + 0.02;
  omega(y, kMi) = 3.0;
  LeafletStops::event_functions(af_circulation(), modes, y.data(), d, kTol, g.data());
  EXPECT_NEAR(g[2 * kMi], 0.0201, 1e-15);
  theta(y, kMi) = kThetaMin - 2.0 * kTol;
  omega(y, kMi) = -6.0;
  LeafletStops::event_functions(af_circulation(), modes, y.data(), d, kTol, g.data());
  EXPECT_NEAR(g[2 * kMi], -kTol, 1e-15);

  d.dP[kMi] = -2.0;
  r = {};
  lo(r, kMi) = -1;
  const LeafletTransitions t = LeafletStops::apply(af_circulation(), modes, r.data(), y.data(), d);
  EXPECT_TRUE(t.any);
  EXPECT_TRUE(t.closed[kMi]);
  EXPECT_EQ(modes[kMi], LeafletState::at_min);
  EXPECT_EQ(theta(y, kMi), kThetaMin);
  EXPECT_EQ(omega(y, kMi), 0.0);
}

TEST(LeafletStops, ReleasePushedFreesOnlyHeldShutLeafletsWithAnOpeningForce) {
  // accel (a0) = +5, -5, 0, +1e-9: mitral and pulmonary freed; aortic (pressed) and tricuspid
  // (a0 = 0, not > 0) stay at theta_min. An at_max leaflet is not touched.
  LeafletModes modes = LeafletStops::initial_modes(af_circulation());
  AlgebraicQuantities d;
  d.accel = {5.0, -5.0, 0.0, 1e-9};
  LeafletStops::release_pushed(af_circulation(), modes, d);
  EXPECT_EQ(modes[kMi], LeafletState::free);
  EXPECT_EQ(modes[kAo], LeafletState::at_min);
  EXPECT_EQ(modes[kTi], LeafletState::at_min);
  EXPECT_EQ(modes[kPo], LeafletState::free);
  LeafletModes open = {LeafletState::at_max, LeafletState::at_max, LeafletState::at_max,
                       LeafletState::at_max};
  LeafletStops::release_pushed(af_circulation(), open, d);
  for (const LeafletState s : open) EXPECT_EQ(s, LeafletState::at_max);
}

TEST(LeafletStops, IdealValvesHaveNothingToSwitch) {
  const Circulation c(load({"valves.model = \"ideal\"", "simulation.closure = \"flow\""}));
  LeafletModes modes = LeafletStops::initial_modes(c);
  for (const LeafletState s : modes) EXPECT_EQ(s, LeafletState::free);
  State y{};
  for (std::size_t k = 0; k < kValveCount; ++k) theta(y, k) = -1.0;  // far past any "stop"
  AlgebraicQuantities d;
  std::array<double, LeafletStops::kEventCount> g{};
  LeafletStops::event_functions(c, modes, y.data(), d, kTol, g.data());
  for (const double v : g) EXPECT_EQ(v, 1.0);
  Directions r;
  r.fill(-1);
  const State before = y;
  const LeafletTransitions t = LeafletStops::apply(c, modes, r.data(), y.data(), d);
  EXPECT_FALSE(t.any);
  for (const bool closed : t.closed) EXPECT_FALSE(closed);
  for (std::size_t i = 0; i < kStateCount; ++i) EXPECT_EQ(y[i], before[i]);
}

}  // namespace
}  // namespace afsim
