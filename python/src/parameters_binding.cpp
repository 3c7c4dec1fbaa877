// Parameter sets for the Python module: resolve_parameters (the CLI's way of building one,
// app/commands.cpp ModelOptions::resolve) with a recorded RR series given as an array, and the
// functions afsim.presets, afsim.params, the index catalogue and the paper's Table 1.
//
// A recorded series as data (rr_s) is played back as the config loader plays back
// rhythm.rr_file (input/recorded_rhythm.cpp, load_recorded_rhythm): the same plausibility bounds
// per interval (input/rr_file.hpp, 0.2-3 s), rhythm.hr_bpm = 60 / mean RR inside the schema's
// range, simulation.beats = the number of intervals. Its provenance (summary "recorded_rr"):
// source "<rr array>", the SHA-256 and size of the intervals as float64 bytes.
#include <pybind11/stl.h>

#include <memory>
#include <sstream>

#include "afsim/analysis/index_catalog.hpp"
#include "afsim/input/config_loader.hpp"
#include "afsim/input/embedded_data.hpp"
#include "afsim/input/rr_file.hpp"
#include "afsim/model/parameter_schema.hpp"
#include "afsim/output/run_output.hpp"
#include "afsim/rhythm/rr_series.hpp"
#include "afsim/solver/validated_tolerances.hpp"
#include "afsim/version.hpp"
#include "bindings.hpp"

namespace afsim::python {

namespace {

constexpr const char* kArraySource = "<rr array>";

ModelArgs model_args(std::optional<std::string> preset, const py::list& overrides,
                     std::optional<std::string> rhythm, std::optional<double> hr,
                     std::optional<std::int64_t> beats, std::optional<std::int64_t> transient,
                     std::optional<std::int64_t> seed) {
  return {std::move(preset), set_entries(overrides), std::move(rhythm), hr, beats, transient, seed,
          std::nullopt};
}

}  // namespace

std::vector<SetEntry> set_entries(const py::list& entries) {
  std::vector<SetEntry> out;
  for (const py::handle item : entries) {
    const auto t = item.cast<py::tuple>();
    SetEntry e;
    e.key = t[0].cast<std::string>();
    e.text = t[2].cast<std::string>();
    e.origin = t[3].cast<std::string>();
    const py::handle v = t[1];
    if (py::isinstance<py::bool_>(v)) {
      e.value = v.cast<bool>();
    } else if (py::isinstance<py::int_>(v)) {
      int overflow = 0;
      const long long x = PyLong_AsLongLongAndOverflow(v.ptr(), &overflow);
      if (overflow != 0)
        throw ConfigError(e.origin + ": " + py::str(v).cast<std::string>() +
                          " is out of range: must be a 64-bit integer");
      e.value = static_cast<std::int64_t>(x);
    } else if (py::isinstance<py::float_>(v)) {
      e.value = v.cast<double>();
    } else if (py::isinstance<py::str>(v)) {
      e.value = v.cast<std::string>();
    }
    out.push_back(std::move(e));
  }
  return out;
}

void throw_out_of_range(const std::string& name, double value, const std::string& range) {
  std::ostringstream os;
  os << name << ": " << value << " is out of range: must be " << range;
  throw ConfigError(os.str());
}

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
  auto& o = req.overrides;
  for (const SetEntry& e : a.overrides) {
    if (e.key.empty()) {
      ConfigOverride text(e.text);
      text.origin = e.origin;
      o.push_back(std::move(text));
    } else {
      o.emplace_back(e.key, e.value, e.origin);
    }
  }
  // The keywords are the CLI's shortcuts in their order (input/run_shortcuts.hpp): typed
  // overrides validated as their keys, named by the keyword in messages ("hr: key ...").
  if (a.rhythm) o.emplace_back("rhythm.kind", *a.rhythm, "rhythm");
  if (a.hr_bpm) o.emplace_back("rhythm.hr_bpm", *a.hr_bpm, "hr");
  if (a.beats) o.emplace_back("simulation.beats", *a.beats, "beats");
  if (a.transient) o.emplace_back("simulation.transient_beats", *a.transient, "transient");
  if (a.seed) o.emplace_back("simulation.seed", *a.seed, "seed");
  Parameters p = load_parameters(req);
  if (a.rr_s)
    use_recorded_series(
        p, std::make_shared<const RrSeries>(rr_series_from_intervals(*a.rr_s, "rr", kArraySource)));
  return p;
}

void warn_if_tolerance_unvalidated(const Parameters& p) {
  // As the CLI warns (app/command_guard.hpp), in Python's terms.
  if (const auto w = tolerance_warning(p)) {
    const ValidatedTolerance v = validated_tolerance(p);
    std::ostringstream os;
    os << *w << ": pass set={\"solver.rtol\": " << v.rtol << ", \"solver.atol\": " << v.atol << "}";
    py::module_::import("warnings")
        .attr("warn")(os.str(), py::module_::import("builtins").attr("UserWarning"), 2);
  }
}

void register_parameters(py::module_& m) {
  m.attr("__version__") = kVersion;
  m.attr("__commit__") = build_commit();
  m.def("presets", &preset_names, "Names of the shipped presets.");
  m.def("parameter_keys", &parameter_keys, "Every configuration key, dotted.");
  m.def(
      "params_json",
      [](std::optional<std::string> preset, const py::list& overrides,
         std::optional<std::string> rhythm, std::optional<double> hr,
         std::optional<std::int64_t> beats, std::optional<std::int64_t> transient,
         std::optional<std::int64_t> seed) {
        return json_text(parameters_to_json(resolve_parameters(model_args(
            std::move(preset), overrides, std::move(rhythm), hr, beats, transient, seed))));
      },
      py::arg("preset"), py::arg("overrides"), py::arg("rhythm"), py::arg("hr"), py::arg("beats"),
      py::arg("transient"), py::arg("seed"), "The resolved parameter set as JSON text.");
  m.def(
      "params_toml",
      [](std::optional<std::string> preset, const py::list& overrides,
         std::optional<std::string> rhythm, std::optional<double> hr,
         std::optional<std::int64_t> beats, std::optional<std::int64_t> transient,
         std::optional<std::int64_t> seed) {
        return parameters_to_toml(resolve_parameters(model_args(
            std::move(preset), overrides, std::move(rhythm), hr, beats, transient, seed)));
      },
      py::arg("preset"), py::arg("overrides"), py::arg("rhythm"), py::arg("hr"), py::arg("beats"),
      py::arg("transient"), py::arg("seed"), "The resolved parameter set as TOML (afsim params).");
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
