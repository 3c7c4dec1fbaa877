#include "afsim/study/rate_study.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <memory>
#include <mutex>
#include <sstream>
#include <thread>

#include "afsim/io/config_loader.hpp"
#include "afsim/io/run_output.hpp"

namespace afsim {

std::string heart_rate_dir_name(double hr_bpm) {
  std::ostringstream os;
  os << "hr_" << hr_bpm;
  return os.str();
}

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
/// Per-heart-rate output files, committed only when the whole study succeeded.
struct HeartRateOutputs {
  std::unique_ptr<BeatsCsvWriter> beats;
  std::unique_ptr<TraceCsvWriter> trace;
  std::unique_ptr<AtomicFile> summary;
};
}  // namespace

StudyResult run_rate_study(const StudyRequest& req, const StudyProgress& progress) {
  const auto wall0 = std::chrono::steady_clock::now();
  const std::size_t n = req.hr_bpm.size();
  StudyResult result;
  result.runs.resize(n);
  std::vector<HeartRateOutputs> outputs(n);
  std::vector<std::exception_ptr> errors(n);

  // The study sets the heart rate of each run; a recorded series has its own.
  if (req.base.rhythm.kind == RhythmKind::recorded)
    throw ConfigError("the rate study sets the heart rate of each run, but a recorded RR series (" +
                      req.base.rhythm.rr_file +
                      ") has its own: play it back with afsim run --rr-file");
  // Parameters of every heart rate are resolved and validated before anything runs.
  for (std::size_t i = 0; i < n; ++i) {
    Parameters p = req.base;
    p.rhythm.hr_bpm = req.hr_bpm[i];
    try {
      validate_parameters(p);
    } catch (const ConfigError& e) {
      throw ConfigError(std::string("--hr ") + heart_rate_dir_name(req.hr_bpm[i]).substr(3) + ": " +
                        e.what());
    }
    result.runs[i].hr_bpm = req.hr_bpm[i];
    result.runs[i].params = p;
  }

  std::atomic<bool> failed{false};
  std::atomic<std::size_t> next{0};
  auto worker = [&] {
    while (true) {
      const std::size_t i = next.fetch_add(1);
      if (i >= n || failed.load()) return;
      try {
        const Parameters& p = result.runs[i].params;
        const auto dir = req.out / heart_rate_dir_name(p.rhythm.hr_bpm);
        prepare_output_directory(dir);
        auto& o = outputs[i];
        o.beats = std::make_unique<BeatsCsvWriter>(dir / "beats.csv", p);
        if (req.trace_beats > 0) o.trace = std::make_unique<TraceCsvWriter>(dir / "trace.csv", p);
        RunOptions opt;
        opt.stream_id = heart_rate_stream_id(p.rhythm.hr_bpm);
        opt.trace = o.trace.get();
        opt.trace_beats = req.trace_beats;
        // Stop this run when the user interrupts or another heart rate failed.
        std::atomic<bool> stop{false};
        opt.cancel = &stop;
        opt.on_beat = [&](const BeatRecord& r) {
          o.beats->write(r);
          if ((req.cancel && req.cancel->load()) || failed.load()) stop.store(true);
        };
        opt.on_progress = [&](std::int64_t done, std::int64_t total) {
          if (progress) progress(i, done, total);
        };
        result.runs[i].summary = run_simulation(p, opt);
        o.summary = std::make_unique<AtomicFile>(dir / "summary.json");
        o.summary->stream() << summary_to_json(result.runs[i].summary, p).dump(2) << '\n';
      } catch (...) {
        errors[i] = std::current_exception();
        failed.store(true);
      }
    }
  };
  const int threads = std::max(1, std::min<int>(req.threads, static_cast<int>(n)));
  {
    std::vector<std::jthread> pool;
    for (int t = 1; t < threads; ++t) pool.emplace_back(worker);
    worker();
  }
  if (req.cancel && req.cancel->load()) throw Interrupted();
  for (std::size_t i = 0; i < n; ++i) {
    if (!errors[i]) continue;
    try {
      std::rethrow_exception(errors[i]);
    } catch (const Interrupted&) {
      continue;  // stopped because another heart rate failed
    } catch (const SolverError& e) {
      throw SolverError("heart rate " + heart_rate_dir_name(req.hr_bpm[i]).substr(3) +
                        " bpm: " + e.what());
    } catch (const std::exception& e) {
      throw std::runtime_error("heart rate " + heart_rate_dir_name(req.hr_bpm[i]).substr(3) +
                               " bpm: " + e.what());
    }
  }
  for (auto& o : outputs) {
    o.beats->commit();
    if (o.trace) o.trace->commit();
    o.summary->commit();
  }
  result.table = make_table1(result.runs);
  result.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return result;
}

}  // namespace afsim
