// The loading path (config_loader.hpp): the layers in order (preset with its base chain, the
// config file, the overrides) and then one finish for every parameter set, loaded or
// overridden: values -> Parameters against the schema, a recorded rhythm, the relations.
// The jobs are in their own files: toml_values (TOML -> flat values), config_overrides (the
// override layer, the rhythm-atria rule), parameter_validation (ranges and relations),
// recorded_rhythm, schema_keys, key_hints (did-you-mean), parameters_toml (serialisation).
#include "afsim/input/config_loader.hpp"

#include <set>

#include "afsim/input/config_overrides.hpp"
#include "afsim/input/key_hints.hpp"
#include "afsim/input/parameter_validation.hpp"
#include "afsim/input/parameters_toml.hpp"
#include "afsim/input/recorded_rhythm.hpp"
#include "afsim/input/toml_values.hpp"

namespace afsim {

namespace {

using config::FlatConfig;

struct Finish {
  /// The set's name when `cfg` has none.
  std::string default_name;
  /// A recorded rhythm's series when it is already loaded (with_overrides), else null.
  std::shared_ptr<const RrSeries> series;
  std::function<std::string(const std::filesystem::path&)> read_rr_file;
  /// Starts the messages of relations between values (which name no single value).
  std::string context;
};

/// Flat values, overrides applied, to a validated Parameters.
Parameters finish(FlatConfig& cfg, const std::set<std::string>& user_keys, const Finish& how) {
  config::bring_rhythm_atria(cfg);
  Parameters p = config::parameters_from_values(cfg);
  if (auto it = cfg.find("name"); it != cfg.end()) {
    // The name goes into every output's provenance line: one line of text or nothing.
    const auto* name = std::get_if<std::string>(&it->second.v);
    if (!name) throw ConfigError(it->second.origin + ": key 'name' must be a string");
    for (const unsigned char c : *name)
      if (c < 0x20 || c == 0x7f)
        throw ConfigError(it->second.origin +
                          ": key 'name' must be one line without control characters");
    p.name = *name;
  } else {
    p.name = how.default_name;
  }
  if (p.rhythm.kind == RhythmKind::recorded && !p.rhythm.rr_file.empty())
    config::load_recorded_rhythm(p, cfg, user_keys.count("simulation.beats") > 0, how.series,
                                 how.read_rr_file);
  try {
    validate_parameters(p);
  } catch (const ConfigError& e) {
    if (how.context.empty()) throw;
    throw ConfigError(how.context + ": " + e.what());
  }
  return p;
}

/// `file_text` is the config file's contents (named `file_name` in messages), or nullopt when
/// there is no config file.
Parameters load_layers(const ConfigRequest& req, std::optional<std::string_view> file_text,
                       const std::string& file_name) {
  FlatConfig file_layer;
  if (file_text)
    file_layer =
        config::parse_toml(*file_text, file_name, std::filesystem::path(file_name).parent_path());
  // Keys the user gave (config file, overrides), as opposed to the preset's.
  std::set<std::string> user_keys;
  for (const auto& [k, v] : file_layer) user_keys.insert(k);
  std::optional<std::string> base = req.preset;
  if (auto it = file_layer.find("base"); it != file_layer.end()) {
    if (!std::holds_alternative<std::string>(it->second.v))
      throw ConfigError(it->second.origin + ": key 'base' must be a preset name string");
    base = std::get<std::string>(it->second.v);
  }
  if (!file_text && !base) base = "anselmino2015-af";

  FlatConfig cfg;
  if (base) {
    try {
      cfg = config::resolve_preset(*base);
    } catch (const ConfigError& e) {
      // A base named by the config file: its file and line, and the preset meant.
      const auto it = file_layer.find("base");
      if (it == file_layer.end() || config::preset_text(*base)) throw;
      throw ConfigError(it->second.origin + ": unknown preset '" + printable_in_message(*base) +
                        "' as base (did you " + "mean '" + config::closest_preset(*base) +
                        "'? available: " + config::join_presets() + ")");
    }
  }
  for (auto& [k, v] : file_layer) {
    cfg[k] = v;
    cfg[k].layer = config::kFileLayer;
  }
  config::apply_overrides(cfg, req.overrides, user_keys);
  return finish(
      cfg, user_keys,
      {base.value_or(file_name), nullptr, req.read_rr_file, file_text ? file_name : std::string()});
}

}  // namespace

Parameters load_parameters(const ConfigRequest& req) {
  if (!req.file) return load_layers(req, std::nullopt, {});
  return load_layers(req, config::read_config_file(*req.file), req.file->string());
}

Parameters load_parameters_from_text(std::string_view toml, std::string_view source_name,
                                     const ConfigRequest& request) {
  if (request.file)
    throw std::invalid_argument("load_parameters_from_text: request.file must be empty");
  return load_layers(request, toml, std::string(source_name));
}

Parameters with_overrides(const Parameters& base, const std::vector<ConfigOverride>& overrides,
                          std::string_view context) {
  FlatConfig cfg = config::values_of(base, "parameters '" + base.name + "'");
  std::set<std::string> user_keys;
  config::apply_overrides(cfg, overrides, user_keys);
  // The base's series plays on while its file, column and unit stay.
  const auto same = [&](const char* key, const std::string& value) {
    const auto* s = std::get_if<std::string>(&cfg.at(key).v);
    return s && *s == value;
  };
  std::shared_ptr<const RrSeries> series;
  if (base.rhythm.recorded && same("rhythm.rr_file", base.rhythm.rr_file) &&
      same("rhythm.rr_column", base.rhythm.rr_column) &&
      same("rhythm.rr_unit", to_string(base.rhythm.rr_unit)))
    series = base.rhythm.recorded;
  return finish(cfg, user_keys, {base.name, std::move(series), {}, std::string(context)});
}

}  // namespace afsim
