#pragma once
// What the data say about the estimate (issue 18 step 3, first part; docs/calibration.md): the
// Gauss-Newton (Laplace) approximation of the parameters' covariance at the estimate,
//   C = (J^T J)^-1,   J_ij = d r_i / d x_j   (r_i = (model_i - value_i) / sd_i),
// so the targets' SDs are taken as known (no rescaling by the residuals). From C: each
// parameter's SD and 95 % interval (estimate +- 1.96 SD), the correlation matrix, and the
// condition number of J^T J after scaling it to unit diagonal (units do not count, only how
// nearly two parameters' effects on the targets coincide). Above kIdentifiableCondition the
// parameters are flagged as not identifiable from these targets; above kSingularCondition
// the matrix counts as singular and the SDs are infinite.
#include <cstddef>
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
  std::vector<double> lower95, upper95;  ///< estimate -+ 1.96 sd (+-inf if singular)
  std::vector<double> correlation;       ///< n x n, row-major (nan if singular)
  double condition = 0;                  ///< of the unit-diagonal J^T J (inf if a column is 0)
  bool identifiable = false;             ///< condition <= kIdentifiableCondition
  bool singular = false;                 ///< condition > kSingularCondition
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

}  // namespace afsim
