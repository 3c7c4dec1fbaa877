#pragma once
// StaticSparseNewtonMatrix<N, Pattern>: the Newton matrix A = diag I - J of a Rosenbrock
// method (J row-major) on a sparsity pattern known when compiling (Pattern::rows, bit masks
// per row, a superset of every J the system produces), factored P A P^T = L U with diagonal
// pivots in the order of sparse_lu_analysis.hpp, analysed by the compiler, with DenseLu<N>
// (partial pivoting) as the fallback.
//
// Why: SparseNewtonMatrix (sparse_newton_matrix.hpp) finds the pattern at run time, so every
// factorisation checks J's non-zeros against it and every operation reads its operands'
// places from the operation lists (loop counters, index loads, bounds). With the pattern a
// compile-time constant, the lists are constants too: gathering A, the elimination and the
// two triangular solves expand (fold expressions over the lists) into straight-line
// multiply-adds on fixed offsets, the code of a hand-written sparse LU of this one pattern.
// The operations and their order are SparseNewtonMatrix's on the same pattern (the same
// numbers, tested), and so are the growth check and the fallback:
// - a zero or non-finite pivot, or max |U| > kMaxGrowth max |A|, rejects the factorisation and
//   DenseLu (partial pivoting) factors A instead (singular exactly when DenseLu says so);
// - the pattern is a promise of the system (for the circulation, model/jacobian_pattern.hpp,
//   checked against its Jacobians by tests/model/test_jacobian_pattern.cpp); builds with
//   assertions check every J against it.
#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <utility>

#include "afsim/solver/dense_lu_newton_matrix.hpp"
#include "afsim/solver/sparse_lu_analysis.hpp"

namespace afsim {

template <std::size_t N, class Pattern>
class StaticSparseNewtonMatrix {
  static_assert(N > 0 && N <= 64, "one 64-bit mask per row");
  static constexpr SymbolicLu<N> kLu = analyse_sparsity<N>(Pattern::rows);

 public:
  static constexpr double kMaxGrowth = 1e4;

  /// Forms diag I - J (J row-major) and factors it; false if it is singular.
  bool factor(const double* jacobian_rowmajor, double diag) {
    const double* J = jacobian_rowmajor;
    assert(inside_pattern(J));
    ++statistics_.factorisations;
    if (eliminate(J, diag)) {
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
    // Forward: y_i = b_order[i] - sum_k<i L_ik y_k, by rows of L.
    for_each<N>([&]<std::size_t I>() {
      constexpr std::size_t begin = kLu.l_row_begin[I], end = kLu.l_row_begin[I + 1];
      double s = b[kLu.order[I]];
      for_each<end - begin>([&]<std::size_t E>() {
        s -= a_[kLu.l_row_offset[begin + E]] * y[kLu.l_row_col[begin + E]];
      });
      y[I] = s;
    });
    // Backward: y_k = (y_k - sum_j>k U_kj y_j) / U_kk, k = N-1 .. 0, U's row k from its end.
    for_each<N>([&]<std::size_t R>() {
      constexpr std::size_t k = N - 1 - R;
      constexpr std::size_t begin = kLu.u_begin[k], end = kLu.u_begin[k + 1];
      double s = y[k];
      for_each<end - begin>([&]<std::size_t E>() {
        constexpr std::size_t e = end - 1 - E;
        s -= a_[kLu.u_offset[e]] * y[kLu.u_col[e]];
      });
      y[k] = s * inv_diag_[k];
    });
    for_each<N>([&]<std::size_t K>() { b[kLu.order[K]] = y[K]; });
  }

  struct Statistics {
    std::int64_t factorisations = 0;
    std::int64_t fallbacks = 0;  ///< to partial pivoting (growth, zero pivot)
  };
  const Statistics& statistics() const { return statistics_; }

  /// Whether every non-zero of J (row-major) lies in Pattern (the diagonal always does).
  static bool inside_pattern(const double* J) {
    for (std::size_t i = 0; i < N; ++i)
      for (std::size_t j = 0; j < N; ++j)
        if (i != j && !((Pattern::rows[i] >> j) & 1u) && J[i * N + j] != 0.0) return false;
    return true;
  }

 private:
  /// f.template operator()<I>() for I = 0 .. M-1, in order.
  template <std::size_t M, class F>
  static void for_each(F&& f) {
    [&]<std::size_t... I>(std::index_sequence<I...>) { (f.template operator()<I>(), ...); }
    (std::make_index_sequence<M>{});
  }

  /// Gaussian elimination without pivoting on the analysed entries (SparseNewtonMatrix's
  /// replay, unrolled); false on a zero or non-finite pivot or a growth above kMaxGrowth.
  bool eliminate(const double* J, double diag) {
    double a_max = 0;
    for_each<kLu.gather_count>([&]<std::size_t E>() {
      const double v = 0.0 - J[kLu.gather_j[E]];
      a_[kLu.gather_a[E]] = v;
      a_max = std::max(a_max, std::fabs(v));
    });
    for_each<N>([&]<std::size_t K>() {
      const double v = diag - J[std::size_t{kLu.order[K]} * (N + 1)];
      a_[K * N + K] = v;
      a_max = std::max(a_max, std::fabs(v));
    });
    for_each<kLu.fill_count>([&]<std::size_t E>() { a_[kLu.fill[E]] = 0.0; });
    double u_max = 0;
    bool pivots_regular = true;
    for_each<N>([&]<std::size_t K>() {
      constexpr std::size_t l0 = kLu.l_begin[K], l1 = kLu.l_begin[K + 1];
      constexpr std::size_t u0 = kLu.u_begin[K], u1 = kLu.u_begin[K + 1];
      const double pivot = a_[K * N + K];
      pivots_regular = pivots_regular && pivot != 0.0 && std::isfinite(pivot);
      const double inv = 1.0 / pivot;
      inv_diag_[K] = inv;
      u_max = std::max(u_max, std::fabs(pivot));
      for_each<l1 - l0>([&]<std::size_t E>() { a_[K * N + kLu.l_rows[l0 + E]] *= inv; });
      for_each<u1 - u0>([&]<std::size_t F>() {
        constexpr std::size_t col_j = std::size_t{kLu.u_col[u0 + F]} * N;
        const double ukj = a_[col_j + K];
        u_max = std::max(u_max, std::fabs(ukj));
        for_each<l1 - l0>([&]<std::size_t E>() {
          constexpr std::size_t i = kLu.l_rows[l0 + E];
          a_[col_j + i] -= a_[K * N + i] * ukj;
        });
      });
    });
    return pivots_regular && u_max <= kMaxGrowth * a_max;  // false also for a NaN
  }

  bool dense_used_ = false;
  Statistics statistics_{};
  std::array<double, N * N> a_{};  // column-major; only the structural entries are used
  std::array<double, N> inv_diag_{};
  DenseLuNewtonMatrix<N> fallback_{};  // partial pivoting, when the diagonal pivots fail
};

}  // namespace afsim
