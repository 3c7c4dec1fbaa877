#pragma once
// LU factorisation with partial pivoting of a small dense N x N matrix of compile-time size,
// stored column-major (element (i, j) at a[j * N + i], SUNDIALS' dense layout):
//   P A = L U,  L unit lower triangular (below the diagonal), U upper triangular (on and
//   above it), both overwriting A; pivot[k] = the row swapped with row k at step k.
// Why not SUNDIALS' own dense solver: at N = 22 its run-time-sized loops cost ~14 000
// instructions per solve (a quarter of all the integration time); with N known at compile
// time and the Jacobian's zeros skipped in the elimination, both steps are several times
// cheaper. The results are the same up to rounding (tests/solver/test_dense_lu.cpp).
#include <array>
#include <cmath>
#include <cstddef>

namespace afsim {

template <std::size_t N>
struct DenseLu {
  std::array<std::size_t, N> pivot{};

  /// Factors `a` in place. Returns 0, or k + 1 if the pivot of column k is exactly zero.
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
        if (ukj == 0.0) continue;  // most of this sparse Jacobian's entries
        for (std::size_t i = k + 1; i < N; ++i) col_j[i] -= col_k[i] * ukj;
      }
    }
    return 0;
  }

  /// Solves A x = b with the factors of `a`; b is overwritten by x.
  void solve(const double* a, double* b) const {
    for (std::size_t k = 0; k < N; ++k) {
      if (pivot[k] != k) std::swap(b[k], b[pivot[k]]);
    }
    for (std::size_t k = 0; k < N; ++k) {
      const double bk = b[k];
      if (bk == 0.0) continue;
      const double* col_k = a + k * N;
      for (std::size_t i = k + 1; i < N; ++i) b[i] -= col_k[i] * bk;
    }
    for (std::size_t k = N; k-- > 0;) {
      const double* col_k = a + k * N;
      b[k] /= col_k[k];
      const double bk = b[k];
      if (bk == 0.0) continue;
      for (std::size_t i = 0; i < k; ++i) b[i] -= col_k[i] * bk;
    }
  }
};

}  // namespace afsim
