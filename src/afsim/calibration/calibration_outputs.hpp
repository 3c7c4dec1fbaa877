#pragma once
// The files of `afsim calibrate FILE --out DIR` (docs/calibration.md, "Outputs"), each written
// atomically (output/atomic_file.hpp):
//   fit.csv          each target: index, statistic, hr_bpm, value, sd, start, fitted, residual
//                    in SDs at the start and at the estimate
//   parameters.csv   each parameter: key, scale, lower, upper, start, estimate, sd, ci95_lower,
//                    ci95_upper (Gauss-Newton, uncertainty.hpp; inf when the data cannot
//                    separate the parameters), at_bound (the estimate within 1 % of the range
//                    from a bound)
//   correlation.csv  the parameters' correlation matrix (nan when singular)
//   history.csv      every evaluation: number, kind, column, the parameter values, cost, status,
//                    error
//   calibrated.toml  a complete config (parameters_to_toml) of the estimate at the first rate,
//                    which `afsim run --config` loads
#include <filesystem>
#include <set>
#include <string>

#include "afsim/calibration/calibration_file.hpp"
#include "afsim/calibration/fit.hpp"

namespace afsim {

/// The names written directly under the directory (for remove_stale_outputs).
const std::set<std::string>& calibration_output_names();

std::string fit_csv(const CalibrationFile& file, const FitResult& result);
std::string parameters_csv(const CalibrationFile& file, const FitResult& result);
std::string correlation_csv(const CalibrationFile& file, const FitResult& result);
std::string history_csv(const CalibrationFile& file, const FitResult& result);
std::string calibrated_toml(const CalibrationFile& file, const FitResult& result);

/// Writes every file above into `dir` (which exists), each atomically.
void write_calibration_outputs(const std::filesystem::path& dir, const CalibrationFile& file,
                               const FitResult& result);

/// Whether the estimate of parameter j lies within 1 % of its range from a bound (in the
/// parameter's scale).
bool near_bound(const CalibrationParameter& c, double x);

}  // namespace afsim
