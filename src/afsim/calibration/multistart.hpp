#pragma once
// A calibration from several starts (issue 18 step 2; docs/calibration.md, "Starts"): the fit
// (fit.hpp) from the file's start point, then from K - 1 points of a Latin hypercube inside the
// bounds (the sweep's design code, sweep/design.hpp: one point per stratum of each parameter's
// range in its scale, drawn from the file's seed), one after the other, each with its Jacobian
// columns on the threads. The best start (lowest cost at its estimate; the earlier on a tie) is
// the calibration; every start is kept and reported. A start whose own point fails (outside the
// region where the heart beats, say) is recorded as failed and the others go on; when every
// start fails, FitFailure with the first start's message.
#include <atomic>
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "afsim/calibration/calibration_file.hpp"
#include "afsim/calibration/fit.hpp"
#include "afsim/calibration/uncertainty.hpp"

namespace afsim {

struct MultistartOptions {
  std::size_t starts = 1;  ///< the file's start and starts - 1 hypercube points
  int threads = 1;         ///< Jacobian columns in parallel (FitOptions::threads)
  const std::atomic<bool>* cancel = nullptr;
  /// After every evaluation: the start (0-based), the evaluations of that start so far, the
  /// one just made (on the calling thread).
  std::function<void(std::size_t start, std::size_t count, const FitEvaluation&)> on_evaluation;
};

struct StartResult {
  std::string origin;   ///< "file" or "hypercube"
  FitResult fit;        ///< of a failed start: start, history, termination (the message)
  bool failed = false;  ///< the start point itself failed
};

struct MultistartResult {
  std::vector<StartResult> starts;
  std::size_t best = 0;
  ParameterUncertainty uncertainty;  ///< at the best estimate (unknown_uncertainty if no Jacobian)
  double wall_seconds = 0;

  const FitResult& best_fit() const { return starts.at(best).fit; }
};

/// The start points: the file's, then the hypercube's (in the order they are fitted).
std::vector<std::vector<double>> start_points(const CalibrationFile& file, std::size_t starts);

/// Fits from every start point (see above). Interrupted propagates.
MultistartResult fit_from_starts(const CalibrationFile& file, const MultistartOptions& options);

}  // namespace afsim
