// The integration loop allocates nothing on the heap once running (issue 4: fixed-size state,
// no allocation inside a step or the right-hand side). Global operator new is counted while
// HeartIntegrator::run_beat integrates AF beats at the default preset, with events, restarts
// and quadrature harvests; CVODE's own work memory is allocated once, at construction.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <vector>

#include "afsim/input/config_loader.hpp"
#include "afsim/rhythm/beat_schedule.hpp"
#include "afsim/rhythm/rr_generator.hpp"
#include "afsim/simulation/heart_integrator.hpp"
#include "support/allocation_counter.hpp"

namespace afsim {
namespace {

TEST(NoAllocation, RunBeatDoesNotAllocateAfterWarmUp) {
#ifndef AFSIM_COUNT_ALLOCATIONS
  GTEST_SKIP() << "operator new is not replaced under AddressSanitizer";
#endif
  ConfigRequest req;
  req.preset = "anselmino2015-af";
  const Parameters p = load_parameters(req);
  BeatSchedule schedule(p, make_rr_generator(p.rhythm, p.simulation.seed, 0));
  HeartIntegrator integ(p);
  std::vector<BeatMeasurements> done;
  done.reserve(8);
  for (int b = 0; b < 5; ++b) {  // warm-up: past the start-up transient
    done.clear();
    integ.run_beat(schedule.next(), done);
  }
  std::vector<Beat> beats;
  beats.reserve(30);
  for (int b = 0; b < 30; ++b) beats.push_back(schedule.next());
  const long before = testing_support::allocation_count();
  ASSERT_GT(before, 0) << "the counting operator new is not in use";
  for (const Beat& beat : beats) {
    done.clear();
    integ.run_beat(beat, done);
  }
  const long during = testing_support::allocation_count() - before;
  const SolverStatistics s = integ.statistics();
  EXPECT_GT(s.reinitialisations, 30) << "the beats must include solver restarts";
  EXPECT_EQ(during, 0) << "operator new calls while integrating 30 beats";
}

}  // namespace
}  // namespace afsim
