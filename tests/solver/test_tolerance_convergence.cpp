// The indexes are converged in the solver tolerances: halving solver.rtol and solver.atol
// changes every one of the 29 mean indexes by less than 0.1 % (the criterion: a
// tolerance-induced error well below the 2-4 significant figures Table 1 reports), with the
// same RR sequence (same seed), AF preset at 75 bpm, 40 collected beats after 20 transient.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "afsim/analysis/index_catalog.hpp"
#include "afsim/input/config_loader.hpp"
#include "afsim/simulation/run.hpp"

namespace afsim {
namespace {

constexpr double kMaxRelativeChange = 1e-3;       // 0.1 %, the bound; not to be loosened
constexpr double kMaxRelativeVolumeDrift = 1e-8;  // SPEC 8 invariant, as in test_blood_volume

Parameters af75(double rtol, double atol) {
  ConfigRequest req;
  req.preset = "anselmino2015-af";
  char buf[2][64];
  std::snprintf(buf[0], sizeof buf[0], "solver.rtol = %.17g", rtol);
  std::snprintf(buf[1], sizeof buf[1], "solver.atol = %.17g", atol);
  req.overrides = {"rhythm.hr_bpm = 75.0", "simulation.transient_beats = 20",
                   "simulation.beats = 40", buf[0], buf[1]};
  return load_parameters(req);
}

Parameters preset_parameters() {
  ConfigRequest req;
  req.preset = "anselmino2015-af";
  return load_parameters(req);
}

double relative_change(double a, double b) { return std::fabs(a - b) / std::fabs(b); }

void expect_volume_conserved(const RunSummary& s, const char* label) {
  EXPECT_LT(s.volume_max_drift_ml / s.volume_initial_ml, kMaxRelativeVolumeDrift) << label;
  EXPECT_LT(std::fabs(s.volume_final_ml - s.volume_initial_ml) / s.volume_initial_ml,
            kMaxRelativeVolumeDrift)
      << label;
}

TEST(ToleranceConvergence, HalvingTolerancesChangesEveryMeanIndexByLessThan0_1Percent) {
  const Parameters base = preset_parameters();
  const Parameters p1 = af75(base.solver.rtol, base.solver.atol);
  const Parameters p2 = af75(base.solver.rtol / 2.0, base.solver.atol / 2.0);
  ASSERT_EQ(p2.solver.rtol, p1.solver.rtol / 2.0);
  ASSERT_EQ(p2.solver.atol, p1.solver.atol / 2.0);
  ASSERT_EQ(p1.simulation.seed, p2.simulation.seed);

  const RunSummary a = run_simulation(p1);  // preset tolerances
  const RunSummary b = run_simulation(p2);  // halved: the reference
  // Same RR sequence: the collected time is the sum of the same RR draws.
  ASSERT_DOUBLE_EQ(a.collected_time_s, b.collected_time_s);
  ASSERT_EQ(a.beats, 40);
  // The tighter run did work harder, i.e. the override took effect.
  EXPECT_GT(b.solver.steps, a.solver.steps);

  std::printf("  rtol/atol %.3g/%.3g vs %.3g/%.3g; steps %lld vs %lld\n", p1.solver.rtol,
              p1.solver.atol, p2.solver.rtol, p2.solver.atol,
              static_cast<long long>(a.solver.steps), static_cast<long long>(b.solver.steps));
  std::printf("  %-10s %16s %16s %10s\n", "index", "mean (preset)", "mean (halved)", "rel diff");
  double worst = 0;
  for (std::size_t i = 0; i < kIndexCount; ++i) {
    const auto& info = index_catalog()[i];
    const double ma = a.indexes[i].mean, mb = b.indexes[i].mean;
    ASSERT_TRUE(std::isfinite(ma) && std::isfinite(mb)) << info.key;
    const double r = relative_change(ma, mb);
    worst = std::fmax(worst, r);
    std::printf("  %-10.*s %16.8g %16.8g %10.2e\n", static_cast<int>(info.key.size()),
                info.key.data(), ma, mb, r);
    EXPECT_LT(r, kMaxRelativeChange) << info.key << ": " << ma << " vs " << mb;
  }
  std::printf("  largest relative change %.2e\n", worst);
  EXPECT_EQ(a.incomplete_beats, 0);
  EXPECT_EQ(b.incomplete_beats, 0);
  expect_volume_conserved(a, "preset tolerances");
  expect_volume_conserved(b, "halved tolerances");
}

TEST(ToleranceConvergence, CriterionDetectsAnUnconvergedSolution) {
  // The 0.1 % comparison is not vacuous: with tolerances 30x looser than the presets'
  // (rodas4 at 3e-3) at least one index moves by more than 0.1 % against the preset run
  // (measured: 2.6 %). Session 2 used 1000x with CVODES at 1e-5 (~1.6 %); the
  // preset's rodas4 tolerance is 1e-4 and rtol above 1e-2 is refused.
  constexpr double kLooser = 30.0;
  const Parameters base = preset_parameters();
  const RunSummary ref = run_simulation(af75(base.solver.rtol, base.solver.atol));
  const RunSummary loose =
      run_simulation(af75(kLooser * base.solver.rtol, kLooser * base.solver.atol));
  double worst = 0;
  for (std::size_t i = 0; i < kIndexCount; ++i)
    worst = std::fmax(worst, relative_change(loose.indexes[i].mean, ref.indexes[i].mean));
  std::printf("  rtol x%g: largest relative change %.2e\n", kLooser, worst);
  EXPECT_GT(worst, kMaxRelativeChange);
}

}  // namespace
}  // namespace afsim
