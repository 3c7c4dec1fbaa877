#pragma once
// The parameter set of one case of a sweep: the base request (the `afsim run` options: preset or
// config, --set, then the shortcuts --rhythm, --hr, --beats, --transient, --seed as overrides,
// exactly as `afsim run` resolves them) followed by one override per design column, so a
// column wins over every option and is validated, with the config loader's message, as the key
// it stands for. A failure is a DesignError "SOURCE:LINE:COLUMN: <the loader's message>" (the
// column of the offending cell; a relation between values, e.g. a heart rate outside the AF
// law's range, names the row only: "SOURCE:LINE: ...").
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "afsim/input/config_loader.hpp"
#include "afsim/model/parameters.hpp"
#include "afsim/sweep/design.hpp"

namespace afsim {

/// The `afsim run` shortcuts, appended to a request's overrides in this order (as
/// app/model_options.cpp does): rhythm.kind, rhythm.hr_bpm, simulation.beats,
/// simulation.transient_beats, simulation.seed, then a recorded RR file.
struct RunShortcuts {
  std::optional<std::string> rhythm;
  std::optional<double> hr_bpm;
  std::optional<std::int64_t> beats;
  std::optional<std::int64_t> transient;
  std::optional<std::uint64_t> seed;
  std::optional<std::string> rr_file;
  std::optional<std::string> rr_column;
  std::optional<std::string> rr_unit;
};
void append_run_shortcuts(ConfigRequest& request, const RunShortcuts& shortcuts);

/// The override ("key = value") that a cell of `column` stands for; bare names of rhythm are
/// quoted. Not for the preset column.
std::string design_cell_override(const std::string& column, const std::string& cell);

/// The request of case `row`: the base's, then the row's overrides (and its preset).
ConfigRequest case_request(const ConfigRequest& base, const Design& d, std::size_t row);
/// The validated parameters of case `row` (DesignError naming the cell, see above).
Parameters case_parameters(const ConfigRequest& base, const Design& d, std::size_t row);

/// SHA-256 of parameters_to_toml(p): tells whether a finished case was run with exactly these
/// parameters (resume).
std::string parameters_fingerprint(const Parameters& p);

}  // namespace afsim
