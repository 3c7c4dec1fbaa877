#include "afsim/study/rate_study.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <memory>
#include <sstream>

#include "afsim/input/config_loader.hpp"
#include "afsim/output/run_output.hpp"
#include "afsim/output/worker_pool.hpp"

namespace afsim {

std::uint64_t heart_rate_stream_id(double hr_bpm) {
  return static_cast<std::uint64_t>(std::llround(hr_bpm * 1000.0));
}

Table1 make_table1(const std::vector<HeartRateResult>& runs) {
  Table1 t;
  for (const auto& r : runs) t.heart_rates_bpm.push_back(r.hr_bpm);
  for (std::size_t i = 0; i < kIndexCount; ++i) {
    const IndexInfo& info = index_catalog()[i];
    Table1Row row;
    row.key = std::string(info.key);
    row.unit = std::string(info.unit);
    for (const auto& r : runs) {
      row.mean.push_back(r.summary.indexes[i].mean);
      row.sd.push_back(r.summary.indexes[i].sd);
    }
    row.max_var_pct = max_variation_pct(row.mean);
    t.rows.push_back(std::move(row));
  }
  return t;
}

namespace {
/// Per-run output files, committed only when every run succeeded.
struct RunOutputs {
  std::unique_ptr<BeatsCsvWriter> beats;
  std::unique_ptr<TraceCsvWriter> trace;
  std::unique_ptr<AtomicFile> summary;
};
}  // namespace

std::vector<RunSummary> run_study_runs(const std::vector<StudyRun>& runs, int threads_requested,
                                       std::int64_t trace_beats, const std::atomic<bool>* cancel,
                                       const StudyProgress& progress) {
  const std::size_t n = runs.size();
  std::vector<RunSummary> summaries(n);
  std::vector<RunOutputs> outputs(n);
  std::vector<std::exception_ptr> errors(n);
  std::atomic<bool> failed{false};
  // Each run on the next free thread; after a failure the rest are skipped.
  for_each_index(n, threads_requested, [&](std::size_t i) {
    if (failed.load()) return;
    try {
      const StudyRun& run = runs[i];
      const Parameters& p = run.params;
      auto& o = outputs[i];
      if (!run.dir.empty()) {
        prepare_output_directory(run.dir);
        o.beats = std::make_unique<BeatsCsvWriter>(run.dir / "beats.csv", p);
        if (trace_beats > 0) o.trace = std::make_unique<TraceCsvWriter>(run.dir / "trace.csv", p);
      }
      RunOptions opt;
      opt.stream_id = run.stream_id;
      opt.trace = o.trace.get();
      opt.trace_beats = o.trace ? trace_beats : 0;
      // Stop this run when the user interrupts or another run failed.
      std::atomic<bool> stop{false};
      opt.cancel = &stop;
      opt.on_beat = [&](const BeatRecord& r) {
        if (o.beats) o.beats->write(r);
        if ((cancel && cancel->load()) || failed.load()) stop.store(true);
      };
      opt.on_progress = [&](std::int64_t done, std::int64_t total) {
        if (progress) progress(i, done, total);
      };
      summaries[i] = run_simulation(p, opt);
      if (!run.dir.empty()) {
        o.summary = std::make_unique<AtomicFile>(run.dir / "summary.json");
        o.summary->stream() << summary_to_json(summaries[i], p).dump(2) << '\n';
      }
    } catch (...) {
      errors[i] = std::current_exception();
      failed.store(true);
    }
  });
  if (cancel && cancel->load()) throw Interrupted();
  for (std::size_t i = 0; i < n; ++i) {
    if (!errors[i]) continue;
    try {
      std::rethrow_exception(errors[i]);
    } catch (const Interrupted&) {
      continue;  // stopped because another run failed
    } catch (const OutputError&) {
      throw;  // names its file already; an output error, not a failed simulation
    } catch (const SolverError& e) {
      throw SolverError(runs[i].label + ": " + e.what());
    } catch (const std::exception& e) {
      throw std::runtime_error(runs[i].label + ": " + e.what());
    }
  }
  // Every file written out before any is renamed into place: a full disk or a file-size limit
  // fails here with the earlier outputs untouched.
  for (auto& o : outputs) {
    if (o.beats) o.beats->prepare();
    if (o.trace) o.trace->prepare();
    if (o.summary) o.summary->prepare();
  }
  for (auto& o : outputs) {
    if (o.beats) o.beats->commit();
    if (o.trace) o.trace->commit();
    if (o.summary) o.summary->commit();
  }
  return summaries;
}

std::vector<StudyRun> rate_study_runs(const Parameters& base, const std::vector<double>& hr_bpm,
                                      const std::filesystem::path& out,
                                      const std::string& label_prefix) {
  // The study sets the heart rate of each run; a recorded series has its own.
  if (base.rhythm.kind == RhythmKind::recorded)
    throw ConfigError(
        "the rate study sets the heart rate of each run, but a recorded RR series (" +
        base.rhythm.rr_file +
        ") has its own: play it back with afsim run --rr-file, or beside sinus rhythm with "
        "afsim compare --rr-file");
  return rate_study_runs(base, {}, hr_bpm, out, label_prefix);
}

std::vector<StudyRun> rate_study_runs(const Parameters& base,
                                      const std::vector<ConfigOverride>& overrides,
                                      const std::vector<double>& hr_bpm,
                                      const std::filesystem::path& out,
                                      const std::string& label_prefix) {
  std::vector<StudyRun> runs;
  // Parameters of every heart rate are resolved and validated before anything runs.
  for (double hr : hr_bpm) {
    StudyRun run;
    const std::string rate = heart_rate_dir_name(hr).substr(3);
    // Through the loader: the rate's range is the schema's, its messages the loader's.
    const std::string origin = label_prefix + "--hr " + rate;
    std::vector<ConfigOverride> at_rate = overrides;
    at_rate.emplace_back("rhythm.hr_bpm", hr, origin);
    run.params = with_overrides(base, at_rate, origin);
    run.stream_id = heart_rate_stream_id(hr);
    if (!out.empty()) run.dir = out / heart_rate_dir_name(hr);
    run.label = label_prefix + "heart rate " + rate + " bpm";
    runs.push_back(std::move(run));
  }
  return runs;
}

StudyResult run_rate_study(const StudyRequest& req, const StudyProgress& progress) {
  const auto wall0 = std::chrono::steady_clock::now();
  const std::vector<StudyRun> runs = rate_study_runs(req.base, req.hr_bpm, req.out, "");
  const std::vector<RunSummary> summaries =
      run_study_runs(runs, req.threads, req.trace_beats, req.cancel, progress);
  StudyResult result;
  for (std::size_t i = 0; i < runs.size(); ++i)
    result.runs.push_back({req.hr_bpm[i], runs[i].params, summaries[i]});
  result.table = make_table1(result.runs);
  result.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return result;
}

}  // namespace afsim
