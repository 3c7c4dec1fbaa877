// RosenbrockMethod (Rodas4, rosenbrock_method.hpp): observed orders of the solution, the
// embedded solution and the dense output on a smooth non-autonomous problem with a known
// solution; stiff problems (Prothero-Robinson, Van der Pol mu = 1000 against CVODES); a
// linear system against its matrix exponential; t_limit, reset() and the failure statuses.
// The order, dense and status tests run with both Newton-matrix solvers (DenseLu, Eigen);
// the orders, Prothero-Robinson and Van der Pol also with the Rodas5P tableau.
// Eigen checks at run time that it never allocates while is_malloc_allowed() is false; its
// assertions are reported as exceptions here (eigen_assert is otherwise off under NDEBUG).
#define EIGEN_RUNTIME_NO_MALLOC
#include <stdexcept>
#define eigen_assert(x) \
  ((x) ? static_cast<void>(0) : throw std::runtime_error("Eigen assertion failed: " #x))

#include <cvodes/cvodes.h>
#include <gtest/gtest.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <new>
#include <vector>

#include "afsim/solver/rosenbrock_method.hpp"
#include "support/allocation_counter.hpp"

namespace afsim {
namespace {

// ---------------------------------------------------------------------------------------
// y' = F(y) - F(ye(t)) + ye'(t): a nonlinear, non-autonomous, non-stiff problem whose
// solution through ye(0) is ye(t) = (sin t + 2, exp(-t) + cos 2t, 1 / (1 + t)), with
// F(y) = (-y0 y1 + y2^2, y0 - y1^3 / 2, -y0 y2 + sin y1). df/dt at fixed y is
// -F'(ye) ye' + ye'', so a wrong d_i (gamma_i) coefficient spoils the order.
struct SmoothProblem {
  static std::array<double, 3> exact(double t) {
    return {std::sin(t) + 2, std::exp(-t) + std::cos(2 * t), 1 / (1 + t)};
  }
  static std::array<double, 3> exact_d(double t) {
    return {std::cos(t), -std::exp(-t) - 2 * std::sin(2 * t), -1 / ((1 + t) * (1 + t))};
  }
  static std::array<double, 3> exact_dd(double t) {
    return {-std::sin(t), std::exp(-t) - 4 * std::cos(2 * t), 2 / ((1 + t) * (1 + t) * (1 + t))};
  }
  static std::array<double, 3> big_f(const double* y) {
    return {-y[0] * y[1] + y[2] * y[2], y[0] - 0.5 * y[1] * y[1] * y[1],
            -y[0] * y[2] + std::sin(y[1])};
  }
  static void big_f_jac(const double* y, double* J) {
    const double rows[9] = {-y[1], -y[0], 2 * y[2],       1,    -1.5 * y[1] * y[1],
                            0,     -y[2], std::cos(y[1]), -y[0]};
    std::copy(rows, rows + 9, J);
  }
  void rhs(double t, const double* y, double* out) const {
    const auto fy = big_f(y);
    const auto ye = exact(t);
    const auto fe = big_f(ye.data());
    const auto d = exact_d(t);
    for (std::size_t k = 0; k < 3; ++k) out[k] = fy[k] - fe[k] + d[k];
  }
  void jacobian(double, const double* y, double* J) const { big_f_jac(y, J); }
  void time_derivative(double t, const double*, double* out) const {
    const auto ye = exact(t);
    const auto d = exact_d(t);
    const auto dd = exact_dd(t);
    double Je[9];
    big_f_jac(ye.data(), Je);
    for (std::size_t i = 0; i < 3; ++i) {
      double s = dd[i];
      for (std::size_t j = 0; j < 3; ++j) s -= Je[i * 3 + j] * d[j];
      out[i] = s;
    }
  }
};

template <std::size_t N>
OneStepSettings<N> tolerances(double rtol, double atol) {
  OneStepSettings<N> s;
  s.rtol = rtol;
  s.atol.fill(atol);
  return s;
}

/// Settings that make every step accepted at exactly h: an error norm near 0 lets the
/// controller propose 6 h, which h_max cuts back to h.
template <std::size_t N>
OneStepSettings<N> fixed_step(double h) {
  OneStepSettings<N> s = tolerances<N>(1e10, 1e10);
  s.h_initial_s = h;
  s.h_max_s = h;
  return s;
}

/// Least-squares slope of log(err) against log(h).
double fitted_order(const std::vector<double>& h, const std::vector<double>& err) {
  const double n = static_cast<double>(h.size());
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < h.size(); ++i) {
    const double x = std::log(h[i]), y = std::log(err[i]);
    sx += x, sy += y, sxx += x * x, sxy += x * y;
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

template <std::size_t N>
double max_abs_diff(const double* a, const double* b) {
  double m = 0;
  for (std::size_t i = 0; i < N; ++i) m = std::max(m, std::fabs(a[i] - b[i]));
  return m;
}

template <class Stepper, class Sys>
void run_to(Stepper& st, Sys& sys, double t_end) {
  while (st.t() < t_end) {
    const StepStatus status = st.step(sys, t_end);
    ASSERT_EQ(status, StepStatus::accepted) << "at t = " << st.t();
  }
}

template <class NewtonMatrix>
class RosenbrockSolvers : public ::testing::Test {};
using NewtonMatrices = ::testing::Types<DenseLuNewtonMatrix<3>, EigenNewtonMatrix<3>>;
TYPED_TEST_SUITE(RosenbrockSolvers, NewtonMatrices);

template <class NewtonMatrix>
using Stepper3 = RosenbrockMethod<3, Rodas4, NewtonMatrix>;

// (a) Global error at t = 1 with fixed steps h = 0.05 / 2^k, k = 0..4.
TYPED_TEST(RosenbrockSolvers, SolutionHasObservedOrderFour) {
  SmoothProblem sys;
  std::vector<double> hs, errs;
  for (int k = 0; k < 5; ++k) {
    const double h = 0.05 / std::pow(2.0, k);
    Stepper3<TypeParam> st(fixed_step<3>(h));
    const auto y0 = SmoothProblem::exact(0.0);
    st.reset(0.0, y0.data());
    run_to(st, sys, 1.0);
    EXPECT_EQ(st.counters().rejected_steps, 0);
    EXPECT_EQ(st.counters().accepted_steps, std::llround(1.0 / h));
    const auto ye = SmoothProblem::exact(1.0);
    hs.push_back(h);
    errs.push_back(max_abs_diff<3>(st.y(), ye.data()));
  }
  // Measured (both solvers): errors 3.68e-7, 1.67e-8, 8.50e-10, 4.70e-11, 2.76e-12, p = 4.25
  // (the successive ratios approach 4 from above: 4.46, 4.30, 4.18, 4.09). The brief's band:
  const double p = fitted_order(hs, errs);
  EXPECT_GE(p, 3.7);
  EXPECT_LE(p, 4.4);
}

/// A problem that hides df/dt from the method: the same f, but time_derivative returns 0.
struct SmoothProblemWithoutDfDt : SmoothProblem {
  void time_derivative(double, const double*, double* out) const { std::fill(out, out + 3, 0.0); }
};

// The d_i h df/dt term matters: without it the method drops to first order.
TEST(RosenbrockMethod, WithoutTheTimeDerivativeTheOrderDrops) {
  SmoothProblemWithoutDfDt sys;
  std::vector<double> hs, errs;
  for (int k = 0; k < 5; ++k) {
    const double h = 0.05 / std::pow(2.0, k);
    RosenbrockMethod<3> st(fixed_step<3>(h));
    const auto y0 = SmoothProblem::exact(0.0);
    st.reset(0.0, y0.data());
    run_to(st, sys, 1.0);
    const auto ye = SmoothProblem::exact(1.0);
    hs.push_back(h);
    errs.push_back(max_abs_diff<3>(st.y(), ye.data()));
  }
  const double p = fitted_order(hs, errs);
  EXPECT_LT(p, 1.5);  // measured p = 1.01 (4.25 with df/dt)
}

/// One fixed step of size h from the exact solution at t0.
template <class NewtonMatrix, class Method = Rodas4>
RosenbrockMethod<3, Method, NewtonMatrix> one_step_from_exact(double t0, double h) {
  SmoothProblem sys;
  RosenbrockMethod<3, Method, NewtonMatrix> st(fixed_step<3>(h));
  const auto y0 = SmoothProblem::exact(t0);
  st.reset(t0, y0.data());
  EXPECT_EQ(st.step(sys, t0 + h), StepStatus::accepted);
  EXPECT_EQ(st.t(), t0 + h);
  return st;
}

// (b) Local errors of one step from the exact solution, h = 0.05 / 2^k: the solution's is
// O(h^5) (order 4), the embedded solution's O(h^4) (order 3), and the estimate y1 - yhat
// follows the embedded error.
TYPED_TEST(RosenbrockSolvers, EmbeddedSolutionHasOrderThree) {
  const double t0 = 0.3;
  std::vector<double> hs, main_err, emb_err, est;
  for (int k = 0; k < 5; ++k) {
    const double h = 0.05 / std::pow(2.0, k);
    const auto st = one_step_from_exact<TypeParam>(t0, h);
    const auto ye = SmoothProblem::exact(t0 + h);
    std::array<double, 3> yhat{};
    for (std::size_t i = 0; i < 3; ++i) yhat[i] = st.y()[i] - st.error_estimate()[i];
    hs.push_back(h);
    main_err.push_back(max_abs_diff<3>(st.y(), ye.data()));
    emb_err.push_back(max_abs_diff<3>(yhat.data(), ye.data()));
    est.push_back(max_abs_diff<3>(yhat.data(), st.y()));
  }
  const double p_main = fitted_order(hs, main_err) - 1, p_emb = fitted_order(hs, emb_err) - 1,
               p_est = fitted_order(hs, est) - 1;
  // Measured: local errors 2.67e-8 ... 2.04e-14 (solution), 5.42e-6 ... 9.15e-11 (embedded);
  // orders 4.08 (solution), 2.97 (embedded), 2.96 (estimate).
  EXPECT_NEAR(p_main, 4.0, 0.3);
  EXPECT_NEAR(p_emb, 3.0, 0.2);
  EXPECT_NEAR(p_est, 3.0, 0.2);
}

// (c) Dense output: max error at s = 0.25, 0.5, 0.75 of one step from the exact solution is
// O(h^4), an order-3 interpolant.
TYPED_TEST(RosenbrockSolvers, DenseOutputHasOrderThree) {
  const double t0 = 0.3;
  std::vector<double> hs, errs;
  for (int k = 0; k < 5; ++k) {
    const double h = 0.05 / std::pow(2.0, k);
    const auto st = one_step_from_exact<TypeParam>(t0, h);
    double e = 0;
    for (double s : {0.25, 0.5, 0.75}) {
      std::array<double, 3> yd{};
      st.dense(t0 + s * h, yd.data());
      const auto ye = SmoothProblem::exact(t0 + s * h);
      e = std::max(e, max_abs_diff<3>(yd.data(), ye.data()));
    }
    hs.push_back(h);
    errs.push_back(e);
  }
  // The ends of the interpolant are the step's ends exactly.
  const auto st = one_step_from_exact<TypeParam>(t0, 0.05);
  std::array<double, 3> y_start{}, y_end{};
  st.dense(st.t_previous(), y_start.data());
  st.dense(st.t(), y_end.data());
  const auto y0 = SmoothProblem::exact(t0);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_DOUBLE_EQ(y_start[i], y0[i]);
    EXPECT_DOUBLE_EQ(y_end[i], st.y()[i]);
  }
  // Measured: 2.76e-6, 1.84e-7, 1.18e-8, 7.48e-10, 4.71e-11, order 2.96.
  const double p = fitted_order(hs, errs) - 1;
  EXPECT_GE(p, 2.8);
  EXPECT_LE(p, 3.3);
}

// (d) Prothero-Robinson, y' = lambda (y - sin t) + cos t, lambda = -1e6, y(0) = 0: y = sin t.
struct ProtheroRobinson {
  double lambda = -1e6;
  void rhs(double t, const double* y, double* out) const {
    out[0] = lambda * (y[0] - std::sin(t)) + std::cos(t);
  }
  void jacobian(double, const double*, double* J) const { J[0] = lambda; }
  void time_derivative(double t, const double*, double* out) const {
    out[0] = -lambda * std::cos(t) - std::sin(t);
  }
};

// The dense output on a stiff component: Prothero-Robinson with fixed steps h = 0.4 / 2^k over
// [0, 2], max interpolation error at s = 0.25, 0.5, 0.75 of every step. Stiffness reduces its
// local order from h^4 to h^3 (measured 8.438e-4, 1.062e-4, 1.329e-5, 1.662e-6: ratios 7.95,
// 7.99, 8.00), and here the U_5 terms of the interpolant (D_25, D_35) are not small as they
// are on non-stiff problems, so its value pins them: D_25 or D_35 off by 1% moves the error at
// h = 0.1 to 1.353e-5 or 1.347e-5 (measured with the coefficient changed).
TEST(RosenbrockMethod, DenseOutputOnAStiffComponentIsOrderTwo) {
  std::vector<double> hs, errs;
  for (int k = 0; k < 4; ++k) {
    const double h = 0.4 / std::pow(2.0, k);
    ProtheroRobinson sys;
    RosenbrockMethod<1> st(fixed_step<1>(h));
    const double y0 = 0;
    st.reset(0.0, &y0);
    double worst = 0;
    while (st.t() < 2.0) {
      ASSERT_EQ(st.step(sys, 2.0), StepStatus::accepted);
      for (double s : {0.25, 0.5, 0.75}) {
        const double t = st.t_previous() + s * (st.t() - st.t_previous());
        double yd = 0;
        st.dense(t, &yd);
        worst = std::max(worst, std::fabs(yd - std::sin(t)));
      }
    }
    hs.push_back(h);
    errs.push_back(worst);
  }
  EXPECT_NEAR(fitted_order(hs, errs), 3.0, 0.1);  // measured 2.99
  EXPECT_NEAR(errs[2], 1.329e-5, 0.005 * 1.329e-5);
}

TEST(RosenbrockMethod, ProtheroRobinsonIsSolvedToTheToleranceInFewSteps) {
  ProtheroRobinson sys;
  RosenbrockMethod<1> st(tolerances<1>(1e-6, 1e-6));
  const double y0 = 0;
  st.reset(0.0, &y0);
  double worst = 0;
  while (st.t() < 10.0) {
    ASSERT_EQ(st.step(sys, 10.0), StepStatus::accepted);
    worst = std::max(worst, std::fabs(st.y()[0] - std::sin(st.t())));
  }
  const auto& c = st.counters();
  // Measured: worst error 5.3e-7 (tolerance 1e-6), 10 steps, no rejection, 61 f evaluations.
  // An explicit method is stability-bound to h < ~3 / |lambda| here: > 3e6 steps.
  EXPECT_LT(worst, 1e-6);
  EXPECT_LT(c.accepted_steps + c.rejected_steps, 20);
}

// (e) Van der Pol, y1'' = mu (1 - y1^2) y1' - y1, mu = 1000, y(0) = (2, 0), at t = 2000 (in
// the slow phase after the second jump): rtol = atol = 1e-6 against references at 1e-12 by
// Rodas4 itself and by CVODES (BDF).
struct VanDerPol {
  double mu = 1000;
  void rhs(double, const double* y, double* out) const {
    out[0] = y[1];
    out[1] = mu * (1 - y[0] * y[0]) * y[1] - y[0];
  }
  void jacobian(double, const double* y, double* J) const {
    J[0] = 0;
    J[1] = 1;
    J[2] = -2 * mu * y[0] * y[1] - 1;
    J[3] = mu * (1 - y[0] * y[0]);
  }
  void time_derivative(double, const double*, double* out) const { out[0] = out[1] = 0; }
};

template <class Method = Rodas4>
std::array<double, 2> van_der_pol_rosenbrock(double tol, double t_end, OneStepCounters* counters) {
  VanDerPol sys;
  RosenbrockMethod<2, Method> st(tolerances<2>(tol, tol));
  const std::array<double, 2> y0 = {2.0, 0.0};
  st.reset(0.0, y0.data());
  while (st.t() < t_end) {
    const StepStatus s = st.step(sys, t_end);
    EXPECT_EQ(s, StepStatus::accepted);
    if (s != StepStatus::accepted) break;
  }
  if (counters) *counters = st.counters();
  return {st.y()[0], st.y()[1]};
}

int cvode_van_der_pol_rhs(sunrealtype t, N_Vector y, N_Vector ydot, void* ud) {
  static_cast<VanDerPol*>(ud)->rhs(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot));
  return 0;
}

int cvode_van_der_pol_jac(sunrealtype t, N_Vector y, N_Vector, SUNMatrix J, void* ud, N_Vector,
                          N_Vector, N_Vector) {
  double rowmajor[4];
  static_cast<VanDerPol*>(ud)->jacobian(t, N_VGetArrayPointer(y), rowmajor);
  double* a = SUNDenseMatrix_Data(J);  // column-major
  a[0] = rowmajor[0], a[1] = rowmajor[2], a[2] = rowmajor[1], a[3] = rowmajor[3];
  return 0;
}

std::array<double, 2> van_der_pol_cvodes(double tol, double t_end) {
  VanDerPol sys;
  SUNContext ctx = nullptr;
  EXPECT_EQ(SUNContext_Create(nullptr, &ctx), 0);
  N_Vector y = N_VNew_Serial(2, ctx);
  N_VGetArrayPointer(y)[0] = 2.0;
  N_VGetArrayPointer(y)[1] = 0.0;
  void* mem = CVodeCreate(CV_BDF, ctx);
  SUNMatrix A = SUNDenseMatrix(2, 2, ctx);
  SUNLinearSolver LS = SUNLinSol_Dense(y, A, ctx);
  EXPECT_EQ(CVodeInit(mem, &cvode_van_der_pol_rhs, 0.0, y), CV_SUCCESS);
  EXPECT_EQ(CVodeSStolerances(mem, tol, tol), CV_SUCCESS);
  EXPECT_EQ(CVodeSetUserData(mem, &sys), CV_SUCCESS);
  EXPECT_EQ(CVodeSetLinearSolver(mem, LS, A), CV_SUCCESS);
  EXPECT_EQ(CVodeSetJacFn(mem, &cvode_van_der_pol_jac), CV_SUCCESS);
  EXPECT_EQ(CVodeSetMaxNumSteps(mem, 10000000), CV_SUCCESS);
  EXPECT_EQ(CVodeSetStopTime(mem, t_end), CV_SUCCESS);
  double t = 0;
  EXPECT_GE(CVode(mem, t_end, y, &t, CV_NORMAL), 0);
  EXPECT_EQ(t, t_end);
  const std::array<double, 2> out = {N_VGetArrayPointer(y)[0], N_VGetArrayPointer(y)[1]};
  CVodeFree(&mem);
  SUNLinSolFree(LS);
  SUNMatDestroy(A);
  N_VDestroy(y);
  SUNContext_Free(&ctx);
  return out;
}

TEST(RosenbrockMethod, StiffVanDerPolMatchesTightReferencesOfItselfAndCvodes) {
  const double t_end = 2000;
  OneStepCounters c{};
  const auto y = van_der_pol_rosenbrock(1e-6, t_end, &c);
  const auto ref = van_der_pol_rosenbrock(1e-12, t_end, nullptr);
  const auto cv = van_der_pol_cvodes(1e-12, t_end);
  // Measured: Rodas4 at 1e-6 took 604 steps (15 rejected); y - ref = (-4.8e-6, -4.8e-9),
  // ref - cvodes = (1.1e-9, 1.4e-12). Bounds about twice (ten times for the references) these.
  EXPECT_NEAR(ref[0], cv[0], 1e-8);
  EXPECT_NEAR(ref[1], cv[1], 1e-11);
  EXPECT_NEAR(y[0], ref[0], 1e-5);
  EXPECT_NEAR(y[1], ref[1], 1e-8);
}

// The rejection observer (rejection_observer.hpp) sees every rejected attempt, with its start,
// its length and an error norm above 1, and counts the accepted steps since the last reset().
struct RecordedRejections final : RejectionObserver {
  std::vector<RejectedAttempt> seen;
  void rejected(const RejectedAttempt& a) override { seen.push_back(a); }
};

TEST(RosenbrockMethod, ReportsEveryRejectedAttemptToItsObserver) {
  VanDerPol sys;
  RecordedRejections observer;
  OneStepSettings<2> settings = tolerances<2>(1e-6, 1e-6);
  settings.rejection_observer = &observer;
  RosenbrockMethod<2> st(settings);
  const std::array<double, 2> y0 = {2.0, 0.0};
  st.reset(0.0, y0.data());
  const double t_restart = 1000.0, t_end = 2000.0;
  std::int64_t accepted_at_restart = -1;
  while (st.t() < t_end) {
    const std::size_t before = observer.seen.size();
    const double t_start = st.t();
    const std::int64_t accepted = st.counters().accepted_steps;
    ASSERT_EQ(st.step(sys, st.t() < t_restart ? t_restart : t_end), StepStatus::accepted);
    for (std::size_t k = before; k < observer.seen.size(); ++k) {
      const RejectedAttempt& a = observer.seen[k];
      EXPECT_EQ(a.t_s, t_start);  // a rejection is retried from the step's start
      EXPECT_GT(a.h_s, 0.0);
      EXPECT_GT(a.error_norm, 1.0);
      const std::int64_t since = accepted - (accepted_at_restart < 0 ? 0 : accepted_at_restart);
      EXPECT_EQ(a.accepted_since_reset, since);
    }
    if (st.t() == t_restart && accepted_at_restart < 0) {
      accepted_at_restart = st.counters().accepted_steps;
      const std::array<double, 2> y = {st.y()[0], st.y()[1]};
      st.reset(st.t(), y.data());
    }
  }
  // Measured: 15 rejections over [0, 2000] without the restart (the test above).
  EXPECT_GT(observer.seen.size(), 5u);
  EXPECT_EQ(static_cast<std::int64_t>(observer.seen.size()), st.counters().rejected_steps);
}

// (f) y' = A y, A = V diag(-1, -10, -1000) V^-1, V = [[1,1,0],[0,1,1],[1,0,1]],
// V^-1 = [[1,-1,1],[1,1,-1],[-1,1,1]] / 2: y(t) = V diag(exp(lambda_k t)) V^-1 y0.
struct LinearSystem {
  static constexpr double V[3][3] = {{1, 1, 0}, {0, 1, 1}, {1, 0, 1}};
  static constexpr double W[3][3] = {{0.5, -0.5, 0.5}, {0.5, 0.5, -0.5}, {-0.5, 0.5, 0.5}};
  static constexpr double lambda[3] = {-1, -10, -1000};
  std::array<double, 9> A{};
  LinearSystem() {
    for (std::size_t i = 0; i < 3; ++i)
      for (std::size_t j = 0; j < 3; ++j)
        for (std::size_t k = 0; k < 3; ++k) A[i * 3 + j] += V[i][k] * lambda[k] * W[k][j];
  }
  static std::array<double, 3> exact(double t, const std::array<double, 3>& y0) {
    std::array<double, 3> z{}, y{};
    for (std::size_t k = 0; k < 3; ++k)
      for (std::size_t j = 0; j < 3; ++j) z[k] += W[k][j] * y0[j];
    for (std::size_t k = 0; k < 3; ++k) z[k] *= std::exp(lambda[k] * t);
    for (std::size_t i = 0; i < 3; ++i)
      for (std::size_t k = 0; k < 3; ++k) y[i] += V[i][k] * z[k];
    return y;
  }
  void rhs(double, const double* y, double* out) const {
    for (std::size_t i = 0; i < 3; ++i)
      out[i] = A[i * 3] * y[0] + A[i * 3 + 1] * y[1] + A[i * 3 + 2] * y[2];
  }
  void jacobian(double, const double*, double* J) const { std::copy(A.begin(), A.end(), J); }
  void time_derivative(double, const double*, double* out) const { std::fill(out, out + 3, 0.0); }
};

TEST(RosenbrockMethod, LinearSystemFollowsItsMatrixExponential) {
  LinearSystem sys;
  const std::array<double, 3> y0 = {1.0, -2.0, 0.5};
  RosenbrockMethod<3> st(tolerances<3>(1e-8, 1e-10));
  st.reset(0.0, y0.data());
  double worst = 0;
  while (st.t() < 3.0) {
    ASSERT_EQ(st.step(sys, 3.0), StepStatus::accepted);
    const auto ye = LinearSystem::exact(st.t(), y0);
    worst = std::max(worst, max_abs_diff<3>(st.y(), ye.data()));
  }
  // Measured: worst 1.3e-9 over 351 steps (1 rejected); bounded by rtol.
  EXPECT_LT(worst, 1e-8);
}

// L-stability: one step of y' = lambda y with h lambda = z damps the mode, R(z) -> 0 like
// c / z.
TEST(RosenbrockMethod, HugeStepsDampAStiffModeLikeOneOverZ) {
  struct Decay {
    double lambda;
    void rhs(double, const double* y, double* out) const { out[0] = lambda * y[0]; }
    void jacobian(double, const double*, double* J) const { J[0] = lambda; }
    void time_derivative(double, const double*, double* out) const { out[0] = 0; }
  };
  std::vector<double> zr;
  for (double z : {-1e4, -1e6, -1e8}) {
    Decay sys{z};
    RosenbrockMethod<1> st(fixed_step<1>(1.0));
    const double y0 = 1;
    st.reset(0.0, &y0);
    ASSERT_EQ(st.step(sys, 1.0), StepStatus::accepted);
    zr.push_back(z * st.y()[0]);
  }
  // Measured: z R(z) = -8.8233, -8.8417, -8.8418.
  for (double v : zr) EXPECT_NEAR(v, zr.back(), 1e-2 * std::fabs(zr.back()));
  EXPECT_LT(std::fabs(zr.back()), 10.0);
}

// (g) Steps never pass t_limit and end exactly on it; a step truncated by t_limit does not
// shrink the proposal; reset() keeps the proposal and the next step uses it.
TEST(RosenbrockMethod, StepsEndExactlyAtTLimitAndResetKeepsTheProposedStep) {
  SmoothProblem sys;
  RosenbrockMethod<3> st(tolerances<3>(1e-8, 1e-8));
  const auto y0 = SmoothProblem::exact(0.0);
  st.reset(0.0, y0.data());
  std::array<double, 3> yd{};
  st.dense(0.1, yd.data());  // before any step: the state
  EXPECT_EQ(yd, y0);
  const double t_limit = 0.37;
  int steps = 0;
  while (st.t() < t_limit) {
    ASSERT_EQ(st.step(sys, t_limit), StepStatus::accepted);
    EXPECT_LE(st.t(), t_limit);
    ++steps;
  }
  EXPECT_EQ(st.t(), t_limit);
  EXPECT_GT(steps, 3);
  // A limit far inside the proposed step: the step is cut to 1e-6 s, the proposal is not.
  const double h_before = st.proposed_step();
  ASSERT_GT(h_before, 1e-3);
  ASSERT_EQ(st.step(sys, t_limit + 1e-6), StepStatus::accepted);
  EXPECT_EQ(st.t(), t_limit + 1e-6);
  EXPECT_EQ(st.t_previous(), t_limit);
  EXPECT_GE(st.proposed_step(), h_before);
  // reset() at a new state keeps the proposed step; the next step is that long.
  const double h_kept = st.proposed_step();
  const auto y_restart = SmoothProblem::exact(st.t());
  st.reset(st.t(), y_restart.data());
  EXPECT_EQ(st.proposed_step(), h_kept);
  EXPECT_EQ(st.t_previous(), st.t());
  const auto rejected = st.counters().rejected_steps;
  ASSERT_EQ(st.step(sys, 10.0), StepStatus::accepted);
  ASSERT_EQ(st.counters().rejected_steps, rejected);
  EXPECT_NEAR(st.t() - st.t_previous(), h_kept, 1e-16);  // t + h rounds at t ~ 0.37
}

// Work counters of one step without rejection: 1 + 5 f evaluations (f at the start and at
// stages 2..6), one Jacobian, one LU; a first step without h_initial_s adds one f (HINIT).
TEST(RosenbrockMethod, CountsTheWorkOfAStep) {
  SmoothProblem sys;
  RosenbrockMethod<3> st(fixed_step<3>(0.01));
  const auto y0 = SmoothProblem::exact(0.0);
  st.reset(0.0, y0.data());
  ASSERT_EQ(st.step(sys, 1.0), StepStatus::accepted);
  ASSERT_EQ(st.step(sys, 1.0), StepStatus::accepted);
  const OneStepCounters& c = st.counters();
  EXPECT_EQ(c.accepted_steps, 2);
  EXPECT_EQ(c.rejected_steps, 0);
  EXPECT_EQ(c.rhs_evaluations, 12);
  EXPECT_EQ(c.jacobian_evaluations, 2);
  EXPECT_EQ(c.lu_decompositions, 2);
  RosenbrockMethod<3> estimated(tolerances<3>(1e-6, 1e-6));
  estimated.reset(0.0, y0.data());
  ASSERT_EQ(estimated.step(sys, 1.0), StepStatus::accepted);
  const OneStepCounters& e = estimated.counters();
  EXPECT_EQ(e.rhs_evaluations, 1 + 6 + 5 * e.rejected_steps);
  EXPECT_EQ(e.lu_decompositions, 1 + e.rejected_steps);
  EXPECT_EQ(e.jacobian_evaluations, 1);  // reused after a rejection
}

// (h) Failures are statuses, and the state stays at the start of the failed step.
struct NanEverywhere {
  void rhs(double, const double*, double* out) const {
    std::fill(out, out + 3, std::numeric_limits<double>::quiet_NaN());
  }
  void jacobian(double, const double*, double* J) const { std::fill(J, J + 9, 0.0); }
  void time_derivative(double, const double*, double* out) const { std::fill(out, out + 3, 0.0); }
};

/// SmoothProblem, but f is NaN beyond t = 0.5: stage evaluations past it fail.
struct NanAfterHalf : SmoothProblem {
  void rhs(double t, const double* y, double* out) const {
    SmoothProblem::rhs(t, y, out);
    if (t > 0.5) out[1] = std::numeric_limits<double>::quiet_NaN();
  }
};

TYPED_TEST(RosenbrockSolvers, ReturnsNonFiniteForNaN) {
  const std::array<double, 3> y0 = {1.0, 2.0, 3.0};
  {
    NanEverywhere sys;
    Stepper3<TypeParam> st(tolerances<3>(1e-6, 1e-6));
    st.reset(0.0, y0.data());
    EXPECT_EQ(st.step(sys, 1.0), StepStatus::non_finite);
    EXPECT_EQ(st.t(), 0.0);
    EXPECT_EQ(st.counters().accepted_steps, 0);
  }
  {
    // Steps that reach past 0.5 fail and shrink until the step size is exhausted.
    NanAfterHalf sys;
    Stepper3<TypeParam> st(tolerances<3>(1e-6, 1e-6));
    const auto ye = SmoothProblem::exact(0.0);
    st.reset(0.0, ye.data());
    StepStatus status = StepStatus::accepted;
    int steps = 0;
    while (status == StepStatus::accepted && steps < 10000) {
      status = st.step(sys, 1.0);
      ++steps;
    }
    EXPECT_EQ(status, StepStatus::non_finite);
    EXPECT_LE(st.t(), 0.5);
    EXPECT_GT(st.t(), 0.49);
    for (std::size_t i = 0; i < 3; ++i) EXPECT_TRUE(std::isfinite(st.y()[i]));
  }
}

TYPED_TEST(RosenbrockSolvers, ReturnsStepTooSmallAndTooManyRejections) {
  SmoothProblem sys;
  const auto y0 = SmoothProblem::exact(0.0);
  {
    // rtol 1e-12 needs h ~ 1e-3 here (the estimate at h = 0.01 is ~1e-8): below h_min.
    auto s = tolerances<3>(1e-12, 1e-12);
    s.h_initial_s = 0.05;
    s.h_min_s = 0.01;
    Stepper3<TypeParam> st(s);
    st.reset(0.0, y0.data());
    EXPECT_EQ(st.step(sys, 1.0), StepStatus::step_too_small);
    EXPECT_EQ(st.t(), 0.0);
    EXPECT_EQ(st.y()[0], y0[0]);
    EXPECT_GT(st.counters().rejected_steps, 0);
    EXPECT_LT(st.proposed_step(), s.h_min_s);
  }
  {
    auto s = tolerances<3>(1e-10, 1e-10);
    s.h_initial_s = 0.5;
    s.max_rejections_per_step = 0;
    Stepper3<TypeParam> st(s);
    st.reset(0.0, y0.data());
    EXPECT_EQ(st.step(sys, 1.0), StepStatus::too_many_rejections);
    EXPECT_EQ(st.counters().rejected_steps, 1);
    EXPECT_EQ(st.t(), 0.0);
  }
}

// I / (gamma h) - J is exactly singular at h = 1/4, 1/8, ..., 1/64 for J = diag(16, ..., 256)
// (1 / (gamma h) = 4 / h): five halvings, then singular_matrix.
template <class NewtonMatrix>
void expect_singular_matrix() {
  struct Singular {
    void rhs(double, const double* y, double* out) const {
      for (std::size_t i = 0; i < 5; ++i) out[i] = 16.0 * std::pow(2.0, i) * y[i];
    }
    void jacobian(double, const double*, double* J) const {
      std::fill(J, J + 25, 0.0);
      for (std::size_t i = 0; i < 5; ++i) J[i * 5 + i] = 16.0 * std::pow(2.0, i);
    }
    void time_derivative(double, const double*, double* out) const { std::fill(out, out + 5, 0.0); }
  } sys;
  auto s = tolerances<5>(1e-6, 1e-6);
  s.h_initial_s = 0.25;
  RosenbrockMethod<5, Rodas4, NewtonMatrix> st(s);
  const std::array<double, 5> y0 = {1, 1, 1, 1, 1};
  st.reset(0.0, y0.data());
  EXPECT_EQ(st.step(sys, 1.0), StepStatus::singular_matrix);
  EXPECT_EQ(st.counters().lu_decompositions, 5);
  EXPECT_EQ(st.t(), 0.0);
}

TEST(RosenbrockMethod, ReturnsSingularMatrix) {
  expect_singular_matrix<DenseLuNewtonMatrix<5>>();
  expect_singular_matrix<EigenNewtonMatrix<5>>();
}

// ---------------------------------------------------------------------------------------
// Rodas5P (Steinebach 2023) through the same stepper.
TEST(Rodas5P, SolutionHasObservedOrderFive) {
  SmoothProblem sys;
  std::vector<double> hs, errs;
  for (int k = 0; k < 5; ++k) {
    const double h = 0.05 / std::pow(2.0, k);
    RosenbrockMethod<3, Rodas5P> st(fixed_step<3>(h));
    const auto y0 = SmoothProblem::exact(0.0);
    st.reset(0.0, y0.data());
    run_to(st, sys, 1.0);
    const auto ye = SmoothProblem::exact(1.0);
    hs.push_back(h);
    errs.push_back(max_abs_diff<3>(st.y(), ye.data()));
  }
  // Measured: errors 1.30e-7, 4.61e-9, 1.52e-10, 4.84e-12, 1.55e-13, p = 4.93 (ratios 4.82,
  // 4.93, 4.97, 4.96).
  const double p = fitted_order(hs, errs);
  EXPECT_NEAR(p, 5.0, 0.3);
}

TEST(Rodas5P, EmbeddedSolutionAndDenseOutputHaveOrderFour) {
  const double t0 = 0.3;
  std::vector<double> hs, main_err, emb_err, dense_err;
  for (int k = 0; k < 4; ++k) {
    const double h = 0.05 / std::pow(2.0, k);
    const auto st = one_step_from_exact<DefaultNewtonMatrix<3>, Rodas5P>(t0, h);
    const auto ye = SmoothProblem::exact(t0 + h);
    std::array<double, 3> yhat{};
    for (std::size_t i = 0; i < 3; ++i) yhat[i] = st.y()[i] - st.error_estimate()[i];
    double e = 0;
    for (double s : {0.25, 0.5, 0.75}) {
      std::array<double, 3> yd{};
      st.dense(t0 + s * h, yd.data());
      const auto yx = SmoothProblem::exact(t0 + s * h);
      e = std::max(e, max_abs_diff<3>(yd.data(), yx.data()));
    }
    hs.push_back(h);
    main_err.push_back(max_abs_diff<3>(st.y(), ye.data()));
    emb_err.push_back(max_abs_diff<3>(yhat.data(), ye.data()));
    dense_err.push_back(e);
  }
  const double p_main = fitted_order(hs, main_err) - 1, p_emb = fitted_order(hs, emb_err) - 1,
               p_dense = fitted_order(hs, dense_err) - 1;
  // Measured: local errors 2.26e-8 ... 1.19e-13 (solution), 4.52e-7 ... 1.18e-11 (embedded),
  // 6.12e-8 ... 1.40e-12 (dense); orders 4.85, 4.07, 4.14.
  EXPECT_NEAR(p_main, 5.0, 0.3);
  EXPECT_NEAR(p_emb, 4.0, 0.2);
  EXPECT_NEAR(p_dense, 4.0, 0.2);
}

// On the stiff Prothero-Robinson problem Rodas5P keeps order 3 in the solution and its dense
// output stays O(h^4) per step, where Rodas4 drops to 1 and O(h^3) (the aim of its
// construction, Steinebach 2023).
TEST(Rodas5P, StiffProtheroRobinsonKeepsItsOrder) {
  std::vector<double> hs, y_err, dense_err;
  for (int k = 0; k < 4; ++k) {
    const double h = 0.4 / std::pow(2.0, k);
    ProtheroRobinson sys;
    RosenbrockMethod<1, Rodas5P> st(fixed_step<1>(h));
    const double y0 = 0;
    st.reset(0.0, &y0);
    double worst_y = 0, worst_dense = 0;
    while (st.t() < 2.0) {
      ASSERT_EQ(st.step(sys, 2.0), StepStatus::accepted);
      worst_y = std::max(worst_y, std::fabs(st.y()[0] - std::sin(st.t())));
      for (double s : {0.25, 0.5, 0.75}) {
        const double t = st.t_previous() + s * (st.t() - st.t_previous());
        double yd = 0;
        st.dense(t, &yd);
        worst_dense = std::max(worst_dense, std::fabs(yd - std::sin(t)));
      }
    }
    hs.push_back(h);
    y_err.push_back(worst_y);
    dense_err.push_back(worst_dense);
  }
  // Measured: solution 4.14e-10, 5.26e-11, 6.59e-12, 8.24e-13 (order 2.99); dense 6.92e-6,
  // 4.36e-7, 2.73e-8, 1.71e-9 (exponent 4.00). Rodas4 at h = 0.1: 2.3e-9 and 1.3e-5.
  EXPECT_NEAR(fitted_order(hs, y_err), 3.0, 0.2);
  EXPECT_NEAR(fitted_order(hs, dense_err), 4.0, 0.2);

  ProtheroRobinson sys;
  RosenbrockMethod<1, Rodas5P> st(tolerances<1>(1e-6, 1e-6));
  const double y0 = 0;
  st.reset(0.0, &y0);
  double worst = 0;
  while (st.t() < 10.0) {
    ASSERT_EQ(st.step(sys, 10.0), StepStatus::accepted);
    worst = std::max(worst, std::fabs(st.y()[0] - std::sin(st.t())));
  }
  // Measured: worst 1.4e-7 (Rodas4 5.3e-7), 10 steps, no rejection.
  EXPECT_LT(worst, 1e-6);
  EXPECT_LT(st.counters().accepted_steps + st.counters().rejected_steps, 20);
}

TEST(Rodas5P, StiffVanDerPolMatchesTightReferencesOfItselfAndCvodes) {
  const double t_end = 2000;
  OneStepCounters c{};
  const auto y = van_der_pol_rosenbrock<Rodas5P>(1e-6, t_end, &c);
  const auto ref = van_der_pol_rosenbrock<Rodas5P>(1e-12, t_end, nullptr);
  const auto cv = van_der_pol_cvodes(1e-12, t_end);
  // Measured: 359 steps (17 rejected; Rodas4 604); y - ref = (-1.4e-6, -2.1e-9), ref - cvodes =
  // (1.1e-9, 1.4e-12), ref - Rodas4's ref = 3e-12.
  EXPECT_NEAR(ref[0], cv[0], 1e-8);
  EXPECT_NEAR(ref[1], cv[1], 1e-11);
  EXPECT_NEAR(y[0], ref[0], 3e-6);
  EXPECT_NEAR(y[1], ref[1], 5e-9);
}

// No heap allocation inside step(): neither operator new nor Eigen's allocator, with either
// Newton-matrix solver, at the model's size N = 22 (a stiff linear chain).
template <class NewtonMatrix>
void expect_no_allocation_while_stepping() {
  constexpr std::size_t N = 22;
  struct Chain {
    void rhs(double t, const double* y, double* out) const {
      for (std::size_t i = 0; i < N; ++i)
        out[i] = -std::pow(3.0, static_cast<double>(i % 8)) * y[i] + (i ? y[i - 1] : std::sin(t));
    }
    void jacobian(double, const double*, double* J) const {
      std::fill(J, J + N * N, 0.0);
      for (std::size_t i = 0; i < N; ++i) {
        J[i * N + i] = -std::pow(3.0, static_cast<double>(i % 8));
        if (i) J[i * N + i - 1] = 1.0;
      }
    }
    void time_derivative(double t, const double*, double* out) const {
      std::fill(out, out + N, 0.0);
      out[0] = std::cos(t);
    }
  } sys;
  RosenbrockMethod<N, Rodas4, NewtonMatrix> st(tolerances<N>(1e-6, 1e-8));
  std::array<double, N> y0{};
  y0.fill(1.0);
  st.reset(0.0, y0.data());
  const long before = testing_support::allocation_count();
  Eigen::internal::set_is_malloc_allowed(false);
  int steps = 0;
  while (st.t() < 5.0 && steps < 100000) {
    ASSERT_EQ(st.step(sys, 5.0), StepStatus::accepted);
    ++steps;
  }
  Eigen::internal::set_is_malloc_allowed(true);
  EXPECT_GT(steps, 10);
  EXPECT_EQ(testing_support::allocation_count() - before, 0);
}

TEST(RosenbrockMethod, StepDoesNotAllocate) {
#ifndef AFSIM_COUNT_ALLOCATIONS
  GTEST_SKIP() << "operator new is not replaced under AddressSanitizer";
#endif
  ASSERT_GT(testing_support::allocation_count(), 0) << "the counting operator new is not in use";
  Eigen::internal::set_is_malloc_allowed(false);  // and Eigen's check is live:
  EXPECT_THROW(Eigen::VectorXd(22).setZero(), std::runtime_error);
  Eigen::internal::set_is_malloc_allowed(true);
  expect_no_allocation_while_stepping<DenseLuNewtonMatrix<22>>();
  expect_no_allocation_while_stepping<EigenNewtonMatrix<22>>();
}

}  // namespace
}  // namespace afsim
