// OneStepStepper (solver/one_step_stepper.hpp): events located on the dense output to the stated
// 1e-10 s, integrals of the integrands, output at t_out, restarts; and, through the simulation,
// that every method agrees with CVODES at tight tolerances and that a one-step solver failure
// still reports beat, time and state.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <string>

#include "afsim/analysis/index_catalog.hpp"
#include "afsim/input/config_loader.hpp"
#include "afsim/simulation/run.hpp"
#include "afsim/solver/one_step_stepper.hpp"
#include "afsim/solver/rosenbrock_method.hpp"

namespace afsim {
namespace {

/// A ball thrown up from h0 under gravity: h' = v, v' = -g. Events: h (ground) and v (apex).
/// Integrand: h (int h dt = h0 t + v0 t^2 / 2 - g t^3 / 6).
class Ballistic final : public StepperProblem {
 public:
  static constexpr double g = 9.81, h0 = 10.0, v0 = 5.0;
  std::size_t state_count() const override { return 2; }
  std::size_t event_count() const override { return 2; }
  std::size_t integrand_count() const override { return 1; }
  void rhs(double, const double* y, double* dy) override {
    dy[0] = y[1];
    dy[1] = -g;
  }
  void jacobian(double, const double*, double* J) override {
    J[0] = 0, J[1] = 1, J[2] = 0, J[3] = 0;
  }
  void time_derivative(double, const double*, double* ft) override { ft[0] = ft[1] = 0; }
  void events(double, const double* y, double* e) override {
    e[0] = y[0];
    e[1] = y[1];
  }
  void integrands(double, const double* y, double* q) override { q[0] = y[0]; }

  static double apex_s() { return v0 / g; }
  static double ground_s() { return (v0 + std::sqrt(v0 * v0 + 2 * g * h0)) / g; }
  static double integral_h(double t) { return h0 * t + v0 * t * t / 2 - g * t * t * t / 6; }
};

using BallStepper = OneStepStepper<RosenbrockMethod<2>, Ballistic, 2, 2, 1>;

StepperSettings ball_settings() {
  StepperSettings s;
  s.rtol = 1e-6;
  s.atol = {1e-6, 1e-6};
  return s;
}

TEST(OneStepStepper, LocatesEventsToTheStatedPrecisionAndIntegratesAlongTheWay) {
  Ballistic ball;
  const std::array<double, 2> y0 = {Ballistic::h0, Ballistic::v0};
  BallStepper st(ball, ball_settings(), 0.0, y0.data(), "rodas4");
  st.set_stop_time(10.0);
  double integral = 0;
  // Apex: v falls through 0; the stepper reports the instant past the crossing.
  ASSERT_EQ(st.advance(10.0, 1000), AdvanceResult::root);
  EXPECT_EQ(st.root_directions()[1], -1);
  EXPECT_EQ(st.root_directions()[0], 0);
  // The solution is a quadratic, which Rodas4 and its dense output reproduce exactly, so the
  // error is the locator's: within its 1e-10 s (plus round-off).
  EXPECT_NEAR(st.t(), Ballistic::apex_s(), 1.1e-10);
  EXPECT_GE(st.t(), Ballistic::apex_s() - 1e-15);
  // No reset: the rest of the step stays in use and the next root is found after this one.
  ASSERT_EQ(st.advance(10.0, 1000), AdvanceResult::root);
  EXPECT_EQ(st.root_directions()[0], -1);
  EXPECT_NEAR(st.t(), Ballistic::ground_s(), 1.1e-10);
  EXPECT_NEAR(st.y()[0], 0.0, 1e-9);
  double q = 0;
  st.take_integrals(&q);
  integral += q;
  // Gauss-Legendre (3 points) is exact for the cubic int h dt.
  EXPECT_NEAR(integral, Ballistic::integral_h(st.t()), 1e-9);
  st.take_integrals(&q);
  EXPECT_EQ(q, 0.0);  // taken: restarted at 0
}

TEST(OneStepStepper, OutputTimesAreInterpolatedAndTheStopTimeIsNotPassed) {
  Ballistic ball;
  const std::array<double, 2> y0 = {Ballistic::h0, Ballistic::v0};
  BallStepper st(ball, ball_settings(), 0.0, y0.data(), "rodas4");
  st.set_stop_time(0.3);
  // Outputs at 0.1 and 0.2 s (before the apex): exact values of the quadratic.
  for (double t_out : {0.1, 0.2}) {
    ASSERT_EQ(st.advance(t_out, 1000), AdvanceResult::reached);
    EXPECT_DOUBLE_EQ(st.t(), t_out);
    EXPECT_NEAR(st.y()[0], Ballistic::h0 + Ballistic::v0 * t_out - Ballistic::g * t_out * t_out / 2,
                1e-12);
  }
  ASSERT_EQ(st.advance(1.0, 1000), AdvanceResult::reached);  // stops at the stop time
  EXPECT_DOUBLE_EQ(st.t(), 0.3);
}

TEST(OneStepStepper, ResetRestartsFromTheNewStateAndCountsIt) {
  Ballistic ball;
  const std::array<double, 2> y0 = {Ballistic::h0, Ballistic::v0};
  BallStepper st(ball, ball_settings(), 0.0, y0.data(), "rodas4");
  st.set_stop_time(10.0);
  ASSERT_EQ(st.advance(10.0, 1000), AdvanceResult::root);  // apex
  // An impact-like jump: the ball is thrown up again from where it is, at v0.
  const std::array<double, 2> y1 = {st.y()[0], Ballistic::v0};
  const double t1 = st.t();
  st.reset(t1, y1.data());
  EXPECT_EQ(st.statistics().reinitialisations, 1);
  ASSERT_EQ(st.advance(10.0, 1000), AdvanceResult::root);  // the second apex
  EXPECT_EQ(st.root_directions()[1], -1);
  EXPECT_NEAR(st.t() - t1, Ballistic::apex_s(), 1.1e-10);
}

TEST(OneStepStepper, StepLimitIsReported) {
  Ballistic ball;
  const std::array<double, 2> y0 = {Ballistic::h0, Ballistic::v0};
  StepperSettings s = ball_settings();
  s.max_step_s = 1e-3;  // 1000 steps to the ground at least
  BallStepper st(ball, s, 0.0, y0.data(), "rodas4");
  st.set_stop_time(10.0);
  EXPECT_EQ(st.advance(0.4, 10), AdvanceResult::step_limit);
  EXPECT_NE(st.failure_detail().find("10 steps"), std::string::npos) << st.failure_detail();
}

Parameters af75(const std::string& method, double rtol, double atol) {
  char tol[2][64];
  std::snprintf(tol[0], sizeof tol[0], "solver.rtol = %.17g", rtol);
  std::snprintf(tol[1], sizeof tol[1], "solver.atol = %.17g", atol);
  ConfigRequest req;
  req.preset = "anselmino2015-af";
  req.overrides = {"rhythm.hr_bpm = 75.0",
                   "simulation.transient_beats = 5",
                   "simulation.beats = 10",
                   "solver.method = \"" + method + "\"",
                   tol[0],
                   tol[1]};
  return load_parameters(req);
}

TEST(OneStepMethods, AgreeWithCvodesAtTightTolerances) {
  // Every method at rtol = atol = 1e-8 (x state scales) against CVODES at the same: the 29 mean
  // indexes over 10 AF beats. Measured worst relative difference (2026-12-16): rodas4 2.4e-6
  // (SW), rodas5p 7.4e-7 (TTI_min), dopri5 1.6e-6 (SW); the bound is 100x below the 0.1 %
  // accuracy goal at the default tolerances.
  const RunSummary ref = run_simulation(af75("cvodes", 1e-8, 1e-8));
  for (const char* m : {"rodas4", "rodas5p", "dopri5"}) {
    const RunSummary s = run_simulation(af75(m, 1e-8, 1e-8));
    double worst = 0;
    std::string where;
    for (std::size_t i = 0; i < kIndexCount; ++i) {
      const double e =
          std::fabs(s.indexes[i].mean - ref.indexes[i].mean) / std::fabs(ref.indexes[i].mean);
      if (e > worst) worst = e, where = std::string(index_catalog()[i].key);
    }
    std::printf("  %s vs cvodes at 1e-8: worst mean %.2e (%s), %lld steps\n", m, worst,
                where.c_str(), static_cast<long long>(s.solver.steps));
    EXPECT_LT(worst, 1e-5) << m << ": " << where;
  }
}

TEST(OneStepMethods, SolverFailureReportsBeatTimeAndState) {
  ConfigRequest req;
  req.preset = "anselmino2015-af";
  req.overrides = {"simulation.transient_beats = 0", "simulation.beats = 2",
                   "solver.max_steps_per_beat = 100", "solver.rtol = 1e-9", "solver.atol = 1e-9"};
  const Parameters p = load_parameters(req);
  ASSERT_EQ(p.solver.method, SolverMethod::rodas4);
  try {
    run_simulation(p);
    FAIL() << "expected a SolverError";
  } catch (const SolverError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("more than solver.max_steps_per_beat = 100"), std::string::npos) << what;
    EXPECT_NE(what.find("at simulated beat 1 (transient beats included), t = "), std::string::npos)
        << what;
    EXPECT_NE(what.find("100 steps since the beat's onset at t = 0 s"), std::string::npos) << what;
    EXPECT_NE(what.find("Rodas4"), std::string::npos) << what;
    EXPECT_NE(what.find("state: V_la_ml="), std::string::npos) << what;
    EXPECT_NE(what.find("omega_po_radps="), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace afsim
