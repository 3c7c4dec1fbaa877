// Tests of render_comparison_figures: a ComparisonTable built in code (numbers chosen so every
// cell is distinguishable) with synthetic trace.csv files under af/hr_<hr>/ and nsr/hr_<hr>/,
// and a real `afsim compare` directory (compare.csv parsed back), rendered with the real
// gnuplot; the .dat files must hold the table's numbers and the traces' samples, and a failure
// must leave no figures/ directory.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "afsim/figures/comparison_figures.hpp"
#include "afsim/output/comparison_table.hpp"
#include "afsim/study/rate_study.hpp"
#include "figures/figure_test_support.hpp"
#include "support/afsim_process.hpp"
#include "support/temp_dir_fixture.hpp"

namespace afsim {
namespace {

namespace fs = std::filesystem;
using namespace testing_support;
constexpr double kPi = 3.14159265358979323846;

const std::vector<std::string> kPanelKeys = {"SV", "EF", "CO", "P_sas", "SW", "PVA_min"};
const std::vector<std::string> kPanelFigures = {"compare_sv",    "compare_ef", "compare_co",
                                                "compare_p_sas", "compare_sw", "compare_pva_min"};

/// af_mean = 100 k + hr, af_sd = k + 1, nsr_mean = 100 k + hr + 10, nsr_sd = k + 2 for the
/// k-th row (extra rows before and after the panels' keys, as the catalogue has).
ComparisonTable make_table(const std::vector<double>& hrs) {
  ComparisonTable t;
  t.heart_rates_bpm = hrs;
  std::vector<std::pair<std::string, std::string>> keys = {{"P_la", "mmHg"}};
  const std::vector<std::string> units = {"ml", "%", "l/min", "mmHg", "J", "J/min"};
  for (std::size_t i = 0; i < kPanelKeys.size(); ++i) keys.emplace_back(kPanelKeys[i], units[i]);
  keys.emplace_back("SW_PVA", "%");
  for (std::size_t k = 0; k < keys.size(); ++k) {
    ComparisonRow r;
    r.key = keys[k].first;
    r.unit = keys[k].second;
    for (double hr : hrs) {
      ComparisonCell c;
      c.af_mean = 100.0 * static_cast<double>(k) + hr;
      c.af_sd = static_cast<double>(k) + 1;
      c.nsr_mean = c.af_mean + 10;
      c.nsr_sd = static_cast<double>(k) + 2;
      c.diff_pct = relative_difference_pct(c.af_mean, c.nsr_mean);
      r.cells.push_back(c);
    }
    t.rows.push_back(r);
  }
  return t;
}

class ComparisonFiguresTest : public TempDirFixture {
 protected:
  void SetUp() override {
    TempDirFixture::SetUp();
    table_ = make_table(hrs_);
    for (const char* rhythm : {"af", "nsr"}) write_trace(rhythm, 75, 6.0);
  }

  /// trace.csv of `seconds` s from t = 20 s every 2 ms: P_lv = 50 + 40 sin(2 pi t) for AF,
  /// 60 + 50 sin(2 pi t) for NSR (so the blocks can be told apart).
  void write_trace(const std::string& rhythm, double hr, double seconds) {
    const fs::path sub = root_ / rhythm / heart_rate_dir_name(hr);
    fs::create_directories(sub);
    std::ostringstream s;
    s.precision(12);
    s << "# afsim test trace\nt_s,V_lv_ml,P_lv_mmHg,P_sas_mmHg\n";
    const bool af = rhythm == "af";
    for (int k = 0; k * 0.002 <= seconds + 1e-12; ++k) {
      const double t = k * 0.002;
      s << 20 + t << ",100,"
        << (af ? 50 + 40 * std::sin(2 * kPi * t) : 60 + 50 * std::sin(2 * kPi * t)) << ",80\n";
    }
    write_text(sub / "trace.csv", s.str());
  }

  ComparisonFigureInputs inputs(double trace_hr = 75) const { return {hrs_, &table_, trace_hr}; }

  std::string render_error(const ComparisonFigureInputs& in) {
    try {
      render_comparison_figures(root_, in);
    } catch (const std::runtime_error& e) {
      return e.what();
    }
    return "(no exception)";
  }

  fs::path fig() const { return root_ / "figures"; }
  std::vector<double> hrs_{50, 75, 130};
  ComparisonTable table_;
};

TEST_F(ComparisonFiguresTest, RendersEveryFigureWithTheTablesNumbers) {
  if (!has_gnuplot()) GTEST_SKIP() << "gnuplot is not installed";
  render_comparison_figures(root_, inputs());
  expect_rendered(fig(), "compare_indexes_vs_hr");
  expect_rendered(fig(), "compare_lv_pressure_series");
  for (const auto& name : kPanelFigures) expect_rendered(fig(), name);
  EXPECT_EQ(entries(fig()).size(), 8u * 4u) << "png, svg, gp, dat of 8 figures";
  EXPECT_TRUE(leftover_temporaries(root_).empty());

  // Combined file: hr, then af_mean af_sd nsr_mean nsr_sd of the six panels (rows 1..6).
  const auto all = dat_rows(fig() / "compare_indexes_vs_hr.dat");
  ASSERT_EQ(all.size(), 3u);
  for (std::size_t h = 0; h < 3; ++h) {
    ASSERT_EQ(all[h].size(), 1u + 4u * 6u);
    EXPECT_DOUBLE_EQ(all[h][0], hrs_[h]);
    for (std::size_t i = 0; i < 6; ++i) {
      const ComparisonCell& c = table_.find(kPanelKeys[i])->cells[h];
      EXPECT_DOUBLE_EQ(all[h][1 + 4 * i], c.af_mean) << kPanelKeys[i];
      EXPECT_DOUBLE_EQ(all[h][2 + 4 * i], c.af_sd);
      EXPECT_DOUBLE_EQ(all[h][3 + 4 * i], c.nsr_mean);
      EXPECT_DOUBLE_EQ(all[h][4 + 4 * i], c.nsr_sd);
    }
  }
  // One panel: CO is row 3: af_mean = 300 + hr, nsr_mean = 310 + hr, diff = -10 / (310 + hr).
  const auto co = dat_rows(fig() / "compare_co.dat");
  ASSERT_EQ(co.size(), 3u);
  EXPECT_DOUBLE_EQ(co[1][0], 75.0);
  EXPECT_DOUBLE_EQ(co[1][1], 375.0);
  EXPECT_DOUBLE_EQ(co[1][2], 4.0);
  EXPECT_DOUBLE_EQ(co[1][3], 385.0);
  EXPECT_DOUBLE_EQ(co[1][4], 5.0);
  EXPECT_NEAR(co[1][5], -1000.0 / 385.0, 1e-7);
  const std::string gp = read_text(fig() / "compare_co.gp");
  EXPECT_NE(gp.find("set ylabel 'CO [l/min]'"), std::string::npos);
  EXPECT_NE(gp.find("title 'AF'"), std::string::npos);
  EXPECT_NE(gp.find("title 'sinus rhythm (NSR)'"), std::string::npos);
  EXPECT_NE(read_text(fig() / "compare_pva_min.gp").find("set ylabel 'PVA/min [J/min]'"),
            std::string::npos);
  EXPECT_NE(read_text(fig() / "compare_p_sas.dat").find("af_mean[mmHg]"), std::string::npos);
}

TEST_F(ComparisonFiguresTest, SeriesHoldFiveSecondsOfEachRhythmFromTraceStart) {
  if (!has_gnuplot()) GTEST_SKIP() << "gnuplot is not installed";
  render_comparison_figures(root_, inputs());
  const auto blocks = dat_blocks(fig() / "compare_lv_pressure_series.dat");
  ASSERT_EQ(blocks.size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) {
    SCOPED_TRACE(k);
    ASSERT_EQ(blocks[k].size(), 2501u) << "5 s at 2 ms";
    EXPECT_DOUBLE_EQ(blocks[k].front()[0], 0.0);
    EXPECT_NEAR(blocks[k].back()[0], 5.0, 1e-9);
    // At t = 0.25 s (row 125) sin = 1: AF 90 mmHg, NSR 110 mmHg.
    EXPECT_NEAR(blocks[k][125][1], k ? 110.0 : 90.0, 1e-6);
  }
  // Both panels share the axis: 0 to 20 ceil((110 + 0.04 * 100) / 20) = 120 mmHg.
  EXPECT_NE(read_text(fig() / "compare_lv_pressure_series.gp").find("set yrange [0:120]"),
            std::string::npos);
}

TEST_F(ComparisonFiguresTest, ShortTracesShortenTheWindowAndNoTraceHrMeansNoSeries) {
  if (!has_gnuplot()) GTEST_SKIP() << "gnuplot is not installed";
  write_trace("nsr", 75, 3.0);
  render_comparison_figures(root_, inputs());
  const auto blocks = dat_blocks(fig() / "compare_lv_pressure_series.dat");
  ASSERT_EQ(blocks.size(), 2u);
  EXPECT_EQ(blocks[0].size(), 1501u) << "AF cut to the 3 s of the NSR trace";
  EXPECT_EQ(blocks[1].size(), 1501u);

  render_comparison_figures(root_, inputs(0));
  EXPECT_FALSE(fs::exists(fig() / "compare_lv_pressure_series.png"));
  expect_rendered(fig(), "compare_indexes_vs_hr");
}

// One heart rate (a single --hr, or a recorded series beside NSR at its mean rate): no
// index-versus-rate panels, which would have one point and no axis; the P_lv series remains.
TEST_F(ComparisonFiguresTest, OneHeartRateDrawsTheSeriesOnly) {
  if (!has_gnuplot()) GTEST_SKIP() << "gnuplot is not installed";
  hrs_ = {75};
  table_ = make_table(hrs_);
  render_comparison_figures(root_, inputs());
  expect_rendered(fig(), "compare_lv_pressure_series");
  EXPECT_EQ(entries(fig()).size(), 4u) << "png, svg, gp, dat of the series only";
  EXPECT_FALSE(fs::exists(fig() / "compare_indexes_vs_hr.png"));
  fs::remove_all(fig());
  render_comparison_figures(root_, inputs(0));
  EXPECT_FALSE(fs::exists(fig())) << "nothing to draw: no figures/";
}

TEST_F(ComparisonFiguresTest, MissingInputsNameTheFigureAndLeaveNoFigures) {
  if (!has_gnuplot()) GTEST_SKIP() << "gnuplot is not installed";
  fs::remove(root_ / "nsr" / "hr_75" / "trace.csv");
  EXPECT_EQ(render_error(inputs()),
            "figure compare_lv_pressure_series: nsr/hr_75/trace.csv not found (the comparison "
            "must write traces, --trace-beats > 0)");
  EXPECT_FALSE(fs::exists(fig()));
  EXPECT_TRUE(leftover_temporaries(root_).empty());

  ComparisonFigureInputs other_hr = inputs(0);
  other_hr.hr_bpm = {50, 90};
  EXPECT_EQ(render_error(other_hr),
            "figure compare_indexes_vs_hr: compare.csv has no column for 90 bpm");
  ComparisonTable no_sw = table_;
  std::erase_if(no_sw.rows, [](const ComparisonRow& r) { return r.key == "SW"; });
  EXPECT_EQ(render_error({hrs_, &no_sw, 0}),
            "figure compare_indexes_vs_hr: compare.csv has no row 'SW'");
  EXPECT_EQ(render_error({hrs_, nullptr, 0}),
            "figures: no comparison table (inputs.table is null)");
  EXPECT_EQ(render_error({{}, &table_, 0}), "figures: the comparison has no heart rates");
  EXPECT_FALSE(fs::exists(fig()));
  EXPECT_TRUE(leftover_temporaries(root_).empty());
}

// The files of a real `afsim compare` (three rates, 30 beats, 8 traced).
TEST_F(ComparisonFiguresTest, RealComparisonDirectory) {
  if (!has_gnuplot()) GTEST_SKIP() << "gnuplot is not installed";
  const fs::path dir = root_ / "compare";
  const RunResult r = run_afsim({"compare", "--hr", "60,75,100", "--beats", "30", "--trace-beats",
                                 "8", "--threads", "2", "--out", dir.string(), "--quiet"},
                                root_);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const ComparisonTable t =
      parse_comparison_csv(read_text(dir / "compare.csv"), (dir / "compare.csv").string());
  render_comparison_figures(dir, {{60, 75, 100}, &t, 75});
  expect_rendered(dir / "figures", "compare_indexes_vs_hr");
  expect_rendered(dir / "figures", "compare_lv_pressure_series");
  const auto sv = dat_rows(dir / "figures" / "compare_sv.dat");
  ASSERT_EQ(sv.size(), 3u);
  for (std::size_t h = 0; h < 3; ++h) {
    const ComparisonCell& c = t.find("SV")->cells[h];
    EXPECT_NEAR(sv[h][1], c.af_mean, 1e-8 * std::fabs(c.af_mean));
    EXPECT_NEAR(sv[h][3], c.nsr_mean, 1e-8 * std::fabs(c.nsr_mean));
    EXPECT_GT(sv[h][1], 20.0) << "a stroke volume in ml";
  }
  const auto series = dat_blocks(dir / "figures" / "compare_lv_pressure_series.dat");
  ASSERT_EQ(series.size(), 2u);
  for (const auto& b : series) {
    double pmax = 0;
    for (const auto& row : b) pmax = std::max(pmax, row[1]);
    EXPECT_GT(pmax, 80.0) << "systolic LV pressure";
    EXPECT_GT(b.back()[0], 4.0) << "8 beats at 75 bpm last about 6.4 s";
  }
  keep_for_inspection(dir / "figures", "comparison_figures_real");
}

}  // namespace
}  // namespace afsim
