// The Sobol figure of afsim sensitivity (figures/sobol_figure.hpp; issue 24, item 19): tick
// labels that tell systemic from pulmonary, a y range that holds every value and interval, a y
// label, a title that says what the error bars are, one key above the panels, and the house
// style (terminals, fonts, PNG and SVG, all-or-nothing).
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "afsim/figures/sobol_figure.hpp"
#include "figures/figure_test_support.hpp"
#include "support/afsim_process.hpp"
#include "support/temp_dir_fixture.hpp"

namespace afsim {
namespace {

using testing_support::read_text;

TEST(SobolFigure, LabelsKeepEverySectionAndDropTheUnit) {
  EXPECT_EQ(sobol_parameter_labels(
                {"systemic.artery.C_ml_per_mmHg", "pulmonary.artery.C_ml_per_mmHg",
                 "heart.lv.E_active_mmHg_per_ml", "initial.V_rv_ml",
                 "systemic.arterioles_R_mmHg_s_per_ml", "rhythm.af_cv", "rhythm.hr_bpm"}),
            (std::vector<std::string>{"systemic.artery.C", "pulmonary.artery.C",
                                      "heart.lv.E_active", "initial.V_rv", "systemic.arterioles_R",
                                      "rhythm.af_cv", "rhythm.hr"}));
  // Two keys with the same short name keep their full names.
  EXPECT_EQ(sobol_parameter_labels({"a.x_ml", "a.x_s", "b.y_ml"}),
            (std::vector<std::string>{"a.x_ml", "a.x_s", "b.y"}));
  // A name that is only a unit word stays.
  EXPECT_EQ(sobol_parameter_labels({"a.s"}), (std::vector<std::string>{"a.s"}));
}

TEST(SobolFigure, YRangeHoldsEveryValueAndInterval) {
  SobolFigurePanel p;
  p.bars = {{0.5, 0.4, 0.6, 0.55, 0.5, 0.6}};
  EXPECT_EQ(sobol_y_range({p}), (std::pair<double, double>{-0.1, 1.1}));
  p.bars.push_back({1.25, 1.1, 1.42, 0.9, -0.31, 1.0});
  const auto [lo, hi] = sobol_y_range({p});
  EXPECT_LE(lo, -0.31 - 0.05);
  EXPECT_GE(hi, 1.42 + 0.05);
  EXPECT_DOUBLE_EQ(lo, -0.4);
  EXPECT_DOUBLE_EQ(hi, 1.5);
  // NaN (no estimate) does not widen the axis.
  p.bars = {{std::nan(""), std::nan(""), std::nan(""), 0.2, 0.1, 0.3}};
  EXPECT_EQ(sobol_y_range({p}), (std::pair<double, double>{-0.1, 1.1}));
}

class SobolFigureRender : public testing_support::TempDirFixture {};

TEST_F(SobolFigureRender, DrawsEveryValueWithLabelsKeyAndIntervals) {
  if (!testing_support::has_gnuplot()) GTEST_SKIP() << "gnuplot not installed";
  SobolFigureInputs in;
  in.keys = {"systemic.artery.C_ml_per_mmHg", "pulmonary.artery.C_ml_per_mmHg"};
  in.labels = sobol_parameter_labels(in.keys);
  in.design = "N = 8 base samples (32 runs), seed 3";
  SobolFigurePanel sv{"SV", "ml", {{1.2, 0.9, 1.35, 1.1, 1.0, 1.2}, {-0.2, -0.3, 0.1, 0, 0, 0.01}}};
  SobolFigurePanel ef{"EF", "%", {{0.3, 0.2, 0.4, 0.3, 0.2, 0.4}, {0.1, 0.0, 0.2, 0.1, 0.0, 0.2}}};
  in.panels = {sv, ef};
  render_sobol_figure(root_, in);
  const auto dir = root_ / "figures";
  testing_support::expect_rendered(dir, "sobol");
  const std::string gp = read_text(dir / "sobol.gp");
  EXPECT_NE(gp.find("set yrange [-0.4:1.5]"), std::string::npos) << gp;  // nothing cut off
  EXPECT_NE(gp.find("set ylabel 'Sobol index'"), std::string::npos);
  EXPECT_NE(gp.find("bars: 95 % bootstrap intervals"), std::string::npos);
  EXPECT_NE(gp.find("N = 8 base samples (32 runs), seed 3"), std::string::npos);
  EXPECT_NE(gp.find("pngcairo"), std::string::npos);
  EXPECT_NE(gp.find("font 'Sans,13'"), std::string::npos);     // the house terminal
  EXPECT_NE(gp.find("set key at screen"), std::string::npos);  // one key, outside the panels
  EXPECT_EQ(gp.find("set key top right"), std::string::npos);
  const std::string dat = read_text(dir / "sobol_SV.dat");
  EXPECT_NE(dat.find("\nsystemic.artery.C 1.2 0.9 1.35 1.1 1 1.2 systemic.artery.C_ml_per_mmHg\n"),
            std::string::npos)
      << dat;
  EXPECT_NE(
      dat.find("\npulmonary.artery.C -0.2 -0.3 0.1 0 0 0.01 pulmonary.artery.C_ml_per_mmHg\n"),
      std::string::npos)
      << dat;
  EXPECT_TRUE(std::filesystem::exists(dir / "sobol_EF.dat"));
}

TEST_F(SobolFigureRender, MismatchedInputsLeaveNoFigures) {
  SobolFigureInputs in;
  in.keys = {"a.x", "b.y"};
  in.labels = sobol_parameter_labels(in.keys);
  in.panels = {{"SV", "ml", {{0.1, 0, 0.2, 0.1, 0, 0.2}}}};  // one bar for two parameters
  EXPECT_THROW(render_sobol_figure(root_, in), std::runtime_error);
  EXPECT_FALSE(std::filesystem::exists(root_ / "figures"));
}

}  // namespace
}  // namespace afsim
