// Table-1 CSV reader/writer, max % variation and bold flags, fidelity counting, and the
// study's thread-count independence.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "afsim/input/embedded_data.hpp"
#include "afsim/output/table1_csv.hpp"
#include "afsim/study/fidelity.hpp"

namespace afsim {
namespace {

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(Table1Csv, ReferenceParsesWithAllRowsAndHeartRates) {
  const Table1& t = reference_table1();
  ASSERT_EQ(t.heart_rates_bpm, (std::vector<double>{50, 70, 90, 110, 130}));
  ASSERT_EQ(t.rows.size(), 29u);
  const Table1Row* sv = t.find("SV");
  ASSERT_NE(sv, nullptr);
  EXPECT_EQ(sv->unit, "ml");
  EXPECT_DOUBLE_EQ(sv->mean[0], 77.45);
  EXPECT_DOUBLE_EQ(sv->sd[4], 8.08);
  EXPECT_DOUBLE_EQ(sv->max_var_pct, -50);
  EXPECT_EQ(t.find("TTI_min")->unit, "mmHg s/min");
}

TEST(Table1Csv, RoundTripsThroughTheSameReader) {
  const Table1& ref = reference_table1();
  const std::string text = format_table1_csv(ref, {"a comment", "another"});
  const Table1 back = parse_table1_csv(text, "roundtrip");
  ASSERT_EQ(back.heart_rates_bpm, ref.heart_rates_bpm);
  ASSERT_EQ(back.rows.size(), ref.rows.size());
  for (std::size_t i = 0; i < ref.rows.size(); ++i) {
    EXPECT_EQ(back.rows[i].key, ref.rows[i].key);
    EXPECT_EQ(back.rows[i].unit, ref.rows[i].unit);
    EXPECT_EQ(back.rows[i].mean, ref.rows[i].mean);  // 6 significant digits cover the table
    EXPECT_EQ(back.rows[i].sd, ref.rows[i].sd);
    EXPECT_DOUBLE_EQ(back.rows[i].max_var_pct, ref.rows[i].max_var_pct);
  }
  // The header is byte-identical to the reference file's.
  const std::string hdr =
      "key,unit,mean_50,sd_50,mean_70,sd_70,mean_90,sd_90,mean_110,sd_110,"
      "mean_130,sd_130,max_var_pct\n";
  EXPECT_NE(text.find(hdr), std::string::npos);
  EXPECT_NE(std::string(embedded::reference_table1_csv()).find(hdr), std::string::npos);
}

TEST(Table1Csv, RejectsMalformedInputWithLine) {
  EXPECT_THROW(parse_table1_csv("key,unit,mean_50\n", "x"), std::runtime_error);
  try {
    parse_table1_csv("# c\nkey,unit,mean_50,sd_50,max_var_pct\nP_la,mmHg,1,abc,3\n", "f.csv");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("f.csv:3"), std::string::npos) << e.what();
  }
  EXPECT_THROW(parse_table1_csv("key,unit,mean_50,sd_50,max_var_pct\nP_la,mmHg,1,2\n", "y"),
               std::runtime_error);
}

TEST(MaxVariation, LargestMagnitudeWithSignRelativeToFirst) {
  // (m_i - m_0)/m_0 x 100 by hand: 10 -> 12 (+20), 9 (-10), 7 (-30), 11 (+10): -30 wins.
  EXPECT_DOUBLE_EQ(max_variation_pct({10, 12, 9, 7, 11}), -30.0);
  EXPECT_DOUBLE_EQ(max_variation_pct({4, 5, 6}), 50.0);
  EXPECT_DOUBLE_EQ(max_variation_pct({4, 4, 4}), 0.0);
  // The paper's rows: SV 77.45 -> 39.09 is -49.5 %, printed -50.
  const Table1Row* sv = reference_table1().find("SV");
  EXPECT_NEAR(max_variation_pct(sv->mean), -49.53, 0.01);
  EXPECT_TRUE(is_bold(-15.01));
  EXPECT_TRUE(is_bold(15.01));
  EXPECT_FALSE(is_bold(15.0));
  EXPECT_FALSE(is_bold(-14.9));
}

TEST(MaxVariation, ReproducesEveryBoldRowOfThePaper) {
  // Recomputing max % variation from the paper's means gives the paper's bold rows and,
  // to its printed whole percent, its values, except P_lv_min: the paper prints 0 although
  // its 70 bpm mean (4.77) is 1.6 % below 50 bpm (4.85); 0 is the 130-vs-50 change.
  for (const auto& r : reference_table1().rows) {
    const double v = max_variation_pct(r.mean);
    if (r.key != "P_lv_min") {
      EXPECT_NEAR(v, r.max_var_pct, 0.5 + 1e-9) << r.key;
    }
    EXPECT_EQ(is_bold(v), is_bold(r.max_var_pct)) << r.key;
  }
}

Table1 hand_table() {
  Table1 t;
  t.heart_rates_bpm = {50, 130};
  t.rows.push_back({"A", "ml", {100, 50}, {10, 5}, -50});
  t.rows.push_back({"B", "mmHg", {10, 10.2}, {1, 1}, 2});
  return t;
}

TEST(Fidelity, CountsMeansSdsTrendsAndBoldOnAHandMadeTable) {
  const Table1 paper = hand_table();
  Table1 ours = paper;
  ours.rows[0].mean = {104.9, 52.6};  // +4.9 % ok, +5.2 % not
  ours.rows[0].sd = {12.4, 3.0};      // +24 % ok, -40 % not
  ours.rows[1].mean = {10.1, 9.9};    // +1 %, -2.9 %: ok; trend flips (+ in paper, - here)
  ours.rows[0].max_var_pct = max_variation_pct(ours.rows[0].mean);
  const FidelityReport r = compare_with_reference(ours, paper);
  EXPECT_EQ(r.means_total, 4);
  EXPECT_EQ(r.means_ok, 3);
  EXPECT_EQ(r.sds_total, 4);
  EXPECT_EQ(r.sds_ok, 3);
  EXPECT_EQ(r.rows[1].afsim_trend, -1);
  EXPECT_EQ(r.rows[1].paper_trend, 1);
  EXPECT_EQ(r.trends_total, 2);
  EXPECT_EQ(r.trends_ok, 1);
  EXPECT_EQ(r.bold_total, 2);
  EXPECT_EQ(r.bold_ok, 2);
  EXPECT_NEAR(r.rows[0].cells[1].mean_diff_pct, 5.2, 1e-9);
  EXPECT_EQ(r.summary_line(),
            "3/4 means within 5 %, 3/4 SDs within 25 %, 1/2 trends agree, 2/2 bold classes agree");
}

// A study at rates the paper lacks says what was compared instead of "0/0 means".
TEST(Fidelity, SummarySaysWhichRatesWereCompared) {
  const Table1 paper = hand_table();  // 50 and 130 bpm
  Table1 ours;
  ours.heart_rates_bpm = {75};
  ours.rows = {{"A", "ml", {100}, {10}, 0}, {"B", "mmHg", {10}, {1}, 0}};
  EXPECT_EQ(compare_with_reference(ours, paper).summary_line(),
            "nothing to compare: the paper has 50 and 130 bpm only, not 75 bpm");
  ours.heart_rates_bpm = {60, 130};
  ours.rows = {{"A", "ml", {90, 50}, {9, 5}, 0}, {"B", "mmHg", {10, 10.2}, {1, 1}, 0}};
  EXPECT_EQ(compare_with_reference(ours, paper).summary_line(),
            "at 130 bpm (the paper has no 60 bpm): 2/2 means within 5 %, 2/2 SDs within 25 %; "
            "trends and bold classes need 50 and 130 bpm");
  ours.heart_rates_bpm = {50, 90, 130};
  ours.rows = {{"A", "ml", {100, 70, 50}, {10, 7, 5}, -50},
               {"B", "mmHg", {10, 10, 10.2}, {1, 1, 1}, 2}};
  EXPECT_EQ(compare_with_reference(ours, paper).summary_line(),
            "at 50 and 130 bpm (the paper has no 90 bpm): 4/4 means within 5 %, 4/4 SDs within "
            "25 %, 2/2 trends agree, 2/2 bold classes agree");
}

TEST(Fidelity, ReferenceAgainstItselfIsPerfect) {
  const FidelityReport r = compare_with_reference(reference_table1(), reference_table1());
  EXPECT_EQ(r.means_ok, 145);
  EXPECT_EQ(r.sds_ok, 145);
  EXPECT_EQ(r.trends_ok, 29);
  EXPECT_EQ(r.bold_ok, 29);
}

int run(const std::string& args) {
  const std::string cmd = std::string(AFSIM_BINARY) + " " + args + " >/dev/null 2>&1";
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

TEST(StudyCommand, Table1BytesIdenticalForOneAndTwoThreads) {
  const auto dir = std::filesystem::path(testing::TempDir()) / "afsim-study-threads";
  std::filesystem::remove_all(dir);
  const std::string common = " study --beats 15 --transient 5 --hr 50,90,130 --quiet --seed 11 ";
  ASSERT_EQ(run(common + "--threads 1 --out " + (dir / "t1").string()), 0);
  ASSERT_EQ(run(common + "--threads 2 --out " + (dir / "t2").string()), 0);
  for (const char* f : {"table1.csv", "table1.md", "fidelity.csv", "hr_90/beats.csv"}) {
    const std::string a = slurp(dir / "t1" / f), b = slurp(dir / "t2" / f);
    EXPECT_FALSE(a.empty()) << f;
    EXPECT_EQ(a, b) << f;
  }
  // table1.csv parses with the reader of the reference file and has its schema.
  const Table1 t = parse_table1_csv(slurp(dir / "t1" / "table1.csv"), "table1.csv");
  EXPECT_EQ(t.heart_rates_bpm, (std::vector<double>{50, 90, 130}));
  ASSERT_EQ(t.rows.size(), reference_table1().rows.size());
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    EXPECT_EQ(t.rows[i].key, reference_table1().rows[i].key);
    EXPECT_EQ(t.rows[i].unit, reference_table1().rows[i].unit);
    EXPECT_NEAR(t.rows[i].max_var_pct, max_variation_pct(t.rows[i].mean), 0.051);
  }
  // A heart rate studied alone gets the same random stream as inside the list.
  ASSERT_EQ(run(" study --beats 15 --transient 5 --hr 90 --quiet --seed 11 --out " +
                (dir / "alone").string()),
            0);
  EXPECT_EQ(slurp(dir / "alone" / "hr_90" / "beats.csv"),
            slurp(dir / "t1" / "hr_90" / "beats.csv"));
  std::filesystem::remove_all(dir);
}

/// The data rows of a beats.csv (its # provenance lines dropped).
std::string data_rows(const std::string& csv) {
  std::istringstream in(csv);
  std::string line, out;
  while (std::getline(in, line))
    if (!line.starts_with("#")) out += line + '\n';
  return out;
}

// afsim run with the printed seed draws stream 0; with --study-stream the stream afsim study
// draws at that rate, so it reproduces the study's column beat for beat.
TEST(StudyCommand, RunWithStudyStreamReproducesTheStudysRate) {
  const auto dir = std::filesystem::path(testing::TempDir()) / "afsim-study-stream";
  std::filesystem::remove_all(dir);
  const std::string common = " --beats 12 --transient 4 --seed 11 --quiet ";
  ASSERT_EQ(run(" study --hr 70,90 --no-figures --trace-beats 0" + common + "--out " +
                (dir / "study").string()),
            0);
  ASSERT_EQ(run(" run --hr 70 --study-stream" + common + "--out " + (dir / "same").string()), 0);
  ASSERT_EQ(run(" run --hr 70" + common + "--out " + (dir / "plain").string()), 0);
  const std::string study = data_rows(slurp(dir / "study" / "hr_70" / "beats.csv"));
  EXPECT_FALSE(study.empty());
  EXPECT_EQ(data_rows(slurp(dir / "same" / "beats.csv")), study);
  EXPECT_NE(data_rows(slurp(dir / "plain" / "beats.csv")), study);
  EXPECT_NE(slurp(dir / "same" / "summary.json").find("\"random_stream\": 70000"),
            std::string::npos);
  EXPECT_NE(slurp(dir / "study" / "table1.csv").find("stream=round(1000 hr_bpm)"),
            std::string::npos);
  std::filesystem::remove_all(dir);
}

TEST(StudyCommand, FailingHeartRateLeavesNoTable) {
  const auto dir = std::filesystem::path(testing::TempDir()) / "afsim-study-fail";
  std::filesystem::remove_all(dir);
  // 45 bpm is outside the AF RR law: rejected before anything runs.
  EXPECT_EQ(run(" study --beats 5 --hr 50,45 --quiet --out " + dir.string()), 2);
  EXPECT_FALSE(std::filesystem::exists(dir));
  // A solver failure at one heart rate: nothing of the study is committed.
  // (at most 100 steps of 1 us per solver call cannot reach the next event: CV_TOO_MUCH_WORK)
  EXPECT_EQ(
      run(" study --beats 5 --transient 0 --hr 50,130 --quiet --set solver.max_steps_per_beat=100"
          " --set solver.max_step_s=1e-6 --out " +
          dir.string()),
      1);
  EXPECT_FALSE(std::filesystem::exists(dir / "table1.csv"));
  EXPECT_FALSE(std::filesystem::exists(dir / "hr_50" / "beats.csv"));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace afsim
