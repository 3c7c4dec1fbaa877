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
// - Analysis (sparse_lu_analysis.hpp): the elimination order (independent sets of low
//   degree, which roughly halves the loop of compartments at every level), then symbolic
//   Gaussian elimination of P A P^T in that order (column k's rows below k, row k's columns
//   right of k, fill-in added), giving the entries of L and U.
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
#include <cmath>
#include <cstddef>
#include <cstdint>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "afsim/solver/dense_lu_newton_matrix.hpp"
#include "afsim/solver/sparse_lu_analysis.hpp"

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
    return fallback_.factor(J, diag);
  }

  /// b <- (diag I - J)^-1 b with the last successful factorisation.
  void solve(double* b) const {
    if (dense_used_) {
      fallback_.solve(b);
      return;
    }
    std::array<double, N> y;  // in the elimination order
    for (std::size_t i = 0; i < N; ++i) {
      double s = b[sym_.order[i]];
      for (std::size_t e = sym_.l_row_begin[i]; e < sym_.l_row_begin[i + 1]; ++e)
        s -= a_[sym_.l_row_offset[e]] * y[sym_.l_row_col[e]];
      y[i] = s;
    }
    for (std::size_t k = N; k-- > 0;) {
      double s = y[k];
      for (std::size_t e = sym_.u_begin[k + 1]; e-- > sym_.u_begin[k];)
        s -= a_[sym_.u_offset[e]] * y[sym_.u_col[e]];
      y[k] = s * inv_diag_[k];
    }
    for (std::size_t k = 0; k < N; ++k) b[sym_.order[k]] = y[k];
  }

  struct Statistics {
    std::int64_t factorisations = 0;
    std::int64_t fallbacks = 0;  ///< to partial pivoting (growth, zero pivot)
    std::int64_t analyses = 0;
  };
  const Statistics& statistics() const { return statistics_; }

 private:
  using Mask = std::uint64_t;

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

  /// The operation lists of row_pattern_ (sparse_lu_analysis.hpp).
  void analyse() {
    ++statistics_.analyses;
    sym_ = analyse_sparsity<N>(row_pattern_);
    analysed_ = true;
  }

  /// The analysed factorisation of diag I - J in a_; false if a pivot is zero or not finite
  /// or the growth exceeds kMaxGrowth.
  bool replay(const double* J, double diag) {
    double a_max = 0;
    for (std::size_t e = 0; e < sym_.gather_count; ++e) {
      const double v = 0.0 - J[sym_.gather_j[e]];
      a_[sym_.gather_a[e]] = v;
      a_max = std::max(a_max, std::fabs(v));
    }
    for (std::size_t k = 0; k < N; ++k) {
      const double v = diag - J[std::size_t{sym_.order[k]} * (N + 1)];
      a_[k * N + k] = v;
      a_max = std::max(a_max, std::fabs(v));
    }
    for (std::size_t e = 0; e < sym_.fill_count; ++e) a_[sym_.fill[e]] = 0.0;
    double u_max = 0;
    for (std::size_t k = 0; k < N; ++k) {
      double* col_k = a_.data() + k * N;
      const double pivot = col_k[k];
      if (!(pivot != 0.0) || !std::isfinite(pivot)) return false;
      const double inv = 1.0 / pivot;
      inv_diag_[k] = inv;
      u_max = std::max(u_max, std::fabs(pivot));
      const std::size_t l0 = sym_.l_begin[k], l1 = sym_.l_begin[k + 1];
      for (std::size_t e = l0; e < l1; ++e) col_k[sym_.l_rows[e]] *= inv;
      for (std::size_t f = sym_.u_begin[k]; f < sym_.u_begin[k + 1]; ++f) {
        double* col_j = a_.data() + std::size_t{sym_.u_col[f]} * N;
        const double ukj = col_j[k];
        u_max = std::max(u_max, std::fabs(ukj));
        for (std::size_t e = l0; e < l1; ++e) {
          const std::size_t i = sym_.l_rows[e];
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
  SymbolicLu<N> sym_{};                // the operation lists of row_pattern_
  std::array<double, N * N> a_{};      // column-major; only the structural entries are used
  std::array<double, N> inv_diag_{};
  DenseLuNewtonMatrix<N> fallback_{};  // partial pivoting, when the diagonal pivots fail
};

}  // namespace afsim
