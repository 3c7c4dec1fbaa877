#pragma once
// The options every command that builds a parameter set shares (--preset, --config, --set,
// --rhythm, --hr, --beats, --transient, --seed, --rr-file, --rr-column, --rr-unit) and their
// resolution into a ConfigRequest and Parameters through the config loader, so a command-line
// shortcut is validated exactly as the key it stands for.
#include <CLI/CLI.hpp>
#include <optional>
#include <string>
#include <vector>

#include "afsim/input/config_loader.hpp"
#include "afsim/input/run_shortcuts.hpp"
#include "afsim/model/parameters.hpp"

namespace afsim::app {

struct ModelOptions {
  std::optional<std::string> preset;
  std::optional<std::string> config;
  std::vector<std::string> set;
  RunShortcuts shortcuts;  ///< --rhythm, --hr, --beats, --transient, --seed, --rr-file, ...

  /// Registers the options on `cmd`. with_hr: a single --hr (run, params); commands that take
  /// a list of heart rates register their own. with_rhythm: --rhythm (compare sets the
  /// rhythms itself). with_rr_file: --rr-file, --rr-column, --rr-unit (without them --rhythm
  /// does not offer "recorded", which needs its file).
  void add_to(CLI::App* cmd, bool with_hr = true, bool with_rhythm = true,
              bool with_rr_file = true);
  /// The --rr-file option after add_to (null without it), for a command's own exclusions.
  CLI::Option* rr_file_option = nullptr;

  /// The request: the preset or config, then the --set overrides, then the shortcuts as typed
  /// overrides (input/run_shortcuts.hpp), so each is validated as the key it stands for.
  ConfigRequest request() const;
  /// The parameter set of request().
  Parameters resolve() const;
};

/// The names of a choice table of the schema (the values CLI11 accepts for its option).
template <class T>
std::vector<std::string> choice_names(const T& table) {
  std::vector<std::string> names;
  for (const auto& [name, value] : table) names.emplace_back(name);
  return names;
}

}  // namespace afsim::app
