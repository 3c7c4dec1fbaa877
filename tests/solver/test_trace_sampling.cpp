// TraceSink sampling of HeartIntegrator::run_beat: one sample every trace_dt from the beat
// onset, inside [onset, onset + RR), so that consecutive beats give an evenly spaced series
// with no repeated instants (trace.csv and every sink that integrates samples rely on it).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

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

}  // namespace
}  // namespace afsim
