// RunOptions::on_simulated_beat: called with 0 and the initial volume, then once per simulated
// beat in order, with the volume whose maximum deviation RunSummary reports.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "afsim/input/config_loader.hpp"
#include "afsim/simulation/run.hpp"

namespace afsim {
namespace {

TEST(RunHooks, OnSimulatedBeatReportsEveryBeatAndTheVolume) {
  ConfigRequest req;
  req.overrides = {"simulation.beats = 3", "simulation.transient_beats = 2"};
  const Parameters p = load_parameters(req);
  std::vector<std::int64_t> beats;
  std::vector<double> volumes;
  std::int64_t collected = 0;
  RunOptions opt;
  opt.on_simulated_beat = [&](std::int64_t n, double v) {
    beats.push_back(n);
    volumes.push_back(v);
  };
  opt.on_beat = [&](const BeatRecord&) { ++collected; };
  const RunSummary s = run_simulation(p, opt);

  ASSERT_GE(beats.size(), 6u);  // 0, then 2 transient + 3 collected + the 1-2 closing beats
  ASSERT_LE(beats.size(), 8u);
  for (std::size_t i = 0; i < beats.size(); ++i) EXPECT_EQ(beats[i], static_cast<std::int64_t>(i));
  EXPECT_EQ(collected, 3);
  EXPECT_EQ(volumes.front(), s.volume_initial_ml);
  EXPECT_EQ(volumes.back(), s.volume_final_ml);
  double max_drift = 0;
  for (double v : volumes) max_drift = std::fmax(max_drift, std::fabs(v - volumes.front()));
  EXPECT_EQ(max_drift, s.volume_max_drift_ml);
  EXPECT_LT(max_drift / s.volume_initial_ml, 1e-6);
}

}  // namespace
}  // namespace afsim
