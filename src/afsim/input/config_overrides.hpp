#pragma once
// Internal to the config loader: the override layer (--set lines and typed overrides, in order)
// and the rule that a rhythm brings its atria.
#include <set>
#include <string>
#include <vector>

#include "afsim/input/config_loader.hpp"
#include "afsim/input/toml_values.hpp"

namespace afsim::config {

/// Applies `overrides` to `cfg` in order as the override layer; inserts each key they set into
/// `user_keys`.
void apply_overrides(FlatConfig& cfg, const std::vector<ConfigOverride>& overrides,
                     std::set<std::string>& user_keys);
/// A rhythm brings its atria (docs/model.md section 7.2a): see config_overrides.cpp.
void bring_rhythm_atria(FlatConfig& cfg);

}  // namespace afsim::config
