#pragma once
// The residuals of a calibration (docs/calibration.md): for parameter values x, one simulation per
// rate of the file, each target's model value (the mean or the beat-to-beat SD of its index at its
// rate) and its weighted residual r = (model - value) / sd.
//
// Every evaluated set goes through the config loader: the base's request, then the rate
// (rhythm.hr_bpm) and one typed override per parameter (origin: its [[parameter]] line), so a
// value the schema or validate_parameters rejects is an error with the loader's message. Common
// random numbers: every evaluation runs with the file's seed on random stream 0 (as `afsim run
// --seed S --hr H`), so the RR series at a rate is the same in every evaluation and the
// residuals change with the parameters only.
#include <atomic>
#include <cstddef>
#include <string>
#include <vector>

#include "afsim/calibration/calibration_file.hpp"
#include "afsim/model/parameters.hpp"
#include "afsim/simulation/run.hpp"

namespace afsim {

/// One evaluation of the residuals at parameter values x (in the file's order).
struct Evaluation {
  std::vector<double> x;
  std::vector<double> model;      ///< per target: the model's value (empty when failed)
  std::vector<double> residuals;  ///< per target: (model - value) / sd (empty when failed)
  double cost = 0;                ///< 0.5 * sum of squared residuals (Ceres' convention)
  bool ok = false;
  std::string error;  ///< why it failed (the loader's or the solver's message)
  double wall_seconds = 0;
};

class TargetResiduals {
 public:
  explicit TargetResiduals(const CalibrationFile& file) : file_(file) {}

  /// The validated parameters at values x and rate slot `rate` (CalibrationFile::rates()).
  /// Throws CalibrationError with the loader's message.
  Parameters parameters_at(const std::vector<double>& x, std::size_t rate) const;
  /// Runs every rate at x. A failure of the loader or of a simulation (SolverError, e.g. a heart
  /// that does not beat) is returned as a failed Evaluation; Interrupted (`cancel`) propagates.
  /// Thread-safe (const, no shared state).
  Evaluation evaluate(const std::vector<double>& x,
                      const std::atomic<bool>* cancel = nullptr) const;
  /// The model value of `target` in a run's summary.
  static double model_value(const CalibrationTarget& target, const RunSummary& summary);

  const CalibrationFile& file() const { return file_; }

 private:
  const CalibrationFile& file_;
};

}  // namespace afsim
