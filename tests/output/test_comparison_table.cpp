// compare.csv (output/comparison_table.hpp): the relative difference, the CSV round trip, its
// header, and errors naming the line.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "afsim/output/comparison_table.hpp"

namespace afsim {
namespace {

ComparisonTable sample() {
  ComparisonTable t;
  t.heart_rates_bpm = {50, 72.5};
  t.rows.push_back(
      {"SV", "ml", {{77.2, 4.4, 84.5, 1.2, -8.63905}, {60.8, 3.9, 66.8, 1.1, -8.98204}}});
  t.rows.push_back(
      {"EF", "%", {{61.9, 2.2, 62.6, 0.5, -1.11821}, {53.6, 2.0, 0, 0.4, std::nan("")}}});
  return t;
}

TEST(ComparisonTable, RelativeDifferenceIsAgainstTheSinusRhythmMagnitude) {
  EXPECT_DOUBLE_EQ(relative_difference_pct(110, 100), 10);
  EXPECT_DOUBLE_EQ(relative_difference_pct(90, 100), -10);
  EXPECT_DOUBLE_EQ(relative_difference_pct(-90, -100), 10);  // less negative: +10 %
  EXPECT_TRUE(std::isnan(relative_difference_pct(1, 0)));
  EXPECT_TRUE(std::isnan(relative_difference_pct(std::nan(""), 1)));
}

TEST(ComparisonTable, CsvHasTheDocumentedHeaderAndRoundTrips) {
  const std::string text = format_comparison_csv(sample(), {"provenance"});
  EXPECT_EQ(text.rfind("# provenance\nkey,unit,af_mean_50,af_sd_50,nsr_mean_50,nsr_sd_50,"
                       "diff_pct_50,af_mean_72.5,af_sd_72.5,nsr_mean_72.5,nsr_sd_72.5,"
                       "diff_pct_72.5\nSV,ml,77.2,4.4,84.5,1.2,-8.63905,",
                       0),
            0u)
      << text;
  const ComparisonTable back = parse_comparison_csv(text, "compare.csv");
  ASSERT_EQ(back.heart_rates_bpm, sample().heart_rates_bpm);
  ASSERT_EQ(back.rows.size(), 2u);
  EXPECT_EQ(back.column_of(72.5), 1);
  EXPECT_EQ(back.find("EF")->unit, "%");
  EXPECT_EQ(back.find("SV")->cells[1].nsr_sd, 1.1);
  EXPECT_EQ(back.find("SV")->cells[0].diff_pct, -8.63905);
  EXPECT_TRUE(std::isnan(back.find("EF")->cells[1].diff_pct));
}

TEST(ComparisonTable, MarkdownHasOneTablePerHeartRate) {
  const std::string md = format_comparison_md(sample(), {});
  EXPECT_NE(md.find("## 50 bpm"), std::string::npos);
  EXPECT_NE(md.find("## 72.5 bpm"), std::string::npos);
  EXPECT_NE(md.find("| SV | ml | 77.20 ± 4.40 | 84.50 ± 1.20 | -8.6 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| EF | % | 53.60 ± 2.00 | 0.00 ± 0.40 | n/a |"), std::string::npos) << md;
}

TEST(ComparisonTable, BadInputNamesTheLine) {
  const auto message = [](const std::string& text) {
    try {
      parse_comparison_csv(text, "c.csv");
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message("# only a comment\n"), "c.csv: no header line");
  EXPECT_EQ(message("key,unit,af_mean_50,af_sd_50,nsr_mean_50,nsr_sd_50,diff_pct_60\n"),
            "c.csv:1: column 'diff_pct_60' should be 'diff_pct_50'");
  EXPECT_EQ(message("key,unit,af_mean_50,af_sd_50,nsr_mean_50,nsr_sd_50,diff_pct_50\nSV,ml,1,2\n"),
            "c.csv:2: expected 7 columns, got 4");
  EXPECT_EQ(message("key,unit,af_mean_50,af_sd_50,nsr_mean_50,nsr_sd_50,diff_pct_50\n"
                    "SV,ml,1,2,x,4,5\n"),
            "c.csv:2: 'x' is not a number");
}

}  // namespace
}  // namespace afsim
