#pragma once
// What the schema (model/parameter_schema.hpp) says about one key, for checks and messages
// about values the schema's walk does not itself reach. parameter_keys and describe_range are
// in config_loader.hpp.
#include <string>
#include <string_view>

#include "afsim/model/parameter_schema.hpp"

namespace afsim {

/// A number or integer key's range and unit.
struct KeyRange {
  Range range;
  std::string unit;
};
/// The range and unit of the number or integer key `key` (std::invalid_argument for any other
/// name): for a check that meets a key's value before the loader does (a command-line option's
/// parse-time check), so that the range is written in the schema only.
KeyRange parameter_range(std::string_view key);

}  // namespace afsim

namespace afsim::config {

/// The Range of a number or integer key (the whole line for another key).
Range schema_range(const std::string& key);
/// Internal to the config loader. Whether a key takes a string: a choice, a text key, base or
/// name.
bool is_string_key(const std::string& key);

}  // namespace afsim::config
