// The figure of afsim calibrate (figures/calibration_figure.hpp): the targets as percentages of
// their measurements (in SDs when a measurement is 0), a y range that holds every marker and
// error bar, the correlation heat map with its numbers and "n/a" cells, the house style, and
// the all-or-nothing failure paths.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include "afsim/figures/calibration_figure.hpp"
#include "figures/figure_test_support.hpp"
#include "support/afsim_process.hpp"
#include "support/temp_dir_fixture.hpp"

namespace afsim {
namespace {

using testing_support::PathOverride;

namespace fs = std::filesystem;
using testing_support::dat_rows;
using testing_support::read_text;

const double kNan = std::nan("");

/// The 3-target, 2-parameter case whose percentages are worked out by hand below.
CalibrationFigureInputs three_targets() {
  CalibrationFigureInputs in;
  in.targets = {{"SV (mean) 75 bpm", "ml", 80, 8, 60, 78},
                {"MAP (mean) 75 bpm", "mmHg", 90, 4.5, 99, 91.8},
                {"EF (mean) 75 bpm", "%", 50, 5, 40, 49}};
  in.parameter_labels = {"R_sa", "C_sa"};
  in.correlation = {1, -0.43, -0.43, 1};
  in.subtitle = "cost 3.58 -> 0.21, 12 evaluations";
  return in;
}

void expect_point(const CalibrationFigurePoint& p, double measured, double error, double start,
                  double fitted) {
  EXPECT_NEAR(p.measured, measured, 1e-12);
  EXPECT_NEAR(p.error, error, 1e-12);
  EXPECT_NEAR(p.start, start, 1e-12);
  EXPECT_NEAR(p.fitted, fitted, 1e-12);
}

TEST(CalibrationFigure, AxisInPercentOfTheMeasurement) {
  const auto axis = calibration_figure_axis(three_targets().targets);
  EXPECT_FALSE(axis.in_sds);
  ASSERT_EQ(axis.points.size(), 3u);
  // 100 * x / value; the bar is 100 * sd / |value|.
  expect_point(axis.points[0], 100, 10, 75, 97.5);  // 60/80, 78/80, 8/80
  expect_point(axis.points[1], 100, 5, 110, 102);   // 99/90, 91.8/90, 4.5/90
  expect_point(axis.points[2], 100, 10, 80, 98);    // 40/50, 49/50, 5/50
  // A negative measurement: the ratio stays a ratio, the bar stays positive.
  const auto neg = calibration_figure_axis({{"dP", "mmHg", -10, 2, -5, -11}});
  expect_point(neg.points[0], 100, 20, 50, 110);
  // A failed evaluation (NaN) stays NaN, so the marker is left out.
  const auto failed = calibration_figure_axis({{"SV", "ml", 80, 8, kNan, 78}});
  EXPECT_TRUE(std::isnan(failed.points[0].start));
  EXPECT_NEAR(failed.points[0].fitted, 97.5, 1e-12);
}

TEST(CalibrationFigure, AMeasurementOfZeroPutsThePanelInSds) {
  const auto axis =
      calibration_figure_axis({{"dV", "ml", 0, 0.5, 1, 0.1}, {"SV", "ml", 80, 8, 60, 78}});
  EXPECT_TRUE(axis.in_sds);
  ASSERT_EQ(axis.points.size(), 2u);
  // (x - value) / sd; the measurement at 0 with a bar of 1 SD.
  expect_point(axis.points[0], 0, 1, 2, 0.2);
  expect_point(axis.points[1], 0, 1, -2.5, -0.25);  // (60 - 80) / 8, (78 - 80) / 8
}

TEST(CalibrationFigure, RefusesTargetsItCannotDraw) {
  const auto message = [](const std::vector<CalibrationFigureTarget>& t) -> std::string {
    try {
      calibration_figure_axis(t);
    } catch (const std::runtime_error& e) {
      return e.what();
    }
    return "no exception";
  };
  EXPECT_EQ(message({{"dV", "ml", 0, 0, 1, 0}}),
            "target 'dV': measured as 0 with an SD of 0, so neither a percentage of the "
            "measurement nor SDs from it exist");
  // On the SD scale another target's SD of 0 cannot be drawn either.
  EXPECT_EQ(message({{"dV", "ml", 0, 1, 1, 0}, {"SV", "ml", 80, 0, 60, 78}}),
            "target 'SV': an SD of 0 cannot be drawn in SDs (the panel is in SDs because a "
            "measurement is 0)");
  EXPECT_EQ(message({{"SV", "ml", kNan, 1, 1, 0}}), "target 'SV': the measurement is not finite");
  EXPECT_EQ(message({{"SV", "ml", 80, -1, 1, 0}}),
            "target 'SV': the SD must be finite and at least 0");
  // In percent an SD of 0 is fine: the bar has no length.
  EXPECT_NO_THROW(calibration_figure_axis({{"SV", "ml", 80, 0, 60, 78}}));
}

/// Every finite marker and bar end lies inside [lo, hi] with 8 % of their span to spare.
void expect_covered(const CalibrationFigureAxis& axis, std::pair<double, double> range) {
  double lo = axis.in_sds ? 0 : 100, hi = lo;
  for (const auto& p : axis.points)
    for (double v : {p.measured - p.error, p.measured + p.error, p.start, p.fitted})
      if (std::isfinite(v)) {
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      }
  EXPECT_LE(range.first, lo - 0.08 * (hi - lo));
  EXPECT_GE(range.second, hi + 0.08 * (hi - lo));
}

TEST(CalibrationFigure, YRangeHoldsEveryMarkerAndErrorBarWithAMargin) {
  // The 3-target case: markers 75..110 (start of SV, start of MAP and the bars' tops), span 35,
  // margin 2.8 -> 72.2..112.8, tic step 10 (40.6 / 6 = 6.8 rounds up to 10) -> [70, 120].
  const auto three = calibration_figure_axis(three_targets().targets);
  EXPECT_EQ(calibration_y_range(three), (std::pair<double, double>{70, 120}));
  expect_covered(three, calibration_y_range(three));

  CalibrationFigureAxis axis;
  // A close fit keeps at least 95..105: span 10, margin 0.8, step 2 -> [94, 106].
  axis.points = {{100, 0.5, 101, 100.2}};
  EXPECT_EQ(calibration_y_range(axis), (std::pair<double, double>{94, 106}));
  // A NaN start does not widen the axis: 90..110 (the bar), margin 1.6, step 5 -> [85, 115].
  axis.points = {{100, 10, kNan, 97.5}};
  EXPECT_EQ(calibration_y_range(axis), (std::pair<double, double>{85, 115}));
  // A start far off: 95..400, margin 24.4, step 100 -> [0, 500].
  axis.points = {{100, 2, 400, 101}};
  EXPECT_EQ(calibration_y_range(axis), (std::pair<double, double>{0, 500}));
  expect_covered(axis, calibration_y_range(axis));

  axis.in_sds = true;
  // In SDs: -3..1, margin 0.32, step 1 -> [-4, 2].
  axis.points = {{0, 1, -3, 0.4}};
  EXPECT_EQ(calibration_y_range(axis), (std::pair<double, double>{-4, 2}));
  expect_covered(axis, calibration_y_range(axis));
  // The bar's -1..1 alone: margin 0.16, step 0.5 -> [-1.5, 1.5], exactly (no 3 * 0.5 drift).
  axis.points = {{0, 1, 0.2, -0.1}};
  const auto [lo, hi] = calibration_y_range(axis);
  EXPECT_DOUBLE_EQ(lo, -1.5);
  EXPECT_DOUBLE_EQ(hi, 1.5);
}

class CalibrationFigureRender : public testing_support::TempDirFixture {};

TEST_F(CalibrationFigureRender, DrawsThePercentagesAndTheCorrelations) {
  if (!testing_support::has_gnuplot()) GTEST_SKIP() << "gnuplot not installed";
  render_calibration_figure(root_, three_targets());
  const auto dir = root_ / "figures";
  testing_support::keep_for_inspection(dir, "calibration-3x2");
  testing_support::expect_rendered(dir, "calibration");
  EXPECT_EQ(testing_support::entries(dir),
            (std::vector<std::string>{"calibration.gp", "calibration.png", "calibration.svg",
                                      "calibration_correlation.dat", "calibration_targets.dat"}));

  // x, measurement (%), its 1 SD (%), start (%), fitted (%), then the raw value, sd, start,
  // fitted: the numbers of AxisInPercentOfTheMeasurement.
  const auto rows = dat_rows(dir / "calibration_targets.dat");
  const std::vector<std::vector<double>> want = {{0, 100, 10, 75, 97.5, 80, 8, 60, 78},
                                                 {1, 100, 5, 110, 102, 90, 4.5, 99, 91.8},
                                                 {2, 100, 10, 80, 98, 50, 5, 40, 49}};
  ASSERT_EQ(rows.size(), want.size());
  for (std::size_t i = 0; i < want.size(); ++i) {
    ASSERT_EQ(rows[i].size(), want[i].size()) << i;
    for (std::size_t k = 0; k < want[i].size(); ++k) EXPECT_NEAR(rows[i][k], want[i][k], 1e-9);
  }
  const std::string targets = read_text(dir / "calibration_targets.dat");
  EXPECT_NE(targets.find("#   1: MAP (mean) 75 bpm [mmHg]\n"), std::string::npos) << targets;

  // column, row, r: row-major over the rows.
  EXPECT_EQ(dat_rows(dir / "calibration_correlation.dat"),
            (testing_support::Rows{{0, 0, 1}, {1, 0, -0.43}, {0, 1, -0.43}, {1, 1, 1}}));

  const std::string gp = read_text(dir / "calibration.gp");
  EXPECT_NE(gp.find("set yrange [70:120]"), std::string::npos) << gp;
  EXPECT_NE(gp.find("set ylabel 'model / measurement (%)'"), std::string::npos);
  EXPECT_NE(gp.find("first 100 to graph 1, first 100 nohead"), std::string::npos);  // 100 % line
  EXPECT_NE(gp.find("\"afsim calibrate: targets and fit\\ncost 3.58 -> 0.21, 12 evaluations\""),
            std::string::npos);
  EXPECT_NE(gp.find("set title '(b) parameter correlations'"), std::string::npos);
  EXPECT_NE(
      gp.find("set xtics ('SV (mean) 75 bpm' 0, 'MAP (mean) 75 bpm' 1, 'EF (mean) 75 bpm' 2)"),
      std::string::npos);
  EXPECT_NE(gp.find("norotate center"), std::string::npos);  // three labels fit horizontally
  EXPECT_EQ(gp.find("rotate by 45"), std::string::npos);
  EXPECT_NE(gp.find("set cbrange [-1:1]"), std::string::npos);
  EXPECT_NE(gp.find("set palette defined (-1 '#0072B2', 0 '#F7F7F7', 1 '#D55E00')"),
            std::string::npos);
  EXPECT_NE(gp.find("set yrange [1.5:-0.5]"), std::string::npos);  // first parameter on top
  EXPECT_NE(gp.find("pt 6"), std::string::npos);                   // start: open circle
  EXPECT_NE(gp.find("pt 7"), std::string::npos);                   // fitted: filled circle
  EXPECT_NE(gp.find("font 'Sans,13'"), std::string::npos);         // the house terminal
  EXPECT_NE(gp.find("set key at screen"), std::string::npos);

  // What gnuplot drew: the key, the tick labels, and each cell's number with 2 decimals.
  const std::string svg = read_text(dir / "calibration.svg");
  for (const char* text : {"measurement ± 1 SD", "start", "fitted", "MAP (mean) 75 bpm", "R_sa",
                           "C_sa", "-0.43", "1.00", "parameter correlations"})
    EXPECT_NE(svg.find(text), std::string::npos) << text;
  EXPECT_EQ(svg.find("n/a"), std::string::npos);
}

TEST_F(CalibrationFigureRender, NanCorrelationsAndOneParameterRender) {
  if (!testing_support::has_gnuplot()) GTEST_SKIP() << "gnuplot not installed";
  auto in = three_targets();
  in.correlation = {1, kNan, kNan, 1};  // singular
  render_calibration_figure(root_, in);
  const auto dir = root_ / "figures";
  testing_support::keep_for_inspection(dir, "calibration-nan");
  testing_support::expect_rendered(dir, "calibration");
  const auto rows = dat_rows(dir / "calibration_correlation.dat");
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows[0], (std::vector<double>{0, 0, 1}));
  EXPECT_TRUE(std::isnan(rows[1][2]));
  EXPECT_TRUE(std::isnan(rows[2][2]));
  const std::string svg = read_text(dir / "calibration.svg");
  EXPECT_NE(svg.find("n/a"), std::string::npos);
  EXPECT_NE(svg.find("1.00"), std::string::npos);
  EXPECT_EQ(svg.find("nan"), std::string::npos);
  EXPECT_EQ(svg.find("NaN"), std::string::npos);

  // One parameter: a 1 x 1 matrix.
  in.parameter_labels = {"R_sa"};
  in.correlation = {1};
  render_calibration_figure(root_, in);
  testing_support::keep_for_inspection(dir, "calibration-1par");
  testing_support::expect_rendered(dir, "calibration");
  EXPECT_EQ(dat_rows(dir / "calibration_correlation.dat"), (testing_support::Rows{{0, 0, 1}}));
  EXPECT_NE(read_text(dir / "calibration.gp").find("set yrange [0.5:-0.5]"), std::string::npos);
  EXPECT_NE(read_text(dir / "calibration.svg").find("1.00"), std::string::npos);
}

TEST_F(CalibrationFigureRender, OneTargetAndOneParameterRender) {
  if (!testing_support::has_gnuplot()) GTEST_SKIP() << "gnuplot not installed";
  CalibrationFigureInputs in;
  in.targets = {{"SV (mean) 75 bpm", "ml", 80, 8, 60, 78}};
  in.parameter_labels = {"heart.lv.E_active"};
  in.correlation = {1};
  render_calibration_figure(root_, in);
  const auto dir = root_ / "figures";
  testing_support::keep_for_inspection(dir, "calibration-1x1");
  testing_support::expect_rendered(dir, "calibration");
  EXPECT_EQ(dat_rows(dir / "calibration_targets.dat"),
            (testing_support::Rows{{0, 100, 10, 75, 97.5, 80, 8, 60, 78}}));
  const std::string gp = read_text(dir / "calibration.gp");
  EXPECT_NE(gp.find("set xrange [-0.6:0.6]"), std::string::npos) << gp;
  EXPECT_NE(gp.find("set yrange [70:120]"), std::string::npos) << gp;  // 75..110, as SV above
  // No subtitle: the title is one line.
  EXPECT_NE(gp.find("set multiplot title \"afsim calibrate: targets and fit\" font"),
            std::string::npos);
}

TEST_F(CalibrationFigureRender, ManyTargetsRotateTheirLabels) {
  if (!testing_support::has_gnuplot()) GTEST_SKIP() << "gnuplot not installed";
  CalibrationFigureInputs in;
  for (int i = 0; i < 30; ++i) {
    const double value = 10.0 + i;
    in.targets.push_back({"index_" + std::to_string(i) + " (mean) 75 bpm", "ml", value,
                          0.05 * value, value * (0.7 + 0.02 * i), value * (0.98 + 0.001 * i)});
  }
  for (int j = 0; j < 8; ++j) in.parameter_labels.push_back("section.param_" + std::to_string(j));
  for (int i = 0; i < 8; ++i)
    for (int j = 0; j < 8; ++j) in.correlation.push_back(i == j ? 1 : 0.9 - 0.25 * (i + j) / 2.0);
  render_calibration_figure(root_, in);
  const auto dir = root_ / "figures";
  testing_support::keep_for_inspection(dir, "calibration-30x8");
  testing_support::expect_rendered(dir, "calibration");
  const std::string gp = read_text(dir / "calibration.gp");
  EXPECT_NE(gp.find("rotate by 45 right"), std::string::npos);
  EXPECT_EQ(dat_rows(dir / "calibration_targets.dat").size(), 30u);
  EXPECT_EQ(dat_rows(dir / "calibration_correlation.dat").size(), 64u);
  // The last target: start 39 * 1.28 and fitted 39 * 1.009, in percent.
  const auto last = dat_rows(dir / "calibration_targets.dat").back();
  EXPECT_NEAR(last[3], 128, 1e-9);
  EXPECT_NEAR(last[4], 100.9, 1e-9);
}

TEST_F(CalibrationFigureRender, AMeasurementOfZeroIsDrawnInSds) {
  if (!testing_support::has_gnuplot()) GTEST_SKIP() << "gnuplot not installed";
  auto in = three_targets();
  in.targets.push_back({"dV (mean) 75 bpm", "ml", 0, 0.5, 1, 0.1});
  render_calibration_figure(root_, in);
  const auto dir = root_ / "figures";
  testing_support::keep_for_inspection(dir, "calibration-sds");
  testing_support::expect_rendered(dir, "calibration");
  const std::string gp = read_text(dir / "calibration.gp");
  EXPECT_NE(gp.find("set ylabel '(model - measurement) / SD'"), std::string::npos);
  EXPECT_NE(gp.find("in SDs from its measurement (a measurement is 0)"), std::string::npos);
  EXPECT_NE(gp.find("first 0 to graph 1, first 0 nohead"), std::string::npos);
  const auto rows = dat_rows(dir / "calibration_targets.dat");
  ASSERT_EQ(rows.size(), 4u);
  // SV: (60 - 80) / 8 = -2.5, (78 - 80) / 8 = -0.25; dV: (1 - 0) / 0.5 = 2, 0.1 / 0.5 = 0.2.
  const std::vector<std::vector<double>> want = {{0, 0, 1, -2.5, -0.25}, {3, 0, 1, 2, 0.2}};
  for (const auto& w : want) {
    const auto& r = rows[static_cast<std::size_t>(w[0])];
    for (std::size_t k = 0; k < w.size(); ++k) EXPECT_NEAR(r[k], w[k], 1e-9) << w[0] << " " << k;
  }
}

TEST_F(CalibrationFigureRender, MissingGnuplotThrowsAndLeavesNothing) {
  {
    PathOverride path("/nonexistent");
    try {
      render_calibration_figure(root_, three_targets());
      FAIL() << "expected an exception";
    } catch (const std::runtime_error& e) {
      EXPECT_STREQ(e.what(), "gnuplot not found: install gnuplot-nox (scripts/install-deps.sh)");
    }
  }
  EXPECT_STRNE(std::getenv("PATH"), "/nonexistent") << "PATH restored";
  EXPECT_FALSE(fs::exists(root_ / "figures"));
  EXPECT_TRUE(testing_support::leftover_temporaries(root_).empty());

  // An existing figures/ is left as it was.
  fs::create_directory(root_ / "figures");
  std::ofstream(root_ / "figures" / "old.png") << "old";
  {
    PathOverride path("/nonexistent");
    EXPECT_THROW(render_calibration_figure(root_, three_targets()), std::runtime_error);
  }
  EXPECT_EQ(testing_support::entries(root_ / "figures"), (std::vector<std::string>{"old.png"}));
  EXPECT_EQ(read_text(root_ / "figures" / "old.png"), "old");
}

TEST_F(CalibrationFigureRender, BadInputsSayWhyAndLeaveNoFigures) {
  const auto message = [&](const CalibrationFigureInputs& in) -> std::string {
    try {
      render_calibration_figure(root_, in);
    } catch (const std::runtime_error& e) {
      return e.what();
    }
    return "no exception";
  };
  auto in = three_targets();
  in.correlation = {1, 0, 0};
  EXPECT_EQ(message(in),
            "figure calibration: the correlation matrix has 3 values for 2 parameters (4 "
            "expected)");
  in = three_targets();
  in.targets.clear();
  EXPECT_EQ(message(in), "figure calibration: no targets to draw");
  in = three_targets();
  in.parameter_labels.clear();
  in.correlation.clear();
  EXPECT_EQ(message(in), "figure calibration: no parameters to draw");
  in = three_targets();
  in.targets[1].value = 0;
  in.targets[1].sd = 0;
  EXPECT_EQ(message(in),
            "figure calibration: target 'MAP (mean) 75 bpm': measured as 0 with an SD of 0, so "
            "neither a percentage of the measurement nor SDs from it exist");
  EXPECT_FALSE(fs::exists(root_ / "figures"));
  EXPECT_TRUE(testing_support::leftover_temporaries(root_).empty());
}

}  // namespace
}  // namespace afsim
