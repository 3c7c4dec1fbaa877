#pragma once
// The calibration file of `afsim calibrate` (issue 18, docs/calibration.md): which parameters to
// fit, inside which bounds, to which measured targets. TOML:
//
//   base = "anselmino2015-af"   # a preset name or a config file (relative to this file)
//   beats = 1000                # optional: collected beats per evaluation (default: the base's)
//   seed = 7                    # optional: one seed for every evaluation (default: the base's)
//   hr_bpm = [75]               # optional: the rates of the targets (default: the base's rhythm)
//
//   [fit]                       # optional: settings of the fit (defaults: FitSettings)
//   max_iterations = 50
//   step = 0.01                 # finite-difference step, fraction of each parameter's range
//   function_tolerance = 1e-4
//   parameter_tolerance = 1e-4
//
//   [[parameter]]
//   key = "heart.lv.E_active_mmHg_per_ml"   # a real-valued key of `afsim params`
//   lower = 1.5                             # inside the key's admissible range
//   upper = 3.5
//   scale = "linear"                        # or "log" (lower > 0); optional, default linear
//   start = 2.4                             # optional, default: the base's value
//
//   [[target]]
//   index = "SV"                # an index of the catalogue (analysis/index_catalog.hpp)
//   statistic = "mean"          # or "sd" (the beat-to-beat SD)
//   value = 58.0
//   sd = 3.0                    # > 0: the measurement's uncertainty, in the index's unit
//   hr_bpm = 75                 # required when hr_bpm lists several rates; one of them
//
// Every error is a CalibrationError of one line, "FILE:LINE: ...", naming the offending value
// (unknown keys and indexes with the nearest name). The base is loaded through the config loader
// (load_parameters) with beats and seed as typed overrides, so its errors are the loader's.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "afsim/analysis/index_catalog.hpp"
#include "afsim/input/config_loader.hpp"
#include "afsim/model/parameters.hpp"

namespace afsim {

/// A bad calibration file: an input error (a ConfigError, so commands exit with 2). The message
/// is one line: a control character of a quoted key or string is written as \xHH.
class CalibrationError : public ConfigError {
 public:
  explicit CalibrationError(const std::string& message)
      : ConfigError(printable_in_message(message)) {}
};

enum class ParameterScale { linear, log };
enum class TargetStatistic { mean, sd };

const char* to_string(ParameterScale);
const char* to_string(TargetStatistic);

struct CalibrationParameter {
  std::string key;  ///< dotted configuration key (a number key of the schema)
  double lower = 0, upper = 0;
  ParameterScale scale = ParameterScale::linear;
  double start = 0;    ///< the given start, else the base's value
  std::string origin;  ///< "FILE:LINE" of its [[parameter]] table
};

struct CalibrationTarget {
  Index index{};
  TargetStatistic statistic = TargetStatistic::mean;
  double value = 0;
  double sd = 0;
  /// Which of CalibrationFile::rates the target refers to.
  std::size_t rate = 0;
  std::string origin;  ///< "FILE:LINE" of its [[target]] table
};

/// Settings of the fit ([fit] in the file); the defaults are those documented above.
struct FitSettings {
  int max_iterations = 50;
  /// Forward-difference step of the Jacobian, as a fraction of each parameter's bound range (in
  /// the parameter's scale): large enough to stand above the integrator's tolerance.
  double step = 0.01;
  /// Converged when the cost's relative decrease, or the step's relative size in the normalised
  /// coordinates (fit.hpp), falls below these. Not finer: the integrator's tolerance (rtol 1e-4)
  /// makes the cost noisy at about 1e-4 relative, and smaller steps only chase that noise.
  double function_tolerance = 1e-4;
  double parameter_tolerance = 1e-4;
};

struct CalibrationFile {
  std::filesystem::path source;  ///< the file as given
  /// The base's request (preset or file) with beats and seed as typed overrides; an evaluation
  /// appends its rate and its parameter values.
  ConfigRequest base;
  std::string base_name;  ///< as written in the file
  /// The rates of the targets; empty: one evaluation at the base's own rhythm (e.g. a recorded
  /// RR file), and rates() has one entry, nullopt.
  std::vector<double> hr_bpm;
  std::vector<CalibrationParameter> parameters;
  std::vector<CalibrationTarget> targets;
  FitSettings fit;
  /// The base's parameters with beats and seed applied (the values start defaults come from).
  Parameters base_parameters;

  /// One entry per evaluated rate: the hr_bpm override, or nullopt for the base's rhythm.
  std::vector<std::optional<double>> rates() const;
};

/// Reads and validates a calibration file (CalibrationError "FILE:LINE: ..." on any bad input).
CalibrationFile load_calibration_file(const std::filesystem::path& path);
/// The same from text; `source_name` stands for the file in messages, `directory` is where a
/// relative base config file is looked up.
CalibrationFile load_calibration_text(std::string_view toml, std::string_view source_name,
                                      const std::filesystem::path& directory = {});

}  // namespace afsim
