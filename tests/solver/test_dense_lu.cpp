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

/// The dense column-oriented algorithm DenseLu follows sparsely (dense_lu.hpp before the
/// sparse version, verbatim but for the reciprocal pivot in the back substitution): the
/// reference for the bit-for-bit comparison below.
template <std::size_t N>
struct ReferenceDenseLu {
  std::array<std::size_t, N> pivot{};
  std::size_t factor(double* a) {
    for (std::size_t k = 0; k < N; ++k) {
      double* col_k = a + k * N;
      std::size_t p = k;
      double best = std::fabs(col_k[k]);
      for (std::size_t i = k + 1; i < N; ++i) {
        const double v = std::fabs(col_k[i]);
        if (v > best) best = v, p = i;
      }
      pivot[k] = p;
      if (best == 0.0) return k + 1;
      if (p != k)
        for (std::size_t j = 0; j < N; ++j) std::swap(a[j * N + k], a[j * N + p]);
      const double inv = 1.0 / col_k[k];
      for (std::size_t i = k + 1; i < N; ++i) col_k[i] *= inv;
      for (std::size_t j = k + 1; j < N; ++j) {
        double* col_j = a + j * N;
        const double ukj = col_j[k];
        if (ukj == 0.0) continue;
        for (std::size_t i = k + 1; i < N; ++i) col_j[i] -= col_k[i] * ukj;
      }
    }
    return 0;
  }
  void solve(const double* a, double* b) const {
    for (std::size_t k = 0; k < N; ++k)
      if (pivot[k] != k) std::swap(b[k], b[pivot[k]]);
    for (std::size_t k = 0; k < N; ++k) {
      const double bk = b[k];
      if (bk == 0.0) continue;
      const double* col_k = a + k * N;
      for (std::size_t i = k + 1; i < N; ++i) b[i] -= col_k[i] * bk;
    }
    for (std::size_t k = N; k-- > 0;) {
      const double* col_k = a + k * N;
      b[k] *= 1.0 / col_k[k];  // (the one change: the reciprocal pivot)
      const double bk = b[k];
      if (bk == 0.0) continue;
      for (std::size_t i = 0; i < k; ++i) b[i] -= col_k[i] * bk;
    }
  }
};

TEST(DenseLu, SparseFactorisationsAreBitIdenticalToTheDenseAlgorithm) {
  // One DenseLu object through a sequence of matrices as an integrator sees them: a fixed
  // sparse pattern with changing values and a weak diagonal (the partial pivot moves between
  // rows), entries switched off and on, new patterns now and then, and singular matrices.
  constexpr std::size_t N = kStateCount;
  std::mt19937_64 rng(2024);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::bernoulli_distribution nonzero(0.12), drop(0.1), singular(0.05);
  std::array<bool, N * N> base{};
  for (std::size_t e = 0; e < N * N; ++e) base[e] = nonzero(rng);
  DenseLu<N> lu;
  int swapped = 0, singular_seen = 0;
  for (int trial = 0; trial < 400; ++trial) {
    if (trial % 100 == 99)  // a new pattern now and then
      for (std::size_t e = 0; e < N * N; ++e) base[e] = nonzero(rng);
    const double diag = (trial % 3 == 0) ? 0.05 : 2.0;
    std::array<double, N * N> a{};
    for (std::size_t j = 0; j < N; ++j)
      for (std::size_t i = 0; i < N; ++i) {
        const bool on = base[j * N + i] && !drop(rng);
        a[j * N + i] = (i == j ? diag * (1.0 + u(rng)) : 0.0) + (on ? 3 * u(rng) : 0.0);
      }
    if (singular(rng)) {  // a zero row
      const std::size_t r = static_cast<std::size_t>(trial) % N;
      for (std::size_t j = 0; j < N; ++j) a[j * N + r] = 0.0;
    }
    std::array<double, N*N> ours = a, ref = a;
    ReferenceDenseLu<N> reference;
    const std::size_t status = lu.factor(ours.data());
    ASSERT_EQ(status, reference.factor(ref.data())) << trial;
    if (status != 0) {
      ++singular_seen;
      continue;
    }
    ASSERT_EQ(lu.pivot, reference.pivot) << trial;
    for (std::size_t k = 0; k < N; ++k) swapped += reference.pivot[k] != k;
    for (std::size_t e = 0; e < N * N; ++e) ASSERT_EQ(ours[e], ref[e]) << trial << " " << e;
    for (int rhs = 0; rhs < 3; ++rhs) {
      std::array<double, N> x{};
      for (auto& v : x) v = (rhs == 2 && u(rng) > 0) ? 0.0 : u(rng);  // zeros in b too
      std::array<double, N> y = x;
      lu.solve(ours.data(), x.data());
      reference.solve(ref.data(), y.data());
      for (std::size_t i = 0; i < N; ++i) ASSERT_EQ(x[i], y[i]) << trial << " " << i;
    }
  }
  EXPECT_GT(swapped, 100);  // the sequence exercised pivoting
  EXPECT_GT(singular_seen, 5);
}

TEST(FixedSizeLinearSolver, MatchesSundialsDenseSolver) {
  constexpr auto N = static_cast<sunindextype>(kStateCount);
  SUNContext ctx = nullptr;
  ASSERT_EQ(SUNContext_Create(nullptr, &ctx), 0);
  N_Vector b = N_VNew_Serial(N, ctx), x1 = N_VClone(b), x2 = N_VClone(b);
  SUNMatrix A1 = SUNDenseMatrix(N, N, ctx), A2 = SUNDenseMatrix(N, N, ctx);
  SUNLinearSolver ours = make_fixed_size_linear_solver(ctx, kStateCount);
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
  // Sizes without a compiled solver: none (the caller takes SUNLinSol_Dense).
  EXPECT_EQ(make_fixed_size_linear_solver(ctx, 0), nullptr);
  EXPECT_EQ(make_fixed_size_linear_solver(ctx, kMaxFixedLinearSolverSize + 1), nullptr);
  SUNContext_Free(&ctx);
}

}  // namespace
}  // namespace afsim
