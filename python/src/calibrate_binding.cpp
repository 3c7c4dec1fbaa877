// afsim._afsim.calibrate: `afsim calibrate FILE` without files (app/calibrate_command.cpp,
// docs/calibration.md). The calibration comes from a file (load_calibration_file, as the CLI
// reads it) or from TOML text (load_calibration_text: the package turns a dict into it); the
// fit runs from every start (fit_from_starts) with the GIL released, and its outputs come back
// as the texts of the CLI's files, made by the functions that write them
// (calibration/calibration_outputs.hpp), so every number is the CLI's. The CLI's warnings
// (a failed start, no convergence, not identifiable, at a bound) come back in its words, for
// the package to give as UserWarnings (a dict's naming its entries); a solver tolerance looser
// than validated is a UserWarning before the fit.
#include <pybind11/stl.h>

#include <cmath>
#include <filesystem>
#include <iomanip>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "afsim/calibration/calibration_file.hpp"
#include "afsim/calibration/calibration_outputs.hpp"
#include "afsim/calibration/calibration_warnings.hpp"
#include "afsim/calibration/multistart.hpp"
#include "afsim/calibration/uncertainty.hpp"
#include "bindings.hpp"

namespace afsim::python {

namespace {

void user_warning(const std::string& text) {
  py::module_::import("warnings")
      .attr("warn")(text, py::module_::import("builtins").attr("UserWarning"), 2);
}

/// What the fit gives back: the CLI's files as text and the best estimate.
struct CalibrationOutputs {
  std::string fit, markdown, parameters, correlation, starts, history, summary, toml;
  std::optional<std::string> samples;
  std::vector<double> estimate;
  std::vector<std::string> warnings;
};

py::dict calibrate(const std::optional<std::string>& path, const std::optional<std::string>& text,
                   const std::string& source_name, const std::string& directory,
                   std::int64_t starts, int threads, std::int64_t posterior_samples) {
  // The CLI's option ranges (app/calibrate_command.cpp), before the file is read.
  if (starts < 1 || starts > 1000)
    throw_out_of_range("starts", static_cast<double>(starts), "[1, 1000]");
  if (threads < 1 || threads > 256) throw_out_of_range("threads", threads, "[1, 256]");
  if (posterior_samples < 0 || posterior_samples > 1000000)
    throw_out_of_range("posterior_samples", static_cast<double>(posterior_samples), "[0, 1e+06]");
  const CalibrationFile f = path ? load_calibration_file(*path)
                                 : load_calibration_text(text.value_or(""), source_name,
                                                         std::filesystem::path(directory));
  // Every evaluation simulates with the base's solver.
  if (const auto w = calibration_tolerance_warning(f)) user_warning(*w);
  std::atomic<bool> cancel{false};
  CalibrationOutputs out = run_interruptibly(cancel, [&] {
    MultistartOptions options;
    options.starts = static_cast<std::size_t>(starts);
    options.threads = threads;
    options.cancel = &cancel;
    const MultistartResult r = fit_from_starts(f, options);
    CalibrationRunInfo info;
    info.threads = threads;
    info.posterior_samples = static_cast<std::size_t>(posterior_samples);
    CalibrationOutputs o;
    const CalibrationTexts t = calibration_texts(f, r, info);
    o.fit = t.fit, o.markdown = t.markdown, o.parameters = t.parameters;
    o.correlation = t.correlation, o.starts = t.starts, o.history = t.history;
    o.summary = t.summary, o.toml = t.toml, o.samples = t.samples;
    o.estimate = r.best_fit().estimate;
    o.warnings = calibration_warnings(f, r);
    return o;
  });
  py::list estimate;
  for (std::size_t j = 0; j < f.parameters.size(); ++j)
    estimate.append(py::make_tuple(f.parameters[j].key, out.estimate[j]));
  py::dict d;
  d["fit_csv"] = out.fit;
  d["fit_md"] = out.markdown;
  d["parameters_csv"] = out.parameters;
  d["correlation_csv"] = out.correlation;
  d["starts_csv"] = out.starts;
  d["history_csv"] = out.history;
  d["summary_json"] = out.summary;
  d["calibrated_toml"] = out.toml;
  d["samples_csv"] = out.samples ? py::object(py::str(*out.samples)) : py::object(py::none());
  d["estimate"] = estimate;
  d["warnings"] = out.warnings;
  return d;
}

}  // namespace

void register_calibrate(py::module_& m) {
  m.def("calibrate", &calibrate, py::arg("path"), py::arg("text"), py::arg("source_name"),
        py::arg("directory"), py::arg("starts"), py::arg("threads"), py::arg("posterior_samples"),
        "A calibration (afsim calibrate) from a file `path` or TOML `text` (named source_name, "
        "its relative base in directory): {fit_csv, fit_md, parameters_csv, correlation_csv, "
        "starts_csv, history_csv, summary_json, calibrated_toml, samples_csv (or None), "
        "estimate [(key, value)], warnings [str]}, the CLI's files as text.");
}

}  // namespace afsim::python
