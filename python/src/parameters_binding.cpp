// Parameter sets for the Python module: resolve_parameters (the CLI's way of building one,
// app/commands.cpp ModelOptions::resolve) with a recorded RR series given as an array, and the
// functions afsim.presets, afsim.params, the index catalogue and the paper's Table 1.
//
// A recorded series as data (rr_s) is played back as the config loader plays back
// rhythm.rr_file (input/config_loader.cpp, load_recorded_rhythm): the same plausibility bounds
// per interval (input/rr_file.hpp, 0.2-3 s), rhythm.hr_bpm = 60 / mean RR inside the schema's
// range, simulation.beats = the number of intervals. Its provenance (summary "recorded_rr"):
// source "<rr array>", the SHA-256 and size of the intervals as float64 bytes.
#include <pybind11/stl.h>

#include <cmath>
#include <cstring>
#include <memory>
#include <sstream>

#include "afsim/analysis/index_catalog.hpp"
#include "afsim/input/config_loader.hpp"
#include "afsim/input/embedded_data.hpp"
#include "afsim/input/rr_file.hpp"
#include "afsim/input/run_shortcuts.hpp"
#include "afsim/model/parameter_schema.hpp"
#include "afsim/output/run_output.hpp"
#include "afsim/rhythm/rr_series.hpp"
#include "afsim/version.hpp"
#include "bindings.hpp"

namespace afsim::python {

namespace {

constexpr const char* kArraySource = "<rr array>";

/// "rhythm.hr_bpm = 90.0": the CLI's --hr override, a TOML float with every digit.
std::string number_text(double v) {
  std::ostringstream os;
  os.precision(6);
  os << v;
  return os.str();
}

/// The series of the intervals, checked as the lines of an RR file are.
std::shared_ptr<RrSeries> array_series(const std::vector<double>& rr_s) {
  if (rr_s.empty()) throw ConfigError("rr: no RR intervals (at least one is needed)");
  if (static_cast<double>(rr_s.size()) > 1e8)
    throw ConfigError("rr: " + std::to_string(rr_s.size()) +
                      " RR intervals; simulation.beats admits [1, 1e+08]");
  const auto plausible = [](double v) {
    return std::isfinite(v) && v >= kMinPlausibleRr_s && v <= kMaxPlausibleRr_s;
  };
  for (std::size_t i = 0; i < rr_s.size(); ++i) {
    if (plausible(rr_s[i])) continue;
    std::string msg = "rr[" + std::to_string(i) + "] = " + number_text(rr_s[i]) +
                      " s is implausible: expected " + number_text(kMinPlausibleRr_s) + " to " +
                      number_text(kMaxPlausibleRr_s) + " s";
    if (plausible(rr_s[i] / 1000.0)) msg += "; it looks like milliseconds: pass rr / 1000";
    throw ConfigError(msg);
  }
  auto series = std::make_shared<RrSeries>();
  series->source = kArraySource;
  series->intervals_s = rr_s;
  series->size_bytes = rr_s.size() * sizeof(double);
  std::string bytes(series->size_bytes, '\0');
  std::memcpy(bytes.data(), rr_s.data(), bytes.size());
  series->sha256 = sha256_hex(bytes);
  series->statistics = rr_series_statistics(rr_s);
  return series;
}

/// The schema's range of rhythm.hr_bpm.
struct HrRange {
  Range range;
  void number(std::string_view s, std::string_view n, const double&, std::string_view,
              const Range& r) {
    if (s == "rhythm" && n == "hr_bpm") range = r;
  }
  void integer(std::string_view, std::string_view, const std::int64_t&, std::string_view,
               const Range&) {}
  void seed(std::string_view, std::string_view, const std::uint64_t&) {}
  void flag(std::string_view, std::string_view, const bool&) {}
  template <class E, class T>
  void choice(std::string_view, std::string_view, const E&, const T&) {}
  void text(std::string_view, std::string_view, const std::string&, TextKind) {}
};

/// Plays back `series` with everything else of `p` (as load_recorded_rhythm).
void use_recorded_series(Parameters& p, std::shared_ptr<RrSeries> series) {
  const RrSeriesStatistics& st = series->statistics;
  HrRange hr;
  visit_parameters(p, hr);
  const double hr_bpm = 60.0 / st.mean_s;
  if (!hr.range.contains(hr_bpm)) {
    std::ostringstream os;
    os.precision(4);
    os << kArraySource << ": the mean RR " << st.mean_s << " s is a heart rate of " << hr_bpm
       << " bpm, outside the range of rhythm.hr_bpm: [" << hr.range.min << ", " << hr.range.max
       << "] bpm";
    throw ConfigError(os.str());
  }
  p.rhythm.kind = RhythmKind::recorded;
  p.rhythm.rr_file = kArraySource;
  p.rhythm.rr_column.clear();
  p.rhythm.rr_unit = RrUnit::s;
  p.rhythm.hr_bpm = hr_bpm;
  p.simulation.beats = st.count;
  p.rhythm.recorded = std::move(series);
  validate_parameters(p);
}

ModelArgs model_args(std::optional<std::string> preset, std::vector<std::string> overrides,
                     std::optional<std::string> rhythm, std::optional<double> hr,
                     std::optional<std::int64_t> beats, std::optional<std::int64_t> transient,
                     std::optional<std::uint64_t> seed) {
  return {std::move(preset), std::move(overrides), std::move(rhythm), hr, beats, transient, seed,
          std::nullopt};
}

}  // namespace

Parameters resolve_parameters(const ModelArgs& a) {
  // As the CLI's --rr-file, an array of intervals fixes the rhythm, its rate and the beats.
  if (a.rr_s) {
    const char* conflicting = a.rhythm ? "rhythm" : a.hr_bpm ? "hr" : a.beats ? "beats" : nullptr;
    if (conflicting)
      throw ConfigError(std::string("rr excludes ") + conflicting +
                        ": a recorded RR series fixes the rhythm, its heart rate and the beats");
  }
  ConfigRequest req;
  req.preset = a.preset;
  req.overrides.assign(a.overrides.begin(), a.overrides.end());
  // The keywords are the CLI's shortcuts: typed overrides, validated as their keys.
  append_run_shortcuts(req, {a.rhythm, a.hr_bpm, a.beats, a.transient, a.seed, std::nullopt,
                             std::nullopt, std::nullopt});
  Parameters p = load_parameters(req);
  if (a.rr_s) use_recorded_series(p, array_series(*a.rr_s));
  return p;
}

void register_parameters(py::module_& m) {
  m.attr("__version__") = kVersion;
  m.def("presets", &preset_names, "Names of the shipped presets.");
  m.def("parameter_keys", &parameter_keys, "Every configuration key, dotted.");
  m.def(
      "params_json",
      [](std::optional<std::string> preset, std::vector<std::string> overrides,
         std::optional<std::string> rhythm, std::optional<double> hr,
         std::optional<std::int64_t> beats, std::optional<std::int64_t> transient,
         std::optional<std::uint64_t> seed) {
        return json_text(parameters_to_json(
            resolve_parameters(model_args(std::move(preset), std::move(overrides),
                                          std::move(rhythm), hr, beats, transient, seed))));
      },
      py::arg("preset"), py::arg("overrides"), py::arg("rhythm"), py::arg("hr"), py::arg("beats"),
      py::arg("transient"), py::arg("seed"), "The resolved parameter set as JSON text.");
  m.def(
      "params_toml",
      [](std::optional<std::string> preset, std::vector<std::string> overrides,
         std::optional<std::string> rhythm, std::optional<double> hr,
         std::optional<std::int64_t> beats, std::optional<std::int64_t> transient,
         std::optional<std::uint64_t> seed) {
        return parameters_to_toml(
            resolve_parameters(model_args(std::move(preset), std::move(overrides),
                                          std::move(rhythm), hr, beats, transient, seed)));
      },
      py::arg("preset"), py::arg("overrides"), py::arg("rhythm"), py::arg("hr"), py::arg("beats"),
      py::arg("transient"), py::arg("seed"), "The resolved parameter set as TOML (afsim params).");
  m.def("toml_basic_string", &toml_basic_string, py::arg("s"),
        "`s` as a TOML basic string (quoted and escaped).");
  m.def(
      "index_catalog",
      [] {
        std::vector<std::tuple<std::string, std::string, std::string, std::string>> rows;
        for (const IndexInfo& info : index_catalog())
          rows.emplace_back(info.key, info.unit, to_string(info.kind), info.description);
        return rows;
      },
      "(key, unit, kind, description) of the 29 indexes, in Table 1 order.");
  m.def(
      "reference_table1_csv", [] { return std::string(embedded::reference_table1_csv()); },
      "data/reference/anselmino2015_table1.csv as compiled into the library.");
}

}  // namespace afsim::python
