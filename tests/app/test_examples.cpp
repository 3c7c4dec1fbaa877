// Examples that cannot rot: every "# Run:" command written in examples/*.toml, *.txt and *.sh
// is run here as written (with fewer beats and the output in a temporary directory), and the
// claims the examples' comments make are checked on the numbers they produce.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "afsim/output/comparison_table.hpp"
#include "support/afsim_process.hpp"
#include "support/temp_dir_fixture.hpp"

namespace {

namespace fs = std::filesystem;
using afsim::testing_support::read_text;
using afsim::testing_support::run_afsim;
using afsim::testing_support::RunResult;

const fs::path kExamples = fs::path(AFSIM_SOURCE_DIR) / "examples";

struct RunLine {
  fs::path file;
  std::vector<std::string> words;  ///< after "# Run:"
};

std::vector<RunLine> run_lines() {
  std::vector<RunLine> out;
  for (const auto& e : fs::directory_iterator(kExamples)) {
    const auto ext = e.path().extension();
    if (ext != ".toml" && ext != ".txt" && ext != ".sh") continue;
    std::istringstream in(read_text(e.path()));
    std::string line;
    while (std::getline(in, line)) {
      const auto at = line.find("# Run:");
      if (at != 0) continue;
      RunLine r{e.path(), {}};
      std::istringstream words(line.substr(6));
      for (std::string w; words >> w;) r.words.push_back(w);
      out.push_back(std::move(r));
    }
  }
  return out;
}

class Examples : public afsim::testing_support::TempDirFixture {
 protected:
  /// The afsim command of a Run line with repository paths made absolute, fewer beats, and
  /// --out in the temporary directory.
  std::vector<std::string> afsim_args(const RunLine& r, const fs::path& out) const {
    std::vector<std::string> args;
    for (std::size_t i = 1; i < r.words.size(); ++i) {
      std::string w = r.words[i];
      if (w.rfind("examples/", 0) == 0) w = (fs::path(AFSIM_SOURCE_DIR) / w).string();
      if (i > 1 && r.words[i - 1] == "--beats") w = "20";
      if (i > 1 && r.words[i - 1] == "--out") w = out.string();
      args.push_back(w);
    }
    return args;
  }
};

TEST_F(Examples, EveryRunLineRunsAsWritten) {
  const auto lines = run_lines();
  ASSERT_GE(lines.size(), 5u) << "expected the Run lines of the toml, txt and sh examples";
  int n = 0;
  for (const auto& r : lines) {
    const fs::path out = root_ / ("out" + std::to_string(n++));
    const std::string what = r.file.filename().string();
    if (r.words.front() == "afsim") {
      const RunResult res = run_afsim(afsim_args(r, out), root_);
      EXPECT_EQ(res.exit_code, 0) << what << ": " << res.err;
      EXPECT_TRUE(fs::exists(out / "summary.json")) << what;
    } else {
      // A script example: run it with the test's binary and few beats.
      ASSERT_EQ(r.words.front(), "examples/" + r.file.filename().string()) << what;
      const std::string cmd = "AFSIM='" + std::string(AFSIM_BINARY) + "' BEATS=60 HRS=60,90 '" +
                              r.file.string() + "' '" + out.string() + "' > '" +
                              (root_ / "script.out").string() + "' 2>&1";
      EXPECT_EQ(std::system(cmd.c_str()), 0) << what << ": " << read_text(root_ / "script.out");
    }
  }
}

double mean_of(const fs::path& run_dir, const std::string& key) {
  const auto j = nlohmann::json::parse(read_text(run_dir / "summary.json"));
  return j["indexes"][key]["mean"].get<double>();
}

TEST_F(Examples, StiffVentricleHasTheConsequencesItsCommentClaims) {
  // virtual-patient-stiff-lv.toml: higher P_lved and P_la, smaller V_lved and SV than
  // af-75bpm.toml (the same rhythm, seed and beats).
  const std::vector<std::string> common = {"--beats", "40", "--transient", "20", "--quiet"};
  for (const char* name : {"af-75bpm", "virtual-patient-stiff-lv"}) {
    std::vector<std::string> args = {"run", "--config",
                                     (kExamples / (std::string(name) + ".toml")).string(), "--out",
                                     (root_ / name).string()};
    args.insert(args.end(), common.begin(), common.end());
    const RunResult r = run_afsim(args, root_);
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  const fs::path ref = root_ / "af-75bpm", stiff = root_ / "virtual-patient-stiff-lv";
  EXPECT_GT(mean_of(stiff, "P_lved"), mean_of(ref, "P_lved"));
  EXPECT_GT(mean_of(stiff, "P_la"), mean_of(ref, "P_la"));
  EXPECT_LT(mean_of(stiff, "V_lved"), mean_of(ref, "V_lved"));
  EXPECT_LT(mean_of(stiff, "SV"), mean_of(ref, "SV"));
}

TEST_F(Examples, AfCostsTheStiffVentricleMoreStrokeVolume) {
  // compare-af-nsr.sh: AF lowers SV relative to sinus rhythm, more in the stiff heart.
  const fs::path out = root_ / "cmp";
  const std::string cmd = "AFSIM='" + std::string(AFSIM_BINARY) + "' BEATS=100 HRS=60,90 '" +
                          (kExamples / "compare-af-nsr.sh").string() + "' '" + out.string() +
                          "' > '" + (root_ / "script.out").string() + "' 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << read_text(root_ / "script.out");
  const auto table = [&](const char* heart) {
    return afsim::parse_comparison_csv(read_text(out / heart / "compare.csv"), heart);
  };
  const auto ref = table("reference"), stiff = table("stiff-lv");
  for (std::size_t k = 0; k < 2; ++k) {
    const double d_ref = ref.find("SV")->cells[k].diff_pct;
    const double d_stiff = stiff.find("SV")->cells[k].diff_pct;
    EXPECT_LT(d_ref, 0) << "AF should lower SV at " << ref.heart_rates_bpm[k] << " bpm";
    EXPECT_LT(d_stiff, d_ref) << "at " << ref.heart_rates_bpm[k] << " bpm";
  }
  EXPECT_NE(read_text(root_ / "script.out").find("stiff-lv  SV in AF vs sinus rhythm:"),
            std::string::npos);
}

// From any working directory, the script finds the binary of its own checkout (build/afsim).
TEST_F(Examples, CompareScriptRunsFromOutsideTheProjectRoot) {
  const fs::path default_binary = kExamples.parent_path() / "build" / "afsim";
  if (!fs::exists(default_binary)) GTEST_SKIP() << "no " << default_binary << " (make build)";
  const std::string cmd = "cd '" + root_.string() + "' && env -u AFSIM BEATS=5 HRS=75 '" +
                          (kExamples / "compare-af-nsr.sh").string() + "' out > script.out 2>&1";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << read_text(root_ / "script.out");
  EXPECT_TRUE(fs::exists(root_ / "out" / "stiff-lv" / "compare.csv"));
}

TEST_F(Examples, RecordedSampleIsPlayedBackIntervalForInterval) {
  const fs::path out = root_ / "rr";
  const RunResult r = run_afsim({"run", "--rr-file", (kExamples / "rr-af-sample.txt").string(),
                                 "--out", out.string(), "--quiet"},
                                root_);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::vector<double> file_rr;
  std::istringstream in(read_text(kExamples / "rr-af-sample.txt"));
  for (std::string line; std::getline(in, line);)
    if (!line.empty() && line[0] != '#') file_rr.push_back(std::stod(line));
  std::vector<double> played;
  std::istringstream beats(read_text(out / "beats.csv"));
  bool header = true;
  for (std::string line; std::getline(beats, line);) {
    if (line.empty() || line[0] == '#') continue;
    if (header) {
      header = false;
      continue;
    }
    std::istringstream cells(line);
    std::string cell;
    for (int c = 0; c < 3 && std::getline(cells, cell, ','); ++c) {
    }
    played.push_back(std::stod(cell));
  }
  ASSERT_EQ(played.size(), file_rr.size());
  for (std::size_t i = 0; i < played.size(); ++i) EXPECT_NEAR(played[i], file_rr[i], 1e-9) << i;
}

}  // namespace
