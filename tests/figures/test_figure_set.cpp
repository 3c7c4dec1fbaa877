// Tests of render_figure_set (figure_set.hpp): all-or-nothing rendering with the real gnuplot
// (and a stand-in that fails), under any directory name, and the error forms.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cstdlib>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "afsim/figures/figure_set.hpp"
#include "afsim/figures/gnuplot_script.hpp"
#include "figures/figure_test_support.hpp"
#include "support/afsim_process.hpp"
#include "support/temp_dir_fixture.hpp"

namespace afsim {
namespace {

using testing_support::PathOverride;

namespace fs = std::filesystem;
using namespace testing_support;

/// A line through (0, 1) and (1, 3), with its data file.
FigureJob line_job(const std::string& name) {
  FigureJob j;
  j.name = name;
  j.data_files = {{name + ".dat", "# x y\n0 1\n1 3\n"}};
  j.script = gnuplot::single_plot_script(name, "a line", {name + ".dat"}, {320, 240}, "",
                                         "plot '" + name + ".dat' using 1:2 with lines");
  return j;
}

using FigureSetTest = TempDirFixture;

TEST_F(FigureSetTest, RendersEveryJobUnderTheGivenName) {
  if (!has_gnuplot()) GTEST_SKIP() << "gnuplot is not installed";
  render_figure_set(root_, "plots", {line_job("a"), line_job("b")});
  const fs::path dir = root_ / "plots";
  expect_rendered(dir, "a");
  expect_rendered(dir, "b");
  EXPECT_EQ(entries(dir), (std::vector<std::string>{"a.dat", "a.gp", "a.png", "a.svg", "b.dat",
                                                    "b.gp", "b.png", "b.svg"}));
  EXPECT_EQ(read_text(dir / "a.dat"), "# x y\n0 1\n1 3\n");
  EXPECT_EQ(entries(root_), std::vector<std::string>{"plots"}) << "no temporary left";
}

TEST_F(FigureSetTest, AFailingScriptLeavesTheOldDirectory) {
  if (!has_gnuplot()) GTEST_SKIP() << "gnuplot is not installed";
  fs::create_directories(root_ / "figures");
  write_text(root_ / "figures" / "old.png", "old");
  FigureJob bad = line_job("bad");
  bad.script = "set terminal pngcairo\nset output 'bad.png'\nplot nosuchfunction(x)\n";
  try {
    render_figure_set(root_, "figures", {line_job("a"), bad});
    FAIL() << "expected an exception";
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.rfind("figure bad: gnuplot exited with status 1: ", 0), 0u) << m;
    EXPECT_NE(m.find("nosuchfunction"), std::string::npos) << "gnuplot's stderr quoted: " << m;
  }
  EXPECT_EQ(entries(root_ / "figures"), std::vector<std::string>{"old.png"});
  EXPECT_TRUE(leftover_temporaries(root_).empty());

  // A script that exits 0 without writing the SVG.
  FigureJob no_svg = line_job("no_svg");
  no_svg.script = "set terminal pngcairo\nset output 'no_svg.png'\nplot x\nset output\n";
  try {
    render_figure_set(root_, "figures", {no_svg});
    FAIL() << "expected an exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "figure no_svg: gnuplot wrote no no_svg.svg");
  }
  EXPECT_EQ(read_text(root_ / "figures" / "old.png"), "old");
  EXPECT_TRUE(leftover_temporaries(root_).empty());
}

TEST_F(FigureSetTest, AddFigureNamesTheFigureOfAFailedJob) {
  std::vector<FigureJob> jobs;
  add_figure(jobs, "a", [] { return line_job("a"); });
  ASSERT_EQ(jobs.size(), 1u);
  try {
    add_figure(jobs, "b", []() -> FigureJob { throw std::invalid_argument("no data"); });
    FAIL() << "expected an exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "figure b: no data");
  }
  EXPECT_EQ(jobs.size(), 1u);
  EXPECT_STREQ(figure_error("x", "why").what(), "figure x: why");
}

TEST_F(FigureSetTest, NoGnuplotOnPath) {
  {
    PathOverride path("/nonexistent");
    EXPECT_THROW(require_gnuplot(), std::runtime_error);
    try {
      render_figure_set(root_, "figures", {line_job("a")});
      FAIL() << "expected an exception";
    } catch (const std::runtime_error& e) {
      EXPECT_STREQ(e.what(), "gnuplot not found: install gnuplot-nox (scripts/install-deps.sh)");
    }
  }
  EXPECT_TRUE(entries(root_).empty());
}

TEST_F(FigureSetTest, StandInGnuplotIsGivenEachScriptInTheTemporaryDirectory) {
  // A stand-in that records its working directory and argument, and writes both outputs.
  const fs::path bin = root_ / "bin";
  fs::create_directories(bin);
  write_text(bin / "gnuplot",
             "#!/bin/sh\nn=${1%.gp}\npwd > \"$n.where\"\nprintf x > \"$n.png\"\n"
             "printf x > \"$n.svg\"\n");
  ::chmod((bin / "gnuplot").c_str(), 0755);
  {
    PathOverride path(bin.string());
    render_figure_set(root_, "out", {line_job("a"), line_job("b")});
  }
  for (const char* n : {"a", "b"}) {
    const std::string where = read_text(root_ / "out" / (std::string(n) + ".where"));
    EXPECT_NE(where.find("/.out.tmp-"), std::string::npos) << where;
  }
}

}  // namespace
}  // namespace afsim
