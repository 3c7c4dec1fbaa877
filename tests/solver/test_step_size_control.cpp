// The step-size controllers, the proposal bounds and the first-step estimate shared by the
// one-step methods (solver/step_size_control.hpp, solver/initial_step.hpp), on values worked
// out by hand from the formulas in those headers (rodas.f's and dopri5.f's constants).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "afsim/solver/initial_step.hpp"
#include "afsim/solver/step_size_control.hpp"

namespace afsim {
namespace {

// Rodas4: embedded order 3, exponent 1/4.
using Rodas4Controller = PredictiveController<3>;

TEST(PredictiveController, FirstAcceptedStepUsesTheErrorAlone) {
  Rodas4Controller c;
  // err = 1: fac = 1 / 0.9, h_new = 0.9 h.
  EXPECT_DOUBLE_EQ(c.accepted(1.0, 2.0), 1.8);
}

TEST(PredictiveController, GrowthAndShrinkAreBoundedAsInRodas) {
  Rodas4Controller c;
  EXPECT_DOUBLE_EQ(c.accepted(1e-16, 1.0), 6.0);      // at most 6 h
  EXPECT_DOUBLE_EQ(c.rejected(1e8, true, 1.0), 0.2);  // at least h / 5
  EXPECT_DOUBLE_EQ(c.rejected(std::numeric_limits<double>::quiet_NaN(), false, 1.0), 0.2);
  // err = 16: fac = 16^(1/4) / 0.9 = 2 / 0.9.
  EXPECT_DOUBLE_EQ(c.rejected(16.0, true, 1.0), 0.45);
}

TEST(PredictiveController, GustafssonTermActsAfterAnAcceptedStepAndResetForgetsIt) {
  Rodas4Controller c;
  c.accepted(0.1, 1.0);  // h_acc = 1, err_acc = 0.1
  // err rises to 0.9: fac = 0.9^(1/4) / 0.9 = 1.0822; Gustafsson's
  // fac_g = (1 / 1) (0.81 / 0.1)^(1/4) / 0.9 = 1.6870 / 0.9 = 1.8745 is larger and wins.
  const double h_new = c.accepted(0.9, 1.0);
  EXPECT_NEAR(h_new, 0.9 / std::pow(8.1, 0.25), 1e-15);
  EXPECT_NEAR(h_new, 0.53348, 1e-5);
  c.reset();
  EXPECT_NEAR(c.accepted(0.9, 1.0), 0.9 / std::pow(0.9, 0.25), 1e-15);  // no history
  // err_acc is at least 0.01: after err = 1e-6, (err^2 / 0.01) and not (err^2 / 1e-6).
  Rodas4Controller d;
  d.accepted(1e-6, 1.0);
  const double fac = std::pow(0.25, 0.25) / 0.9;                          // 0.7857
  const double fac_g = 1.0 * std::pow(0.0625 / 0.01, 0.25) / 0.9;         // 1.7568
  EXPECT_NEAR(d.accepted(0.25, 1.0), 1.0 / std::max(fac, fac_g), 1e-15);  // = 0.5692
}

TEST(PiController, AcceptedStepCarriesTheLundTerm) {
  PiController<5> c;  // err_old = 1e-4 at the start
  // err = 1: fac = 1 / (1e-4)^0.04 / 0.9 = 1.44544 / 0.9 = 1.60605, h_new = 0.62265 h.
  EXPECT_NEAR(c.accepted(1.0, 1.0), 0.9 * std::pow(1e-4, 0.04), 1e-15);
  EXPECT_NEAR(c.accepted(1.0, 1.0), 0.9, 1e-15);  // err_old is now 1
  c.reset();
  EXPECT_NEAR(c.accepted(1.0, 1.0), 0.62265, 1e-5);
}

TEST(PiController, BoundsAndRejection) {
  PiController<5> c;
  EXPECT_DOUBLE_EQ(c.accepted(1e-30, 1.0), 10.0);  // at most 10 h
  // A rejection has no PI term: h / min(5, err^0.17 / 0.9); err = 4: 1.40640.
  EXPECT_NEAR(c.rejected(4.0, true, 1.0), 0.9 / std::pow(4.0, 0.17), 1e-15);
  EXPECT_DOUBLE_EQ(c.rejected(1e30, true, 1.0), 0.2);  // at least h / 5
  EXPECT_DOUBLE_EQ(c.rejected(0.0, false, 1.0), 0.2);  // not finite: 0.2 h
}

TEST(BoundedProposal, LandingDoesNotShrinkTheProposal) {
  // Asked 1.0, shortened to 0.3 to land on t_limit; its error allows 0.5 >= 0.3: keep 1.0.
  EXPECT_EQ(bounded_proposal(0.5, 0.3, 1.0, true, false, 0.0), 1.0);
  // Its error asks for less than it took: the controller's 0.2 stands.
  EXPECT_EQ(bounded_proposal(0.2, 0.3, 1.0, true, false, 0.0), 0.2);
  // Not a landing: the controller's proposal.
  EXPECT_EQ(bounded_proposal(0.5, 0.3, 1.0, false, false, 0.0), 0.5);
  // A landing stretched beyond the step asked (h_taken > h_asked): the proposal stands.
  EXPECT_EQ(bounded_proposal(2.0, 1.005, 1.0, true, false, 0.0), 2.0);
}

TEST(BoundedProposal, NoGrowthAfterARejectionAndHmax) {
  EXPECT_EQ(bounded_proposal(3.0, 1.0, 1.0, false, true, 0.0), 1.0);
  EXPECT_EQ(bounded_proposal(0.7, 1.0, 1.0, false, true, 0.0), 0.7);
  EXPECT_EQ(bounded_proposal(3.0, 1.0, 1.0, false, false, 2.5), 2.5);
  EXPECT_EQ(bounded_proposal(3.0, 1.0, 1.0, false, false, 0.0), 3.0);  // 0: no limit
}

struct Decay {  // y' = -y
  int evaluations = 0;
  void rhs(double, const double* y, double* f) {
    ++evaluations;
    f[0] = -y[0];
  }
};

struct Still {  // y' = 0
  void rhs(double, const double*, double* f) { f[0] = 0.0; }
};

TEST(InitialStepEstimate, HandComputedOnExponentialDecay) {
  // y0 = 1, f0 = -1, atol = 1, rtol = 0 (sk = 1): h0 = 0.01 |y0| / |f0| = 0.01; the Euler
  // state 0.99 gives f1 = -0.99, d2 = |f1 - f0| / h0 = 1, max(d2, |f0|) = 1, so
  // h1 = 0.01^(1/order) and h = min(100 h0 = 1, h1, h_bound).
  const std::array<double, 1> y0{1.0}, f0{-1.0}, atol{1.0};
  std::array<double, 1> y_trial{}, f_trial{};
  Decay sys;
  EXPECT_NEAR(initial_step_estimate<1>(sys, 0.0, y0, f0, 0.0, atol, 5, 10.0, y_trial, f_trial),
              std::pow(0.01, 0.2), 1e-15);  // 0.398107
  EXPECT_EQ(sys.evaluations, 1);
  EXPECT_DOUBLE_EQ(y_trial[0], 0.99);
  EXPECT_NEAR(initial_step_estimate<1>(sys, 0.0, y0, f0, 0.0, atol, 4, 10.0, y_trial, f_trial),
              0.1 * std::sqrt(10.0), 1e-15);  // 0.01^(1/4) = 0.316228
  EXPECT_EQ(initial_step_estimate<1>(sys, 0.0, y0, f0, 0.0, atol, 5, 0.2, y_trial, f_trial), 0.2);
}

TEST(InitialStepEstimate, StillSystemTakesTheSmallestGuess) {
  // f = 0: h0 = 1e-6 and max(d2, |f0|) = 0, so h1 = max(1e-6, 1e-3 h0) = 1e-6.
  const std::array<double, 1> y0{1.0}, f0{0.0}, atol{1e-3};
  std::array<double, 1> y_trial{}, f_trial{};
  Still sys;
  EXPECT_EQ(initial_step_estimate<1>(sys, 0.0, y0, f0, 1e-3, atol, 4, 1.0, y_trial, f_trial), 1e-6);
}

}  // namespace
}  // namespace afsim
