#pragma once
// The parameter set of one case of a sweep: the base request (the `afsim run` options: preset or
// config, --set, then the shortcuts --rhythm, --hr, --beats, --transient, --seed as typed
// overrides, input/run_shortcuts.hpp, exactly as `afsim run` resolves them) followed by one
// override per design column, so a column wins over every option and is validated, with the config
// loader's message, as the key it stands for. A failure is a DesignError "SOURCE:LINE:COLUMN: <the
// loader's message>" (the column of the offending cell; a relation between values, e.g. a heart
// rate outside the AF law's range, names the row only: "SOURCE:LINE: ..."); a generated design
// names the option, the case and the value instead (design_cell_where, design_row_where).
#include <string>
#include <vector>

#include "afsim/input/config_loader.hpp"
#include "afsim/model/parameters.hpp"
#include "afsim/sweep/design.hpp"

namespace afsim {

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
