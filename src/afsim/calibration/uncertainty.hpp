#pragma once
// What the data say about the estimate (issue 18 step 3; docs/calibration.md): the
// Gauss-Newton (Laplace) approximation of the parameters' covariance at the estimate,
//   C = (J^T J)^-1,   J_ij = d r_i / d x_j   (r_i = (model_i - value_i) / sd_i),
// so the targets' SDs are taken as known (no rescaling by the residuals). From C: each
// parameter's SD and 95 % interval, the correlation matrix, and the condition number of J^T J
// after scaling it to unit diagonal (units do not count, only how nearly two parameters'
// effects on the targets coincide). Above kIdentifiableCondition the parameters are flagged as
// not identifiable from these targets; above kSingularCondition the matrix counts as singular
// and the SDs are infinite.
//
// Intervals: a linear parameter's is estimate +- 1.96 SD; a log parameter's is symmetric in
// ln x (x exp(-+1.96 SD/x), the delta method: the SD of ln x is SD/x), so it never reaches 0.
// A parameter whose estimate lies at a bound (within 1 % of its range, near_bound) is where the
// Laplace approximation does not hold: it is held at the bound for the covariance of the
// others (C from J's other columns), its SD is its conditional SD 1/sqrt((J^T J)_jj) and its
// interval one-sided, from the bound inwards by 1.645 SD (one-sided 95 %); its correlations are
// nan. Every interval is clipped to the parameter's bounds (the box is what the file admits).
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "afsim/calibration/calibration_file.hpp"
#include "afsim/calibration/fit.hpp"

namespace afsim {

/// Above this condition of the unit-diagonal J^T J the targets do not identify the parameters:
/// the weakest combination is constrained sqrt(1e3) ~ 32 times less than the strongest; for two
/// parameters it is a correlation of 0.998. Two resistances in series measure 3e4 with
/// finite-difference noise (tests/calibration/test_calibration_fit.cpp), identifiable pairs a
/// few units.
inline constexpr double kIdentifiableCondition = 1e3;
/// Above this condition J^T J is singular to working precision: the SDs are infinite.
inline constexpr double kSingularCondition = 1e12;

struct ParameterUncertainty {
  std::vector<double> sd;                ///< per parameter, natural units (inf if singular)
  std::vector<double> lower95, upper95;  ///< the 95 % interval (see above; +-inf if singular)
  std::vector<bool> at_bound;            ///< the estimate within 1 % of the range of a bound
  /// n x n, row-major, natural units: the free parameters' covariance (rows and columns of a
  /// parameter at a bound are 0; nan if singular).
  std::vector<double> covariance;
  std::vector<double> correlation;  ///< n x n, row-major (nan if singular or at a bound)
  double condition = 0;             ///< of the unit-diagonal J^T J (inf if a column is 0)
  bool identifiable = false;        ///< condition <= kIdentifiableCondition
  bool singular = false;            ///< condition > kSingularCondition
  /// The unit-diagonal J^T J's eigenvector of its smallest eigenvalue: the combination of the
  /// (scaled) parameters the targets constrain least.
  std::vector<double> weakest_direction;
};

/// The weakest direction in words: the parameters that take part in it (a component at least
/// half the largest), "A and B move together" (components of one sign: more of one with more
/// of the other changes the targets little) or "A and B trade off" (opposite signs: more of one
/// and less of the other), then ": fix or measure one". Empty if the direction is undefined.
std::string weakest_direction_words(const CalibrationFile& file, const ParameterUncertainty& u);

/// From result.jacobian (std::invalid_argument if it is empty or not targets x parameters).
ParameterUncertainty gauss_newton_uncertainty(const CalibrationFile& file, const FitResult& result);

/// Every number nan (no Jacobian at the estimate: e.g. a fit that never moved).
ParameterUncertainty unknown_uncertainty(std::size_t parameters);

/// `count` parameter sets drawn from the Laplace approximation: normal with covariance C around
/// the estimate, in each parameter's scale (x linear, ln x log: C transformed by the delta
/// method), parameters at a bound held at their estimate, truncated to the bounds (a draw outside
/// is drawn again). RandomStream(seed, stream "POSTERIOR"), so a seed gives the same sets.
/// Throws std::runtime_error when the covariance is singular or unknown, or when fewer than 1
/// draw in 100 falls inside the bounds.
std::vector<std::vector<double>> posterior_samples(const CalibrationFile& file,
                                                   const std::vector<double>& estimate,
                                                   const ParameterUncertainty& u, std::size_t count,
                                                   std::uint64_t seed);

}  // namespace afsim
