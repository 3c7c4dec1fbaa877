#include "afsim/input/run_shortcuts.hpp"

#include <limits>

namespace afsim {

void append_run_shortcuts(ConfigRequest& req, const RunShortcuts& s) {
  auto& o = req.overrides;
  if (s.rhythm) o.emplace_back("rhythm.kind", *s.rhythm, "--rhythm");
  if (s.hr_bpm) o.emplace_back("rhythm.hr_bpm", *s.hr_bpm, "--hr");
  if (s.beats) o.emplace_back("simulation.beats", *s.beats, "--beats");
  if (s.transient) o.emplace_back("simulation.transient_beats", *s.transient, "--transient");
  if (s.seed) {
    // Configuration integers are TOML's (int64): a larger seed has no key value to stand for.
    if (*s.seed > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max()))
      throw ConfigError("--seed " + std::to_string(*s.seed) +
                        ": key 'simulation.seed' must be at most 9223372036854775807");
    o.emplace_back("simulation.seed", static_cast<std::int64_t>(*s.seed), "--seed");
  }
  if (s.rr_file) {
    o.emplace_back("rhythm.kind", std::string("recorded"), "--rr-file");
    o.emplace_back("rhythm.rr_file", *s.rr_file, "--rr-file");
    o.emplace_back("rhythm.rr_column", s.rr_column.value_or(""), "--rr-column");
    o.emplace_back("rhythm.rr_unit", s.rr_unit.value_or("s"), "--rr-unit");
  }
}

}  // namespace afsim
