#pragma once
// Internal to the config loader: what the schema (model/parameter_schema.hpp) says about one
// key, for checks and messages about values the schema's walk does not itself reach. The
// public ones, parameter_keys and describe_range, are in config_loader.hpp.
#include <string>

#include "afsim/model/parameter_schema.hpp"

namespace afsim::config {

/// The Range of a number or integer key (the whole line for another key).
Range schema_range(const std::string& key);
/// Whether a key takes a string: a choice, a text key, base or name.
bool is_string_key(const std::string& key);

}  // namespace afsim::config
