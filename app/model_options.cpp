#include "model_options.hpp"

#include "afsim/input/config_loader.hpp"
#include "afsim/input/run_shortcuts.hpp"
#include "afsim/model/parameter_schema.hpp"
#include "afsim/rhythm/rr_generator.hpp"
#include "afsim/rhythm/rr_series.hpp"
#include "option_checks.hpp"

namespace afsim::app {

namespace {
/// "af (EMG RR), nsr (Gaussian RR), ..." from the library's list of rhythms; without
/// "recorded" for a command without --rr-file (a recorded rhythm needs its file).
std::string rhythm_help(bool with_recorded) {
  std::string s;
  for (const auto& [name, kind] : kRhythmKinds)
    if (with_recorded || kind != RhythmKind::recorded)
      s += (s.empty() ? "" : ", ") + std::string(name) + " (" + rhythm_kind_description(kind) + ")";
  return s;
}

std::vector<std::string> rhythm_names(bool with_recorded) {
  std::vector<std::string> names;
  for (const auto& [name, kind] : kRhythmKinds)
    if (with_recorded || kind != RhythmKind::recorded) names.emplace_back(name);
  return names;
}
}  // namespace

void ModelOptions::add_to(CLI::App* cmd, bool with_hr, bool with_rhythm, bool with_rr_file) {
  auto* p = cmd->add_option("--preset", preset, "Start from a shipped preset")
                ->check(CLI::IsMember(preset_names()));
  cmd->add_option("--config", config,
                  "TOML config file (complete, or starting with base = \"<preset>\")")
      ->check(CLI::ExistingFile)
      ->excludes(p);
  cmd->add_option("--set", set,
                  "Override one key, e.g. --set heart.lv.E_active_mmHg_per_ml=2.5 (repeatable)");
  CLI::Option* rhythm_opt = nullptr;
  if (with_rhythm)
    rhythm_opt =
        cmd->add_option(
               "--rhythm", shortcuts.rhythm,
               std::string(
                   "RR law, and the atria with it: af makes the atria passive, nsr active ") +
                   "(unless --set activation.atria_active=...); " +
                   (with_rr_file ? "fixed and recorded keep" : "fixed keeps") + " the preset's. " +
                   rhythm_help(with_rr_file))
            ->check(CLI::IsMember(rhythm_names(with_rr_file)));
  CLI::Option* hr_opt = nullptr;
  if (with_hr)
    hr_opt = cmd->add_option("--hr", shortcuts.hr_bpm,
                             "Mean heart rate [bpm] (default: the preset's rhythm.hr_bpm; AF's "
                             "default RR law at cv 0.24: 49.4-160.8; "
                             "rhythm.af_law = \"exponential_share\" exists at every rate)")
                 ->check(number_in_range_of("rhythm.hr_bpm"));
  auto* beats_opt =
      cmd->add_option("--beats", shortcuts.beats,
                      "Beats collected into statistics (default: the preset's simulation.beats)")
          ->check(whole_number_in_range_of("simulation.beats"));
  cmd->add_option(
         "--transient", shortcuts.transient,
         "Beats simulated and discarded first (default: the preset's simulation.transient_beats)")
      ->check(whole_number_in_range_of("simulation.transient_beats"));
  cmd->add_option("--seed", shortcuts.seed,
                  "Seed of the random RR intervals (default: the preset's simulation.seed; afsim "
                  "study and compare draw each rate from "
                  "its own stream of the seed; afsim run --study-stream draws from the study's)")
      ->check(seed_number());
  if (!with_rr_file) return;
  // A recorded rhythm fixes the rhythm, its rate and the beat count (README.md, "Recorded RR
  // series"), so --rhythm, --hr and --beats cannot go with it.
  auto* rr = cmd->add_option("--rr-file", shortcuts.rr_file,
                             "Play back a recorded RR series: one interval a line, ann2rr -V "
                             "output, or CSV with --rr-column (README: Recorded RR series)")
                 ->check(CLI::ExistingFile)
                 ->excludes(beats_opt);
  if (rhythm_opt) rr->excludes(rhythm_opt);
  if (hr_opt) rr->excludes(hr_opt);
  rr_file_option = rr;
  cmd->add_option("--rr-column", shortcuts.rr_column,
                  "Column of the RR intervals in --rr-file: a CSV column name, or the number of a "
                  "whitespace-separated column (2 for ann2rr -V -v)")
      ->needs(rr);
  cmd->add_option("--rr-unit", shortcuts.rr_unit, "Unit of the values in --rr-file (default: s)")
      ->check(CLI::IsMember(choice_names(kRrUnits)))
      ->needs(rr);
}

ConfigRequest ModelOptions::request() const {
  ConfigRequest req;
  req.preset = preset;
  if (config) req.file = *config;
  req.overrides.assign(set.begin(), set.end());
  append_run_shortcuts(req, shortcuts);
  return req;
}

Parameters ModelOptions::resolve() const { return load_parameters(request()); }

}  // namespace afsim::app
