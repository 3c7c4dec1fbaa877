#include "afsim/calibration/uncertainty.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace afsim {

ParameterUncertainty gauss_newton_uncertainty(const CalibrationFile& file, const FitResult& r) {
  const auto n = static_cast<Eigen::Index>(file.parameters.size());
  const auto m = static_cast<Eigen::Index>(file.targets.size());
  if (r.jacobian.size() != static_cast<std::size_t>(m * n) ||
      r.estimate.size() != file.parameters.size())
    throw std::invalid_argument("gauss_newton_uncertainty: no Jacobian at the estimate");
  const double inf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> J(
      r.jacobian.data(), m, n);
  const Eigen::MatrixXd A = J.transpose() * J;
  const Eigen::VectorXd scale = A.diagonal().cwiseSqrt();
  ParameterUncertainty u;
  const std::size_t nn = file.parameters.size();
  u.sd.assign(nn, inf);
  u.lower95.assign(nn, -inf);
  u.upper95.assign(nn, inf);
  u.correlation.assign(nn * nn, nan);
  u.weakest_direction.assign(nn, nan);
  if ((scale.array() > 0).all()) {
    const Eigen::MatrixXd R = scale.asDiagonal().inverse() * A * scale.asDiagonal().inverse();
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(R);
    const Eigen::VectorXd& lambda = eigen.eigenvalues();  // ascending
    u.condition = lambda(0) > 0 ? lambda(n - 1) / lambda(0) : inf;
    for (Eigen::Index j = 0; j < n; ++j)
      u.weakest_direction[static_cast<std::size_t>(j)] = eigen.eigenvectors()(j, 0);
    u.identifiable = u.condition <= kIdentifiableCondition;
    u.singular = !(u.condition <= kSingularCondition);
    if (!u.singular) {
      const Eigen::MatrixXd R_inverse = eigen.eigenvectors() * lambda.cwiseInverse().asDiagonal() *
                                        eigen.eigenvectors().transpose();
      for (Eigen::Index j = 0; j < n; ++j) {
        const auto jj = static_cast<std::size_t>(j);
        u.sd[jj] = std::sqrt(R_inverse(j, j)) / scale(j);
        u.lower95[jj] = r.estimate[jj] - 1.96 * u.sd[jj];
        u.upper95[jj] = r.estimate[jj] + 1.96 * u.sd[jj];
        for (Eigen::Index k = 0; k < n; ++k)
          u.correlation[jj * nn + static_cast<std::size_t>(k)] =
              R_inverse(j, k) / std::sqrt(R_inverse(j, j) * R_inverse(k, k));
      }
    }
  } else {
    u.condition = inf;
    u.singular = true;
  }
  return u;
}

std::string weakest_direction_words(const CalibrationFile& file, const ParameterUncertainty& u) {
  double largest = 0;
  for (const double v : u.weakest_direction) {
    if (!std::isfinite(v)) return {};
    largest = std::max(largest, std::abs(v));
  }
  if (!(largest > 0)) return {};
  std::vector<std::size_t> members;
  for (std::size_t j = 0; j < u.weakest_direction.size(); ++j)
    if (std::abs(u.weakest_direction[j]) >= 0.5 * largest) members.push_back(j);
  if (members.size() == 1)
    return file.parameters[members[0]].key + " barely moves the targets: fix it or add a target";
  bool same_sign = true;
  for (const std::size_t j : members)
    same_sign = same_sign && (u.weakest_direction[j] > 0) == (u.weakest_direction[members[0]] > 0);
  std::string names;
  for (std::size_t k = 0; k < members.size(); ++k)
    names += (k == 0                    ? ""
              : k + 1 == members.size() ? " and "
                                        : ", ") +
             file.parameters[members[k]].key;
  return names + (same_sign ? " move together" : " trade off") + ": fix or measure one";
}

}  // namespace afsim
