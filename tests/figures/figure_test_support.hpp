#pragma once
// Helpers of the figure tests: the blocks of a gnuplot .dat file, the checks that a rendered
// figure exists as PNG, SVG and script, and the leftovers of a failed render.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "afsim/figures/gnuplot_runner.hpp"
#include "support/afsim_process.hpp"

namespace afsim::testing_support {

using Rows = std::vector<std::vector<double>>;

/// Sets PATH for the lifetime of the object and restores it afterwards.
class PathOverride {
 public:
  explicit PathOverride(const std::string& value) {
    if (const char* old = std::getenv("PATH")) old_ = old;
    ::setenv("PATH", value.c_str(), 1);
  }
  ~PathOverride() {
    if (old_)
      ::setenv("PATH", old_->c_str(), 1);
    else
      ::unsetenv("PATH");
  }
  PathOverride(const PathOverride&) = delete;
  PathOverride& operator=(const PathOverride&) = delete;

 private:
  std::optional<std::string> old_;
};

/// The blocks of a .dat file (separated by two blank lines, gnuplot's `index`), each the
/// non-comment rows split on whitespace ("NaN" read as NaN).
inline std::vector<Rows> dat_blocks(const std::filesystem::path& p) {
  std::vector<Rows> blocks(1);
  std::istringstream in(read_text(p));
  std::string line;
  int blanks = 0;
  while (std::getline(in, line)) {
    if (line.empty()) {
      if (++blanks == 2 && !blocks.back().empty()) blocks.emplace_back();
      continue;
    }
    blanks = 0;
    if (line[0] == '#') continue;
    std::istringstream ls(line);
    std::vector<double> row;
    std::string tok;
    while (ls >> tok) row.push_back(tok == "NaN" ? std::nan("") : std::stod(tok));
    blocks.back().push_back(row);
  }
  if (blocks.back().empty()) blocks.pop_back();
  return blocks;
}

/// All rows of a .dat file, blocks concatenated.
inline Rows dat_rows(const std::filesystem::path& p) {
  Rows all;
  for (auto& b : dat_blocks(p)) all.insert(all.end(), b.begin(), b.end());
  return all;
}

inline bool has_gnuplot() { return !gnuplot::find_executable("gnuplot").empty(); }

/// <dir>/<name>.png (PNG signature), .svg (an <svg> element) and .gp (reads its data by
/// relative name, writes both outputs) exist and are non-empty; no .log is left.
inline void expect_rendered(const std::filesystem::path& dir, const std::string& name) {
  SCOPED_TRACE(name);
  for (const char* ext : {".png", ".svg", ".gp"}) {
    const auto p = dir / (name + ext);
    ASSERT_TRUE(std::filesystem::is_regular_file(p)) << p;
    EXPECT_GT(std::filesystem::file_size(p), 0u) << p;
  }
  EXPECT_EQ(read_text(dir / (name + ".png")).substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  EXPECT_NE(read_text(dir / (name + ".svg")).find("<svg"), std::string::npos);
  const std::string gp = read_text(dir / (name + ".gp"));
  EXPECT_NE(gp.find("set output '" + name + ".png'"), std::string::npos);
  EXPECT_NE(gp.find("set output '" + name + ".svg'"), std::string::npos);
  EXPECT_EQ(gp.find(dir.parent_path().string()), std::string::npos) << "relative names only";
  EXPECT_FALSE(std::filesystem::exists(dir / (name + ".log")));
}

/// Names of the entries of `dir` that start with ".figures.tmp" (temporary render dirs).
inline std::vector<std::string> leftover_temporaries(const std::filesystem::path& dir) {
  std::vector<std::string> out;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (name.rfind(".figures.tmp", 0) == 0) out.push_back(name);
  }
  return out;
}

/// The entries of `dir` (file names), sorted.
inline std::vector<std::string> entries(const std::filesystem::path& dir) {
  std::vector<std::string> out;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

/// With AFSIM_FIGURE_TEST_KEEP=<dir> in the environment, copies `figures` to <dir>/<tag> so that
/// the rendered PNGs can be looked at after the test removed its directory.
inline void keep_for_inspection(const std::filesystem::path& figures, const std::string& tag) {
  const char* keep = std::getenv("AFSIM_FIGURE_TEST_KEEP");
  if (!keep || !*keep) return;
  const std::filesystem::path to = std::filesystem::path(keep) / tag;
  std::filesystem::remove_all(to);
  std::filesystem::create_directories(to.parent_path());
  std::filesystem::copy(figures, to, std::filesystem::copy_options::recursive);
}

}  // namespace afsim::testing_support
