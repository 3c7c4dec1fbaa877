// A recorded rhythm (recorded_rhythm.hpp): a series of RR intervals played back as the rhythm,
// and the heart rate and beat count it fixes, each inside its schema range.
#include "afsim/input/recorded_rhythm.hpp"

#include <sstream>
#include <stdexcept>

#include "afsim/input/config_loader.hpp"
#include "afsim/input/rr_file.hpp"
#include "afsim/input/schema_keys.hpp"
#include "afsim/rhythm/rr_series.hpp"

namespace afsim {

namespace {

/// Sets rhythm.recorded = series, hr_bpm = 60 / its mean RR and simulation.beats = its count,
/// each checked against its range (RrFileError naming the series' source).
void set_recorded_series(Parameters& p, std::shared_ptr<const RrSeries> series) {
  const RrSeriesStatistics& st = series->statistics;
  const auto count = st.count;
  const Range beats_range = config::schema_range("simulation.beats");
  if (!beats_range.contains(static_cast<double>(count)))
    throw RrFileError(series->source + ": " + std::to_string(count) +
                      " RR intervals; simulation.beats admits " + describe_range(beats_range, "1"));
  const double hr_bpm = 60.0 / st.mean_s;
  const Range hr_range = config::schema_range("rhythm.hr_bpm");
  if (!hr_range.contains(hr_bpm)) {
    std::ostringstream os;
    os.precision(4);
    os << series->source << ": the mean RR " << st.mean_s << " s is a heart rate of " << hr_bpm
       << " bpm, outside the range of rhythm.hr_bpm: " << describe_range(hr_range, "bpm");
    throw RrFileError(os.str());
  }
  p.rhythm.hr_bpm = hr_bpm;
  p.simulation.beats = count;
  p.rhythm.recorded = std::move(series);
}

}  // namespace

namespace config {

void load_recorded_rhythm(
    Parameters& p, const FlatConfig& cfg, bool beats_by_user,
    std::shared_ptr<const RrSeries> series,
    const std::function<std::string(const std::filesystem::path&)>& read_rr_file) {
  if (!series) {
    const std::filesystem::path path(p.rhythm.rr_file);
    const std::string bytes = read_rr_file ? read_rr_file(path) : read_rr_file_bytes(path);
    series = std::make_shared<const RrSeries>(
        make_rr_series(bytes, p.rhythm.rr_file, {p.rhythm.rr_column, p.rhythm.rr_unit}));
  }
  const auto count = series->statistics.count;
  if (beats_by_user && p.simulation.beats != count)
    throw ConfigError(cfg.at("simulation.beats").origin +
                      ": simulation.beats = " + std::to_string(p.simulation.beats) +
                      ", but a recorded rhythm collects every interval of " + p.rhythm.rr_file +
                      ": " + std::to_string(count) + " (leave simulation.beats out, or set it to " +
                      std::to_string(count) + ")");
  set_recorded_series(p, std::move(series));
}

}  // namespace config

void use_recorded_series(Parameters& p, std::shared_ptr<const RrSeries> series) {
  if (!series) throw std::invalid_argument("use_recorded_series: no series");
  p.rhythm.kind = RhythmKind::recorded;
  p.rhythm.rr_file = series->source;
  p.rhythm.rr_column.clear();
  p.rhythm.rr_unit = RrUnit::s;
  set_recorded_series(p, std::move(series));
  validate_parameters(p);
}

}  // namespace afsim
