#pragma once
// Builds a complete, validated Parameters from TOML layers:
//   1. a base: the file's `base = "<preset>"`, else the --preset name, else none;
//   2. the config file itself (if any);
//   3. overrides: `--set key=value` (each a one-line TOML document, e.g. "rhythm.hr_bpm = 90")
//      and typed command-line shortcuts (ConfigOverride), in order.
// Every key of the schema must end up defined exactly; unknown keys, wrong types and values
// outside their range are errors (ConfigError) naming the file, line and key.
// simulation.closure = "auto" is resolved here, after every key is read: "angle" with
// valves.model = "dynamic", "flow" with "ideal". Parameters only ever holds flow or angle, and
// parameters_to_toml writes the resolved value. An explicit "angle" with ideal valves is an error.
//
// Recorded rhythm (rhythm.kind = "recorded", README "Recorded RR series"): rhythm.rr_file names
// a file of RR intervals (input/rr_file.hpp), resolved to an absolute path (a relative path against
// the directory of the config file that gives it; given by --set, against the working
// directory). The loader reads it into rhythm.recorded and sets from it rhythm.hr_bpm = 60 /
// mean RR (whatever the layers said) and simulation.beats = the number of intervals: a
// simulation.beats given by the config file or an override (not the preset) must be that
// number. A non-empty rr_file with another kind, and kind = "recorded" without rr_file, are
// errors.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

#include "afsim/model/parameters.hpp"

namespace afsim {

struct Range;  // model/parameter_schema.hpp

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// One override of a configuration key, applied after the base and the config file, in the
/// order given. Either TOML text as `--set` passes it (one line, "rhythm.hr_bpm = 90"), or a
/// typed value with the name of the option that gave it (a command-line shortcut such as
/// `--hr`, input/run_shortcuts.hpp), which is validated exactly as the key without being printed
/// and parsed again; messages then start with that name ("--hr: key 'rhythm.hr_bpm' ...").
struct ConfigOverride {
  using Value = std::variant<double, std::int64_t, bool, std::string>;
  ConfigOverride(std::string toml_text) : text(std::move(toml_text)) {}  // NOLINT: --set text
  ConfigOverride(const char* toml_text) : text(toml_text) {}             // NOLINT: --set text
  ConfigOverride(std::string key_, Value value_, std::string origin_)
      : key(std::move(key_)), value(std::move(value_)), origin(std::move(origin_)) {}
  bool typed() const { return text.empty(); }
  bool operator==(const ConfigOverride&) const = default;

  std::string text;  ///< the TOML line of a --set override; empty for a typed one
  std::string key;   ///< typed: the dotted key
  Value value;       ///< typed: its value
  /// What gave it, for messages: typed, the option ("--hr"); text, empty for "--set 'TEXT'"
  /// or another name (the Python module's "set[0] 'TEXT'").
  std::string origin;
};

struct ConfigRequest {
  std::optional<std::string> preset;          ///< --preset NAME
  std::optional<std::filesystem::path> file;  ///< --config FILE
  std::vector<ConfigOverride> overrides;      ///< --set KEY=VALUE and shortcuts, in order
  /// Reads the bytes of rhythm.rr_file (the resolved path); empty: from the file system
  /// (read_rr_file_bytes). Lets the fuzz target load recorded rhythms without touching files.
  std::function<std::string(const std::filesystem::path&)> read_rr_file;
};

Parameters load_parameters(const ConfigRequest& request);
/// As load_parameters with the config file given as TOML text instead of a path: `source_name`
/// stands for the file name in messages (and as the preset name when there is no base or name).
/// request.preset and request.overrides apply as usual; request.file must be empty
/// (std::invalid_argument otherwise).
Parameters load_parameters_from_text(std::string_view toml, std::string_view source_name,
                                     const ConfigRequest& request = {});
/// Plays back `series` (rr_file.hpp: make_rr_series, rr_series_from_intervals) as the rhythm of
/// `p`, as the loader does for rhythm.rr_file: rhythm.kind = recorded, rhythm.rr_file = its
/// source, rr_column "" and rr_unit s, hr_bpm = 60 / its mean RR and simulation.beats = its
/// count (RrFileError, naming the source, if either is out of its range); then
/// validate_parameters. For series that are not files (the Python module's arrays).
void use_recorded_series(Parameters& p, std::shared_ptr<const RrSeries> series);
/// Checks relations between values (theta_min < theta_max, HR inside the RR law, ...).
void validate_parameters(const Parameters& p);
/// `base` with `overrides` applied over its values, through the loading path of load_parameters:
/// each value's type and range from the schema, a rhythm's atria, the relations
/// (validate_parameters). The way to change a loaded set (the rate study's heart rates), so
/// that every parameter set passes the same checks. A typed override's messages start with
/// its origin; `context`, if not empty, starts those of the relations (which name no one
/// value). A recorded rhythm keeps base's series while rr_file, rr_column and rr_unit stay.
Parameters with_overrides(const Parameters& base, const std::vector<ConfigOverride>& overrides,
                          std::string_view context = {});

std::vector<std::string> preset_names();
/// The complete parameter set as a TOML document that load_parameters accepts back.
std::string parameters_to_toml(const Parameters& p);
/// Every configuration key, dotted ("heart.lv.V0_ml").
std::vector<std::string> parameter_keys();
/// `s` as a TOML basic string ("..." with quotes, backslashes and control characters escaped),
/// e.g. to pass a file name as an override: "rhythm.rr_file = " + toml_basic_string(path).
std::string toml_basic_string(std::string_view s);
/// `text` for a one-line message: a control character but tab (which TOML and CSV files reject
/// anyway, but a message may quote) as \xHH, so that the message stays one line, and whole
/// (what() would end at a NUL).
std::string printable_in_message(std::string_view text);
/// Levenshtein distance (did-you-mean suggestions).
std::size_t edit_distance(std::string_view a, std::string_view b);
/// The configuration key a misspelt `key` most likely meant (the loader's did-you-mean).
std::string closest_parameter_key(std::string_view key);
/// A key's admissible range as the loader's messages state it ("> 0 mmHg/ml", "[20, 250] bpm").
std::string describe_range(const Range& r, std::string_view unit);

}  // namespace afsim
