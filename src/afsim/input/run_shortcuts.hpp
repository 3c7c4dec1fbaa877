#pragma once
// The command-line shortcuts of a run (`afsim run --rhythm --hr --beats --transient --seed
// --rr-file --rr-column --rr-unit`, the same of `afsim sweep` and the Python module's keywords)
// as typed overrides of the keys they stand for (ConfigOverride, config_loader.hpp), appended to
// a request in this order:
//   --rhythm    rhythm.kind
//   --hr        rhythm.hr_bpm
//   --beats     simulation.beats
//   --transient simulation.transient_beats
//   --seed      simulation.seed
//   --rr-file   rhythm.kind = "recorded", rhythm.rr_file, rhythm.rr_column (default ""),
//               rhythm.rr_unit (default "s")
// So a shortcut is validated exactly as its key, and its messages name the option.
#include <cstdint>
#include <optional>
#include <string>

#include "afsim/input/config_loader.hpp"

namespace afsim {

struct RunShortcuts {
  std::optional<std::string> rhythm;
  std::optional<double> hr_bpm;
  std::optional<std::int64_t> beats;
  std::optional<std::int64_t> transient;
  std::optional<std::uint64_t> seed;
  std::optional<std::string> rr_file;
  std::optional<std::string> rr_column;
  std::optional<std::string> rr_unit;
};

/// Appends the given shortcuts to request.overrides (after its --set overrides). A seed above
/// the largest TOML integer (2^63 - 1) is a ConfigError naming --seed.
void append_run_shortcuts(ConfigRequest& request, const RunShortcuts& shortcuts);

}  // namespace afsim
