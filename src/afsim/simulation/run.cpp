#include "afsim/simulation/run.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <vector>

#include "afsim/rhythm/beat_schedule.hpp"
#include "afsim/rhythm/rr_generator.hpp"

namespace afsim {

namespace {
/// Max relative change of volumes, pressures and flows between two beat onsets.
constexpr std::int64_t kExtraBeats = 2;

// Largest change of a volume, pressure or flow relative to its size, or to its kind's typical
// magnitude when it is smaller (a flow near 0 at the onset carries the solver's absolute error).
double relative_change(const State& a, const State& b, const StateScales& scales) {
  double m = 0;
  for (std::size_t i = 0; i < state::theta_mi; ++i)
    m = std::fmax(
        m, std::fabs(a[i] - b[i]) / std::fmax(std::fabs(b[i]), typical_magnitude(scales, i)));
  return m;
}
}  // namespace

struct SimulationRun::Impl {
  Impl(const Parameters& p_, const RunOptions& opt_)
      : wall0(std::chrono::steady_clock::now()),
        p(p_),
        opt(opt_),
        schedule(p, make_rr_generator(p.rhythm, p.simulation.seed, opt.stream_id)),
        integ(p, opt.stepper_factory),
        total(p.simulation.transient_beats + p.simulation.beats),
        previous_onset(integ.state()) {
    out.transient_beats = p.simulation.transient_beats;
    out.stream_id = opt.stream_id;
    out.beats = p.simulation.beats;
    out.volume_initial_ml = integ.circulation().total_volume_ml(integ.state().data());
    if (opt.on_simulated_beat) opt.on_simulated_beat(0, out.volume_initial_ml);
  }

  void advance();
  void collect(const BeatMeasurements& m);
  RunSummary summary() const;

  std::chrono::steady_clock::time_point wall0;
  Parameters p;
  RunOptions opt;
  BeatSchedule schedule;
  HeartIntegrator integ;
  RunSummary out;
  std::int64_t total;
  std::array<RunningStats, kIndexCount> per_beat;
  std::array<TimeWeightedStats, kSignalCount> temporal;
  RunningStats rr;
  std::vector<BeatMeasurements> done;
  std::int64_t started = 0, completed = 0;
  std::int64_t without_end_systole = 0, without_end_diastole = 0;
  State previous_onset;
};

void SimulationRun::Impl::advance() {
  if (opt.cancel && opt.cancel->load(std::memory_order_relaxed)) throw Interrupted();
  done.clear();
  // A beat is complete once the next ejection began, so the last collected beat may need
  // one or two more beats to be simulated (not collected).
  if (started < total + kExtraBeats) {
    const Beat beat = schedule.next();
    const bool tracing = opt.trace && started >= p.simulation.transient_beats &&
                         started < p.simulation.transient_beats + opt.trace_beats;
    integ.run_beat(beat, done, tracing ? opt.trace : nullptr, opt.trace_dt_s);
    ++started;
    const State& now = integ.state();
    if (out.steady_state_beat < 0 && relative_change(now, previous_onset, p.solver.state_scale) <
                                         p.simulation.steady_state_tolerance)
      out.steady_state_beat = started;
    previous_onset = now;
    const double volume = integ.circulation().total_volume_ml(now.data());
    out.volume_max_drift_ml =
        std::fmax(out.volume_max_drift_ml, std::fabs(volume - out.volume_initial_ml));
    if (opt.on_simulated_beat) opt.on_simulated_beat(started, volume);
  } else {
    integ.finish(done);
  }
  for (const BeatMeasurements& m : done) collect(m);
}

void SimulationRun::Impl::collect(const BeatMeasurements& m) {
  // One ejection can complete two beats (a beat without one is completed by the next's), so
  // the last batch may hold a beat past the run's: it is not collected.
  if (completed == total) return;
  ++completed;
  if (completed <= p.simulation.transient_beats) return;
  BeatRecord rec;
  rec.beat = completed - p.simulation.transient_beats;
  rec.onset_s = m.onset_s;
  rec.rr_s = m.rr_s;
  rec.hr_bpm = 60.0 / m.rr_s;
  rec.values = compute_beat_indexes(m, p.heart.lv.V0_ml);
  rr.add(m.rr_s);
  bool complete = true;
  for (std::size_t i = 0; i < kIndexCount; ++i) {
    if (index_catalog()[i].kind != IndexKind::per_beat) continue;
    if (std::isfinite(rec.values[i]))
      per_beat[i].add(rec.values[i]);
    else
      complete = false;
  }
  if (!complete) ++out.incomplete_beats;
  without_end_systole += !m.has_end_systole;
  without_end_diastole += !m.has_end_diastole;
  for (std::size_t s = 0; s < kSignalCount; ++s)
    temporal[s].add_interval(m.rr_s, m.integral_x[s], m.integral_x2[s]);
  if (opt.on_beat) opt.on_beat(rec);
  if (opt.on_progress) opt.on_progress(rec.beat, p.simulation.beats);
}

RunSummary SimulationRun::Impl::summary() const {
  RunSummary s = out;
  if (s.incomplete_beats == p.simulation.beats)
    throw NoCompleteBeat("no collected beat is complete: of " + std::to_string(p.simulation.beats) +
                         " beats, " + std::to_string(without_end_systole) +
                         " had no aortic valve closure (end-systole) and " +
                         std::to_string(without_end_diastole) +
                         " no mitral valve closure (end-diastole), so every per-beat index is "
                         "undefined; the heart did not beat with these parameters (afsim params "
                         "shows them)");
  for (std::size_t i = 0; i < kIndexCount; ++i) {
    if (index_catalog()[i].kind == IndexKind::per_beat)
      s.indexes[i] = {per_beat[i].mean(), per_beat[i].sd(), per_beat[i].count()};
  }
  for (std::size_t k = 0; k < kSignalCount; ++k)
    s.indexes[static_cast<std::size_t>(kSignalIndex[k])] = {temporal[k].mean(), temporal[k].sd(),
                                                            0};
  s.collected_time_s = temporal[0].duration_s();
  s.rr_mean_s = rr.mean();
  s.rr_sd_s = rr.sd();
  s.volume_final_ml = integ.circulation().total_volume_ml(integ.state().data());
  s.solver = integ.statistics();
  s.solver_method = integ.method_name();
  s.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return s;
}

SimulationRun::SimulationRun(const Parameters& p, const RunOptions& options)
    : impl_(std::make_unique<Impl>(p, options)) {}
SimulationRun::~SimulationRun() = default;
SimulationRun::SimulationRun(SimulationRun&&) noexcept = default;
SimulationRun& SimulationRun::operator=(SimulationRun&&) noexcept = default;

void SimulationRun::advance() {
  if (!finished()) impl_->advance();
}
bool SimulationRun::finished() const { return impl_->completed >= impl_->total; }
std::int64_t SimulationRun::collected_beats() const {
  return std::max<std::int64_t>(0, impl_->completed - impl_->p.simulation.transient_beats);
}
std::int64_t SimulationRun::simulated_beats() const { return impl_->started; }
const HeartIntegrator& SimulationRun::integrator() const { return impl_->integ; }
const Parameters& SimulationRun::parameters() const { return impl_->p; }
RunSummary SimulationRun::summary() const {
  if (!finished()) throw std::logic_error("SimulationRun::summary before the run finished");
  return impl_->summary();
}

RunSummary run_simulation(const Parameters& p, const RunOptions& opt) {
  SimulationRun run(p, opt);
  while (!run.finished()) run.advance();
  return run.summary();
}

}  // namespace afsim
