// The integration loop allocates nothing on the heap once running (issue 4: fixed-size state,
// no allocation inside a step or the right-hand side). Global operator new is counted while
// HeartIntegrator::run_beat integrates AF beats at the default preset, with events, restarts
// and quadrature harvests; CVODE's own work memory is allocated once, at construction.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <vector>

#include "afsim/io/config_loader.hpp"
#include "afsim/rhythm/beat_schedule.hpp"
#include "afsim/rhythm/rr_generator.hpp"
#include "afsim/simulation/heart_integrator.hpp"

namespace {
std::atomic<long> g_allocations{0};
}

// Under AddressSanitizer the allocator is ASan's, and replacing operator new beside it makes it
// report mismatched new/free pairs; the count is taken in the normal build only.
#if !defined(__SANITIZE_ADDRESS__)
#define AFSIM_COUNT_ALLOCATIONS 1

// Not inlined: GCC would otherwise see free() of what `new` returned and warn
// (-Wmismatched-new-delete) at every inlined new/delete pair, not knowing both are replaced.
[[gnu::noinline]] void* operator new(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
[[gnu::noinline]] void operator delete(void* p) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#endif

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
  const long before = g_allocations.load();
  ASSERT_GT(before, 0) << "the counting operator new is not in use";
  for (const Beat& beat : beats) {
    done.clear();
    integ.run_beat(beat, done);
  }
  const long during = g_allocations.load() - before;
  const SolverStatistics s = integ.statistics();
  EXPECT_GT(s.reinitialisations, 30) << "the beats must include solver restarts";
  EXPECT_EQ(during, 0) << "operator new calls while integrating 30 beats";
}

}  // namespace
}  // namespace afsim
