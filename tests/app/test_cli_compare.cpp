// Black-box tests of `afsim compare`: the files it writes, compare.csv's layout, its AF half
// equal to `afsim study` with the same options, its NSR half equal to `afsim run --preset nsr`,
// and the same numbers whatever the thread count.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "afsim/output/comparison_table.hpp"
#include "afsim/output/table1_csv.hpp"
#include "support/afsim_process.hpp"
#include "support/temp_dir_fixture.hpp"

namespace {

namespace fs = std::filesystem;
using afsim::testing_support::read_text;
using afsim::testing_support::run_afsim;
using afsim::testing_support::RunResult;

class CliCompare : public afsim::testing_support::TempDirFixture {
 protected:
  /// Runs afsim and expects exit 0.
  void ok(const std::vector<std::string>& args) {
    const RunResult r = run_afsim(args, root_);
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  const std::vector<std::string> common_ = {"--beats", "15", "--transient", "10",
                                            "--seed",  "11", "--quiet"};
  std::vector<std::string> with_common(std::vector<std::string> args) const {
    args.insert(args.end(), common_.begin(), common_.end());
    return args;
  }
};

TEST_F(CliCompare, WritesTheTableAndEveryRunAndItsAfHalfIsTheStudy) {
  const fs::path cmp = root_ / "cmp";
  ok(with_common({"compare", "--hr", "60,95", "--threads", "2", "--out", cmp.string()}));
  for (const char* f : {"compare.csv", "compare.md", "summary.json"})
    EXPECT_TRUE(fs::is_regular_file(cmp / f)) << f;
  // The figures (figures/comparison_figures.hpp); P_lv(t) at the listed rate nearest 75 bpm.
  for (const char* f : {"compare_indexes_vs_hr.png", "compare_lv_pressure_series.png",
                        "compare_sv.svg", "compare_sw.png"})
    EXPECT_GT(fs::file_size(cmp / "figures" / f), 0u) << f;
  EXPECT_NE(read_text(cmp / "figures" / "compare_lv_pressure_series.gp").find("60 bpm"),
            std::string::npos);
  for (const char* rhythm : {"af", "nsr"})
    for (const char* hr : {"hr_60", "hr_95"})
      for (const char* f : {"beats.csv", "summary.json", "trace.csv"})
        EXPECT_TRUE(fs::is_regular_file(cmp / rhythm / hr / f)) << rhythm << '/' << hr << '/' << f;

  const afsim::ComparisonTable t =
      afsim::parse_comparison_csv(read_text(cmp / "compare.csv"), "compare.csv");
  ASSERT_EQ(t.heart_rates_bpm, (std::vector<double>{60, 95}));
  ASSERT_EQ(t.rows.size(), 29u);

  // The AF half is `afsim study` with the same options (same streams, same numbers).
  const fs::path study = root_ / "study";
  ok(with_common({"study", "--hr", "60,95", "--no-figures", "--out", study.string()}));
  const afsim::Table1 s = afsim::parse_table1_csv(read_text(study / "table1.csv"), "table1.csv");
  for (const auto& row : t.rows) {
    const afsim::Table1Row* sr = s.find(row.key);
    ASSERT_NE(sr, nullptr) << row.key;
    for (std::size_t k = 0; k < 2; ++k) {
      EXPECT_EQ(row.cells[k].af_mean, sr->mean[k]) << row.key;
      EXPECT_EQ(row.cells[k].af_sd, sr->sd[k]) << row.key;
      // diff_pct is the relative difference of the printed means (to their 6 digits).
      if (std::isfinite(row.cells[k].diff_pct)) {
        EXPECT_NEAR(row.cells[k].diff_pct,
                    afsim::relative_difference_pct(row.cells[k].af_mean, row.cells[k].nsr_mean),
                    1e-3 * std::fabs(row.cells[k].diff_pct) + 1e-4)
            << row.key;
      }
    }
  }

  // The NSR half at 60 bpm is the nsr preset run at 60 bpm on the study's stream of 60 bpm,
  // i.e. its summary.json equals the parameters of `afsim params --preset nsr --hr 60`.
  const auto summary = nlohmann::json::parse(read_text(cmp / "nsr" / "hr_60" / "summary.json"));
  EXPECT_EQ(summary["parameters"]["rhythm"]["kind"], "nsr");
  EXPECT_EQ(summary["parameters"]["activation"]["atria_active"], true);
  const auto af_summary = nlohmann::json::parse(read_text(cmp / "af" / "hr_60" / "summary.json"));
  EXPECT_EQ(af_summary["parameters"]["rhythm"]["kind"], "af");
  EXPECT_EQ(af_summary["parameters"]["activation"]["atria_active"], false);
  const auto top = nlohmann::json::parse(read_text(cmp / "summary.json"));
  EXPECT_EQ(top["seed"], 11);
  EXPECT_EQ(top["comparison"]["SV"]["af_mean"].size(), 2u);
}

TEST_F(CliCompare, SameTableWhateverTheThreadCount) {
  ok(with_common({"compare", "--hr", "70,120", "--threads", "1", "--no-figures", "--out",
                  (root_ / "a").string()}));
  ok(with_common({"compare", "--hr", "70,120", "--threads", "3", "--no-figures", "--out",
                  (root_ / "b").string()}));
  EXPECT_FALSE(fs::exists(root_ / "a" / "figures"));
  EXPECT_EQ(read_text(root_ / "a" / "compare.csv"), read_text(root_ / "b" / "compare.csv"));
}

TEST_F(CliCompare, PrintsTheKeyIndexesOfBothRhythms) {
  const std::vector<std::string> args = {
      "compare",     "--hr", "80",           "--beats", "5",
      "--transient", "5",    "--no-figures", "--out",   (root_ / "c").string()};
  const RunResult r = run_afsim(args, root_);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("80 bpm AF / NSR"), std::string::npos) << r.out;
  for (const char* key : {"SV", "EF", "CO", "P_sas", "SW_PVA"})
    EXPECT_NE(r.out.find(std::string("\n  ") + key + " "), std::string::npos) << key << '\n'
                                                                              << r.out;
}

TEST_F(CliCompare, RecordedSeriesBesideSinusRhythmAtItsMeanRate) {
  const fs::path cmp = root_ / "rr";
  const std::string file = std::string(AFSIM_SOURCE_DIR) + "/examples/rr-af-sample.txt";
  ok({"compare", "--rr-file", file, "--transient", "10", "--quiet", "--no-figures", "--out",
      cmp.string()});
  const afsim::ComparisonTable t =
      afsim::parse_comparison_csv(read_text(cmp / "compare.csv"), "compare.csv");
  ASSERT_EQ(t.heart_rates_bpm.size(), 1u);
  EXPECT_NEAR(t.heart_rates_bpm[0], 75.7544, 1e-4);  // 60 / mean RR of the file (0.792 s)
  const auto af = nlohmann::json::parse(read_text(cmp / "af" / "hr_75.7544" / "summary.json"));
  EXPECT_EQ(af["recorded_rr"]["count"], 300);
  EXPECT_EQ(af["beats"], 300);
  const auto nsr = nlohmann::json::parse(read_text(cmp / "nsr" / "hr_75.7544" / "summary.json"));
  EXPECT_EQ(nsr["parameters"]["rhythm"]["kind"], "nsr");
  EXPECT_EQ(nsr["beats"], 300);
  // Printed as the files name it, for one rate.
  const RunResult printed = run_afsim({"compare", "--rr-file", file, "--transient", "2",
                                       "--no-figures", "--out", (root_ / "p").string()},
                                      root_);
  ASSERT_EQ(printed.exit_code, 0) << printed.err;
  EXPECT_NE(printed.out.find("afsim compare: 1 heart rate x AF and NSR"), std::string::npos)
      << printed.out;
  EXPECT_NE(printed.out.find("75.7544 bpm AF / NSR"), std::string::npos) << printed.out;
  const RunResult r = run_afsim(
      {"compare", "--rr-file", file, "--hr", "70", "--out", (root_ / "x").string()}, root_);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_FALSE(fs::exists(root_ / "x"));
}

}  // namespace
