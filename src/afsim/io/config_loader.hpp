#pragma once
// Builds a complete, validated Parameters from TOML layers:
//   1. a base: the file's `base = "<preset>"`, else the --preset name, else none;
//   2. the config file itself (if any);
//   3. `--set key=value` overrides (each a one-line TOML document, e.g. "rhythm.hr_bpm = 90").
// Every key of the schema must end up defined exactly; unknown keys, wrong types and values
// outside their range are errors (ConfigError) naming the file, line and key.
// simulation.closure = "auto" is resolved here, after every key is read: "angle" with
// valves.model = "dynamic", "flow" with "ideal". Parameters only ever holds flow or angle, and
// parameters_to_toml writes the resolved value. An explicit "angle" with ideal valves is an error.
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "afsim/model/parameters.hpp"

namespace afsim {

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct ConfigRequest {
  std::optional<std::string> preset;          ///< --preset NAME
  std::optional<std::filesystem::path> file;  ///< --config FILE
  std::vector<std::string> overrides;         ///< --set KEY=VALUE, in order
};

Parameters load_parameters(const ConfigRequest& request);
/// As load_parameters with the config file given as TOML text instead of a path: `source_name`
/// stands for the file name in messages (and as the preset name when there is no base or name).
/// request.preset and request.overrides apply as usual; request.file must be empty
/// (std::invalid_argument otherwise).
Parameters load_parameters_from_text(std::string_view toml, std::string_view source_name,
                                     const ConfigRequest& request = {});
/// Checks relations between values (theta_min < theta_max, HR inside the RR law, ...).
void validate_parameters(const Parameters& p);

std::vector<std::string> preset_names();
/// The complete parameter set as a TOML document that load_parameters accepts back.
std::string parameters_to_toml(const Parameters& p);
/// Every configuration key, dotted ("heart.lv.V0_ml").
std::vector<std::string> parameter_keys();

}  // namespace afsim
