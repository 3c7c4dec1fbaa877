// What a sweep and a sensitivity run write about their cases (issue 24, items 2 and 20): a run
// without a valid beat is no result, cases.csv carries units, and the Sobol outputs say how
// many runs failed, why, and which base samples that left out.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "afsim/analysis/index_catalog.hpp"
#include "afsim/sweep/cases_table.hpp"
#include "afsim/sweep/sensitivity.hpp"
#include "afsim/sweep/sweep_runner.hpp"

namespace afsim {
namespace {

RunSummary finite_summary() {
  RunSummary s;
  s.beats = 5;
  for (auto& x : s.indexes) x = {1.0, 0.1, 5};
  return s;
}

TEST(SweepCase, ASummaryWithoutAValidBeatIsNoResult) {
  RunSummary s = finite_summary();
  EXPECT_EQ(undefined_indexes(s), "");
  s.indexes[0].sd = std::nan("");  // one beat has no SD: still a result
  EXPECT_EQ(undefined_indexes(s), "");
  // What a heart that does not eject gives: every per-beat index without a value.
  s.incomplete_beats = 5;
  std::size_t per_beat = 0;
  for (std::size_t i = 0; i < kIndexCount; ++i)
    if (index_catalog()[i].kind == IndexKind::per_beat) {
      s.indexes[i].mean = std::nan("");
      ++per_beat;
    }
  const std::string why = undefined_indexes(s);
  EXPECT_EQ(why.rfind("no collected beat ejected: " + std::to_string(per_beat) +
                          " of the 29 "
                          "indexes have no value (P_laes, P_laed, V_laes, V_laed, ...); 5 of the 5 "
                          "collected beats lack an end-systole or an end-diastole",
                      0),
            0u)
      << why;
}

TEST(CasesCsv, IndexColumnsCarryTheCatalogUnits) {
  Design d;
  d.columns = {"hr"};
  d.rows = {{"70"}, {"80"}};
  CaseRecord ok;
  ok.index = 0;
  ok.inputs = {"70"};
  ok.ok = true;
  for (auto& x : ok.indexes) x = {2.5, 0.25, 3};
  CaseRecord failed;
  failed.index = 1;
  failed.inputs = {"80"};
  failed.message = "simulation failed: no collected beat ejected";
  const std::string csv = cases_csv(d, {ok, failed});
  std::string header = "case,hr";
  for (const auto& info : index_catalog())
    header += "," + std::string(info.key) + "_mean[" + std::string(info.unit) + "]," +
              std::string(info.key) + "_sd[" + std::string(info.unit) + "]";
  header += ",status,message\n";
  EXPECT_EQ(csv.substr(0, header.size()), header);
  EXPECT_NE(header.find(",CO_mean[l/min],CO_sd[l/min],"), std::string::npos);
  std::string row1 = "1,70";
  for (std::size_t i = 0; i < kIndexCount; ++i) row1 += ",2.5,0.25";
  std::string row2 = "2,80";
  for (std::size_t i = 0; i < kIndexCount; ++i) row2 += ",,";
  EXPECT_EQ(csv.substr(header.size()),
            row1 + ",ok,\n" + row2 + ",failed,simulation failed: no collected beat ejected\n");
}

/// Records of a 2-parameter sensitivity (4 runs a base sample): `failed` are 0-based indexes.
std::vector<CaseRecord> records(std::size_t n, const std::vector<std::size_t>& failed) {
  std::vector<CaseRecord> out(n * 4);
  for (std::size_t k = 0; k < out.size(); ++k) {
    out[k].index = k;
    out[k].ok = true;
    for (auto& x : out[k].indexes) x = {static_cast<double>(k % 7), 0.1, 3};
  }
  for (std::size_t k : failed) {
    out[k].ok = false;
    out[k].message = "simulation failed: case " + std::to_string(k + 1);
    for (auto& x : out[k].indexes) x = {std::nan(""), std::nan(""), 0};
  }
  return out;
}

SensitivitySpec spec(std::size_t n) {
  SensitivitySpec s;
  s.ranges = {{"heart.lv.E_passive_mmHg_per_ml", 0.05, 3}, {"rhythm.hr_bpm", 70, 80}};
  s.n = n;
  s.resamples = 20;
  return s;
}

TEST(SensitivityDrops, CountFailedRunsAndTheBaseSamplesTheyLeaveOut) {
  const auto none = sensitivity_drops(spec(5), records(5, {}));
  EXPECT_EQ(none.failed_runs, 0u);
  EXPECT_EQ(none.summary(), "");
  EXPECT_FALSE(none.no_estimate());
  // Runs 3 and 4 (0-based 2, 3) are base sample 1; run 18 (0-based 17) base sample 5.
  const auto d = sensitivity_drops(spec(5), records(5, {17, 2, 3}));
  EXPECT_EQ(d.runs, 20u);
  EXPECT_EQ(d.failed_runs, 3u);
  EXPECT_EQ(d.base_samples, 5u);
  EXPECT_EQ(d.base_samples_dropped, 2u);
  EXPECT_EQ(d.base_samples_used(), 3u);
  EXPECT_EQ(d.first_failed_case, 3u);
  EXPECT_EQ(d.summary(),
            "3 of 20 runs failed (the first, case 3: simulation failed: case 3): 2 of the 5 base "
            "samples left out, the indices use 3");
  EXPECT_FALSE(d.no_estimate());
  // The Sobol table uses what the drops say.
  const auto rows = sensitivity_table(spec(5), records(5, {17, 2, 3}));
  EXPECT_EQ(rows.at(0).indices.n_used, d.base_samples_used());
  const std::string md = sensitivity_markdown(spec(5), rows, d);
  EXPECT_NE(md.find("\nFailed runs: " + d.summary() + ".\n"), std::string::npos) << md;
  EXPECT_NE(sensitivity_markdown(spec(5), rows, none)
                .find("\nEvery run succeeded: all 5 base samples are used.\n"),
            std::string::npos);
  // One base sample left: no estimate.
  EXPECT_TRUE(sensitivity_drops(spec(2), records(2, {0})).no_estimate());
  EXPECT_TRUE(sensitivity_drops(spec(2), records(2, {0, 1, 2, 3, 4, 5, 6, 7})).no_estimate());
}

TEST(SensitivityTable, AnOutputThatDoesNotVaryIsSaidToHaveNoIndices) {
  // Every case gives every index the same mean: no variance, so S1 and ST are 0/0.
  auto same = records(5, {});
  for (auto& r : same)
    for (auto& x : r.indexes) x = {4.0, 0.1, 3};
  const auto rows = sensitivity_table(spec(5), same);
  ASSERT_FALSE(rows.empty());
  EXPECT_EQ(rows[0].indices.variance, 0.0);
  EXPECT_TRUE(std::isnan(rows[0].indices.first[0].value));
  const std::string md = sensitivity_markdown(spec(5), rows, sensitivity_drops(spec(5), same));
  EXPECT_NE(md.find("The output takes one value over the whole design: none of the parameters "
                    "moves it, and its indices are undefined (nan)."),
            std::string::npos)
      << md;
  // An output that varies has no such line.
  const auto varied = sensitivity_table(spec(5), records(5, {}));
  EXPECT_EQ(sensitivity_markdown(spec(5), varied, sensitivity_drops(spec(5), records(5, {})))
                .find("takes one value"),
            std::string::npos);
}

TEST(SensitivityFigure, UnknownOutputsAreRefusedWithTheList) {
  EXPECT_NO_THROW(check_sensitivity_figure_outputs({"SV", "SW_PVA"}));
  try {
    check_sensitivity_figure_outputs({"SV", "sv"});
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(
        std::string(e.what()).rfind("--figure: no index 'sv' (the indexes: P_la, P_laes, ", 0), 0u)
        << e.what();
  }
}

}  // namespace
}  // namespace afsim
