#pragma once
// The fit of a calibration (docs/calibration.md): weighted least squares on the residuals
// r = (model - value) / sd of every target (residuals.hpp), minimised by bound-constrained
// Levenberg-Marquardt (Ceres Solver's trust-region LM, dense QR).
//
// The optimiser works on normalised coordinates z in [0, 1]: x = lower + z (upper - lower) on a
// linear scale, x = lower (upper / lower)^z on a log scale, so the bounds are the box [0, 1]^n.
// The Jacobian is a forward difference in z with the step FitSettings::step (a fraction of the
// range; backward at the upper bound, so no evaluation leaves the bounds): one evaluation per
// parameter, each a full set of simulations, the columns on FitOptions::threads threads. An
// evaluation whose loader or simulation fails is a failed step (the cost function returns false:
// Ceres shrinks the trust region and tries a shorter step), recorded in the history, never a crash;
// a failure at the start is reported.
#include <atomic>
#include <cstddef>
#include <functional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "afsim/calibration/calibration_file.hpp"
#include "afsim/calibration/residuals.hpp"

namespace afsim {

/// One evaluation in the order the fit made them.
struct FitEvaluation {
  enum class Kind { point, jacobian_column };
  Kind kind = Kind::point;
  std::size_t column = 0;  ///< jacobian_column: which parameter was stepped
  Evaluation evaluation;
};
const char* to_string(FitEvaluation::Kind);

/// The fit could not start: the evaluation at the start point failed (a simulation failure,
/// not an input error: commands exit with 1).
class FitFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
  FitFailure(const std::string& what, std::vector<FitEvaluation> evaluations)
      : std::runtime_error(what), history(std::move(evaluations)) {}
  std::vector<FitEvaluation> history;  ///< the evaluations made (the failed start among them)
};

struct FitOptions {
  /// Threads for the Jacobian's columns (each column's simulations on one thread); the results
  /// do not depend on it (every evaluation is deterministic: one seed, one stream).
  int threads = 1;
  const std::atomic<bool>* cancel = nullptr;  ///< Interrupted is thrown when set
  /// After every evaluation: how many so far and the one just made (on the calling thread).
  std::function<void(std::size_t count, const FitEvaluation&)> on_evaluation;
};

struct FitResult {
  std::vector<double> start;     ///< parameter values (file order)
  std::vector<double> estimate;  ///< the best point found
  Evaluation at_start, at_estimate;
  /// d r_i / d x_j at the estimate (targets x parameters, row-major), natural units: the
  /// forward differences of the last Jacobian evaluation there (empty if none was made).
  std::vector<double> jacobian;
  int iterations = 0;
  std::size_t failed_evaluations = 0;
  bool converged = false;   ///< Ceres' termination is CONVERGENCE
  std::string termination;  ///< Ceres' message
  std::vector<FitEvaluation> history;
};

/// Fits the file's parameters to its targets from their start values. Throws FitFailure when
/// the start point itself fails (with its message), Interrupted when options.cancel is set.
FitResult fit_calibration(const CalibrationFile& file, const FitOptions& options = {});
/// The same from the parameter values `start` (file order, inside the bounds).
FitResult fit_calibration(const CalibrationFile& file, const FitOptions& options,
                          const std::vector<double>& start);

/// The normalised coordinate of x for parameter c, and back.
double to_unit(const CalibrationParameter& c, double x);
double from_unit(const CalibrationParameter& c, double z);
/// Whether x lies within 1 % of c's range from a bound (in its scale): "at a bound".
bool near_bound(const CalibrationParameter& c, double x);

}  // namespace afsim
