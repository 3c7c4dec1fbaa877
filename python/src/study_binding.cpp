// afsim._afsim.study and .compare: the rate study (study/rate_study.hpp) and AF beside sinus
// rhythm (study/rhythm_comparison.hpp) without files (an empty `out`). Tables come back as
// ordered columns {name: values} with the names of table1.csv (output/table1_csv.hpp) and
// compare.csv (output/comparison_table.hpp), the numbers unrounded; each run's summary as the JSON
// of its summary.json.
#include <pybind11/stl.h>

#include "afsim/input/config_loader.hpp"
#include "afsim/output/comparison_table.hpp"
#include "afsim/output/csv_cells.hpp"
#include "afsim/output/run_output.hpp"
#include "afsim/study/rate_study.hpp"
#include "afsim/study/rhythm_comparison.hpp"
#include "bindings.hpp"

namespace afsim::python {

namespace {

/// The checks of the CLI's --hr list and --threads (CLI11 ranges in app/commands.cpp), worded
/// as the config loader's: each heart rate is resolved as `hr` on the study's base options, so
/// a rate outside rhythm.hr_bpm's range, or where the rhythm has no RR distribution, gives
/// the message of afsim.run(hr=...).
void check_study_options(const ModelArgs& base, const std::vector<double>& hr_bpm, int threads) {
  if (hr_bpm.empty()) throw ConfigError("hr: at least one heart rate is needed");
  for (double hr : hr_bpm) {
    ModelArgs at_rate = base;
    at_rate.hr_bpm = hr;
    resolve_parameters(at_rate);
  }
  if (threads < 1 || threads > 256) throw_out_of_range("threads", threads, "[1, 256]");
}

/// The first two columns of a table, key and unit, one entry a row (Table1Row, ComparisonRow).
template <class Rows>
py::dict key_unit_columns(const Rows& rows) {
  py::dict d;
  py::list keys, units;
  for (const auto& r : rows) {
    keys.append(r.key);
    units.append(r.unit);
  }
  d["key"] = keys;
  d["unit"] = units;
  return d;
}

py::dict table1_columns(const Table1& t) {
  py::dict d = key_unit_columns(t.rows);
  for (std::size_t h = 0; h < t.heart_rates_bpm.size(); ++h) {
    const std::string rate = csv::format_number(t.heart_rates_bpm[h]);
    py::list mean, sd;
    for (const auto& r : t.rows) {
      mean.append(r.mean[h]);
      sd.append(r.sd[h]);
    }
    d[py::str("mean_" + rate)] = mean;
    d[py::str("sd_" + rate)] = sd;
  }
  py::list max_var;
  for (const auto& r : t.rows) max_var.append(r.max_var_pct);
  d["max_var_pct"] = max_var;
  return d;
}

py::dict comparison_columns(const ComparisonTable& t) {
  py::dict d = key_unit_columns(t.rows);
  for (std::size_t h = 0; h < t.heart_rates_bpm.size(); ++h) {
    const std::string rate = csv::format_number(t.heart_rates_bpm[h]);
    py::list af_mean, af_sd, nsr_mean, nsr_sd, diff;
    for (const auto& r : t.rows) {
      const ComparisonCell& c = r.cells[h];
      af_mean.append(c.af_mean);
      af_sd.append(c.af_sd);
      nsr_mean.append(c.nsr_mean);
      nsr_sd.append(c.nsr_sd);
      diff.append(c.diff_pct);
    }
    d[py::str("af_mean_" + rate)] = af_mean;
    d[py::str("af_sd_" + rate)] = af_sd;
    d[py::str("nsr_mean_" + rate)] = nsr_mean;
    d[py::str("nsr_sd_" + rate)] = nsr_sd;
    d[py::str("diff_pct_" + rate)] = diff;
  }
  return d;
}

py::dict study_dict(const StudyResult& r, const Parameters& base) {
  py::dict d;
  d["table"] = table1_columns(r.table);
  py::list runs;
  for (const auto& run : r.runs) runs.append(json_text(summary_to_json(run.summary, run.params)));
  d["runs"] = runs;
  d["heart_rates_bpm"] = r.table.heart_rates_bpm;
  d["parameters"] = json_text(parameters_to_json(base));
  d["wall_seconds"] = r.wall_seconds;
  return d;
}

ModelArgs study_args(std::optional<std::string> preset, const py::list& overrides,
                     std::optional<std::string> rhythm, std::optional<std::int64_t> beats,
                     std::optional<std::int64_t> transient, std::optional<std::int64_t> seed) {
  return {std::move(preset),
          set_entries(overrides),
          std::move(rhythm),
          std::nullopt,
          beats,
          transient,
          seed,
          std::nullopt};
}

/// A study or a comparison without files (`Request` StudyRequest or ComparisonRequest): the base
/// through the loader with its tolerance warning, the heart rates and threads checked as the
/// CLI's, no traces; then run(req) in a worker thread that Ctrl-C stops (run_interruptibly).
/// `req` keeps the request (its cancel flag reset) for what the result needs of it.
template <class Request, class Run>
auto run_without_files(const ModelArgs& args, std::vector<double> hr_bpm, int threads, Request& req,
                       Run run) {
  req.base = resolve_parameters(args);
  warn_if_tolerance_unvalidated(req.base);
  check_study_options(args, hr_bpm, threads);
  req.hr_bpm = std::move(hr_bpm);
  req.threads = threads;
  req.trace_beats = 0;
  std::atomic<bool> cancel{false};
  req.cancel = &cancel;
  auto result = run_interruptibly(cancel, [&] { return run(req); });
  req.cancel = nullptr;
  return result;
}

}  // namespace

void register_studies(py::module_& m) {
  m.def(
      "study",
      [](std::optional<std::string> preset, const py::list& overrides,
         std::optional<std::string> rhythm, std::vector<double> hr_bpm,
         std::optional<std::int64_t> beats, std::optional<std::int64_t> transient,
         std::optional<std::int64_t> seed, int threads) {
        // The study is AF unless asked otherwise (as `afsim study`).
        if (!rhythm) rhythm = "af";
        const ModelArgs args =
            study_args(std::move(preset), overrides, std::move(rhythm), beats, transient, seed);
        StudyRequest req;
        const StudyResult r =
            run_without_files(args, std::move(hr_bpm), threads, req,
                              [](const StudyRequest& q) { return run_rate_study(q); });
        return study_dict(r, req.base);
      },
      py::arg("preset"), py::arg("overrides"), py::arg("rhythm"), py::arg("hr"), py::arg("beats"),
      py::arg("transient"), py::arg("seed"), py::arg("threads"),
      "The rate study: {table (Table 1 columns), runs (summary JSON per heart rate), "
      "heart_rates_bpm, parameters (JSON), wall_seconds}.");
  m.def(
      "compare",
      [](std::optional<std::string> preset, const py::list& overrides,
         std::optional<std::string> rhythm, std::vector<double> hr_bpm,
         std::optional<std::int64_t> beats, std::optional<std::int64_t> transient,
         std::optional<std::int64_t> seed, int threads) {
        // The package passes no rhythm (afsim compare has no --rhythm): the base's, which the
        // comparison replaces by each of the two.
        const ModelArgs args =
            study_args(std::move(preset), overrides, std::move(rhythm), beats, transient, seed);
        ComparisonRequest req;
        // Each half's parameter set (its "parameters"): the base through the loader with the
        // rhythm switch, built (and refused, if the base's rate is one a rhythm does not admit)
        // before anything runs.
        Parameters af, nsr;
        const ComparisonResult r = run_without_files(args, std::move(hr_bpm), threads, req,
                                                     [&](const ComparisonRequest& q) {
                                                       af = with_atrial_fibrillation(q.base);
                                                       nsr = with_sinus_rhythm(q.base);
                                                       return run_rhythm_comparison(q);
                                                     });
        py::dict d;
        d["table"] = comparison_columns(r.table);
        d["af"] = study_dict(r.af, af);
        d["nsr"] = study_dict(r.nsr, nsr);
        d["wall_seconds"] = r.wall_seconds;
        return d;
      },
      py::arg("preset"), py::arg("overrides"), py::arg("rhythm"), py::arg("hr"), py::arg("beats"),
      py::arg("transient"), py::arg("seed"), py::arg("threads"),
      "AF beside sinus rhythm: {table (compare.csv columns), af, nsr (as study), "
      "wall_seconds}.");
}

}  // namespace afsim::python
