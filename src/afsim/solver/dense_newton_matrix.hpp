#pragma once
// Newton matrices I / (gamma h) - J of a Rosenbrock method (rosenbrock_method.hpp) with partial
// pivoting, for any pattern: DenseLuNewtonMatrix<N> (the project's DenseLu<N>) and
// EigenNewtonMatrix<N> (Eigen's fixed-size PartialPivLU). The sparse ones are
// sparse_newton_matrix.hpp (pattern found at run time) and static_sparse_newton_matrix.hpp
// (pattern known when compiling); rosenbrock_method.hpp compares their costs.
#include <Eigen/Dense>
#include <array>
#include <cmath>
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

/// I / (gamma h) - J with Eigen's fixed-size PartialPivLU.
template <std::size_t N>
class EigenNewtonMatrix {
  using Matrix = Eigen::Matrix<double, static_cast<int>(N), static_cast<int>(N)>;
  using RowMajorMatrix =
      Eigen::Matrix<double, static_cast<int>(N), static_cast<int>(N), Eigen::RowMajor>;
  using Vector = Eigen::Matrix<double, static_cast<int>(N), 1>;

 public:
  bool factor(const double* jacobian_rowmajor, double diag) {
    const Eigen::Map<const RowMajorMatrix> jac(jacobian_rowmajor);
    lu_.compute(diag * Matrix::Identity() - jac);
    // PartialPivLU does not report singularity: a zero (or non-finite) pivot on U's diagonal.
    const auto u_diag = lu_.matrixLU().diagonal();
    for (Eigen::Index k = 0; k < u_diag.size(); ++k)
      if (!(std::fabs(u_diag[k]) > 0.0) || !std::isfinite(u_diag[k])) return false;
    return true;
  }
  void solve(double* b) const {
    Eigen::Map<Vector> v(b);
    const Vector x = lu_.solve(v);  // a copy: the solve must not alias its right-hand side
    v = x;
  }

 private:
  Eigen::PartialPivLU<Matrix> lu_;
};

}  // namespace afsim
