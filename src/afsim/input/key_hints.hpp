#pragma once
// Internal to the config loader: hints in its messages (the key or preset a misspelt name
// meant, the quotes a bare string value needs). The public ones, edit_distance and
// closest_parameter_key, are in config_loader.hpp.
#include <string>
#include <string_view>

namespace afsim::config {

/// The shipped preset nearest to `name` by edit distance.
std::string closest_preset(std::string_view name);
/// "a string value needs quotes: kind = \"af\"" when `line` is `key = word` with a bare word
/// and the key takes a string (a choice or a path; TOML strings are quoted); empty otherwise.
/// `section`: the [table] the line is in ("" for --set, whose key is dotted).
std::string unquoted_string_hint(std::string_view line, const std::string& section,
                                 bool set_option);

}  // namespace afsim::config
