// The override layer (config_overrides.hpp): --set lines and typed overrides over the preset
// and the config file, and the rhythm-atria rule that relates layers.
#include "afsim/input/config_overrides.hpp"

namespace afsim::config {

void apply_overrides(FlatConfig& cfg, const std::vector<ConfigOverride>& overrides,
                     std::set<std::string>& user_keys) {
  for (const auto& typed_or_text : overrides) {
    if (typed_or_text.typed()) {
      Value v;
      v.v = typed_or_text.value;
      v.origin = typed_or_text.origin;
      v.layer = kOverrideLayer;
      user_keys.insert(typed_or_text.key);
      cfg[typed_or_text.key] = std::move(v);
      continue;
    }
    const std::string& o = typed_or_text.text;
    const std::string source = typed_or_text.origin.empty()
                                   ? "--set '" + printable_in_message(o) + "'"
                                   : typed_or_text.origin;
    if (o.find('=') == std::string::npos)
      throw ConfigError(source + ": expected KEY=VALUE, e.g. rhythm.hr_bpm=90");
    FlatConfig set_layer = parse_toml(o, source);
    // The base is resolved before the overrides apply, so it cannot be one of them.
    if (set_layer.count("base"))
      throw ConfigError(
          set_layer.at("base").origin +
          ": 'base' cannot be set with --set (use --preset, or base = in the config)");
    for (auto& [k, v] : set_layer) {
      user_keys.insert(k);
      v.layer = kOverrideLayer;
      cfg[k] = v;
    }
  }
}

/// A layer that sets rhythm.kind = "af" makes the atria passive and "nsr" active, unless
/// activation.atria_active is set in the same layer or a later one (the layers: preset, config
/// file, overrides). So `--rhythm nsr` on the AF preset is the nsr preset, `--preset nsr --rhythm
/// af` the AF one, and `--rhythm nsr --set activation.atria_active=false` sinus RR with passive
/// atria; "fixed" and "recorded" keep the atria they find.
void bring_rhythm_atria(FlatConfig& cfg) {
  const auto kind = cfg.find("rhythm.kind");
  const auto atria = cfg.find("activation.atria_active");
  if (kind == cfg.end() || atria == cfg.end() || atria->second.layer >= kind->second.layer) return;
  const auto* name = std::get_if<std::string>(&kind->second.v);
  if (!name || (*name != "af" && *name != "nsr")) return;
  atria->second.v = *name == "nsr";
  atria->second.origin = kind->second.origin;
  atria->second.layer = kind->second.layer;
}

}  // namespace afsim::config
