#pragma once
// Internal to the config loader: a recorded rhythm's series and what it fixes (rhythm.hr_bpm,
// simulation.beats). use_recorded_series is public (config_loader.hpp).
#include <filesystem>
#include <functional>
#include <memory>
#include <string>

#include "afsim/input/toml_values.hpp"
#include "afsim/model/parameters.hpp"

namespace afsim::config {

/// With rhythm.kind = recorded and a rhythm.rr_file: plays back `series` if given (a loaded
/// set's own, when rr_file, rr_column and rr_unit are unchanged), else reads rhythm.rr_file
/// (`read_rr_file`, or the file system); sets hr_bpm and simulation.beats from it
/// (config_loader.hpp). `beats_by_user`: simulation.beats came from the config file or an
/// override, and must then be the number of intervals.
void load_recorded_rhythm(
    Parameters& p, const FlatConfig& cfg, bool beats_by_user,
    std::shared_ptr<const RrSeries> series,
    const std::function<std::string(const std::filesystem::path&)>& read_rr_file);

}  // namespace afsim::config
