// DenseLu (fixed-size LU with partial pivoting) against hand-checked and random systems, and
// the SUNLinearSolver built on it against SUNDIALS' own dense solver.
#include <gtest/gtest.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <array>
#include <cmath>
#include <random>

#include "afsim/model/circulation.hpp"
#include "afsim/solver/dense_lu.hpp"
#include "afsim/solver/fixed_size_linear_solver.hpp"

namespace afsim {
namespace {

TEST(DenseLu, SolvesAHandComputedSystemThatNeedsPivoting) {
  // A = [[0, 2], [1, 1]] (column-major {0, 1, 2, 1}); A x = b with x = (1, 3): b = (6, 4).
  std::array<double, 4> a = {0.0, 1.0, 2.0, 1.0};
  std::array<double, 2> b = {6.0, 4.0};
  DenseLu<2> lu;
  ASSERT_EQ(lu.factor(a.data()), 0u);
  EXPECT_EQ(lu.pivot[0], 1u);  // the zero pivot forces a swap
  lu.solve(a.data(), b.data());
  EXPECT_DOUBLE_EQ(b[0], 1.0);
  EXPECT_DOUBLE_EQ(b[1], 3.0);
}

TEST(DenseLu, ReportsTheFirstZeroPivotColumn) {
  std::array<double, 4> a = {1.0, 2.0, 2.0, 4.0};  // rank 1
  DenseLu<2> lu;
  EXPECT_EQ(lu.factor(a.data()), 2u);
}

TEST(DenseLu, RandomSparseSystemsHaveSmallResiduals) {
  constexpr std::size_t N = kStateCount;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::bernoulli_distribution nonzero(0.2);  // sparse like the circulation's Jacobian
  for (int trial = 0; trial < 50; ++trial) {
    std::array<double, N * N> a{}, lu_a{};
    for (std::size_t j = 0; j < N; ++j)
      for (std::size_t i = 0; i < N; ++i)
        a[j * N + i] = (i == j ? 1.0 + std::fabs(u(rng)) : 0.0) + (nonzero(rng) ? 5 * u(rng) : 0.0);
    std::array<double, N> x_true{}, b{};
    for (auto& v : x_true) v = u(rng);
    for (std::size_t i = 0; i < N; ++i)
      for (std::size_t j = 0; j < N; ++j) b[i] += a[j * N + i] * x_true[j];
    lu_a = a;
    DenseLu<N> lu;
    ASSERT_EQ(lu.factor(lu_a.data()), 0u);
    std::array<double, N> x = b;
    lu.solve(lu_a.data(), x.data());
    for (std::size_t i = 0; i < N; ++i) EXPECT_NEAR(x[i], x_true[i], 1e-9) << trial << " " << i;
  }
}

TEST(FixedSizeLinearSolver, MatchesSundialsDenseSolver) {
  constexpr auto N = static_cast<sunindextype>(kStateCount);
  SUNContext ctx = nullptr;
  ASSERT_EQ(SUNContext_Create(nullptr, &ctx), 0);
  N_Vector b = N_VNew_Serial(N, ctx), x1 = N_VClone(b), x2 = N_VClone(b);
  SUNMatrix A1 = SUNDenseMatrix(N, N, ctx), A2 = SUNDenseMatrix(N, N, ctx);
  SUNLinearSolver ours = make_fixed_size_linear_solver(ctx);
  SUNLinearSolver theirs = SUNLinSol_Dense(b, A2, ctx);
  ASSERT_NE(ours, nullptr);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (sunindextype j = 0; j < N; ++j)
    for (sunindextype i = 0; i < N; ++i)
      SM_ELEMENT_D(A1, i, j) = SM_ELEMENT_D(A2, i, j) = (i == j ? 4.0 : 0.0) + u(rng);
  for (sunindextype i = 0; i < N; ++i) NV_Ith_S(b, i) = u(rng);
  EXPECT_EQ(SUNLinSolGetType(ours), SUNLINEARSOLVER_DIRECT);
  ASSERT_EQ(SUNLinSolInitialize(ours), SUNLS_SUCCESS);
  ASSERT_EQ(SUNLinSolInitialize(theirs), SUNLS_SUCCESS);
  ASSERT_EQ(SUNLinSolSetup(ours, A1), SUNLS_SUCCESS);
  ASSERT_EQ(SUNLinSolSetup(theirs, A2), SUNLS_SUCCESS);
  ASSERT_EQ(SUNLinSolSolve(ours, A1, x1, b, 0.0), SUNLS_SUCCESS);
  ASSERT_EQ(SUNLinSolSolve(theirs, A2, x2, b, 0.0), SUNLS_SUCCESS);
  for (sunindextype i = 0; i < N; ++i) EXPECT_NEAR(NV_Ith_S(x1, i), NV_Ith_S(x2, i), 1e-13);

  // A singular matrix is a recoverable setup failure, as with SUNLinSol_Dense.
  SUNMatZero(A1);
  EXPECT_GT(SUNLinSolSetup(ours, A1), 0);
  EXPECT_EQ(SUNLinSolLastFlag(ours), 1);

  SUNLinSolFree(ours);
  SUNLinSolFree(theirs);
  SUNMatDestroy(A1);
  SUNMatDestroy(A2);
  N_VDestroy(b);
  N_VDestroy(x1);
  N_VDestroy(x2);
  SUNContext_Free(&ctx);
}

}  // namespace
}  // namespace afsim
