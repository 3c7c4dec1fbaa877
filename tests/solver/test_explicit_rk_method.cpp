// ExplicitRkMethod (Dormand-Prince 5(4), dopri5.f): observed orders of the solution, of the
// embedded error estimate and of the dense output against exact solutions; an adaptive run on the
// Arenstorf orbit; stiffness detection; t_limit; FSAL evaluation counts; status codes; no heap
// allocation. Measured values are recorded as test properties (--gtest_output=xml) and printed
// when AFSIM_PRINT_MEASUREMENTS is set; every bound below states the measurement it comes from
// (GCC 12, -O2, x86-64).
#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <new>
#include <numbers>
#include <string>
#include <vector>

#include "afsim/solver/explicit_rk_method.hpp"
#include "support/allocation_counter.hpp"
#include "support/measurements.hpp"

namespace afsim {
namespace {

using testing_support::below_step_cap;
using testing_support::measured;

/// Least-squares slope of log(err) against log(h).
double fitted_order(const std::vector<double>& h, const std::vector<double>& err) {
  const double n = static_cast<double>(h.size());
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < h.size(); ++i) {
    const double x = std::log(h[i]);
    const double y = std::log(err[i]);
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

// Non-autonomous, nonlinear, exact solution:
//   y0' = -2 t y0^2,     y0(0) = 1/4  ->  y0 = 1 / (4 + t^2)
//   y1' = -cos(t) y1^2,  y1(0) = 1/2  ->  y1 = 1 / (2 + sin t)
struct Riccati {
  int calls = 0;
  void rhs(double t, const double* y, double* out) {
    ++calls;
    out[0] = -2.0 * t * y[0] * y[0];
    out[1] = -std::cos(t) * y[1] * y[1];
  }
  static std::array<double, 2> exact(double t) {
    return {1.0 / (4.0 + t * t), 1.0 / (2.0 + std::sin(t))};
  }
};

double max_abs_diff(const double* a, const std::array<double, 2>& b) {
  return std::fmax(std::fabs(a[0] - b[0]), std::fabs(a[1] - b[1]));
}

/// Fixed steps of size h: the error test always passes (atol huge) and h_max pins the step.
OneStepSettings<2> fixed_step_settings(double h) {
  OneStepSettings<2> s;
  s.rtol = 0;
  s.atol = {1e10, 1e10};
  s.h_initial_s = h;
  s.h_max_s = h;
  return s;
}

// Error norm with rtol = 0, atol = 1: the RMS of the embedded estimate itself.
OneStepSettings<2> unit_weight_settings(double h) {
  OneStepSettings<2> s;
  s.rtol = 0;
  s.atol = {1.0, 1.0};
  s.h_initial_s = h;
  s.h_max_s = h;
  return s;
}

TEST(DormandPrince5Tableau, IsConsistent) {
  using T = DormandPrince5Tableau;
  constexpr double tol = 1e-15;
  EXPECT_NEAR(T::a21, T::c2, tol);
  EXPECT_NEAR(T::a31 + T::a32, T::c3, tol);
  EXPECT_NEAR(T::a41 + T::a42 + T::a43, T::c4, tol);
  EXPECT_NEAR(T::a51 + T::a52 + T::a53 + T::a54, T::c5, 1e-14);
  EXPECT_NEAR(T::a61 + T::a62 + T::a63 + T::a64 + T::a65, 1.0, 1e-14);
  EXPECT_NEAR(T::a71 + T::a73 + T::a74 + T::a75 + T::a76, 1.0, tol);
  EXPECT_NEAR(T::e1 + T::e3 + T::e4 + T::e5 + T::e6 + T::e7, 0.0, tol);
  // The dense output is exact for y' = const only if r5 vanishes there: sum d_i = 0.
  EXPECT_NEAR(T::d1 + T::d3 + T::d4 + T::d5 + T::d6 + T::d7, 0.0, 1e-14);
}

TEST(ExplicitRkMethod, FixedStepGlobalErrorIsOrderFive) {
  // Over three periods of y1. DP5's principal error coefficients are small (the pair was built
  // for that), so the h^6 terms dominate at coarse steps: the observed order falls to 5 from
  // above (measured pairwise: 7.2, 6.7, 6.1, 5.5, 5.2, 5.1 from h = 1 to h = 1/64). The fit uses
  // the asymptotic range h = 1/16 .. 1/64, whose errors (5e-11 .. 4e-14) are above round-off.
  const double t_end = 20.0;
  std::vector<double> hs, errs;
  for (int n : {320, 640, 1280}) {
    const double h = t_end / n;
    ExplicitRkMethod<2> st(fixed_step_settings(h));
    Riccati sys;
    const auto y0 = Riccati::exact(0.0);
    st.reset(0.0, y0.data());
    while (below_step_cap(st) && st.t() < t_end)
      ASSERT_EQ(st.step(sys, t_end), StepStatus::accepted);
    EXPECT_EQ(st.counters().accepted_steps, n);
    EXPECT_EQ(st.counters().rejected_steps, 0);
    hs.push_back(h);
    errs.push_back(max_abs_diff(st.y(), Riccati::exact(t_end)));
  }
  const double order = fitted_order(hs, errs);
  measured("global_order", order);
  measured("global_error_h1/16", errs.front());
  measured("global_error_h1/64", errs.back());
  // Measured: 5.15.
  EXPECT_GE(order, 4.7);
  EXPECT_LE(order, 5.4);
}

TEST(ExplicitRkMethod, EmbeddedErrorEstimateIsThatOfAnOrderFourMethod) {
  // One step from the exact solution at t = 0.3: the estimate y5 - y4 is the local error of the
  // order-4 solution, O(h^5); the local error of y5 itself is of higher order (local
  // extrapolation), O(h^6) in general. h = 0.2 .. 0.025 (at 0.0125 y5's error is round-off).
  const double t0 = 0.3;
  std::vector<double> hs, est, local5;
  for (double h = 0.2; h > 0.02; h /= 2) {
    ExplicitRkMethod<2> st(unit_weight_settings(h));
    Riccati sys;
    const auto y0 = Riccati::exact(t0);
    st.reset(t0, y0.data());
    ASSERT_EQ(st.step(sys, 10.0), StepStatus::accepted);
    ASSERT_DOUBLE_EQ(st.t(), t0 + h);
    hs.push_back(h);
    est.push_back(st.last_error_norm());
    local5.push_back(max_abs_diff(st.y(), Riccati::exact(t0 + h)));
  }
  const double est_order = fitted_order(hs, est);
  const double local_order = fitted_order(hs, local5);
  measured("estimate_local_exponent", est_order);
  measured("y5_local_exponent", local_order);
  // Measured: estimate ~ h^5.0 (pairwise 5.2, 4.9, 4.9). y5's local error: h^7.0 on this problem
  // at this point (its h^6 term nearly vanishes; 6.3 on 1/(1 + t^2), 1/(1 + sin t)); only the
  // lower bound of an order-5 method is asserted.
  EXPECT_GE(est_order, 4.7);
  EXPECT_LE(est_order, 5.4);
  EXPECT_GE(local_order, 5.6);
  EXPECT_LT(local5.back(), 0.01 * est.back());  // measured ratio 1/182 at h = 0.025
}

TEST(ExplicitRkMethod, DenseOutputIsOrderFourInsideTheStep) {
  // Local error of the interpolant ~ h^5 (order 4), approached from below: pairwise 3.8, 4.6,
  // 4.8, 4.9, 5.0 at theta = 0.5 from h = 0.4 to 0.0125; the fit uses h = 0.1 .. 0.0125.
  const double t0 = 0.3;
  for (double theta : {0.25, 0.5, 0.8}) {
    std::vector<double> hs, errs;
    for (double h = 0.1; h > 0.01; h /= 2) {
      ExplicitRkMethod<2> st(fixed_step_settings(h));
      Riccati sys;
      const auto y0 = Riccati::exact(t0);
      st.reset(t0, y0.data());
      ASSERT_EQ(st.step(sys, 10.0), StepStatus::accepted);
      std::array<double, 2> yd{};
      st.dense(t0 + theta * h, yd.data());
      hs.push_back(h);
      errs.push_back(max_abs_diff(yd.data(), Riccati::exact(t0 + theta * h)));
    }
    const double exponent = fitted_order(hs, errs);
    measured("dense_local_exponent_theta" + std::to_string(theta), exponent);
    // Measured: see the report.
    EXPECT_GE(exponent, 4.7) << "theta " << theta;
    EXPECT_LE(exponent, 5.4) << "theta " << theta;
  }
}

TEST(ExplicitRkMethod, DenseOutputMatchesTheStepEnds) {
  ExplicitRkMethod<2> st(fixed_step_settings(0.1));
  Riccati sys;
  const auto y0 = Riccati::exact(0.0);
  st.reset(0.0, y0.data());
  std::array<double, 2> yd{};
  st.dense(0.0, yd.data());  // before any step: the reset state
  EXPECT_EQ(yd, y0);
  ASSERT_EQ(st.step(sys, 1.0), StepStatus::accepted);
  const std::array<double, 2> y_prev = {st.y()[0], st.y()[1]};
  ASSERT_EQ(st.step(sys, 1.0), StepStatus::accepted);
  st.dense(st.t_previous(), yd.data());
  EXPECT_EQ(yd, y_prev);
  st.dense(st.t(), yd.data());
  EXPECT_NEAR(yd[0], st.y()[0], 1e-16);
  EXPECT_NEAR(yd[1], st.y()[1], 1e-16);
}

// Arenstorf orbit (Hairer, Norsett & Wanner I, Sec. II.0): periodic with period T.
struct Arenstorf {
  static constexpr double mu = 0.012277471;
  static constexpr double mu1 = 1.0 - mu;
  static constexpr double period = 17.0652165601579625588917206249;
  static constexpr std::array<double, 4> y0 = {0.994, 0.0, 0.0, -2.00158510637908252240537862224};
  void rhs(double, const double* y, double* out) const {
    const double r1 = std::hypot(y[0] + mu, y[1]);
    const double r2 = std::hypot(y[0] - mu1, y[1]);
    const double d1 = r1 * r1 * r1;
    const double d2 = r2 * r2 * r2;
    out[0] = y[2];
    out[1] = y[3];
    out[2] = y[0] + 2.0 * y[3] - mu1 * (y[0] + mu) / d1 - mu * (y[0] - mu1) / d2;
    out[3] = y[1] - 2.0 * y[2] - mu1 * y[1] / d1 - mu * y[1] / d2;
  }
};

struct ArenstorfRun {
  double position_error = 0;
  OneStepCounters counters;
};

template <class Tableau = DormandPrince5Tableau>
ArenstorfRun run_arenstorf(double tol) {
  OneStepSettings<4> s;
  s.rtol = tol;
  s.atol.fill(tol);
  ExplicitRkMethod<4, Tableau> st(s);
  Arenstorf sys;
  st.reset(0.0, Arenstorf::y0.data());
  while (below_step_cap(st) && st.t() < Arenstorf::period) {
    if (st.step(sys, Arenstorf::period) != StepStatus::accepted) break;
  }
  ArenstorfRun r;
  r.position_error = std::hypot(st.y()[0] - Arenstorf::y0[0], st.y()[1] - Arenstorf::y0[1]);
  r.counters = st.counters();
  EXPECT_EQ(st.t(), Arenstorf::period);
  return r;
}

TEST(ExplicitRkMethod, AdaptiveArenstorfOrbitClosesToTheTolerance) {
  const ArenstorfRun r7 = run_arenstorf(1e-7);
  const ArenstorfRun r10 = run_arenstorf(1e-10);
  measured("arenstorf_tol1e-7_error", r7.position_error);
  measured("arenstorf_tol1e-7_accepted", static_cast<double>(r7.counters.accepted_steps));
  measured("arenstorf_tol1e-7_rejected", static_cast<double>(r7.counters.rejected_steps));
  measured("arenstorf_tol1e-7_rhs", static_cast<double>(r7.counters.rhs_evaluations));
  measured("arenstorf_tol1e-7_stiff", static_cast<double>(r7.counters.stiffness_detections));
  measured("arenstorf_tol1e-10_error", r10.position_error);
  measured("arenstorf_tol1e-10_accepted", static_cast<double>(r10.counters.accepted_steps));
  measured("arenstorf_tol1e-10_stiff", static_cast<double>(r10.counters.stiffness_detections));
  // Measured: 9.2e-6 after one period at tol 1e-7 (216 accepted + 24 rejected steps, 1442
  // evaluations), 1.6e-8 at tol 1e-10 (841 accepted). Bounds: about 3x the measurement.
  EXPECT_LT(r7.position_error, 3e-5);
  EXPECT_LT(r10.position_error, 5e-8);
  // The tolerance is proportional: 1000x tighter, ~600x smaller error (measured 580).
  EXPECT_GT(r7.position_error / r10.position_error, 100.0);
  // A non-stiff problem: no step is stability-limited.
  EXPECT_EQ(r7.counters.stiffness_detections, 0);
  EXPECT_EQ(r10.counters.stiffness_detections, 0);
}

// dopri5.f's own driver (dr_dopri5.f: Arenstorf, ITOL = 0, RTOL = ATOL = 1e-7, dense output of
// y1, y2 at x = 2, 4, .., 16 through CONTD5) prints, as quoted in cran/deSolve
// inst/doc/examples/Arenstorf.R ("this is what DOPRI5 generates with atol=rtol=1e-7"):
//   X =  2.00    Y = -0.5798781411E+00  0.6090775251E+00    NSTEP =  60   ...
//   X = XEND     Y =  0.9940021016E+00  0.8911185692E-05
//       tol=0.10D-06   fcn= 1442 step= 240 accpt= 216 rejct= 22
// (NSTEP: accepted steps; rejct leaves out rejections before the first accepted step.)
TEST(ExplicitRkMethod, ReproducesDopri5OnTheArenstorfOrbit) {
  struct Reference {
    double x, y0, y1;
    long accepted;
  };
  const Reference ref[] = {
      {2.0, -0.5798781411E+00, 0.6090775251E+00, 60},
      {4.0, -0.1983335270E+00, 0.1137638086E+01, 73},
      {6.0, -0.4735743943E+00, 0.2239068118E+00, 91},
      {8.0, -0.1174553350E+01, -0.2759466982E+00, 110},
      {10.0, -0.8398073466E+00, 0.4468302268E+00, 122},
      {12.0, 0.1314712468E-01, -0.8385751499E+00, 145},
      {14.0, -0.6031129504E+00, -0.9912598031E+00, 159},
      {16.0, 0.2427110999E+00, -0.3899948833E+00, 177},
  };
  // One unit of the last printed digit (10 digits of mantissa), and 1e-12 absolute for
  // round-off: the final y1 ~ 9e-6 differs from the print by 1.9e-13, and writing the
  // right-hand side with pow(r^2, 1.5) instead of hypot(..)^3 alone moves it by 5.9e-13.
  const auto printed_unit = [](double v) {
    const double e = std::floor(std::log10(std::fabs(v))) + 1.0;
    return std::fmax(1e-10 * std::pow(10.0, e), 1e-12);
  };
  OneStepSettings<4> s;
  s.rtol = 1e-7;
  s.atol.fill(1e-7);
  ExplicitRkMethod<4> st(s);
  Arenstorf sys;
  st.reset(0.0, Arenstorf::y0.data());
  std::size_t next = 0;
  while (below_step_cap(st) && st.t() < Arenstorf::period) {
    ASSERT_EQ(st.step(sys, Arenstorf::period), StepStatus::accepted);
    while (next < std::size(ref) && ref[next].x <= st.t()) {
      std::array<double, 4> y{};
      st.dense(ref[next].x, y.data());
      EXPECT_NEAR(y[0], ref[next].y0, printed_unit(ref[next].y0)) << "x = " << ref[next].x;
      EXPECT_NEAR(y[1], ref[next].y1, printed_unit(ref[next].y1)) << "x = " << ref[next].x;
      EXPECT_EQ(st.counters().accepted_steps, ref[next].accepted) << "x = " << ref[next].x;
      ++next;
    }
  }
  EXPECT_EQ(next, std::size(ref));
  EXPECT_NEAR(st.y()[0], 0.9940021016E+00, printed_unit(0.9940021016E+00));
  EXPECT_NEAR(st.y()[1], 0.8911185692E-05, printed_unit(0.8911185692E-05));
  const auto& c = st.counters();
  EXPECT_EQ(c.rhs_evaluations, 1442);
  EXPECT_EQ(c.accepted_steps, 216);
  EXPECT_EQ(c.accepted_steps + c.rejected_steps, 240);  // measured: 24 rejections, 2 of them
                                                        // of the first step
}

// y' = -1e4 (y - cos t): stiff, the explicit step is held at the stability boundary.
struct StiffCosine {
  void rhs(double t, const double* y, double* out) const { out[0] = -1e4 * (y[0] - std::cos(t)); }
};

struct StiffRun {
  OneStepCounters counters;
  double max_ratio = 0;
  double final_error = 0;
};

template <class Tableau = DormandPrince5Tableau>
StiffRun run_stiff_cosine() {
  OneStepSettings<1> s;
  s.rtol = 1e-6;
  s.atol = {1e-6};
  ExplicitRkMethod<1, Tableau> st(s);
  StiffCosine sys;
  const double y0 = 0.0;
  st.reset(0.0, &y0);
  StiffRun run;
  while (below_step_cap(st) && st.t() < 1.0) {
    if (st.step(sys, 1.0) != StepStatus::accepted) {
      ADD_FAILURE() << "step failed at t = " << st.t();
      break;
    }
    run.max_ratio = std::fmax(run.max_ratio, st.last_stiffness_ratio());
  }
  run.counters = st.counters();
  // y -> (cos t + 1e-4 sin t) / (1 + 1e-8) once the transient has decayed.
  run.final_error = std::fabs(st.y()[0] - (std::cos(1.0) + 1e-4 * std::sin(1.0)) / (1.0 + 1e-8));
  return run;
}

TEST(ExplicitRkMethod, DetectsStiffness) {
  const StiffRun run = run_stiff_cosine();
  const auto& c = run.counters;
  const double max_ratio = run.max_ratio;
  measured("stiff_accepted", static_cast<double>(c.accepted_steps));
  measured("stiff_rejected", static_cast<double>(c.rejected_steps));
  measured("stiff_detections", static_cast<double>(c.stiffness_detections));
  measured("stiff_max_ratio", max_ratio);
  // Once the transient is over (t ~ 1e-3) the step size sits at the stability boundary,
  // h * 1e4 ~ 3.3: measured 3050 accepted, 3 rejected, 3015 flagged, largest h|lambda| / 3.25
  // 1.31. 1e4 / 3.3 = 3000 steps is what the stability limit alone costs.
  EXPECT_GT(c.accepted_steps, 2900);
  EXPECT_GT(c.stiffness_detections, 9 * c.accepted_steps / 10);
  EXPECT_GT(max_ratio, 1.0);
  EXPECT_LT(max_ratio, 1.5);
  // Measured error 4.2e-7 at t = 1; bound: the tolerance 1e-6.
  measured("stiff_final_error", run.final_error);
  EXPECT_LT(run.final_error, 1e-6);
}

TEST(ExplicitRkMethod, DoesNotFlagANonStiffProblem) {
  OneStepSettings<2> s;
  s.rtol = 1e-8;
  s.atol = {1e-8, 1e-8};
  ExplicitRkMethod<2> st(s);
  Riccati sys;
  const auto y0 = Riccati::exact(0.0);
  st.reset(0.0, y0.data());
  double max_ratio = 0;
  while (below_step_cap(st) && st.t() < 2.0) {
    ASSERT_EQ(st.step(sys, 2.0), StepStatus::accepted);
    max_ratio = std::fmax(max_ratio, st.last_stiffness_ratio());
  }
  measured("riccati_max_stiffness_ratio", max_ratio);
  // Measured: largest h |lambda| / 3.25 = 0.074 (accuracy, not stability, limits the step).
  EXPECT_EQ(st.counters().stiffness_detections, 0);
  EXPECT_LT(max_ratio, 1.0);
  EXPECT_GT(max_ratio, 0.0);  // the estimate is computed
}

TEST(ExplicitRkMethod, EndsExactlyAtTLimitAndKeepsTheControllersStep) {
  OneStepSettings<2> s;
  s.rtol = 1e-8;
  s.atol = {1e-8, 1e-8};
  ExplicitRkMethod<2> st(s);
  Riccati sys;
  const auto y0 = Riccati::exact(0.0);
  st.reset(0.0, y0.data());
  // Awkward limits: a step never passes t_limit and lands on it exactly.
  for (double t_limit : {0.1 / 3.0, 0.7, 1.0 / 7.0 + 0.7, 1.3}) {
    while (below_step_cap(st) && st.t() < t_limit) {
      ASSERT_EQ(st.step(sys, t_limit), StepStatus::accepted);
      ASSERT_LE(st.t(), t_limit);
    }
    EXPECT_EQ(st.t(), t_limit);
  }
  // A limit 1% of the proposed step ahead: the short step does not shrink the proposal.
  const double h_proposed = st.proposed_step();
  const double t_near = st.t() + 0.01 * h_proposed;
  ASSERT_EQ(st.step(sys, t_near), StepStatus::accepted);
  EXPECT_EQ(st.t(), t_near);
  EXPECT_EQ(st.proposed_step(), h_proposed);
  // Within 1% beyond the proposed step, the step is stretched to land on the limit (dopri5.f).
  const double t_stretch = st.t() + 1.005 * st.proposed_step();
  const auto accepted = st.counters().accepted_steps;
  ASSERT_EQ(st.step(sys, t_stretch), StepStatus::accepted);
  EXPECT_EQ(st.t(), t_stretch);
  EXPECT_EQ(st.counters().accepted_steps, accepted + 1);
  EXPECT_LT(max_abs_diff(st.y(), Riccati::exact(st.t())), 1e-8);
  // Repeating t_limit is no step.
  EXPECT_EQ(st.step(sys, t_stretch), StepStatus::step_too_small);
  EXPECT_EQ(st.t(), t_stretch);
}

TEST(ExplicitRkMethod, HMaxBoundsEveryStep) {
  OneStepSettings<2> s;
  s.rtol = 1e-4;
  s.atol = {1e-4, 1e-4};
  s.h_max_s = 0.03;
  ExplicitRkMethod<2> st(s);
  Riccati sys;
  const auto y0 = Riccati::exact(0.0);
  st.reset(0.0, y0.data());
  while (below_step_cap(st) && st.t() < 2.0) {
    ASSERT_EQ(st.step(sys, 2.0), StepStatus::accepted);
    EXPECT_LE(st.t() - st.t_previous(), 0.03 * (1 + 1e-12));
  }
  EXPECT_GE(st.counters().accepted_steps, 67);  // 2 / 0.03
}

TEST(ExplicitRkMethod, FsalCostsSixEvaluationsPerStepPlusTheFirst) {
  OneStepSettings<4> s;
  s.rtol = 1e-8;
  s.atol.fill(1e-8);
  s.h_initial_s = 1e-3;
  ExplicitRkMethod<4> st(s);
  struct Counting : Arenstorf {
    long calls = 0;
    void rhs(double t, const double* y, double* out) {
      ++calls;
      Arenstorf::rhs(t, y, out);
    }
  } sys;
  st.reset(0.0, Arenstorf::y0.data());
  while (below_step_cap(st) && st.t() < 5.0) ASSERT_EQ(st.step(sys, 5.0), StepStatus::accepted);
  const auto& c = st.counters();
  measured("fsal_accepted", static_cast<double>(c.accepted_steps));
  measured("fsal_rejected", static_cast<double>(c.rejected_steps));
  measured("fsal_rhs", static_cast<double>(c.rhs_evaluations));
  EXPECT_GT(c.rejected_steps, 0);  // the count below includes rejected attempts
  EXPECT_EQ(c.rhs_evaluations, 6 * (c.accepted_steps + c.rejected_steps) + 1);
  EXPECT_EQ(sys.calls, c.rhs_evaluations);

  // Without h_initial_s, HINIT costs one more evaluation.
  OneStepSettings<4> s2 = s;
  s2.h_initial_s = 0;
  ExplicitRkMethod<4> st2(s2);
  sys.calls = 0;
  st2.reset(0.0, Arenstorf::y0.data());
  ASSERT_EQ(st2.step(sys, 5.0), StepStatus::accepted);
  EXPECT_EQ(st2.counters().rhs_evaluations,
            6 * (st2.counters().accepted_steps + st2.counters().rejected_steps) + 2);
  EXPECT_EQ(sys.calls, st2.counters().rhs_evaluations);
}

TEST(ExplicitRkMethod, ResetRecomputesTheFirstStageAndKeepsTheStep) {
  OneStepSettings<2> s;
  s.rtol = 1e-8;
  s.atol = {1e-8, 1e-8};
  ExplicitRkMethod<2> st(s);
  Riccati sys;
  const auto y0 = Riccati::exact(0.0);
  st.reset(0.0, y0.data());
  for (int i = 0; i < 5; ++i) ASSERT_EQ(st.step(sys, 2.0), StepStatus::accepted);
  // An "event" changes the state: restart from a jumped state.
  const double t_jump = st.t();
  const std::array<double, 2> y_jump = {st.y()[0] * 0.5, st.y()[1] + 0.25};
  const double h_kept = st.proposed_step();
  const auto evals = st.counters().rhs_evaluations;
  st.reset(t_jump, y_jump.data());
  EXPECT_EQ(st.proposed_step(), h_kept);
  EXPECT_EQ(st.t(), t_jump);
  EXPECT_EQ(st.t_previous(), t_jump);
  ASSERT_EQ(st.step(sys, 2.0), StepStatus::accepted);
  const auto& c = st.counters();
  // A fresh stepper started there with the kept step takes the identical step: f was
  // recomputed at the new state (a stale FSAL stage would differ).
  OneStepSettings<2> s_fresh = s;
  s_fresh.h_initial_s = h_kept;
  ExplicitRkMethod<2> fresh(s_fresh);
  fresh.reset(t_jump, y_jump.data());
  ASSERT_EQ(fresh.step(sys, 2.0), StepStatus::accepted);
  EXPECT_EQ(st.t(), fresh.t());
  EXPECT_EQ(st.y()[0], fresh.y()[0]);
  EXPECT_EQ(st.y()[1], fresh.y()[1]);
  EXPECT_EQ(st.proposed_step(), fresh.proposed_step());
  EXPECT_EQ(c.rhs_evaluations - evals,
            1 + 6 * (fresh.counters().accepted_steps + fresh.counters().rejected_steps));
}

TEST(ExplicitRkMethod, NonFiniteRightHandSideIsReported) {
  // A model that breaks for good: every attempt is non-finite, the step fails after
  // max_rejections_per_step + 1 attempts with non_finite and leaves the state alone.
  struct Breaks {
    bool broken = false;
    void rhs(double, const double* y, double* out) const {
      out[0] = broken ? std::numeric_limits<double>::quiet_NaN() : -y[0];
    }
  };
  OneStepSettings<1> s;
  s.rtol = 1e-6;
  s.atol = {1e-6};
  s.max_rejections_per_step = 5;
  ExplicitRkMethod<1> st(s);
  Breaks sys;
  const double y0 = 1.0;
  st.reset(0.0, &y0);
  for (int i = 0; i < 3; ++i) ASSERT_EQ(st.step(sys, 1.0), StepStatus::accepted);
  const double t_before = st.t();
  const double y_before = st.y()[0];
  const auto evals = st.counters().rhs_evaluations;
  sys.broken = true;
  EXPECT_EQ(st.step(sys, 1.0), StepStatus::non_finite);
  EXPECT_EQ(st.t(), t_before);
  EXPECT_EQ(st.y()[0], y_before);
  EXPECT_EQ(st.counters().rejected_steps, 6);
  EXPECT_EQ(st.counters().rhs_evaluations - evals, 6 * 6);  // the FSAL stage was still valid

  // A non-finite initial state: the first stage is not finite, no step size can help.
  ExplicitRkMethod<1> st2(s);
  sys.broken = false;
  const double y_nan = std::numeric_limits<double>::quiet_NaN();
  st2.reset(0.0, &y_nan);
  EXPECT_EQ(st2.step(sys, 1.0), StepStatus::non_finite);
  EXPECT_EQ(st2.counters().accepted_steps, 0);
  EXPECT_EQ(st2.counters().rhs_evaluations, 1);
}

TEST(ExplicitRkMethod, RecoversFromANonFiniteTrialState) {
  // f is undefined outside |y| <= 2 (a model's domain); y' = -y from 1 with a first step of 5
  // puts the 4th stage at y = -15: that attempt is rejected with h / 5 and the run goes on.
  struct Domain {
    void rhs(double, const double* y, double* out) const {
      out[0] = std::fabs(y[0]) > 2.0 ? std::numeric_limits<double>::quiet_NaN() : -y[0];
    }
  };
  OneStepSettings<1> s;
  s.rtol = 1e-8;
  s.atol = {1e-8};
  s.h_initial_s = 5.0;
  ExplicitRkMethod<1> st(s);
  Domain sys;
  const double y0 = 1.0;
  st.reset(0.0, &y0);
  ASSERT_EQ(st.step(sys, 3.0), StepStatus::accepted);
  EXPECT_GE(st.counters().rejected_steps, 1);
  while (below_step_cap(st) && st.t() < 3.0) ASSERT_EQ(st.step(sys, 3.0), StepStatus::accepted);
  measured("domain_final_error", std::fabs(st.y()[0] - std::exp(-3.0)));
  EXPECT_NEAR(st.y()[0], std::exp(-3.0), 1e-8);  // measured 1.5e-9 (tolerance 1e-8)
}

TEST(ExplicitRkMethod, StepTooSmallAndTooManyRejections) {
  // y' = y^2, y(0) = 1: blows up at t = 1, the step shrinks below h_min.
  struct BlowUp {
    void rhs(double, const double* y, double* out) const { out[0] = y[0] * y[0]; }
  };
  OneStepSettings<1> s;
  s.rtol = 1e-8;
  s.atol = {1e-8};
  s.h_min_s = 1e-6;
  ExplicitRkMethod<1> st(s);
  BlowUp sys;
  const double y0 = 1.0;
  st.reset(0.0, &y0);
  StepStatus status = StepStatus::accepted;
  while (below_step_cap(st) && status == StepStatus::accepted) status = st.step(sys, 2.0);
  EXPECT_EQ(status, StepStatus::step_too_small);
  EXPECT_LT(st.t(), 1.0);
  EXPECT_GT(st.t(), 0.99);

  // One allowed rejection and a first step far too large for the tolerance: the second
  // rejection (h = 0.9, then at most 0.9 / 5) ends the step.
  OneStepSettings<1> s2;
  s2.rtol = 1e-10;
  s2.atol = {1e-10};
  s2.h_initial_s = 0.9;
  s2.max_rejections_per_step = 1;
  ExplicitRkMethod<1> st2(s2);
  st2.reset(0.0, &y0);
  EXPECT_EQ(st2.step(sys, 2.0), StepStatus::too_many_rejections);
  EXPECT_EQ(st2.t(), 0.0);
  EXPECT_EQ(st2.counters().rejected_steps, 2);
}

TEST(ExplicitRkMethod, StepsDoNotAllocate) {
#ifndef AFSIM_COUNT_ALLOCATIONS
  GTEST_SKIP() << "operator new is not replaced under AddressSanitizer";
#endif
  OneStepSettings<4> s;
  s.rtol = 1e-8;
  s.atol.fill(1e-8);
  ExplicitRkMethod<4> st(s);
  Arenstorf sys;
  st.reset(0.0, Arenstorf::y0.data());
  std::array<double, 4> yd{};
  const long before = testing_support::allocation_count();
  while (below_step_cap(st) && st.t() < 1.0) {
    ASSERT_EQ(st.step(sys, 1.0), StepStatus::accepted);
    st.dense(0.5 * (st.t() + st.t_previous()), yd.data());
  }
  st.reset(st.t(), yd.data());
  ASSERT_EQ(st.step(sys, 2.0), StepStatus::accepted);
  EXPECT_EQ(testing_support::allocation_count(), before);
}

// ---- Tsitouras 5(4) on the same stepper ----

TEST(Tsitouras5Tableau, IsConsistent) {
  using T = Tsitouras5Tableau;
  // Row sums = c (measured deviations <= 7.8e-16), sum of the error weights 0 (1.4e-17),
  // b_i(1) = b_i (<= 2.7e-15), sum_i b_i(theta) = theta (column sums 1, 0, 0, 0: <= 1.4e-14,
  // the r are O(90)).
  for (std::size_t i = 1; i < 7; ++i) {
    double row = 0;
    for (double v : T::a[i]) row += v;
    EXPECT_NEAR(row, T::c[i], 2e-15) << "row " << i;
  }
  double e_sum = 0;
  for (double v : T::e) e_sum += v;
  EXPECT_NEAR(e_sum, 0.0, 1e-16);
  for (std::size_t i = 0; i < 7; ++i) {
    const double b_at_1 = T::r[i][0] + T::r[i][1] + T::r[i][2] + T::r[i][3];
    EXPECT_NEAR(b_at_1, T::a[6][i], 1e-14) << "stage " << i;
  }
  for (std::size_t p = 0; p < 4; ++p) {
    double col = 0;
    for (const auto& row : T::r) col += row[p];
    EXPECT_NEAR(col, p == 0 ? 1.0 : 0.0, 5e-14) << "power " << p + 1;
  }
}

TEST(Tsitouras5Stepper, FixedStepGlobalErrorIsOrderFive) {
  // As for DP5 (same problem, same asymptotic range h = 1/16 .. 1/64): pairwise orders 6.1, 6.4,
  // 6.2, 5.6, 5.2, 5.1 from h = 1 to 1/64.
  const double t_end = 20.0;
  std::vector<double> hs, errs;
  for (int n : {320, 640, 1280}) {
    const double h = t_end / n;
    Tsitouras5Stepper<2> st(fixed_step_settings(h));
    Riccati sys;
    const auto y0 = Riccati::exact(0.0);
    st.reset(0.0, y0.data());
    while (below_step_cap(st) && st.t() < t_end) {
      ASSERT_EQ(st.step(sys, t_end), StepStatus::accepted);
    }
    EXPECT_EQ(st.counters().accepted_steps, n);
    hs.push_back(h);
    errs.push_back(max_abs_diff(st.y(), Riccati::exact(t_end)));
  }
  const double order = fitted_order(hs, errs);
  measured("tsit5_global_order", order);
  // Measured: 5.15 (errors 3.2e-11 .. 2.6e-14, 0.6x DP5's).
  EXPECT_GE(order, 4.7);
  EXPECT_LE(order, 5.4);
}

TEST(Tsitouras5Stepper, EstimateAndDenseOutputAreOrderFour) {
  const double t0 = 0.3;
  std::vector<double> hs, est;
  for (double h = 0.2; h > 0.02; h /= 2) {
    Tsitouras5Stepper<2> st(unit_weight_settings(h));
    Riccati sys;
    const auto y0 = Riccati::exact(t0);
    st.reset(t0, y0.data());
    ASSERT_EQ(st.step(sys, 10.0), StepStatus::accepted);
    hs.push_back(h);
    est.push_back(st.last_error_norm());
  }
  const double est_order = fitted_order(hs, est);
  measured("tsit5_estimate_local_exponent", est_order);
  // Measured: 5.1 (pairwise 5.2, 5.1, 5.0).
  EXPECT_GE(est_order, 4.7);
  EXPECT_LE(est_order, 5.4);
  for (double theta : {0.25, 0.5, 0.8}) {
    std::vector<double> dh, derr;
    for (double h = 0.1; h > 0.01; h /= 2) {
      Tsitouras5Stepper<2> st(fixed_step_settings(h));
      Riccati sys;
      const auto y0 = Riccati::exact(t0);
      st.reset(t0, y0.data());
      ASSERT_EQ(st.step(sys, 10.0), StepStatus::accepted);
      std::array<double, 2> yd{};
      st.dense(t0 + theta * h, yd.data());
      dh.push_back(h);
      derr.push_back(max_abs_diff(yd.data(), Riccati::exact(t0 + theta * h)));
    }
    const double exponent = fitted_order(dh, derr);
    measured("tsit5_dense_local_exponent_theta" + std::to_string(theta), exponent);
    // Measured: 5.0 at theta = 0.25 and 0.8; 5.4 at 0.5, where the h^5 term is small here and
    // the exponent falls to 5.1 at the smallest steps (order 4: local error h^5).
    EXPECT_GE(exponent, 4.7) << "theta " << theta;
  }
  // The interpolant meets the step's ends.
  Tsitouras5Stepper<2> st(fixed_step_settings(0.1));
  Riccati sys;
  const auto y0 = Riccati::exact(t0);
  st.reset(t0, y0.data());
  ASSERT_EQ(st.step(sys, 10.0), StepStatus::accepted);
  std::array<double, 2> yd{};
  st.dense(st.t_previous(), yd.data());
  EXPECT_EQ(yd, y0);
  st.dense(st.t(), yd.data());
  EXPECT_NEAR(yd[0], st.y()[0], 1e-15);
  EXPECT_NEAR(yd[1], st.y()[1], 1e-15);
}

TEST(Tsitouras5Stepper, AdaptiveArenstorfOrbitClosesToTheTolerance) {
  const ArenstorfRun r7 = run_arenstorf<Tsitouras5Tableau>(1e-7);
  const ArenstorfRun r10 = run_arenstorf<Tsitouras5Tableau>(1e-10);
  measured("tsit5_arenstorf_tol1e-7_error", r7.position_error);
  measured("tsit5_arenstorf_tol1e-7_rhs", static_cast<double>(r7.counters.rhs_evaluations));
  measured("tsit5_arenstorf_tol1e-10_error", r10.position_error);
  measured("tsit5_arenstorf_tol1e-10_rhs", static_cast<double>(r10.counters.rhs_evaluations));
  // Measured: 1.4e-5 with 1496 evaluations at tol 1e-7 (DP5: 9.2e-6, 1442); 4.0e-10 with 5186
  // at tol 1e-10 (DP5: 1.6e-8, 5060). Bounds: about 3x the measurement.
  EXPECT_LT(r7.position_error, 4e-5);
  EXPECT_LT(r10.position_error, 1.2e-9);
  EXPECT_EQ(r7.counters.stiffness_detections, 0);
  EXPECT_EQ(r10.counters.stiffness_detections, 0);
  EXPECT_EQ(r7.counters.rhs_evaluations,
            6 * (r7.counters.accepted_steps + r7.counters.rejected_steps) + 2);  // + HINIT
}

TEST(Tsitouras5Stepper, DetectsStiffness) {
  const StiffRun run = run_stiff_cosine<Tsitouras5Tableau>();
  const auto& c = run.counters;
  measured("tsit5_stiff_accepted", static_cast<double>(c.accepted_steps));
  measured("tsit5_stiff_detections", static_cast<double>(c.stiffness_detections));
  measured("tsit5_stiff_max_ratio", run.max_ratio);
  measured("tsit5_stiff_final_error", run.final_error);
  // Measured: 2872 accepted, 3 rejected, 2843 flagged, largest ratio 1.36, error 1.6e-7. The
  // stability boundary 3.51 (DP5: 3.31) makes 1e4 / 3.51 = 2850 steps the floor.
  EXPECT_GT(c.accepted_steps, 2800);
  EXPECT_LT(c.accepted_steps, run_stiff_cosine().counters.accepted_steps);
  EXPECT_GT(c.stiffness_detections, 9 * c.accepted_steps / 10);
  EXPECT_GT(run.max_ratio, 1.0);
  EXPECT_LT(run.max_ratio, 1.5);
  EXPECT_LT(run.final_error, 1e-6);
}

}  // namespace
}  // namespace afsim
