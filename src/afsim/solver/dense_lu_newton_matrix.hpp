#pragma once
// DenseLuNewtonMatrix<N>: the Newton matrix I / (gamma h) - J of a Rosenbrock method
// (rosenbrock_method.hpp) with partial pivoting, for any pattern, on the project's DenseLu<N>.
// It is also the fallback of the sparse ones (sparse_newton_matrix.hpp,
// static_sparse_newton_matrix.hpp) when their diagonal pivots fail; rosenbrock_method.hpp
// compares the costs of all of them.
#include <array>
#include <cstddef>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "afsim/solver/dense_lu.hpp"

namespace afsim {

/// I / (gamma h) - J with the project's DenseLu<N> (column-major, skips zeros of the matrix).
template <std::size_t N>
class DenseLuNewtonMatrix {
 public:
  /// Forms diag I - J (J row-major) and factors it; false if a pivot is zero.
  bool factor(const double* jacobian_rowmajor, double diag) {
    const double* J = jacobian_rowmajor;
    std::size_t i = 0;
#if defined(__SSE2__)
    // The transpose in 2 x 2 blocks: rows i, i + 1 of J, columns j, j + 1, into columns j,
    // j + 1 of a_, rows i, i + 1 (0 - x as in the scalar loop, so the zeros keep their sign).
    const __m128d zero = _mm_setzero_pd();
    for (; i + 2 <= N; i += 2) {
      std::size_t j = 0;
      for (; j + 2 <= N; j += 2) {
        const __m128d r0 = _mm_loadu_pd(J + i * N + j), r1 = _mm_loadu_pd(J + (i + 1) * N + j);
        _mm_storeu_pd(a_.data() + j * N + i, _mm_sub_pd(zero, _mm_unpacklo_pd(r0, r1)));
        _mm_storeu_pd(a_.data() + (j + 1) * N + i, _mm_sub_pd(zero, _mm_unpackhi_pd(r0, r1)));
      }
      for (; j < N; ++j) {
        a_[j * N + i] = 0.0 - J[i * N + j];
        a_[j * N + i + 1] = 0.0 - J[(i + 1) * N + j];
      }
    }
#endif
    for (; i < N; ++i)
      for (std::size_t j = 0; j < N; ++j) a_[j * N + i] = 0.0 - J[i * N + j];
    for (std::size_t k = 0; k < N; ++k) a_[k * N + k] = diag - J[k * N + k];
    return lu_.factor(a_.data()) == 0;
  }
  /// b <- (diag I - J)^-1 b.
  void solve(double* b) const { lu_.solve(a_.data(), b); }

 private:
  std::array<double, N * N> a_{};
  DenseLu<N> lu_;
};

}  // namespace afsim
