#pragma once
// The files of `afsim calibrate FILE --out DIR` (docs/calibration.md, "Outputs"), each written
// atomically (output/atomic_file.hpp), all from the best start (multistart.hpp) unless said:
//   fit.csv          each target: index, statistic, unit, hr_bpm, value, sd, start, fitted,
//                    residual in SDs at the start and at the estimate
//   fit.md           the same and the parameters as Markdown tables, with the verdicts in words
//   parameters.csv   each parameter: key, scale, lower, upper, start, estimate, sd, ci95_lower,
//                    ci95_upper (Gauss-Newton, uncertainty.hpp; nan when J^T J is
//                    singular: infinite SDs), at_bound (the estimate within 1 % of the range
//                    from a bound)
//   correlation.csv  the parameters' correlation matrix (nan when singular or at a bound)
//   starts.csv       every start: number, origin (file or hypercube), status, its start and
//                    estimate of every parameter, cost at both, iterations, evaluations
//   history.csv      every evaluation of every start: start, number, kind, column, the
//                    parameter values, cost, status, error
//   summary.json     provenance (version, the file, seed, base, beats), the settings, the
//                    starts, the best, the cost, identifiability (condition, weakest direction
//                    in numbers and words), every parameter and target
//   calibrated.toml  a complete config (parameters_to_toml) of the estimate at the first rate,
//                    which `afsim run --config` loads
//   samples.csv      (with posterior samples) parameter sets drawn from the Laplace
//                    approximation, one per line, in the design format of `afsim sweep --design`
#include <cstdint>
#include <filesystem>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "afsim/calibration/calibration_file.hpp"
#include "afsim/calibration/multistart.hpp"
#include "afsim/figures/calibration_figure.hpp"

namespace afsim {

/// The names written directly under the directory (for remove_stale_outputs).
const std::set<std::string>& calibration_output_names();

struct CalibrationRunInfo {
  int threads = 1;
  std::size_t posterior_samples = 0;  ///< 0: no samples.csv
};

std::string fit_csv(const CalibrationFile& file, const MultistartResult& result);
std::string fit_markdown(const CalibrationFile& file, const MultistartResult& result);
std::string parameters_csv(const CalibrationFile& file, const MultistartResult& result);
std::string correlation_csv(const CalibrationFile& file, const MultistartResult& result);
std::string starts_csv(const CalibrationFile& file, const MultistartResult& result);
std::string history_csv(const CalibrationFile& file, const MultistartResult& result);
std::string calibration_summary_json(const CalibrationFile& file, const MultistartResult& result,
                                     const CalibrationRunInfo& info);
std::string calibrated_toml(const CalibrationFile& file, const MultistartResult& result);
/// Parameter sets (file order) as a design file: a provenance comment, the keys, one row each.
std::string samples_csv(const CalibrationFile& file,
                        const std::vector<std::vector<double>>& samples);

/// The inputs of figures/calibration.png (figures/calibration_figure.hpp) from the best start:
/// each target as "INDEX" (", sd" for a beat-to-beat SD; " at H bpm" with several rates), the
/// parameters' short names, their correlations, and the cost and evaluations as the subtitle.
CalibrationFigureInputs calibration_figure_inputs(const CalibrationFile& file,
                                                  const MultistartResult& result);

/// Every file's text (samples only when info.posterior_samples > 0, drawn with the file's seed:
/// posterior_samples, which throws for a singular covariance, so nothing is made then).
struct CalibrationTexts {
  std::string fit, markdown, parameters, correlation, starts, history, summary, toml;
  std::optional<std::string> samples;
};
CalibrationTexts calibration_texts(const CalibrationFile& file, const MultistartResult& result,
                                   const CalibrationRunInfo& info);

/// Writes every file above into `dir` (which exists), each atomically; samples.csv when
/// info.posterior_samples > 0 (drawn with the file's seed: posterior_samples).
void write_calibration_outputs(const std::filesystem::path& dir, const CalibrationFile& file,
                               const MultistartResult& result, const CalibrationRunInfo& info);

}  // namespace afsim
