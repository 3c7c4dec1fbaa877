// Tests of the gnuplot text and script helpers (gnuplot_script.hpp): exact strings, since the
// scripts are read back by gnuplot and by people restyling them.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "afsim/figures/gnuplot_script.hpp"

namespace afsim::gnuplot {
namespace {

TEST(GnuplotScript, NumbersHaveNineSignificantDigitsAndNaNForNonFinite) {
  EXPECT_EQ(num(0.1), "0.1");
  EXPECT_EQ(num(75), "75");
  EXPECT_EQ(num(1.0 / 3.0), "0.333333333");
  EXPECT_EQ(num(-2.5e-7), "-2.5e-07");
  EXPECT_EQ(num(123456789012.0), "1.23456789e+11");
  EXPECT_EQ(num(std::numeric_limits<double>::quiet_NaN()), "NaN");
  EXPECT_EQ(num(std::numeric_limits<double>::infinity()), "NaN");
}

TEST(GnuplotScript, StringsAreSingleQuotedWithDoubledQuotes) {
  EXPECT_EQ(gp_string("RR [s]"), "'RR [s]'");
  EXPECT_EQ(gp_string("it's"), "'it''s'");
  EXPECT_EQ(gp_string(""), "''");
  // A zero-width space (U+200B, UTF-8 E2 80 8B) between an enhanced-text group and a space.
  EXPECT_EQ(gp_string("P_{lv} afsim"), "'P_{lv}\xE2\x80\x8B afsim'");
  EXPECT_EQ(gp_string("} x"), "'}\xE2\x80\x8B x'");
  EXPECT_EQ(gp_string(" x y"), "' x y'") << "only after a closing brace";
}

TEST(GnuplotScript, LiteralEscapesEnhancedTextAndUnitTokensHaveNoSpaces) {
  EXPECT_EQ(literal("P_lv"), "P\\_lv");
  EXPECT_EQ(literal("a^b{c}@&~"), "a\\^b\\{c\\}\\@\\&\\~");
  EXPECT_EQ(literal("mmHg s/min"), "mmHg s/min");
  EXPECT_EQ(unit_token("mmHg s/min"), "mmHg.s/min");
  EXPECT_EQ(unit_token("l/min"), "l/min");
  EXPECT_EQ(unit_token(""), "-");
}

TEST(GnuplotScript, HeartRatesAndColumnNames) {
  EXPECT_EQ(hr_text(75), "75");
  EXPECT_EQ(hr_text(62.5), "62.5");
  EXPECT_EQ(column_with_unit("P_lv_mmHg"), "P_lv[mmHg]");
  EXPECT_EQ(column_with_unit("t_s"), "t[s]");
  EXPECT_EQ(column_with_unit("beat"), "beat");
  EXPECT_EQ(column_with_unit("_x"), "_x");
}

TEST(GnuplotScript, MultiplotLoopsOverBothFormatsAfterItsDefinitions) {
  const std::string s =
      multiplot_start("f", "a test", {"f.dat"}, {640, 480}, "by me", "g(x) = 2 * x\n");
  EXPECT_EQ(s.rfind(script_header("f", "a test", {"f.dat"}, "by me") + "\n", 0), 0u);
  EXPECT_EQ(s.substr(script_header("f", "a test", {"f.dat"}, "by me").size() + 1),
            "# `replot` cannot repeat a multiplot, so the figure is drawn once per output "
            "format.\ng(x) = 2 * x\ndo for [fmt in 'png svg'] {\nif (fmt eq 'png') {\n" +
                png_terminal("f", {640, 480}) + "} else {\n" + svg_terminal("f", {640, 480}) +
                "}\n");
  EXPECT_EQ(std::string(kMultiplotEnd), "unset multiplot\nset output\n}\n");
}

TEST(GnuplotScript, IndexPanelsLabelTheirAxesAndKeepTheKeyAwayFromTheTrend) {
  const IndexPanel p{"SW", "fig4c_sw", "SW", "stroke work"};
  EXPECT_EQ(panel_ylabel(p, "mmHg ml"), "SW [mmHg ml]");
  EXPECT_EQ(panel_ylabel(p, "a_b"), "SW [a\\_b]");
  EXPECT_EQ(key_away_from_trend(true),
            "set key inside top right Left reverse\nset offsets 0, 0, graph 0.30, graph 0.05\n");
  EXPECT_EQ(key_away_from_trend(false).rfind("set key inside top left Left reverse\n", 0), 0u);
  EXPECT_EQ(multiplot_panel_start('c', p, "SW [J]", false),
            "\n# (c) SW\nset title '(c) stroke work'\nset ylabel 'SW [J]'\nunset xlabel\n");
  const std::string bottom = multiplot_panel_start('g', p, "SW [J]", true);
  EXPECT_EQ(bottom.substr(bottom.rfind("set ylabel")),
            "set ylabel 'SW [J]'\nset xlabel 'heart rate [bpm]'\n");
}

TEST(GnuplotScript, HeartRateAxisIsPaddedWithATicAtEachRate) {
  EXPECT_EQ(hr_axis({50, 130}, 0.8, "why"),
            "set xlabel 'heart rate [bpm]'\nset xrange [43.6:136.4]\nset xtics (50, 130)\n"
            "dx = 0.8  # why\n");
  EXPECT_EQ(hr_axis({70, 72}, 1.5, "c"),
            "set xlabel 'heart rate [bpm]'\nset xrange [64:78]\nset xtics (70, 72)\n"
            "dx = 1.5  # c\n");
}

TEST(GnuplotScript, OnePlotScriptWritesPngThenReplotsIntoSvg) {
  const std::string s = single_plot_script("f", "a test", {"f.dat", "g.dat"}, {640, 480},
                                           "set xlabel 'x'\n", "plot 'f.dat' using 1:2", "by me");
  EXPECT_EQ(s.rfind("# f.gp: a test\n", 0), 0u);
  EXPECT_NE(s.find("# It reads its data by relative file name: f.dat, g.dat\n"), std::string::npos);
  EXPECT_NE(s.find("# and writes f.png and f.svg.\n# by me\n"), std::string::npos);
  const auto at = [&](const std::string& part) {
    const auto p = s.find(part);
    EXPECT_NE(p, std::string::npos) << part;
    return p;
  };
  const auto png = at("set terminal pngcairo size 640,480 enhanced font 'Sans,13'");
  const auto png_out = at("set output 'f.png'\n");
  const auto settings = at("set xlabel 'x'\n");
  const auto plot = at("plot 'f.dat' using 1:2\n");
  const auto svg = at("set terminal svg size 640,480 enhanced font 'Arial,13' fontscale 1.3");
  const auto svg_out = at("set output 'f.svg'\n");
  EXPECT_LT(png, png_out);
  EXPECT_LT(png_out, settings);
  EXPECT_LT(settings, plot);
  EXPECT_LT(plot, svg);
  EXPECT_LT(svg, svg_out);
  EXPECT_EQ(s.substr(s.size() - 19), "\nreplot\nset output\n") << s.substr(s.size() - 40);
  EXPECT_NE(script_header("f", "w", {}).find("# " + std::string(kStudyCredit) + "\n"),
            std::string::npos)
      << "the study's attribution by default";
}

TEST(GnuplotScript, PaletteCycles) {
  EXPECT_STREQ(palette_colour(0), "#0072B2");
  EXPECT_STREQ(palette_colour(8), palette_colour(0));
  EXPECT_STREQ(palette_colour(13), palette_colour(5));
  EXPECT_STRNE(kAfColour, kNsrColour);
}

}  // namespace
}  // namespace afsim::gnuplot
