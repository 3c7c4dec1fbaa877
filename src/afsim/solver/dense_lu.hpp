#pragma once
// LU factorisation with partial pivoting of a small dense N x N matrix of compile-time size,
// stored column-major (element (i, j) at a[j * N + i], SUNDIALS' dense layout):
//   P A = L U,  L unit lower triangular (below the diagonal), U upper triangular (on and
//   above it), both overwriting A; pivot[k] = the row swapped with row k at step k.
// Why not SUNDIALS' own dense solver: at N = 22 its run-time-sized loops cost ~14 000
// instructions per solve (a quarter of all the integration time); with N known at compile
// time and the matrix's zeros skipped, both steps are several times cheaper.
//
// Sparsity: the circulation's Newton matrix has ~70 of 484 entries non-zero and little
// fill-in (25 entries of L, 57 of U at mid-systole). For N <= 64 the factorisation keeps
// the structure as bit masks, one of rows per column and one of columns per row, starting
// from the non-zero entries of A and adding the fill-in of every elimination step (a
// symbolic elimination run alongside the numeric one, as in Gilbert & Peierls' sparse
// partial pivoting): the pivot search visits only the rows that can be non-zero in the
// column, a row swap only the columns either row occupies, the elimination only the
// structural entries of L's column and U's row; the masks of the final L and U then drive
// the triangular solves.
//
// The results are bit-identical to the dense column-oriented algorithm (dense_factor,
// dense_solve; used for N < 8 and N > 64): an entry outside the structure is exactly zero, skipping
// x -= l * u with l or u exactly zero changes no finite x, the pivot search sees the same
// non-zero candidates in the same order (ties go to the first row in both), and every entry
// receives its updates in the same order (the back substitution runs each row's dot product
// over descending columns, the order in which the column-oriented form subtracts). Only the
// sign of a zero may differ. tests/solver/test_dense_lu.cpp checks this bit for bit.
// Both back substitutions multiply by the reciprocal of the pivot (kept from the
// factorisation, where it scales L's column) instead of dividing by it: one rounding apart
// from the division, and a division's latency less on the solve's critical path.
#include <array>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <utility>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace afsim {

template <std::size_t N>
struct DenseLu {
  static_assert(N > 0, "empty matrix");
  std::array<std::size_t, N> pivot{};

  /// Factors `a` in place. Returns 0, or k + 1 if the pivot of column k is exactly zero.
  std::size_t factor(double* a) {
    if constexpr (!kSparse) {
      return dense_factor(a);
    } else {
      std::array<Mask, N>& col = l_;  // rows per column; column k ends as L's rows below k
      std::array<Mask, N>& row = u_;  // columns per row; row k ends as U's columns right of k
      row.fill(0);
      for (std::size_t j = 0; j < N; ++j) {
        const Mask m = nonzero_rows(a + j * N);
        col[j] = m;
        for (Mask r = m; r != 0; r &= r - 1) row[lowest(r)] |= Mask{1} << j;
      }
      for (std::size_t k = 0; k < N; ++k) {
        double* col_k = a + k * N;
        const Mask below_k = ~((Mask{2} << k) - 1);  // rows (or columns) > k
        std::size_t p = k;
        double best = std::fabs(col_k[k]);
        for (Mask r = col[k] & below_k; r != 0; r &= r - 1) {
          const std::size_t i = lowest(r);
          const double v = std::fabs(col_k[i]);
          if (v > best) best = v, p = i;
        }
        pivot[k] = p;
        if (best == 0.0) return k + 1;
        if (p != k) {
          const Mask kp = (Mask{1} << k) | (Mask{1} << p);
          for (Mask c = row[k] | row[p]; c != 0; c &= c - 1) {
            const std::size_t j = lowest(c);
            std::swap(a[j * N + k], a[j * N + p]);
            const Mask m = col[j];
            col[j] = m ^ (((m >> k) ^ (m >> p)) & 1u) * kp;
          }
          std::swap(row[k], row[p]);
        }
        const double inv = 1.0 / col_k[k];
        inv_diag_[k] = inv;
        const Mask l_rows = col[k] & below_k;
        const Mask u_cols = row[k] & below_k;
        for (Mask r = l_rows; r != 0; r &= r - 1) col_k[lowest(r)] *= inv;
        for (Mask c = u_cols; c != 0; c &= c - 1) {
          const std::size_t j = lowest(c);
          double* col_j = a + j * N;
          const double ukj = col_j[k];
          for (Mask r = l_rows; r != 0; r &= r - 1) {
            const std::size_t i = lowest(r);
            col_j[i] -= col_k[i] * ukj;
          }
          col[j] |= l_rows;
        }
        for (Mask r = l_rows; r != 0; r &= r - 1) row[lowest(r)] |= u_cols;
      }
      for (std::size_t k = 0; k < N; ++k) {
        const Mask below_k = ~((Mask{2} << k) - 1);
        col[k] &= below_k;
        row[k] &= below_k;
      }
      return 0;
    }
  }

  /// Solves A x = b with the factors of `a` (from the last successful factor()); b is
  /// overwritten by x.
  void solve(const double* a, double* b) const {
    for (std::size_t k = 0; k < N; ++k) {
      if (pivot[k] != k) std::swap(b[k], b[pivot[k]]);
    }
    if constexpr (!kSparse) {
      dense_solve(a, b);
    } else {
      for (std::size_t k = 0; k < N; ++k) {
        const double bk = b[k];
        const double* col_k = a + k * N;
        for (Mask r = l_[k]; r != 0; r &= r - 1) {
          const std::size_t i = lowest(r);
          b[i] -= col_k[i] * bk;
        }
      }
      for (std::size_t k = N; k-- > 0;) {
        double s = b[k];
        for (Mask c = u_[k]; c != 0;) {  // columns in descending order
          const std::size_t j = highest(c);
          c ^= Mask{1} << j;
          s -= a[j * N + k] * b[j];
        }
        b[k] = s * inv_diag_[k];
      }
    }
  }

 private:
  // Masks of 64 bits; below N = 8 the dense loops are as cheap (and GCC 12 cannot see that
  // a mask's bits stay below N, -Warray-bounds).
  static constexpr bool kSparse = N >= 8 && N <= 64;
  using Mask = std::uint64_t;

  static std::size_t lowest(Mask m) { return static_cast<std::size_t>(std::countr_zero(m)); }
  static std::size_t highest(Mask m) { return static_cast<std::size_t>(63 - std::countl_zero(m)); }

  /// Bit i set where col[i] != 0 (NaN counts as non-zero).
  static Mask nonzero_rows(const double* col) {
    Mask m = 0;
    std::size_t i = 0;
#if defined(__SSE2__)
    const __m128d zero = _mm_setzero_pd();
    for (; i + 2 <= N; i += 2) {
      const int bits = _mm_movemask_pd(_mm_cmpneq_pd(_mm_loadu_pd(col + i), zero));
      m |= static_cast<Mask>(bits) << i;
    }
#endif
    for (; i < N; ++i) m |= static_cast<Mask>(col[i] != 0.0) << i;
    return m;
  }

  /// The dense algorithm (the reference of the sparse one, and the one for N > 64).
  std::size_t dense_factor(double* a) {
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
        if (ukj == 0.0) continue;  // most of this sparse Jacobian's entries
        for (std::size_t i = k + 1; i < N; ++i) col_j[i] -= col_k[i] * ukj;
      }
    }
    return 0;
  }

  static void dense_solve(const double* a, double* b) {
    for (std::size_t k = 0; k < N; ++k) {
      const double bk = b[k];
      if (bk == 0.0) continue;
      const double* col_k = a + k * N;
      for (std::size_t i = k + 1; i < N; ++i) b[i] -= col_k[i] * bk;
    }
    for (std::size_t k = N; k-- > 0;) {
      const double* col_k = a + k * N;
      b[k] *= 1.0 / col_k[k];
      const double bk = b[k];
      if (bk == 0.0) continue;
      for (std::size_t i = 0; i < k; ++i) b[i] -= col_k[i] * bk;
    }
  }

  // After a successful factor(): l_[k] the rows > k of L's column k, u_[k] the columns > k
  // of U's row k (structurally non-zero), inv_diag_[k] = 1 / u_kk.
  std::array<Mask, kSparse ? N : 1> l_{};
  std::array<Mask, kSparse ? N : 1> u_{};
  std::array<double, kSparse ? N : 1> inv_diag_{};
};

}  // namespace afsim
