#pragma once
// Internal to the config loader: flat values -> Parameters, each key checked against the schema
// (presence, type, range). The relations between values, validate_parameters, are public
// (config_loader.hpp).
#include "afsim/input/toml_values.hpp"
#include "afsim/model/parameters.hpp"

namespace afsim::config {

/// Parameters from `cfg`: no key outside the schema (base and name aside), every key of the
/// schema present, of its type and inside its range (ConfigError naming the value's origin);
/// simulation.closure = "auto" resolved by valves.model. Not the name, not the relations.
Parameters parameters_from_values(const FlatConfig& cfg);

}  // namespace afsim::config
