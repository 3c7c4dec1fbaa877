#pragma once
// The rate-control study of Anselmino et al. 2015: one AF run per heart rate (default
// 50, 70, 90, 110, 130 bpm, 5000 beats each after the transient), run in parallel, then
// Table 1 (mean +- SD of the 29 indexes, max % variation vs the first heart rate).
//
// Reproducibility: the RR stream of heart rate h is stream_id = round(1000 h) of the seed,
// so results do not depend on the thread count, the order of the list, or which other
// heart rates are in it.
#include <atomic>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "afsim/input/config_loader.hpp"
#include "afsim/model/parameters.hpp"
#include "afsim/output/rate_directory.hpp"
#include "afsim/output/table1_csv.hpp"
#include "afsim/simulation/run.hpp"

namespace afsim {

struct StudyRequest {
  Parameters base;  ///< everything but the heart rate
  std::vector<double> hr_bpm;
  int threads = 1;
  std::filesystem::path out;      ///< output directory (per-HR files go to hr_<hr>/); empty:
                                  ///< no files, the results only in memory (Python module)
  std::int64_t trace_beats = 10;  ///< trace.csv beats per heart rate (figures 2b, 3b)
  const std::atomic<bool>* cancel = nullptr;
};

struct HeartRateResult {
  double hr_bpm = 0;
  Parameters params;
  RunSummary summary;
};

struct StudyResult {
  std::vector<HeartRateResult> runs;  ///< in the order of the request
  Table1 table;
  double wall_seconds = 0;
};

/// Progress of heart rate i: beats collected so far out of total.
using StudyProgress = std::function<void(std::size_t i, std::int64_t done, std::int64_t total)>;

/// Random stream of a heart rate (see above).
std::uint64_t heart_rate_stream_id(double hr_bpm);

/// One simulation of a study: its parameters, random stream, output directory (empty: no
/// files) and the label that names it in error messages ("heart rate 70 bpm").
struct StudyRun {
  Parameters params;
  std::uint64_t stream_id = 0;
  std::filesystem::path dir;
  std::string label;
};

/// Runs of a rate study: `base` at each heart rate, set through the loader (with_overrides:
/// the schema's range, the relations; ConfigError "<prefix>--hr 70: ..."), stream
/// heart_rate_stream_id(hr), directory out/hr_<hr> (none if out is empty). A recorded rhythm is a
/// ConfigError.
std::vector<StudyRun> rate_study_runs(const Parameters& base, const std::vector<double>& hr_bpm,
                                      const std::filesystem::path& out,
                                      const std::string& label_prefix);
/// As rate_study_runs, with `overrides` applied to `base` before each rate, in the same call of
/// with_overrides (the comparison's rhythm switch), and without the check of a recorded rhythm
/// (the overrides may replace it).
std::vector<StudyRun> rate_study_runs(const Parameters& base,
                                      const std::vector<ConfigOverride>& overrides,
                                      const std::vector<double>& hr_bpm,
                                      const std::filesystem::path& out,
                                      const std::string& label_prefix);

/// Runs every run on a pool of `threads` (each takes the next run when it is free) and writes
/// each run's beats.csv, summary.json and (trace_beats > 0) trace.csv into its directory,
/// committing them only when every run succeeded. The first failure stops the others and is
/// rethrown with the run's label. Progress: (run index, beats collected, beats total).
std::vector<RunSummary> run_study_runs(const std::vector<StudyRun>& runs, int threads,
                                       std::int64_t trace_beats, const std::atomic<bool>* cancel,
                                       const StudyProgress& progress = {});

/// Runs every heart rate and, unless request.out is empty, writes the per-HR outputs
/// (hr_<hr>/beats.csv, summary.json, trace.csv) atomically. Throws (naming the heart rate) if any
/// run fails; nothing of a failed study is committed. A recorded rhythm (fixed rate) is a
/// ConfigError.
StudyResult run_rate_study(const StudyRequest& request, const StudyProgress& progress = {});

/// Table 1 from the runs (keys and units of the reference table, index catalog order).
Table1 make_table1(const std::vector<HeartRateResult>& runs);

}  // namespace afsim
