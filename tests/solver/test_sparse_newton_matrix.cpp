// SparseNewtonMatrix (analysed pattern, diagonal pivots, growth check, partial-pivoting
// fallback) against DenseLuNewtonMatrix (partial pivoting) on random sparse systems, on
// pattern changes, and on matrices that need pivoting or are singular.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <random>

#include "afsim/solver/rosenbrock_method.hpp"
#include "afsim/solver/sparse_newton_matrix.hpp"

namespace afsim {
namespace {

constexpr std::size_t N = 22;
using Jacobian = std::array<double, N * N>;  // row-major
using Vector = std::array<double, N>;

/// max_i |x_i - y_i| / max_i |y_i|
double relative_difference(const Vector& x, const Vector& y) {
  double d = 0, m = 0;
  for (std::size_t i = 0; i < N; ++i) {
    d = std::fmax(d, std::fabs(x[i] - y[i]));
    m = std::fmax(m, std::fabs(y[i]));
  }
  return d / m;
}

/// A sparse J whose Newton matrix diag I - J needs no pivoting for diag >= 4.
Jacobian random_jacobian(std::mt19937_64& rng, const std::array<bool, N * N>& pattern) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Jacobian J{};
  for (std::size_t e = 0; e < N * N; ++e)
    if (pattern[e]) J[e] = u(rng);
  return J;
}

Vector random_vector(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Vector b{};
  for (auto& v : b) v = u(rng);
  return b;
}

TEST(SparseNewtonMatrix, AgreesWithPartialPivotingAndAnalysesOnlyWhenThePatternGrows) {
  std::mt19937_64 rng(5);
  std::bernoulli_distribution on(0.15);
  std::array<bool, N * N> pattern{};
  for (auto&& p : pattern) p = on(rng);
  SparseNewtonMatrix<N> sparse;
  DenseLuNewtonMatrix<N> dense;
  for (int trial = 0; trial < 60; ++trial) {
    if (trial == 30) pattern[3 * N + 17] = !pattern[3 * N + 17];  // a new entry or one fewer
    if (trial == 40) pattern[3 * N + 17] = !pattern[3 * N + 17];  // back: inside the union
    const Jacobian J = random_jacobian(rng, pattern);
    const double diag = 4.0 + trial;
    ASSERT_TRUE(sparse.factor(J.data(), diag));
    ASSERT_TRUE(dense.factor(J.data(), diag));
    for (int rhs = 0; rhs < 3; ++rhs) {
      Vector x = random_vector(rng), y = x;
      sparse.solve(x.data());
      dense.solve(y.data());
      EXPECT_LT(relative_difference(x, y), 1e-14) << trial;
    }
  }
  EXPECT_EQ(sparse.statistics().factorisations, 60);
  EXPECT_EQ(sparse.statistics().fallbacks, 0);
  // The first factorisation, and the one at trial 30 if the entry was new (none at trial 40,
  // whose pattern lies inside the union).
  EXPECT_EQ(sparse.statistics().analyses, pattern[3 * N + 17] ? 1 : 2);
}

TEST(SparseNewtonMatrix, FallsBackToPartialPivotingOnAZeroPivotOrLargeGrowth) {
  std::mt19937_64 rng(9);
  std::bernoulli_distribution on(0.15);
  std::array<bool, N * N> pattern{};
  for (auto&& p : pattern) p = on(rng);
  const double diag = 10.0;
  Jacobian J = random_jacobian(rng, pattern);
  // A zero pivot: A_00 = diag - J_00 = 0, A_01 = A_10 = 1 (the swap makes it regular).
  J[0] = diag;
  J[1] = -1.0;
  J[N] = -1.0;
  SparseNewtonMatrix<N> sparse;
  DenseLuNewtonMatrix<N> dense;
  ASSERT_TRUE(sparse.factor(J.data(), diag));
  ASSERT_TRUE(dense.factor(J.data(), diag));
  EXPECT_EQ(sparse.statistics().fallbacks, 1);
  Vector x = random_vector(rng), y = x;
  sparse.solve(x.data());
  dense.solve(y.data());
  EXPECT_EQ(x, y);  // the same partial-pivoting factors

  // A tiny pivot: A_00 = 1e-9, so u_11 = A_11 - 1 / 1e-9 grows by 1e9 > kMaxGrowth.
  J[0] = diag - 1e-9;
  ASSERT_TRUE(sparse.factor(J.data(), diag));
  EXPECT_EQ(sparse.statistics().fallbacks, 2);
  ASSERT_TRUE(dense.factor(J.data(), diag));
  x = random_vector(rng), y = x;
  sparse.solve(x.data());
  dense.solve(y.data());
  EXPECT_EQ(x, y);

  // A regular matrix again: back to the analysed factorisation.
  J[0] = 0.5;
  ASSERT_TRUE(sparse.factor(J.data(), diag));
  EXPECT_EQ(sparse.statistics().fallbacks, 2);
  ASSERT_TRUE(dense.factor(J.data(), diag));
  x = random_vector(rng), y = x;
  sparse.solve(x.data());
  dense.solve(y.data());
  EXPECT_LT(relative_difference(x, y), 1e-14);
}

TEST(SparseNewtonMatrix, ReportsASingularMatrix) {
  Jacobian J{};
  const double diag = 2.0;
  for (std::size_t k = 0; k < N; ++k) J[k * N + k] = 1.0;
  J[5 * N + 5] = diag;  // row 5 of diag I - J is zero
  SparseNewtonMatrix<N> sparse;
  EXPECT_FALSE(sparse.factor(J.data(), diag));
  J[5 * N + 5] = 1.0;
  EXPECT_TRUE(sparse.factor(J.data(), diag));
  Vector b{};
  b.fill(1.0);
  sparse.solve(b.data());
  for (double v : b) EXPECT_DOUBLE_EQ(v, 1.0);  // (2 - 1) x = 1
}

}  // namespace
}  // namespace afsim

// StaticSparseNewtonMatrix: the pattern known when compiling, the same operations as
// SparseNewtonMatrix analysed on that pattern (bit for bit), the same fallback.
#include "afsim/solver/static_sparse_newton_matrix.hpp"

namespace afsim {
namespace {

/// A fixed random pattern as a type (15 % of the off-diagonal entries).
constexpr std::array<std::uint64_t, N> random_pattern() {
  std::array<std::uint64_t, N> rows{};
  std::uint64_t x = 88172645463325252ull;  // xorshift64
  for (std::size_t i = 0; i < N; ++i)
    for (std::size_t j = 0; j < N; ++j) {
      x ^= x << 13;
      x ^= x >> 7;
      x ^= x << 17;
      if (i != j && x % 100 < 15) rows[i] |= std::uint64_t{1} << j;
    }
  return rows;
}
struct RandomPattern {
  static constexpr std::array<std::uint64_t, N> rows = random_pattern();
};

std::array<bool, N * N> as_entries(const std::array<std::uint64_t, N>& rows) {
  std::array<bool, N * N> e{};
  for (std::size_t i = 0; i < N; ++i)
    for (std::size_t j = 0; j < N; ++j) e[i * N + j] = (rows[i] >> j) & 1u;
  return e;
}

TEST(StaticSparseNewtonMatrix, IsSparseNewtonMatrixOnTheSamePatternBitForBit) {
  std::mt19937_64 rng(11);
  const std::array<bool, N* N> pattern = as_entries(RandomPattern::rows);
  StaticSparseNewtonMatrix<N, RandomPattern> fixed;
  SparseNewtonMatrix<N> analysed;
  DenseLuNewtonMatrix<N> dense;
  for (int trial = 0; trial < 40; ++trial) {
    Jacobian J = random_jacobian(rng, pattern);
    // Some structural entries zero, as a held leaflet's: still inside the pattern.
    if (trial % 3 == 1)
      for (std::size_t e = 0; e < N * N; e += 7) J[e] = 0.0;
    ASSERT_TRUE((StaticSparseNewtonMatrix<N, RandomPattern>::inside_pattern(J.data())));
    const double diag = 4.0 + trial;
    // The run-time matrix analyses the union of the patterns it has seen: give it the whole
    // pattern first (every entry non-zero), as the compiler has.
    if (trial == 0) {
      Jacobian full = random_jacobian(rng, pattern);
      ASSERT_TRUE(analysed.factor(full.data(), diag));
    }
    ASSERT_TRUE(fixed.factor(J.data(), diag));
    ASSERT_TRUE(analysed.factor(J.data(), diag));
    ASSERT_TRUE(dense.factor(J.data(), diag));
    Vector x = random_vector(rng), y = x, z = x;
    fixed.solve(x.data());
    analysed.solve(y.data());
    dense.solve(z.data());
    EXPECT_EQ(x, y) << trial;
    EXPECT_LT(relative_difference(x, z), 1e-14) << trial;
  }
  EXPECT_EQ(analysed.statistics().analyses, 1);
  EXPECT_EQ(fixed.statistics().factorisations, 40);
  EXPECT_EQ(fixed.statistics().fallbacks, 0);
}

TEST(StaticSparseNewtonMatrix, FallsBackToPartialPivotingAndReportsASingularMatrix) {
  std::mt19937_64 rng(9);
  Jacobian J = random_jacobian(rng, as_entries(RandomPattern::rows));
  // Make A_00 = diag - J_00 = 0 with an entry of row 0 and its transpose in the pattern, so
  // that the swap makes A regular.
  std::size_t j = 1;
  while (!((RandomPattern::rows[0] >> j) & 1u) || !((RandomPattern::rows[j] >> 0) & 1u)) ++j;
  ASSERT_LT(j, N);
  const double diag = 10.0;
  J[0] = diag;
  J[j] = -1.0;
  J[j * N] = -1.0;
  StaticSparseNewtonMatrix<N, RandomPattern> fixed;
  DenseLuNewtonMatrix<N> dense;
  ASSERT_TRUE(fixed.factor(J.data(), diag));
  ASSERT_TRUE(dense.factor(J.data(), diag));
  EXPECT_EQ(fixed.statistics().fallbacks, 1);
  Vector x = random_vector(rng), y = x;
  fixed.solve(x.data());
  dense.solve(y.data());
  EXPECT_EQ(x, y);  // the same partial-pivoting factors

  J[0] = diag - 1e-9;  // a tiny pivot: growth 1e9 > kMaxGrowth
  ASSERT_TRUE(fixed.factor(J.data(), diag));
  EXPECT_EQ(fixed.statistics().fallbacks, 2);

  J[0] = 0.5;  // regular again: back to the compiled elimination
  ASSERT_TRUE(fixed.factor(J.data(), diag));
  EXPECT_EQ(fixed.statistics().fallbacks, 2);
  ASSERT_TRUE(dense.factor(J.data(), diag));
  x = random_vector(rng), y = x;
  fixed.solve(x.data());
  dense.solve(y.data());
  EXPECT_LT(relative_difference(x, y), 1e-14);

  Jacobian S{};  // row 5 of diag I - J zero: singular
  for (std::size_t k = 0; k < N; ++k) S[k * N + k] = 1.0;
  S[5 * N + 5] = 2.0;
  EXPECT_FALSE(fixed.factor(S.data(), 2.0));
}

TEST(StaticSparseNewtonMatrix, KnowsWhatLiesOutsideItsPattern) {
  Jacobian J{};
  std::size_t outside = 0;  // the first off-diagonal entry outside the pattern
  while (outside / N == outside % N || ((RandomPattern::rows[outside / N] >> (outside % N)) & 1u))
    ++outside;
  J[outside] = 1.0;
  EXPECT_FALSE((StaticSparseNewtonMatrix<N, RandomPattern>::inside_pattern(J.data())));
  J[outside] = 0.0;
  J[3 * N + 3] = 5.0;  // the diagonal is always inside
  EXPECT_TRUE((StaticSparseNewtonMatrix<N, RandomPattern>::inside_pattern(J.data())));
}

}  // namespace
}  // namespace afsim
