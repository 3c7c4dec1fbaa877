// TraceSink sampling of HeartIntegrator::run_beat: one sample every trace_dt from the beat
// onset, inside [onset, onset + RR), so that consecutive beats give an evenly spaced series
// with no repeated instants (trace.csv and every sink that integrates samples rely on it).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "afsim/analysis/beat_indexes.hpp"
#include "afsim/analysis/index_catalog.hpp"
#include "afsim/input/config_loader.hpp"
#include "afsim/rhythm/beat_schedule.hpp"
#include "afsim/rhythm/rr_generator.hpp"
#include "afsim/simulation/heart_integrator.hpp"

namespace afsim {
namespace {

class TimeRecorder final : public TraceSink {
 public:
  void sample(double t_s, const State&, const AlgebraicQuantities&) override { t.push_back(t_s); }
  std::vector<double> t;
};

Parameters nsr_fixed_75() {
  ConfigRequest req;
  req.preset = "nsr";
  req.overrides = {"rhythm.kind = \"fixed\"", "rhythm.hr_bpm = 75.0"};
  return load_parameters(req);
}

class TraceSampling : public ::testing::TestWithParam<double> {};

TEST_P(TraceSampling, OneSamplePerIntervalAndNoRepeatAtBeatBoundaries) {
  const double dt = GetParam();
  const Parameters p = nsr_fixed_75();
  BeatSchedule sched(p, make_rr_generator(p.rhythm, p.simulation.seed, 0));
  HeartIntegrator integ(p);
  TimeRecorder rec;
  std::vector<BeatMeasurements> done;
  constexpr int kBeats = 3;
  for (int b = 0; b < kBeats; ++b) {
    const Beat beat = sched.next();
    const std::size_t n0 = rec.t.size();
    integ.run_beat(beat, done, &rec, dt);
    // RR = 0.8 s is a whole number of sampling intervals: exactly RR/dt samples per beat, the
    // first at the onset, all inside [onset, onset + RR - dt/2].
    const auto expected = static_cast<std::size_t>(std::llround(beat.rr_s / dt));
    EXPECT_EQ(rec.t.size() - n0, expected) << "beat " << b << ", dt " << dt;
    ASSERT_GT(rec.t.size(), n0);
    EXPECT_NEAR(rec.t[n0], beat.onset_s, 1e-12);
    EXPECT_LT(rec.t.back(), beat.onset_s + beat.rr_s - 0.5 * dt)
        << "beat " << b << ": last sample at " << rec.t.back() << " repeats the next onset "
        << beat.onset_s + beat.rr_s;
  }
  // Evenly spaced across beats: every step is dt (to accumulated round-off, < 1e-9 s here).
  std::int64_t bad = 0;
  for (std::size_t i = 1; i < rec.t.size(); ++i)
    if (std::fabs(rec.t[i] - rec.t[i - 1] - dt) > 1e-9) ++bad;
  EXPECT_EQ(bad, 0) << "sampling steps that are not dt = " << dt;
}

// 1e-3 s is the CLI default (--trace-dt), 5e-4 and 1e-4 s are used by the model tests.
INSTANTIATE_TEST_SUITE_P(Intervals, TraceSampling, ::testing::Values(1e-3, 5e-4, 1e-4));

// A trace is an observer: its output times are interpolated inside the steps, so a traced run
// takes the same steps, roots and quadrature segments as an untraced one and every per-beat
// index is bit for bit the same (it was not before: the one-step methods split their
// integrals at each sample, CVODE restarted its root search there).
class TraceIsAnObserver : public ::testing::TestWithParam<const char*> {};

TEST_P(TraceIsAnObserver, TracedBeatsHaveTheNumbersOfUntracedOnes) {
  ConfigRequest req;
  req.overrides = {"rhythm.hr_bpm = 70.0", "simulation.seed = 3",
                   std::string("solver.method = \"") + GetParam() + "\""};
  if (std::string(GetParam()) == "cvodes")  // its validated setting (docs/model-choices.md)
    req.overrides.insert(req.overrides.end(), {"solver.rtol = 1e-5", "solver.atol = 3e-6"});
  const Parameters p = load_parameters(req);
  const auto run = [&](bool traced) {
    BeatSchedule sched(p, make_rr_generator(p.rhythm, p.simulation.seed, 0));
    HeartIntegrator integ(p);
    TimeRecorder rec;
    std::vector<BeatIndexes> out;
    std::vector<BeatMeasurements> done;
    for (int b = 0; b < 12; ++b) {
      integ.run_beat(sched.next(), done, traced && b % 2 == 0 ? &rec : nullptr, 1e-3);
      for (const auto& m : done) out.push_back(compute_beat_indexes(m, p.heart.lv.V0_ml));
      done.clear();
    }
    EXPECT_EQ(rec.t.empty(), !traced);
    return std::make_pair(out, integ.statistics().steps);
  };
  const auto [untraced, steps_untraced] = run(false);
  const auto [traced, steps_traced] = run(true);
  EXPECT_EQ(steps_traced, steps_untraced);
  ASSERT_EQ(traced.size(), untraced.size());
  ASSERT_GE(traced.size(), 10u);
  for (std::size_t b = 0; b < traced.size(); ++b)
    for (std::size_t k = 0; k < kIndexCount; ++k)
      EXPECT_TRUE(traced[b][k] == untraced[b][k] ||
                  (std::isnan(traced[b][k]) && std::isnan(untraced[b][k])))
          << traced[b][k] << " vs " << untraced[b][k] << ": " << GetParam() << " beat " << b
          << " index " << index_info(static_cast<Index>(k)).key;
}

INSTANTIATE_TEST_SUITE_P(Methods, TraceIsAnObserver,
                         ::testing::Values("rodas4", "rodas5p", "dopri5", "cvodes"));

}  // namespace
}  // namespace afsim
