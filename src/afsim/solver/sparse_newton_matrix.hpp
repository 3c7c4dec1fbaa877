#pragma once
// SparseNewtonMatrix<N>: the Newton matrix A = diag I - J of a Rosenbrock method (J the
// row-major Jacobian), factored P A P^T = L U with a symmetric permutation P chosen for short
// dependency chains and diagonal pivots, by replaying operations found once by a symbolic
// analysis of A's sparsity pattern, with DenseLu<N> (partial pivoting) as the fallback.
//
// Why: the circulation's A has ~70 of 484 entries non-zero, its pattern changes only with
// the valves' modes, and without pivoting its LU is as sparse as with partial pivoting
// (36 entries in L, 36 in U, mean over 2619 matrices of a 75 bpm run) with a small pivot
// growth (max |U| / max |A| <= 3.9 there), solutions within 7e-15 (relative) of partial
// pivoting's. Partial pivoting spends most of its time finding the structure again at every
// factorisation (masks, pivot search, row swaps); here the structure is found when the
// pattern changes, and a factorisation is a list of multiply-adds.
//
// Method (the static-pivoting idea of sparse direct solvers, e.g. X. S. Li & J. W. Demmel,
// "SuperLU_DIST: a scalable distributed-memory sparse direct solver for unsymmetric linear
// systems", ACM TOMS 29 (2003) 110-140, with a growth check and a partial-pivoting fallback
// in place of their iterative refinement):
// - Pattern: the non-zero entries of J (bit masks per row) plus the diagonal. A factorisation
//   whose J has a non-zero outside the analysed pattern analyses again, on the union of the
//   two patterns (the pattern follows the valves' modes; the union avoids analysing at
//   every switch back).
// - Analysis: the elimination order (elimination_order(): independent sets of low degree,
//   which roughly halves the loop of compartments at every level), then symbolic Gaussian
//   elimination of P A P^T in that order (column k's rows below k, row k's columns right of
//   k, fill-in added), giving the entries of L and U.
// - Factorisation: gather A's entries from J, zero the fill-in, then for k = 0..N-1:
//   l_ik = a_ik / a_kk, a_ij -= l_ik a_kj over the structural entries (the same operations
//   as dense Gaussian elimination without pivoting, in the same order, without the zeros).
// - Growth check: a zero or non-finite pivot, or max |U| > kMaxGrowth max |A|, rejects the
//   factorisation, and DenseLu (partial pivoting) factors A instead (so the matrix is
//   singular exactly when DenseLu says so). With growth rho the backward error is bounded by
//   about N rho eps |A| (Higham, "Accuracy and Stability of Numerical Algorithms", 2nd ed.,
//   Thm. 9.3): kMaxGrowth = 1e4 keeps it below 3e-11 |A|.
// - Solves: y = L^-1 b by rows (forward), x = U^-1 y by rows (backward), multiplying by the
//   pivots' reciprocals.
// No heap: every list is a fixed-size array. N <= 64 (one 64-bit mask per row).
#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <utility>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "afsim/solver/dense_lu.hpp"

namespace afsim {

template <std::size_t N>
class SparseNewtonMatrix {
  static_assert(N > 0 && N <= 64, "one 64-bit mask per row");

 public:
  static constexpr double kMaxGrowth = 1e4;

  /// Forms diag I - J (J row-major) and factors it; false if it is singular.
  bool factor(const double* jacobian_rowmajor, double diag) {
    const double* J = jacobian_rowmajor;
    Mask outside = 0;
    std::array<Mask, N> rows{};
    for (std::size_t i = 0; i < N; ++i) {
      rows[i] = nonzero(J + i * N) | (Mask{1} << i);
      outside |= rows[i] & ~row_pattern_[i];
    }
    if (!analysed_ || outside != 0) {
      for (std::size_t i = 0; i < N; ++i)
        row_pattern_[i] = (analysed_ ? row_pattern_[i] : 0) | rows[i];
      analyse();
    }
    ++statistics_.factorisations;
    if (replay(J, diag)) {
      dense_used_ = false;
      return true;
    }
    ++statistics_.fallbacks;
    dense_used_ = true;
    for (std::size_t j = 0; j < N; ++j)
      for (std::size_t i = 0; i < N; ++i)
        dense_a_[j * N + i] = (i == j ? diag : 0.0) - J[i * N + j];
    return dense_.factor(dense_a_.data()) == 0;
  }

  /// b <- (diag I - J)^-1 b with the last successful factorisation.
  void solve(double* b) const {
    if (dense_used_) {
      dense_.solve(dense_a_.data(), b);
      return;
    }
    std::array<double, N> y;  // in the elimination order
    for (std::size_t i = 0; i < N; ++i) {
      double s = b[order_[i]];
      for (std::size_t e = l_row_begin_[i]; e < l_row_begin_[i + 1]; ++e)
        s -= a_[l_row_offset_[e]] * y[l_row_col_[e]];
      y[i] = s;
    }
    for (std::size_t k = N; k-- > 0;) {
      double s = y[k];
      for (std::size_t e = u_begin_[k + 1]; e-- > u_begin_[k];)
        s -= a_[u_offset_[e]] * y[u_col_[e]];
      y[k] = s * inv_diag_[k];
    }
    for (std::size_t k = 0; k < N; ++k) b[order_[k]] = y[k];
  }

  struct Statistics {
    std::int64_t factorisations = 0;
    std::int64_t fallbacks = 0;  ///< to partial pivoting (growth, zero pivot)
    std::int64_t analyses = 0;
  };
  const Statistics& statistics() const { return statistics_; }

 private:
  using Mask = std::uint64_t;
  using Index = std::uint8_t;
  using Offset = std::uint16_t;
  static constexpr std::size_t kStrict = N * (N - 1) / 2;

  static std::size_t lowest(Mask m) { return static_cast<std::size_t>(std::countr_zero(m)); }

  /// Bit j set where row[j] != 0 (NaN counts as non-zero).
  static Mask nonzero(const double* row) {
    Mask m = 0;
    std::size_t j = 0;
#if defined(__SSE2__)
    const __m128d zero = _mm_setzero_pd();
    for (; j + 2 <= N; j += 2) {
      const int bits = _mm_movemask_pd(_mm_cmpneq_pd(_mm_loadu_pd(row + j), zero));
      m |= static_cast<Mask>(bits) << j;
    }
#endif
    for (; j < N; ++j) m |= static_cast<Mask>(row[j] != 0.0) << j;
    return m;
  }

  /// The elimination order: maximal independent sets of the graph of A + A^T (without the
  /// diagonal), each taken greedily by increasing degree in the graph left by the
  /// eliminations before it (the "multiple elimination" of multiple minimum degree, J. W. H.
  /// Liu, "Modification of the minimum-degree algorithm by multiple elimination", ACM TOMS 11
  /// (1985) 141-153). The nodes of one set do not depend on each other, so the elimination
  /// tree is about as high as the number of sets: for the circulation's loop of compartments
  /// 4.7 levels in L and in U instead of 12 in the natural order (mean over a 75 bpm run),
  /// with less fill-in (30 and 28 entries instead of 36 and 36), which shortens the
  /// dependency chains of the triangular solves and of the factorisation.
  std::array<Index, N> elimination_order() const {
    std::array<Mask, N> g{};
    for (std::size_t i = 0; i < N; ++i)
      for (Mask c = row_pattern_[i] & ~(Mask{1} << i); c != 0; c &= c - 1) {
        const std::size_t j = lowest(c);
        g[i] |= Mask{1} << j;
        g[j] |= Mask{1} << i;
      }
    std::array<Index, N> order{};
    std::size_t n = 0;
    Mask left = N == 64 ? ~Mask{0} : (Mask{1} << N) - 1;
    while (left != 0) {
      std::array<std::pair<int, Index>, N> by_degree{};
      std::size_t m = 0;
      for (Mask r = left; r != 0; r &= r - 1) {
        const std::size_t i = lowest(r);
        by_degree[m++] = {std::popcount(g[i] & left), static_cast<Index>(i)};
      }
      std::sort(by_degree.begin(), by_degree.begin() + static_cast<std::ptrdiff_t>(m));
      Mask chosen = 0, blocked = 0;
      for (std::size_t q = 0; q < m; ++q) {
        const std::size_t i = by_degree[q].second;
        if ((blocked >> i) & 1u) continue;
        chosen |= Mask{1} << i;
        blocked |= g[i] | (Mask{1} << i);
      }
      for (Mask r = chosen; r != 0; r &= r - 1) {  // eliminate: the neighbours become a clique
        const std::size_t i = lowest(r);
        order[n++] = static_cast<Index>(i);
        const Mask nb = g[i] & left & ~(Mask{1} << i);
        for (Mask c = nb; c != 0; c &= c - 1) g[lowest(c)] |= nb & ~(Mask{1} << lowest(c));
        left &= ~(Mask{1} << i);
      }
    }
    return order;
  }

  /// Symbolic elimination of row_pattern_ in the elimination order: the operation lists.
  void analyse() {
    ++statistics_.analyses;
    order_ = elimination_order();
    std::array<Index, N> position{};  // old index -> place in the order
    for (std::size_t k = 0; k < N; ++k) position[order_[k]] = static_cast<Index>(k);
    std::array<Mask, N> row{}, col{};  // A's pattern in the elimination order
    for (std::size_t i = 0; i < N; ++i)
      for (Mask c = row_pattern_[order_[i]]; c != 0; c &= c - 1) {
        const std::size_t j = position[lowest(c)];
        row[i] |= Mask{1} << j;
        col[j] |= Mask{1} << i;
      }
    const std::array<Mask, N> a_col = col;  // A's own pattern, by columns
    std::size_t nl = 0, nu = 0;
    for (std::size_t k = 0; k < N; ++k) {
      const Mask after_k = ~((Mask{2} << k) - 1);
      const Mask l_rows = col[k] & after_k, u_cols = row[k] & after_k;
      l_begin_[k] = static_cast<Offset>(nl);
      for (Mask r = l_rows; r != 0; r &= r - 1) l_rows_[nl++] = static_cast<Index>(lowest(r));
      u_begin_[k] = static_cast<Offset>(nu);
      for (Mask c = u_cols; c != 0; c &= c - 1) {
        const std::size_t j = lowest(c);
        u_col_[nu] = static_cast<Index>(j);
        u_offset_[nu++] = static_cast<Offset>(j * N + k);
        col[j] |= l_rows;
      }
      for (Mask r = l_rows; r != 0; r &= r - 1) row[lowest(r)] |= u_cols;
    }
    l_begin_[N] = static_cast<Offset>(nl);
    u_begin_[N] = static_cast<Offset>(nu);
    // A's off-diagonal entries (gathered from J) and the fill-in (zeroed), by columns.
    std::size_t ng = 0, nf = 0;
    for (std::size_t j = 0; j < N; ++j) {
      for (Mask r = a_col[j] & ~(Mask{1} << j); r != 0; r &= r - 1) {
        const std::size_t i = lowest(r);
        gather_a_[ng] = static_cast<Offset>(j * N + i);
        gather_j_[ng++] = static_cast<Offset>(std::size_t{order_[i]} * N + order_[j]);
      }
      for (Mask r = col[j] & ~a_col[j]; r != 0; r &= r - 1)
        fill_[nf++] = static_cast<Offset>(j * N + lowest(r));
    }
    gather_count_ = ng;
    fill_count_ = nf;
    // L by rows for the forward solve: row i's columns k < i.
    std::size_t ne = 0;
    for (std::size_t i = 0; i < N; ++i) {
      l_row_begin_[i] = static_cast<Offset>(ne);
      for (Mask c = row[i] & ((Mask{1} << i) - 1); c != 0; c &= c - 1) {
        const std::size_t k = lowest(c);
        l_row_col_[ne] = static_cast<Index>(k);
        l_row_offset_[ne++] = static_cast<Offset>(k * N + i);
      }
    }
    l_row_begin_[N] = static_cast<Offset>(ne);
    analysed_ = true;
  }

  /// The analysed factorisation of diag I - J in a_; false if a pivot is zero or not finite
  /// or the growth exceeds kMaxGrowth.
  bool replay(const double* J, double diag) {
    double a_max = 0;
    for (std::size_t e = 0; e < gather_count_; ++e) {
      const double v = 0.0 - J[gather_j_[e]];
      a_[gather_a_[e]] = v;
      a_max = std::max(a_max, std::fabs(v));
    }
    for (std::size_t k = 0; k < N; ++k) {
      const double v = diag - J[std::size_t{order_[k]} * (N + 1)];
      a_[k * N + k] = v;
      a_max = std::max(a_max, std::fabs(v));
    }
    for (std::size_t e = 0; e < fill_count_; ++e) a_[fill_[e]] = 0.0;
    double u_max = 0;
    for (std::size_t k = 0; k < N; ++k) {
      double* col_k = a_.data() + k * N;
      const double pivot = col_k[k];
      if (!(pivot != 0.0) || !std::isfinite(pivot)) return false;
      const double inv = 1.0 / pivot;
      inv_diag_[k] = inv;
      u_max = std::max(u_max, std::fabs(pivot));
      const std::size_t l0 = l_begin_[k], l1 = l_begin_[k + 1];
      for (std::size_t e = l0; e < l1; ++e) col_k[l_rows_[e]] *= inv;
      for (std::size_t f = u_begin_[k]; f < u_begin_[k + 1]; ++f) {
        double* col_j = a_.data() + std::size_t{u_col_[f]} * N;
        const double ukj = col_j[k];
        u_max = std::max(u_max, std::fabs(ukj));
        for (std::size_t e = l0; e < l1; ++e) {
          const std::size_t i = l_rows_[e];
          col_j[i] -= col_k[i] * ukj;
        }
      }
    }
    return u_max <= kMaxGrowth * a_max;  // false also for a NaN
  }

  bool analysed_ = false;
  bool dense_used_ = false;
  Statistics statistics_{};
  std::array<Mask, N> row_pattern_{};  // analysed pattern of A, columns per row
  // Elimination step k: L's rows l_rows_[l_begin_[k] .. l_begin_[k + 1]), U's columns
  // u_col_[u_begin_[k] ..) at offsets u_offset_ (j N + k) of a_.
  std::array<Index, kStrict + 1> l_rows_{};
  std::array<Index, kStrict + 1> u_col_{};
  std::array<Offset, kStrict + 1> u_offset_{};
  std::array<Offset, N + 1> l_begin_{};
  std::array<Offset, N + 1> u_begin_{};
  // L by rows for the solve.
  std::array<Index, kStrict + 1> l_row_col_{};
  std::array<Offset, kStrict + 1> l_row_offset_{};
  std::array<Offset, N + 1> l_row_begin_{};
  // A's off-diagonal entries: a_[gather_a_[e]] = -J[gather_j_[e]]; fill-in a_[fill_[e]] = 0.
  std::array<Offset, N * N> gather_a_{};
  std::array<Offset, N * N> gather_j_{};
  std::array<Offset, N * N> fill_{};
  std::size_t gather_count_ = 0, fill_count_ = 0;
  std::array<double, N * N> a_{};  // column-major; only the structural entries are used
  std::array<double, N> inv_diag_{};
  std::array<Index, N> order_{};  // order_[k]: the state eliminated at step k
  // The fallback.
  DenseLu<N> dense_{};
  std::array<double, N * N> dense_a_{};
};

}  // namespace afsim
