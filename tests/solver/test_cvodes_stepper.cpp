// CvodesStepper (solver/cvodes_stepper.hpp) on systems of other sizes than the circulation's:
// DenseLu<n> where a fixed-size solver is compiled in (n <= kMaxFixedLinearSolverSize),
// SUNDIALS' SUNLinSol_Dense above, each against the exact solution of y_i' = -k_i y_i with an
// event and an integral.
#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <vector>

#include "afsim/solver/cvodes_stepper.hpp"
#include "afsim/solver/fixed_size_linear_solver.hpp"

namespace afsim {
namespace {

/// y_i' = -k_i y_i, y_i(0) = 1, k_i = 1 + i / n. Event: y_0 - 1/2 (at t = ln 2). Integrand:
/// y_0 (its integral over [0, t] is 1 - e^-t).
class Decay final : public StepperProblem {
 public:
  explicit Decay(std::size_t n) : n_(n) {}
  double rate(std::size_t i) const {
    return 1.0 + static_cast<double>(i) / static_cast<double>(n_);
  }
  std::size_t state_count() const override { return n_; }
  std::size_t event_count() const override { return 1; }
  std::size_t integrand_count() const override { return 1; }
  void rhs(double, const double* y, double* dy) override {
    for (std::size_t i = 0; i < n_; ++i) dy[i] = -rate(i) * y[i];
  }
  void jacobian(double, const double*, double* J) override {
    for (std::size_t i = 0; i < n_ * n_; ++i) J[i] = 0.0;
    for (std::size_t i = 0; i < n_; ++i) J[i * n_ + i] = -rate(i);
  }
  void time_derivative(double, const double*, double* ft) override {
    for (std::size_t i = 0; i < n_; ++i) ft[i] = 0.0;
  }
  void events(double, const double* y, double* g) override { g[0] = y[0] - 0.5; }
  void integrands(double, const double* y, double* q) override { q[0] = y[0]; }

 private:
  std::size_t n_;
};

void expect_exact(std::size_t n) {
  SCOPED_TRACE("n = " + std::to_string(n));
  Decay problem(n);
  StepperSettings s;
  s.rtol = 1e-9;
  s.atol.assign(n, 1e-12);
  const std::vector<double> y0(n, 1.0);
  CvodesStepper stepper(problem, s, 0.0, y0.data());
  stepper.set_stop_time(2.0);
  ASSERT_EQ(stepper.advance(2.0, 100000), AdvanceResult::root) << stepper.failure_detail();
  EXPECT_NEAR(stepper.t(), std::log(2.0), 1e-8);
  EXPECT_EQ(stepper.root_directions()[0], -1);
  ASSERT_EQ(stepper.advance(2.0, 100000), AdvanceResult::reached) << stepper.failure_detail();
  EXPECT_DOUBLE_EQ(stepper.t(), 2.0);
  for (std::size_t i = 0; i < n; ++i)
    EXPECT_NEAR(stepper.y()[i], std::exp(-2.0 * problem.rate(i)), 1e-8) << "state " << i;
  double q = 0;
  stepper.take_integrals(&q);
  EXPECT_NEAR(q, 1.0 - std::exp(-2.0), 1e-8);
}

TEST(CvodesStepper, SolvesASystemOfAnySizeWithTheFixedSizeOrSundialsLinearSolver) {
  expect_exact(1);
  expect_exact(2);
  expect_exact(kMaxFixedLinearSolverSize);      // the largest DenseLu compiled in
  expect_exact(kMaxFixedLinearSolverSize + 8);  // SUNLinSol_Dense
}

}  // namespace
}  // namespace afsim
