#pragma once
// EigenNewtonMatrix<N>: the Newton matrix I / (gamma h) - J of a Rosenbrock method
// (rosenbrock_method.hpp) with Eigen's fixed-size PartialPivLU, kept as a well-known reference
// for the project's own matrices (bench/bench_linear_algebra.cpp compares them).
#include <Eigen/Dense>
#include <cmath>
#include <cstddef>

namespace afsim {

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
