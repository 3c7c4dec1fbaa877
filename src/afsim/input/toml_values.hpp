#pragma once
// Internal to the config loader: TOML text as flat values. Every TOML layer (a preset with its
// base chain, the config file, a --set line) becomes a map from dotted keys to values, each with
// where it came from (file and line, or the option), the directory its relative paths resolve
// against and its layer; nothing here knows the schema.
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <variant>

namespace afsim::config {

/// The layers in the order they apply: a rhythm brings its atria only over an earlier layer's.
enum Layer : int { kPresetLayer = 0, kFileLayer = 1, kOverrideLayer = 2 };

struct Value {
  using Type = std::variant<double, std::int64_t, bool, std::string>;
  Type v;
  std::string origin;  ///< "file:line"
  /// Directory against which a relative path value resolves: the config file's; empty (the
  /// working directory) for presets and overrides.
  std::filesystem::path directory;
  /// A path taken as it is: a loaded parameter set's own (resolved when it was loaded, or the
  /// name of a series that is not a file).
  bool path_resolved = false;
  /// Which layer gave the value: the preset (with its base chain), the config file, or the
  /// overrides (--set, shortcuts, a sweep's columns: one layer, whatever their order).
  int layer = kPresetLayer;
  bool is_number() const {
    return std::holds_alternative<double>(v) || std::holds_alternative<std::int64_t>(v);
  }
  double as_double() const {
    return std::holds_alternative<double>(v) ? std::get<double>(v)
                                             : static_cast<double>(std::get<std::int64_t>(v));
  }
  std::string type_name() const;
};
using FlatConfig = std::map<std::string, Value>;

/// "section.name".
std::string dotted(std::string_view section, std::string_view name);
/// A TOML document as flat values named `source` in messages (ConfigError on a syntax error,
/// with a hint for an unquoted string; on a value of a type configurations do not have).
FlatConfig parse_toml(std::string_view text, const std::string& source,
                      const std::filesystem::path& directory = {});
/// The bytes of a config file (ConfigError if it is not a readable regular file).
std::string read_config_file(const std::filesystem::path& path);
/// A shipped preset's TOML text, if there is one of that name.
std::optional<std::string_view> preset_text(std::string_view name);
/// "anselmino2015-af, nsr, ..." for messages.
std::string join_presets();
/// A preset with its `base` chain resolved (base first, then the preset's own keys).
FlatConfig resolve_preset(std::string_view name);

}  // namespace afsim::config
