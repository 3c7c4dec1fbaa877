// illinois_root and RootSearch<M> against functions with known roots (sin, polynomials with
// close roots, a steep tanh), the earliest of several sign changes, simultaneous roots with
// their directions, exact zeros at the ends, the iteration count of Illinois, and a crossing
// time of an ODE solution located on the dense output of the Dormand-Prince stepper.
// Measured values are recorded as test properties and printed when AFSIM_PRINT_MEASUREMENTS is
// set; each bound states the measurement it comes from.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <string>
#include <vector>

#include "afsim/solver/explicit_rk_method.hpp"
#include "afsim/solver/root_locator.hpp"
#include "support/measurements.hpp"

namespace afsim {
namespace {

constexpr double kTol = 1e-10;  // the project's stated event precision
constexpr double kPi = std::numbers::pi;

using testing_support::below_step_cap;
using testing_support::measured;

/// Locates the root of g on [a, b] and checks it against the exact root: the returned time is
/// past the crossing and within the tolerance of it. Returns the evaluation count.
template <class G>
int expect_root(G g, double a, double b, double exact, const std::string& what) {
  int iterations = -1;
  const double t = illinois_root(g, a, g(a), b, g(b), kTol, 100, &iterations);
  EXPECT_GE(t, exact - 1e-15) << what;  // past (or at) the crossing
  EXPECT_LE(t - exact, kTol) << what;
  EXPECT_TRUE(g(t) == 0 || (g(t) > 0) == (g(b) > 0)) << what;
  measured("iterations_" + what, iterations);
  return iterations;
}

TEST(IllinoisRoot, FindsRootsOfKnownFunctions) {
  const auto sine = [](double t) { return std::sin(t); };
  // Sine on brackets from 1e-1 to 1e-6 s wide, both directions.
  expect_root(sine, 3.1, 3.2, kPi, "sin_0.1");
  expect_root([](double t) { return -std::sin(t); }, 3.1, 3.2, kPi, "minus_sin_0.1");
  expect_root(sine, kPi - 3e-7, kPi + 7e-7, kPi, "sin_1e-6");
  // Polynomial with two close roots 1 and 1 + 1e-6; the bracket holds only the first.
  const auto close = [](double t) { return (t - 1.0) * (t - 1.0 - 1e-6) * (t + 2.0); };
  expect_root(close, 0.9, 1.0 + 0.5e-6, 1.0, "close_roots_first");
  expect_root(close, 1.0 + 0.5e-6, 1.05, 1.0 + 1e-6, "close_roots_second");
  // Triple root: g is flat at the root, regula falsi's hard case.
  expect_root([](double t) { return std::pow(t - 0.3, 3); }, 0.25, 0.4, 0.3, "triple_root");
  // Steep tanh: g goes from -1 to 1 within ~1e-4 of t = 0.05123.
  expect_root([](double t) { return std::tanh(1e4 * (t - 0.05123)); }, 0.0, 0.1, 0.05123,
              "steep_tanh");
}

TEST(IllinoisRoot, TakesFewIterationsOnASmoothFunction) {
  // Measured: 4 evaluations of g for sin on [3.1, 3.2] to 1e-10 (bisection would need 30).
  const int n = expect_root([](double t) { return std::sin(t); }, 3.1, 3.2, kPi, "smooth");
  EXPECT_LE(n, 5);
  // Smooth but strongly curved (exp) on a wide bracket: measured 13.
  const int m =
      expect_root([](double t) { return std::exp(t) - 10.0; }, 0.0, 5.0, std::log(10.0), "exp");
  EXPECT_LE(m, 14);
  // Where the function is flat at the root Illinois is only linear: measured 61 for the triple
  // root, 23 and 21 for the close pair, 14 for the steep tanh (FindsRootsOfKnownFunctions).
}

TEST(IllinoisRoot, HandlesExactZerosAndMissingBrackets) {
  const auto lin = [](double t) { return t - 0.25; };
  int it = -1;
  EXPECT_EQ(illinois_root(lin, 0.25, 0.0, 1.0, 0.75, kTol, 100, &it), 0.25);
  EXPECT_EQ(it, 0);
  EXPECT_EQ(illinois_root(lin, 0.0, -0.25, 0.25, 0.0, kTol, 100, &it), 0.25);
  EXPECT_EQ(it, 0);
  // The first secant point of a linear function is its root, evaluated as an exact 0.
  EXPECT_EQ(illinois_root(lin, 0.0, -0.25, 1.0, 0.75, kTol, 100, &it), 0.25);
  EXPECT_EQ(it, 1);
  EXPECT_TRUE(std::isnan(illinois_root(lin, 0.5, 0.25, 1.0, 0.75, kTol, 100)));
}

TEST(IllinoisRoot, RespectsTheIterationLimitAndTheDoubleSpacing) {
  int it = -1;
  const auto sine = [](double t) { return std::sin(t); };
  const double t = illinois_root(sine, 3.0, std::sin(3.0), 3.3, std::sin(3.3), kTol, 2, &it);
  EXPECT_EQ(it, 2);
  EXPECT_GT(t, kPi);  // still past the crossing, on a wider bracket
  // Near t = 1e6 s the doubles are 1.2e-10 apart: the tolerance becomes 4 eps t = 8.9e-10 and
  // the search still ends.
  const double r = 1e6 + 0.123456789;
  const auto far = [r](double x) { return std::sin(x - r); };
  const double tf =
      illinois_root(far, r - 0.01, far(r - 0.01), r + 0.02, far(r + 0.02), kTol, 100, &it);
  EXPECT_LE(std::fabs(tf - r), 4 * std::numeric_limits<double>::epsilon() * 1e6);
  EXPECT_LT(it, 100);
}

// ---- several functions ----

template <std::size_t M, class F>
typename RootSearch<M>::Result search(F f, double t0, double t1) {
  RootSearch<M> rs;
  rs.t_tol_s = kTol;
  std::array<double, M> g0{}, g1{};
  f(t0, g0);
  f(t1, g1);
  return rs.find(t0, g0, t1, g1, f);
}

TEST(RootSearch, NoSignChangeNoRoot) {
  const auto r = search<2>(
      [](double t, std::array<double, 2>& g) {
        g[0] = t + 1.0;
        g[1] = -1.0 - t * t;
      },
      0.0, 1.0);
  EXPECT_FALSE(r.found);
  EXPECT_EQ(r.t_root_s, 1.0);
  EXPECT_EQ(r.direction, (std::array<int, 2>{0, 0}));
  EXPECT_EQ(r.evaluations, 0);
}

TEST(RootSearch, FindsTheEarliestOfSeveral) {
  // g0 crosses at 0.7 (decreasing), g1 at 0.3 (increasing), g2 never. g0's secant estimate on
  // the whole step is 0.23, g1's 0.48, so g0 is located first and g1 is found on re-testing the
  // window below 0.7.
  std::vector<double> evaluated;
  const auto f = [&evaluated](double t, std::array<double, 3>& g) {
    evaluated.push_back(t);
    g[0] = (0.7 - t) * (1.0 + 20.0 * (t - 0.2) * (t - 0.2));
    g[1] = std::tanh(5.0 * (t - 0.3));
    g[2] = 2.0 + t;
  };
  std::array<double, 3> g0{}, g1{};
  f(0.0, g0);
  f(1.0, g1);
  ASSERT_GT(g0[0], 0);
  ASSERT_LT(g1[0], 0);
  const auto r = search<3>(f, 0.0, 1.0);
  ASSERT_TRUE(r.found);
  EXPECT_GE(r.t_root_s, 0.3);
  EXPECT_LE(r.t_root_s - 0.3, kTol);
  EXPECT_EQ(r.direction, (std::array<int, 3>{0, +1, 0}));
  EXPECT_LE(r.t_root_s - r.t_before_s, kTol);
  EXPECT_TRUE(r.converged);
  EXPECT_TRUE(std::any_of(evaluated.begin(), evaluated.end(), [](double t) {
    return std::fabs(t - 0.7) < 1e-6;
  })) << "g0 was expected to be located first";
  measured("earliest_of_three_evaluations", r.evaluations);
}

TEST(RootSearch, SecondComponentCrossingBeforeTheFirstCandidate) {
  // g0 = (t - 0.9) e^(5t): secant estimate on [0, 1] 0.057 (the earliest), root 0.9.
  // g1 = (0.4 - t) e^(-5t): secant estimate 0.99, root 0.4. Trusting the estimates would report
  // 0.9; the locator finds 0.9 first, sees g1 already past its root there and locates it.
  std::vector<double> evaluated;
  const auto f = [&evaluated](double t, std::array<double, 2>& g) {
    evaluated.push_back(t);
    g[0] = (t - 0.9) * std::exp(5.0 * t);
    g[1] = (0.4 - t) * std::exp(-5.0 * t);
  };
  const auto r = search<2>(f, 0.0, 1.0);
  ASSERT_TRUE(r.found);
  EXPECT_GE(r.t_root_s, 0.4);
  EXPECT_LE(r.t_root_s - 0.4, kTol);
  EXPECT_EQ(r.direction, (std::array<int, 2>{0, -1}));
  const bool located_g0 = std::any_of(evaluated.begin(), evaluated.end(),
                                      [](double t) { return std::fabs(t - 0.9) < 1e-6; });
  EXPECT_TRUE(located_g0) << "the test no longer exercises the re-test of the shrunken window";
  measured("second_before_first_evaluations", r.evaluations);
}

TEST(RootSearch, ReportsSimultaneousRootsWithTheirDirections) {
  // Roots at 0.5 (up), 0.5 + 1e-12 (down: well within the tolerance of the first), 0.5 + 1e-9
  // (up: outside it), and 0.8.
  const auto f = [](double t, std::array<double, 4>& g) {
    g[0] = std::sin(3.0 * (t - 0.5));
    g[1] = -(t - (0.5 + 1e-12)) * (1.0 + t);
    g[2] = std::sin(t - (0.5 + 1e-9));
    g[3] = t - 0.8;
  };
  const auto r = search<4>(f, 0.0, 1.0);
  ASSERT_TRUE(r.found);
  EXPECT_GE(r.t_root_s, 0.5 + 1e-12);
  EXPECT_LE(r.t_root_s - 0.5, kTol);
  EXPECT_LE(r.t_root_s - r.t_before_s, kTol);
  EXPECT_EQ(r.direction, (std::array<int, 4>{+1, -1, 0, 0}));
  measured("simultaneous_t_root_minus_0.5", r.t_root_s - 0.5);
  // A linear component: its first secant point is the root itself, an exact zero (degenerate
  // bracket); the other component with the same root crosses there too.
  const auto exact = search<2>(
      [](double t, std::array<double, 2>& g) {
        g[0] = t - 0.5;
        g[1] = std::sin(0.5 - t);
      },
      0.0, 1.0);
  ASSERT_TRUE(exact.found);
  EXPECT_EQ(exact.t_root_s, 0.5);
  EXPECT_EQ(exact.t_before_s, 0.5);
  EXPECT_EQ(exact.direction, (std::array<int, 2>{+1, -1}));
  // Identical roots are always reported together.
  const auto same = search<2>(
      [](double t, std::array<double, 2>& g) {
        g[0] = std::sin(t - 0.25);
        g[1] = -3.0 * std::sin(t - 0.25);
      },
      0.0, 1.0);
  ASSERT_TRUE(same.found);
  EXPECT_NEAR(same.t_root_s, 0.25, kTol);
  EXPECT_EQ(same.direction, (std::array<int, 2>{+1, -1}));
}

TEST(RootSearch, ExactZerosAtTheEnds) {
  // g0(t0) == 0: not a root at t0. It leaves zero upwards and crosses down at 0.6 -> found.
  // g1(t0) == 0 and it only grows: no root in the step.
  // g2(t1) == 0: a root at t1 exactly.
  const auto f = [](double t, std::array<double, 3>& g) {
    g[0] = t * (0.6 - t);
    g[1] = t * t;
    g[2] = 1.0 - t;
  };
  const auto r = search<3>(f, 0.0, 1.0);
  ASSERT_TRUE(r.found);
  EXPECT_GE(r.t_root_s, 0.6);
  EXPECT_LE(r.t_root_s - 0.6, kTol);
  EXPECT_EQ(r.direction, (std::array<int, 3>{-1, 0, 0}));

  // Only the zero at t1: reported at t1 itself, no search needed.
  const auto end = search<3>(
      [](double t, std::array<double, 3>& g) {
        g[0] = t * t;
        g[1] = 1.0 - t;
        g[2] = t - 1.0;
      },
      0.0, 1.0);
  ASSERT_TRUE(end.found);
  EXPECT_EQ(end.t_root_s, 1.0);
  EXPECT_EQ(end.direction, (std::array<int, 3>{0, -1, +1}));
  EXPECT_EQ(end.evaluations, 1);  // the sign of g0 just after t0
}

TEST(RootSearch, WorksOnShortSteps) {
  // A step of 1e-6 s with a root 1/3 of the way in.
  const double t0 = 2.0;
  const double h = 1e-6;
  const double root = t0 + h / 3.0;
  const auto r = search<1>(
      [root](double t, std::array<double, 1>& g) { g[0] = std::cos(1e3 * (t - root) + kPi / 2); },
      t0, t0 + h);
  ASSERT_TRUE(r.found);
  EXPECT_GE(r.t_root_s, root - 1e-15);
  EXPECT_LE(r.t_root_s - root, kTol);
  EXPECT_EQ(r.direction[0], -1);
}

TEST(RootSearch, MissesASignChangeThatComesBackWithinTheStep) {
  // The documented limit: g dips below zero on (0.4, 0.6) and is positive at both ends.
  const auto r =
      search<1>([](double t, std::array<double, 1>& g) { g[0] = (t - 0.4) * (t - 0.6); }, 0.0, 1.0);
  EXPECT_FALSE(r.found);
}

// ---- on the dense output of the Dormand-Prince stepper ----

// y0' = y1, y1' = -y0 with y(0) = (1, 0): y0 = cos t, zero at pi/2 (decreasing).
struct Oscillator {
  void rhs(double, const double* y, double* out) const {
    out[0] = y[1];
    out[1] = -y[0];
  }
};

struct CrossingRun {
  double t_event = 0;
  double interpolant_at_exact = 0;  ///< y0 of the dense output at pi/2, on the event's step
  int direction = 0;
};

CrossingRun locate_cosine_zero(const OneStepSettings<2>& s) {
  ExplicitRkMethod<2> st(s);
  Oscillator sys;
  const std::array<double, 2> y0 = {1.0, 0.0};
  st.reset(0.0, y0.data());
  RootSearch<1> rs;
  rs.t_tol_s = kTol;
  CrossingRun run;
  const auto g_of = [&](double t, std::array<double, 1>& g) {
    std::array<double, 2> y{};
    st.dense(t, y.data());
    g[0] = y[0];
  };
  while (below_step_cap(st) && st.t() < 3.0) {
    const double t0 = st.t();
    const std::array<double, 1> g0 = {st.y()[0]};
    if (st.step(sys, 3.0) != StepStatus::accepted) break;
    const std::array<double, 1> g1 = {st.y()[0]};
    const auto r = rs.find(t0, g0, st.t(), g1, g_of);
    if (r.found) {
      run.t_event = r.t_root_s;
      run.direction = r.direction[0];
      std::array<double, 1> g{};
      g_of(kPi / 2, g);
      run.interpolant_at_exact = g[0];
      return run;
    }
  }
  ADD_FAILURE() << "no crossing found";
  return run;
}

TEST(RootSearch, LocatesACrossingOnTheDormandPrinceDenseOutput) {
  // y0 = cos t crosses 0 downwards at pi/2. The event time error is the interpolant's own error
  // there (|dy0/dt| = 1), the locator adding at most its tolerance.
  struct Case {
    const char* name;
    double h_fixed;  // 0: adaptive
    double tol;
    double bound;  // measured error in the comment
  };
  const Case cases[] = {
      {"fixed_h0.1", 0.1, 0, 2.5e-9},       // measured 1.85e-9
      {"fixed_h0.05", 0.05, 0, 1e-9},       // measured 1.08e-10
      {"adaptive_tol1e-9", 0, 1e-9, 1e-9},  // measured 2.4e-10, step 0.062 at the crossing
  };
  for (const Case& c : cases) {
    OneStepSettings<2> s;
    if (c.h_fixed > 0) {
      s.rtol = 0;
      s.atol = {1e10, 1e10};  // every step accepted: fixed steps of h_max
      s.h_initial_s = c.h_fixed;
      s.h_max_s = c.h_fixed;
    } else {
      s.rtol = c.tol;
      s.atol = {c.tol, c.tol};
    }
    const CrossingRun run = locate_cosine_zero(s);
    const double error = run.t_event - kPi / 2;
    measured(std::string("dense_crossing_error_") + c.name, error);
    EXPECT_EQ(run.direction, -1) << c.name;
    EXPECT_LT(std::fabs(error), c.bound) << c.name;
    // The interpolant p = cos + e crosses at pi/2 + e(pi/2): the locator found that crossing.
    EXPECT_NEAR(error, run.interpolant_at_exact, kTol + 1e-12) << c.name;
  }
}

}  // namespace
}  // namespace afsim
