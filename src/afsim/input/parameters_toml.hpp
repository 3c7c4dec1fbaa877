#pragma once
// Internal to the config loader: a loaded parameter set as flat values, the lowest layer of
// with_overrides. Its TOML text, parameters_to_toml, is public (config_loader.hpp).
#include <string>

#include "afsim/input/toml_values.hpp"
#include "afsim/model/parameters.hpp"

namespace afsim::config {

/// Every key of `p` (and its name) as a value of the preset layer named `origin` in messages;
/// paths taken as they are. A rhythm's recorded series is not a key (with_overrides keeps it).
FlatConfig values_of(const Parameters& p, const std::string& origin);

}  // namespace afsim::config
