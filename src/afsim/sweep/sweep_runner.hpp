#pragma once
// Runs the cases of a sweep (docs/sweeps.md) and keeps what finished on disk.
//
// Each case runs as `afsim run` would: run_simulation with its own parameters (the case's seed,
// random stream 0). An exception other than an interruption (a solver failure, ...) makes the
// case "failed" with its message, and the sweep goes on; so does a run that returns a summary
// with an index without a value (no collected beat ejected: undefined_indexes), so that no NaN
// reaches cases.csv or the Sobol table as an "ok" result. Every finished case is committed at
// once to OUT/cases/<case>.json (atomic rename: it exists complete or not at all), so a sweep
// killed at any moment (SIGKILL included) loses only the cases that were running. Resume runs
// the cases that have no record, or whose record's inputs or parameter fingerprint differ.
//
// Pool: `threads` workers each take the next case index from a shared counter when free
// (dynamic balancing: cases differ in cost). The executor seam lets mpi_pool.hpp hand out the
// same indices to MPI ranks; everything else (records, cases.csv) is the same.
#include <array>
#include <atomic>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "afsim/input/config_loader.hpp"
#include "afsim/simulation/run.hpp"
#include "afsim/sweep/design.hpp"

namespace afsim {

struct CaseRecord {
  std::size_t index = 0;            ///< 0-based row of the design
  std::vector<std::string> inputs;  ///< the row's cells
  std::string fingerprint;          ///< parameters_fingerprint of the case
  std::uint64_t seed = 0;
  bool ok = false;
  std::string message;  ///< why it failed (empty when ok)
  std::array<IndexStatistic, kIndexCount> indexes{};
  std::int64_t beats = 0;
  std::int64_t incomplete_beats = 0;
  double rr_mean_s = 0;
  double wall_seconds = 0;  ///< not in cases.csv (it would differ between runs)
};

/// The record as JSON (non-finite numbers as null) and back (std::runtime_error if malformed).
nlohmann::json case_record_to_json(const CaseRecord& r);
CaseRecord case_record_from_json(const nlohmann::json& j);

/// Why a run's summary is no result ("" when every index mean is finite): the indexes without a
/// value and how many collected beats were incomplete. A case with such a summary fails.
std::string undefined_indexes(const RunSummary& s);

/// 1-based case number with 6 digits: "000001".
std::string case_name(std::size_t index);
/// OUT/cases/<case>.json
std::filesystem::path case_record_path(const std::filesystem::path& out, std::size_t index);

/// What a sweep is: the design, the base request every case starts from, where it goes.
struct SweepPlan {
  Design design;
  ConfigRequest base;
  std::filesystem::path out;
  bool keep_beats = false;  ///< also write OUT/cases/<case>.beats.csv (as afsim run's beats.csv)
  nlohmann::json origin;    ///< how the design was made (manifest.json "design")
};

/// The base request as JSON (preset, absolute config path, overrides) and back.
nlohmann::json request_to_json(const ConfigRequest& r);
ConfigRequest request_from_json(const nlohmann::json& j);

/// Parameters of every case, validated before anything runs (DesignError naming the cell).
std::vector<Parameters> resolve_sweep_cases(const SweepPlan& plan);

/// Runs case `index` with parameters `p` (stream 0, the case's seed). nullopt if interrupted
/// through `cancel`; any other exception is a failed record. With keep_beats the beats file is
/// committed when the case succeeds.
std::optional<CaseRecord> run_sweep_case(const SweepPlan& plan, std::size_t index,
                                         const Parameters& p, const std::atomic<bool>* cancel);

/// Writes OUT/cases/<case>.json atomically.
void commit_case_record(const std::filesystem::path& out, const CaseRecord& r);

/// The committed records that match their case (same inputs and fingerprint), by index.
std::vector<std::optional<CaseRecord>> load_finished_cases(
    const SweepPlan& plan, const std::vector<std::string>& fingerprints);

/// A case runner (index -> record, nullopt when interrupted) and a record sink.
using CaseRunner = std::function<std::optional<CaseRecord>(std::size_t index)>;
using RecordSink = std::function<void(CaseRecord&&)>;

/// Runs `todo` on `threads` workers of this process: each takes the next index when free and
/// gives the record to `sink` (called under a lock, one at a time). `claim` (if given) replaces
/// the internal counter: it returns the next index to run or nullopt.
void run_case_threads(const std::vector<std::size_t>& todo, int threads, const CaseRunner& run,
                      const RecordSink& sink,
                      const std::function<std::optional<std::size_t>()>& claim = {});

/// Runs the given cases somewhere (threads here, or MPI ranks) and gives every record to sink.
using CaseExecutor = std::function<void(const std::vector<std::size_t>& todo, const CaseRunner& run,
                                        const RecordSink& sink)>;

struct SweepProgress {
  std::size_t done = 0;     ///< cases finished in this invocation
  std::size_t failed = 0;   ///< of which failed
  std::size_t total = 0;    ///< cases to run in this invocation
  std::size_t resumed = 0;  ///< cases already finished before
  double elapsed_s = 0;
};

struct SweepSettings {
  bool resume = false;
  int threads = 1;
  const std::atomic<bool>* cancel = nullptr;
  std::function<void(const SweepProgress&)> progress;
  CaseExecutor executor;  ///< empty: run_case_threads with `threads`
  int ranks = 1;          ///< recorded in manifest.json
};

struct SweepResult {
  std::vector<CaseRecord> records;  ///< every case, in design order
  std::size_t failed = 0;
  std::size_t resumed = 0;
  std::size_t ran = 0;
  double wall_seconds = 0;
};

/// The whole sweep: validates every case (nothing is written if one is malformed), prepares
/// OUT (a fresh sweep refuses a directory that already holds manifest.json), writes
/// design.csv and manifest.json (status "running"), runs what is missing, then writes
/// cases.csv and the final manifest.json. Throws Interrupted when cancelled (the finished
/// cases stay for --resume).
SweepResult run_sweep(const SweepPlan& plan, const SweepSettings& settings);

/// The plan of the sweep in `out` (its design.csv and manifest.json), for --resume.
SweepPlan read_sweep_plan(const std::filesystem::path& out);

}  // namespace afsim
