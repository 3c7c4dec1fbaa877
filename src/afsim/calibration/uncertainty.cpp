#include "afsim/calibration/uncertainty.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <tuple>
#include <utility>

#include "afsim/rhythm/random_stream.hpp"

namespace afsim {

namespace {

using RowMajorMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// 1.96: the two-sided 95 % quantile of the normal; 1.645: the one-sided one.
constexpr double kTwoSided95 = 1.959963984540054, kOneSided95 = 1.6448536269514722;

/// The interval of x +- k sd in c's scale (see the header), clipped to the bounds.
std::pair<double, double> interval(const CalibrationParameter& c, double x, double sd, double k) {
  double lo = x - k * sd, hi = x + k * sd;
  if (c.scale == ParameterScale::log && x > 0) {
    lo = x * std::exp(-k * sd / x);
    hi = x * std::exp(k * sd / x);
  }
  return {std::clamp(lo, c.lower, c.upper), std::clamp(hi, c.lower, c.upper)};
}

}  // namespace

ParameterUncertainty unknown_uncertainty(std::size_t n) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  ParameterUncertainty u;
  u.sd.assign(n, nan), u.lower95.assign(n, nan), u.upper95.assign(n, nan);
  u.at_bound.assign(n, false);
  u.covariance.assign(n * n, nan), u.correlation.assign(n * n, nan);
  u.weakest_direction.assign(n, nan);
  u.condition = nan;
  return u;
}

ParameterUncertainty gauss_newton_uncertainty(const CalibrationFile& file, const FitResult& r) {
  const auto n = static_cast<Eigen::Index>(file.parameters.size());
  const auto m = static_cast<Eigen::Index>(file.targets.size());
  if (r.jacobian.size() != static_cast<std::size_t>(m * n) ||
      r.estimate.size() != file.parameters.size())
    throw std::invalid_argument("gauss_newton_uncertainty: no Jacobian at the estimate");
  const double inf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const Eigen::Map<const RowMajorMatrix> J(r.jacobian.data(), m, n);
  const Eigen::MatrixXd A = J.transpose() * J;
  const Eigen::VectorXd scale = A.diagonal().cwiseSqrt();
  ParameterUncertainty u;
  const std::size_t nn = file.parameters.size();
  u.sd.assign(nn, inf);
  u.lower95.assign(nn, -inf);
  u.upper95.assign(nn, inf);
  u.at_bound.assign(nn, false);
  u.covariance.assign(nn * nn, nan);
  u.correlation.assign(nn * nn, nan);
  u.weakest_direction.assign(nn, nan);
  for (std::size_t j = 0; j < nn; ++j)
    u.at_bound[j] = near_bound(file.parameters[j], r.estimate[j]);
  if (!(scale.array() > 0).all()) {
    u.condition = inf;
    u.singular = true;
    return u;
  }
  // Identifiability from every parameter, at a bound or not: can the targets tell them apart?
  const Eigen::MatrixXd R = scale.asDiagonal().inverse() * A * scale.asDiagonal().inverse();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(R);
  const Eigen::VectorXd& lambda = eigen.eigenvalues();  // ascending
  u.condition = lambda(0) > 0 ? lambda(n - 1) / lambda(0) : inf;
  for (Eigen::Index j = 0; j < n; ++j)
    u.weakest_direction[static_cast<std::size_t>(j)] = eigen.eigenvectors()(j, 0);
  u.identifiable = u.condition <= kIdentifiableCondition;
  u.singular = !(u.condition <= kSingularCondition);
  if (u.singular) return u;

  // The covariance of the free parameters, those at a bound held there.
  std::vector<Eigen::Index> free;
  for (Eigen::Index j = 0; j < n; ++j)
    if (!u.at_bound[static_cast<std::size_t>(j)]) free.push_back(j);
  const auto f = static_cast<Eigen::Index>(free.size());
  Eigen::MatrixXd Rf(f, f);
  for (Eigen::Index a = 0; a < f; ++a)
    for (Eigen::Index b = 0; b < f; ++b) Rf(a, b) = R(free[a], free[b]);
  Eigen::MatrixXd Rf_inverse(f, f);
  if (f > 0) {  // (Eigen's eigensolver does not take an empty matrix: every parameter at a bound)
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen_free(Rf);
    Rf_inverse = eigen_free.eigenvectors() * eigen_free.eigenvalues().cwiseInverse().asDiagonal() *
                 eigen_free.eigenvectors().transpose();
  }
  std::fill(u.covariance.begin(), u.covariance.end(), 0.0);
  for (Eigen::Index a = 0; a < f; ++a) {
    const auto j = static_cast<std::size_t>(free[a]);
    u.sd[j] = std::sqrt(Rf_inverse(a, a)) / scale(free[a]);
    std::tie(u.lower95[j], u.upper95[j]) =
        interval(file.parameters[j], r.estimate[j], u.sd[j], kTwoSided95);
    for (Eigen::Index b = 0; b < f; ++b) {
      const auto k = static_cast<std::size_t>(free[b]);
      u.covariance[j * nn + k] = Rf_inverse(a, b) / (scale(free[a]) * scale(free[b]));
      u.correlation[j * nn + k] = Rf_inverse(a, b) / std::sqrt(Rf_inverse(a, a) * Rf_inverse(b, b));
    }
  }
  for (std::size_t j = 0; j < nn; ++j) {
    if (!u.at_bound[j]) continue;
    const auto& c = file.parameters[j];
    u.sd[j] = 1 / scale(static_cast<Eigen::Index>(j));  // conditional on the others
    u.correlation[j * nn + j] = 1;
    const auto [lo, hi] = interval(c, r.estimate[j], u.sd[j], kOneSided95);
    const bool at_lower = to_unit(c, r.estimate[j]) < 0.5;
    u.lower95[j] = at_lower ? c.lower : lo;
    u.upper95[j] = at_lower ? hi : c.upper;
  }
  return u;
}

std::vector<std::vector<double>> posterior_samples(const CalibrationFile& file,
                                                   const std::vector<double>& estimate,
                                                   const ParameterUncertainty& u, std::size_t count,
                                                   std::uint64_t seed) {
  const std::size_t n = file.parameters.size();
  if (estimate.size() != n || u.covariance.size() != n * n)
    throw std::invalid_argument("posterior_samples: one estimate and covariance per parameter");
  if (u.singular || std::any_of(u.covariance.begin(), u.covariance.end(),
                                [](double v) { return !std::isfinite(v); }))
    throw std::runtime_error(
        "posterior samples: the covariance of the estimate is singular or unknown (the targets "
        "do not identify the parameters): no samples can be drawn");
  // In each parameter's scale: y = x (linear) or ln x (log), dy/dx = 1 or 1/x.
  Eigen::VectorXd centre(static_cast<Eigen::Index>(n)), slope(static_cast<Eigen::Index>(n));
  for (std::size_t j = 0; j < n; ++j) {
    const bool log = file.parameters[j].scale == ParameterScale::log;
    centre(static_cast<Eigen::Index>(j)) = log ? std::log(estimate[j]) : estimate[j];
    slope(static_cast<Eigen::Index>(j)) = log ? 1 / estimate[j] : 1.0;
  }
  const Eigen::Map<const RowMajorMatrix> C(u.covariance.data(), static_cast<Eigen::Index>(n),
                                           static_cast<Eigen::Index>(n));
  const Eigen::MatrixXd Cy = slope.asDiagonal() * C * slope.asDiagonal();
  // C is positive semi-definite (rows of parameters at a bound are 0): the symmetric square
  // root from its eigen-decomposition, negative round-off eigenvalues taken as 0.
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(Cy);
  const Eigen::MatrixXd root = eigen.eigenvectors() *
                               eigen.eigenvalues().cwiseMax(0.0).cwiseSqrt().asDiagonal() *
                               eigen.eigenvectors().transpose();
  RandomStream rng(seed, 0x504f5354);  // "POST"
  std::vector<std::vector<double>> out;
  out.reserve(count);
  std::size_t draws = 0;
  Eigen::VectorXd e(static_cast<Eigen::Index>(n));
  while (out.size() < count) {
    if (++draws > 100 * count + 1000)
      throw std::runtime_error(
          "posterior samples: fewer than 1 draw in 100 falls inside the bounds (the "
          "uncertainty is far wider than the ranges: fix or measure a parameter first)");
    for (Eigen::Index j = 0; j < e.size(); ++j) e(j) = rng.standard_normal();
    const Eigen::VectorXd y = centre + root * e;
    std::vector<double> x(n);
    bool inside = true;
    for (std::size_t j = 0; j < n && inside; ++j) {
      const auto& c = file.parameters[j];
      x[j] = u.at_bound[j]                    ? estimate[j]
             : c.scale == ParameterScale::log ? std::exp(y(static_cast<Eigen::Index>(j)))
                                              : y(static_cast<Eigen::Index>(j));
      inside = x[j] >= c.lower && x[j] <= c.upper;
    }
    if (inside) out.push_back(std::move(x));
  }
  return out;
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
