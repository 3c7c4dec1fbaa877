#pragma once
// One simulation run: transient beats (discarded), then `beats` collected beats, with
// streaming statistics of all 29 indexes. Nothing but the current state is kept in memory.
#include <array>
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>

#include "afsim/analysis/beat_indexes.hpp"
#include "afsim/analysis/running_stats.hpp"
#include "afsim/model/parameters.hpp"
#include "afsim/simulation/heart_integrator.hpp"

namespace afsim {

/// Raised when a run is cancelled (SIGINT/SIGTERM) between two beats.
class Interrupted : public std::runtime_error {
 public:
  Interrupted() : std::runtime_error("interrupted") {}
};

/// Raised when no collected beat is complete (every one lacks an end-systole or an
/// end-diastole, so every per-beat index is undefined): the heart did not beat, which is a
/// failed run, not a result. A SolverError, so commands and sweeps report it as one.
class NoCompleteBeat : public SolverError {
 public:
  using SolverError::SolverError;
};

struct BeatRecord {
  std::int64_t beat = 0;  ///< 1-based among collected beats
  double onset_s = 0;
  double rr_s = 0;
  double hr_bpm = 0;
  BeatIndexes values{};
};

struct RunOptions {
  std::uint64_t stream_id = 0;  ///< independent random stream (e.g. one per heart rate)
  TraceSink* trace = nullptr;   ///< receives samples of the first trace_beats collected beats
  std::int64_t trace_beats = 0;
  double trace_dt_s = 1e-3;
  std::function<void(const BeatRecord&)> on_beat;  ///< every collected beat
  std::function<void(std::int64_t done, std::int64_t total)> on_progress;
  /// Once before the first beat (simulated = 0, the initial volume), then after every simulated
  /// beat (transient, collected and the one or two that complete the last collected beat):
  /// beats simulated so far and the total blood volume [ml] at the onset of the next beat.
  std::function<void(std::int64_t simulated, double volume_ml)> on_simulated_beat;
  const std::atomic<bool>* cancel = nullptr;
  /// Makes the run's stepper (HeartIntegrator); empty: the stepper of solver.method.
  StepperFactory stepper_factory;
};

struct IndexStatistic {
  double mean = 0;
  double sd = 0;
  std::int64_t count = 0;  ///< beats (per_beat) or 0 (temporal)
};

struct RunSummary {
  std::array<IndexStatistic, kIndexCount> indexes{};
  std::int64_t beats = 0;
  std::int64_t transient_beats = 0;
  std::int64_t incomplete_beats = 0;    ///< collected beats lacking an end-systole or end-diastole
  std::int64_t steady_state_beat = -1;  ///< first beat whose onset state changed < tolerance
  double rr_mean_s = 0, rr_sd_s = 0;
  double collected_time_s = 0;
  double volume_initial_ml = 0, volume_final_ml = 0, volume_max_drift_ml = 0;
  SolverStatistics solver;
  std::string solver_method;    ///< the method that integrated the run, as the stepper names it
  std::uint64_t stream_id = 0;  ///< the random stream of the seed the RR intervals came from
  double wall_seconds = 0;
};

/// One run advanced beat by beat, for a caller that hands control back between beats (the
/// WebAssembly page, web/): run_simulation is a SimulationRun advanced to its end, so both give
/// the same numbers. The options' callbacks are called as in run_simulation.
class SimulationRun {
 public:
  SimulationRun(const Parameters& p, const RunOptions& options = {});
  ~SimulationRun();
  SimulationRun(SimulationRun&&) noexcept;
  SimulationRun& operator=(SimulationRun&&) noexcept;

  /// Simulates one more beat window (or completes the last collected beat); nothing once
  /// finished. Throws SolverError, Interrupted as run_simulation.
  void advance();
  bool finished() const;
  std::int64_t collected_beats() const;  ///< collected beats completed so far
  std::int64_t simulated_beats() const;  ///< beat windows integrated so far (transient too)
  const HeartIntegrator& integrator() const;
  const Parameters& parameters() const;
  /// The run's summary once finished (std::logic_error before); throws NoCompleteBeat.
  RunSummary summary() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Throws NoCompleteBeat when every collected beat is incomplete, SolverError when the
/// integration fails, Interrupted when options.cancel is set.
RunSummary run_simulation(const Parameters& p, const RunOptions& options = {});

}  // namespace afsim
