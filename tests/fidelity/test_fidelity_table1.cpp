// End-to-end fidelity against Table 1 of Anselmino et al. 2015 (CTest label "fidelity").
//
// The default study reduced to 1000 beats per heart rate (the paper: 5000), default preset and
// seed. The asserted counts are the ones the runs achieve minus a margin set by the seed-to-seed
// spread measured at 1000 beats (docs/fidelity-margins.md: seeds 1, 2, 3 and the preset seed).
#include <gtest/gtest.h>

#include <filesystem>
#include <thread>

#include "afsim/input/config_loader.hpp"
#include "afsim/study/fidelity.hpp"
#include "afsim/study/rate_study.hpp"

namespace afsim {
namespace {

// Achieved at 1000 beats minus the seed-to-seed margin (see the header comment).
constexpr int kMinMeansWithin5Pct = 137;
constexpr int kMinSdsWithin25Pct = 102;
constexpr int kMinBoldAgree = 26;

TEST(FidelityTable1, ThousandBeatStudyReproducesThePaper) {
  ConfigRequest req;
  req.preset = "anselmino2015-af";
  req.overrides = {"simulation.beats = 1000"};
  StudyRequest s;
  s.base = load_parameters(req);
  s.hr_bpm = {50, 70, 90, 110, 130};
  s.threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  s.out = std::filesystem::path(testing::TempDir()) / "afsim-fidelity";
  s.trace_beats = 0;
  std::filesystem::remove_all(s.out);
  const StudyResult r = run_rate_study(s);
  const FidelityReport f = compare_with_reference(r.table, reference_table1());
  std::cout << "fidelity at 1000 beats: " << f.summary_line() << '\n';

  EXPECT_EQ(f.means_total, 145);
  EXPECT_GE(f.means_ok, kMinMeansWithin5Pct);
  EXPECT_GE(f.sds_ok, kMinSdsWithin25Pct);
  EXPECT_EQ(f.trends_ok, 29);  // every trend sign, whatever the seed
  EXPECT_GE(f.bold_ok, kMinBoldAgree);
  // The headline results of the paper's abstract, 50 vs 130 bpm (its +-% variations).
  const auto change = [&](const char* key) {
    const Table1Row* row = r.table.find(key);
    return (row->mean.back() - row->mean.front()) / row->mean.front() * 100.0;
  };
  EXPECT_NEAR(change("P_lv"), 57, 5);
  EXPECT_NEAR(change("SV"), -50, 5);
  EXPECT_NEAR(change("EF"), -36, 5);
  EXPECT_NEAR(change("SW_PVA"), -18, 3);
  std::filesystem::remove_all(s.out);
}

}  // namespace
}  // namespace afsim
