// afsim._afsim.run: one simulation (simulation/run.hpp), as `afsim run` without files. The
// beats come back as an array with the columns of beats.csv, the first trace_beats collected
// beats sampled every trace_dt_s with the columns of trace.csv, the summary and parameters as
// the JSON of summary.json (output/run_output.hpp).
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "afsim/analysis/index_catalog.hpp"
#include "afsim/input/config_loader.hpp"
#include "afsim/model/circulation.hpp"
#include "afsim/output/run_output.hpp"
#include "afsim/simulation/run.hpp"
#include "bindings.hpp"

namespace afsim::python {

namespace {

constexpr std::size_t kBeatColumns = 4 + kIndexCount;
constexpr const char* kTraceAlgebraic[] = {"P_la_mmHg",  "P_lv_mmHg", "P_ra_mmHg", "P_rv_mmHg",
                                           "Q_mi_mlps",  "Q_ao_mlps", "Q_ti_mlps", "Q_po_mlps",
                                           "Q_svn_mlps", "Q_pvn_mlps"};
constexpr std::size_t kTraceColumns = 1 + kStateCount + std::size(kTraceAlgebraic);

/// The header of beats.csv (BeatsCsvWriter).
std::vector<std::string> beat_columns() {
  std::vector<std::string> c = {"beat", "onset_s", "RR_s", "HR_bpm"};
  for (const IndexInfo& info : index_catalog()) c.emplace_back(info.key);
  return c;
}

/// The header of trace.csv (TraceCsvWriter).
std::vector<std::string> trace_columns() {
  std::vector<std::string> c = {"t_s"};
  for (const auto& n : state_names()) c.emplace_back(n);
  for (const char* n : kTraceAlgebraic) c.emplace_back(n);
  return c;
}

/// Trace samples, row by row, in memory (the columns of trace.csv).
class TraceRows final : public TraceSink {
 public:
  explicit TraceRows(std::vector<double>& out) : out_(out) {}
  void sample(double t_s, const State& y, const AlgebraicQuantities& d) override {
    out_.push_back(t_s);
    out_.insert(out_.end(), y.begin(), y.end());
    for (double v :
         {d.P_la, d.P_lv, d.P_ra, d.P_rv, d.Q_mi, d.Q_ao, d.Q_ti, d.Q_po, d.Q_svn, d.Q_pvn})
      out_.push_back(v);
  }

 private:
  std::vector<double>& out_;
};

/// A rows x columns float64 array of `values` (row-major).
py::array_t<double> matrix(const std::vector<double>& values, std::size_t columns) {
  const auto rows = static_cast<py::ssize_t>(values.size() / columns);
  py::array_t<double> a({rows, static_cast<py::ssize_t>(columns)});
  if (!values.empty()) std::memcpy(a.mutable_data(), values.data(), values.size() * sizeof(double));
  return a;
}

struct RunData {
  Parameters params;
  RunSummary summary;
  std::vector<double> beats;  ///< kBeatColumns per beat
  std::vector<double> trace;  ///< kTraceColumns per sample
};

py::dict run(const ModelArgs& args, std::int64_t trace_beats, double trace_dt_s) {
  if (trace_beats < 0) throw_out_of_range("trace_beats", static_cast<double>(trace_beats), ">= 0");
  if (!(trace_dt_s >= 1e-6 && trace_dt_s <= 0.1))
    throw_out_of_range("trace_dt", trace_dt_s, "[1e-06, 0.1] s");
  RunData data;
  data.params = resolve_parameters(args);
  warn_if_tolerance_unvalidated(data.params);
  std::atomic<bool> cancel{false};
  run_interruptibly(cancel, [&] {
    const Parameters& p = data.params;
    // Room for the beats (up to a million; more grow the vector), so growth is rare.
    data.beats.reserve(
        static_cast<std::size_t>(std::min<std::int64_t>(p.simulation.beats, 1000000)) *
        kBeatColumns);
    if (trace_beats > 0) {
      // Room for the traced beats at up to 1.5 x the mean RR, so growth is rare.
      const double samples =
          1.5 * static_cast<double>(trace_beats) * 60.0 / p.rhythm.hr_bpm / trace_dt_s;
      data.trace.reserve(static_cast<std::size_t>(samples) * kTraceColumns);
    }
    TraceRows trace(data.trace);
    RunOptions opt;
    opt.cancel = &cancel;
    opt.trace = trace_beats > 0 ? &trace : nullptr;
    opt.trace_beats = trace_beats;
    opt.trace_dt_s = trace_dt_s;
    opt.on_beat = [&data](const BeatRecord& r) {
      data.beats.push_back(static_cast<double>(r.beat));
      data.beats.push_back(r.onset_s);
      data.beats.push_back(r.rr_s);
      data.beats.push_back(r.hr_bpm);
      data.beats.insert(data.beats.end(), r.values.begin(), r.values.end());
    };
    data.summary = run_simulation(p, opt);
  });
  py::dict out;
  out["beat_columns"] = beat_columns();
  out["beats"] = matrix(data.beats, kBeatColumns);
  out["trace_columns"] = trace_columns();
  out["trace"] = matrix(data.trace, kTraceColumns);
  out["summary"] = json_text(summary_to_json(data.summary, data.params));
  out["parameters"] = json_text(parameters_to_json(data.params));
  return out;
}

}  // namespace

void register_run(py::module_& m) {
  m.def(
      "run",
      [](std::optional<std::string> preset, const py::list& overrides,
         std::optional<std::string> rhythm, std::optional<double> hr,
         std::optional<std::int64_t> beats, std::optional<std::int64_t> transient,
         std::optional<std::int64_t> seed, std::optional<std::vector<double>> rr,
         std::int64_t trace_beats, double trace_dt_s) {
        ModelArgs a{std::move(preset),
                    set_entries(overrides),
                    std::move(rhythm),
                    hr,
                    beats,
                    transient,
                    seed,
                    std::move(rr)};
        return run(a, trace_beats, trace_dt_s);
      },
      py::arg("preset"), py::arg("overrides"), py::arg("rhythm"), py::arg("hr"), py::arg("beats"),
      py::arg("transient"), py::arg("seed"), py::arg("rr"), py::arg("trace_beats"),
      py::arg("trace_dt_s"),
      "One run: {beat_columns, beats (array), trace_columns, trace (array), summary (JSON), "
      "parameters (JSON)}.");
}

}  // namespace afsim::python
