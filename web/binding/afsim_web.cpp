// The page's module (docs/web.md): the library's loading path and runs, bound to JavaScript with
// embind. Nothing here computes: a config is loaded by input/config_loader exactly as
// `afsim run --config FILE --set ...` loads it (the same validation and messages), and a run is
// a SimulationRun (simulation/run.hpp) advanced a few beats per call, so that the page hands
// control back to the browser between calls. No exception crosses into JavaScript: every
// failure becomes an `error` string, worded as the CLI words it after "afsim: error: ".
//
// JavaScript API (createAfsim() resolves to the module):
//   m.indexCatalog()                      -> [{key, unit, perBeat, description}]
//   m.presetNames()                       -> ["anselmino2015-af", ...]
//   new m.WebRun(config, sets, rrName, rrText, traceDt_s)
//     config: TOML text of a config file ("" = none; `base = "PRESET"` chooses the preset);
//     sets: `--set` lines ("rhythm.hr_bpm = 90"), one a line, in order; rrName/rrText: the name
//     and bytes of an RR file that `rhythm.rr_file = "rrName"` in config or sets refers to ("" =
//     none); traceDt_s: the interval of the traces (0 = no traces).
//   run.error()        the loading error, "" if loaded (then nothing else works)
//   run.configToml()   the complete parameter set as TOML (`afsim run --config` runs it)
//   run.step(n)        advances until n more beats are collected or the run ends:
//                      {beats: [{beat, onsetS, rrS, hrBpm, values: [kIndexCount]}],
//                       trace: {tS, pLv, pSas, pLa, vLv} (Float64Arrays), simulated (beat
//                       windows integrated so far, transient too), done, error}
//   run.summary()      {indexes: [{mean, sd, count}], beats, rrMeanS, rrSdS, error} once done
//   run.initialVolumeMl()   the blood volume at the start [ml]
//   run.delete()       frees it (embind objects are not garbage-collected)
#include <emscripten/bind.h>
#include <emscripten/val.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "afsim/analysis/index_catalog.hpp"
#include "afsim/input/config_loader.hpp"
#include "afsim/input/rr_file.hpp"
#include "afsim/simulation/run.hpp"

namespace afsim::web {

namespace {
using emscripten::val;

/// The message of the exception being handled, as `afsim run` states it.
std::string current_error() {
  try {
    throw;
  } catch (const Interrupted&) {
    return "interrupted";
  } catch (const SolverError& e) {
    return std::string("simulation failed: ") + e.what();
  } catch (const std::exception& e) {
    return e.what();
  } catch (...) {
    return "unknown error";
  }
}

val float_array(const std::vector<double>& v) {
  // A copy owned by JavaScript (a typed_memory_view would alias memory that can move).
  val out = val::global("Float64Array").new_(v.size());
  out.call<void>("set", val(emscripten::typed_memory_view(v.size(), v.data())));
  return out;
}

/// The samples of P_lv, P_sas, P_la and V_lv since the last step().
class TraceBuffer final : public TraceSink {
 public:
  void sample(double t_s, const State& y, const AlgebraicQuantities& d) override {
    t_s_.push_back(t_s);
    p_lv_.push_back(d.P_lv);
    p_sas_.push_back(y[state::P_sas]);
    p_la_.push_back(d.P_la);
    v_lv_.push_back(y[state::V_lv]);
  }
  val take() {
    val out = val::object();
    out.set("tS", float_array(t_s_));
    out.set("pLv", float_array(p_lv_));
    out.set("pSas", float_array(p_sas_));
    out.set("pLa", float_array(p_la_));
    out.set("vLv", float_array(v_lv_));
    for (auto* v : {&t_s_, &p_lv_, &p_sas_, &p_la_, &v_lv_}) v->clear();
    return out;
  }

 private:
  std::vector<double> t_s_, p_lv_, p_sas_, p_la_, v_lv_;
};
}  // namespace

class WebRun {
 public:
  WebRun(const std::string& config, const std::string& sets, const std::string& rr_name,
         const std::string& rr_text, double trace_dt_s) {
    try {
      ConfigRequest request;
      for (std::size_t start = 0; start < sets.size();) {
        const std::size_t end = std::min(sets.find('\n', start), sets.size());
        if (end > start) request.overrides.emplace_back(sets.substr(start, end - start));
        start = end + 1;
      }
      const std::string bytes = rr_text;
      request.read_rr_file = [bytes, rr_name](const std::filesystem::path& path) {
        if (rr_name.empty() || path.filename() != std::filesystem::path(rr_name).filename())
          throw RrFileError(path.string() + ": no such RR file (drop it on the page)");
        return bytes;
      };
      params_ = load_parameters_from_text(config, "config.toml", request);
      RunOptions options;
      if (trace_dt_s > 0) {
        options.trace = &trace_;
        options.trace_beats = INT64_MAX / 2;  // every collected beat (transient + this fits)
        options.trace_dt_s = trace_dt_s;
      }
      options.on_beat = [this](const BeatRecord& r) { pending_.push_back(r); };
      options.on_simulated_beat = [this](std::int64_t simulated, double volume_ml) {
        if (simulated == 0) initial_volume_ml_ = volume_ml;
      };
      run_ = std::make_unique<SimulationRun>(*params_, options);
    } catch (...) {
      error_ = current_error();
    }
  }

  std::string error() const { return error_; }

  std::string config_toml() const { return params_ ? parameters_to_toml(*params_) : ""; }

  double initial_volume_ml() const { return initial_volume_ml_; }

  val step(int beats) {
    val out = val::object();
    val list = val::array();
    if (run_ && error_.empty()) {
      try {
        const std::int64_t target = run_->collected_beats() + beats;
        while (!run_->finished() && run_->collected_beats() < target) run_->advance();
      } catch (...) {
        error_ = current_error();
      }
      for (const BeatRecord& r : pending_) {
        val b = val::object();
        b.set("beat", static_cast<double>(r.beat));
        b.set("onsetS", r.onset_s);
        b.set("rrS", r.rr_s);
        b.set("hrBpm", r.hr_bpm);
        b.set("values", float_array(std::vector<double>(r.values.begin(), r.values.end())));
        list.call<void>("push", b);
      }
      pending_.clear();
      out.set("trace", trace_.take());
    }
    out.set("beats", list);
    out.set("simulated", run_ ? static_cast<double>(run_->simulated_beats()) : 0.0);
    out.set("done", !run_ || !error_.empty() || run_->finished());
    out.set("error", error_);
    return out;
  }

  val summary() const {
    val out = val::object();
    if (!run_ || !error_.empty() || !run_->finished()) {
      out.set("error", error_.empty() ? std::string("the run has not finished") : error_);
      return out;
    }
    try {
      const RunSummary s = run_->summary();
      val list = val::array();
      for (const IndexStatistic& st : s.indexes) {
        val e = val::object();
        e.set("mean", st.mean);
        e.set("sd", st.sd);
        e.set("count", static_cast<double>(st.count));
        list.call<void>("push", e);
      }
      out.set("indexes", list);
      out.set("beats", static_cast<double>(s.beats));
      out.set("rrMeanS", s.rr_mean_s);
      out.set("rrSdS", s.rr_sd_s);
      out.set("solverMethod", s.solver_method);
      out.set("error", std::string());
    } catch (...) {
      out.set("error", current_error());
    }
    return out;
  }

 private:
  std::string error_;
  double initial_volume_ml_ = NAN;
  std::optional<Parameters> params_;
  TraceBuffer trace_;
  std::vector<BeatRecord> pending_;
  std::unique_ptr<SimulationRun> run_;
};

val index_catalog_js() {
  val list = val::array();
  for (const IndexInfo& i : index_catalog()) {
    val e = val::object();
    e.set("key", std::string(i.key));
    e.set("unit", std::string(i.unit));
    e.set("perBeat", i.kind == IndexKind::per_beat);
    e.set("description", std::string(i.description));
    list.call<void>("push", e);
  }
  return list;
}

val preset_names_js() {
  val list = val::array();
  for (const std::string& n : preset_names()) list.call<void>("push", n);
  return list;
}

EMSCRIPTEN_BINDINGS(afsim_web) {
  emscripten::function("indexCatalog", &index_catalog_js);
  emscripten::function("presetNames", &preset_names_js);
  emscripten::class_<WebRun>("WebRun")
      .constructor<const std::string&, const std::string&, const std::string&, const std::string&,
                   double>()
      .function("error", &WebRun::error)
      .function("configToml", &WebRun::config_toml)
      .function("initialVolumeMl", &WebRun::initial_volume_ml)
      .function("step", &WebRun::step)
      .function("summary", &WebRun::summary);
}

}  // namespace afsim::web
