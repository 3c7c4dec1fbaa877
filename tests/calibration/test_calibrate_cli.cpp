// afsim calibrate FILE --out DIR (app/calibrate_command.cpp): the outputs of a small fit, a
// calibrated.toml that `afsim run --config` loads with the estimate, and bad input as one line,
// exit 2, nothing written.
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <thread>

#include "afsim/input/config_loader.hpp"
#include "afsim/output/csv_cells.hpp"
#include "afsim/sweep/design.hpp"
#include "support/afsim_process.hpp"
#include "support/temp_dir_fixture.hpp"

namespace afsim {
namespace {

namespace fs = std::filesystem;
using testing_support::catches_signal;
using testing_support::read_text;
using testing_support::run_afsim;
using testing_support::write_text;
using CalibrateCli = testing_support::TempDirFixture;

/// One parameter, one target: SV = 62 ml at 75 bpm (the preset gives about 58 ml); 20 beats after
/// 10 transient, so the whole fit takes well under a second.
const char* kCalibration = R"(base = "base.toml"
beats = 20
seed = 3
hr_bpm = [75]

[[parameter]]
key = "heart.lv.E_active_mmHg_per_ml"
lower = 1.5
upper = 3.5

[[target]]
index = "SV"
value = 62
sd = 2
)";

void write_case(const fs::path& dir, const std::string& calibration = kCalibration) {
  write_text(dir / "base.toml",
             "base = \"anselmino2015-af\"\n[simulation]\ntransient_beats = 10\n");
  write_text(dir / "cal.toml", calibration);
}

/// The cells of the second line (the first row) of a CSV file.
std::vector<std::string> first_row(const fs::path& csv_file) {
  std::istringstream in(read_text(csv_file));
  std::string header, row;
  std::getline(in, header);
  std::getline(in, row);
  return csv::split_cells(row);
}

TEST_F(CalibrateCli, WritesTheFitAndAConfigThatReproducesTheEstimate) {
  write_case(root_);
  const auto out = root_ / "out";
  const auto r =
      run_afsim({"calibrate", (root_ / "cal.toml").string(), "--out", out.string()}, root_);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("afsim calibrate: 1 parameters, 1 targets"), std::string::npos) << r.out;
  for (const char* name : {"fit.csv", "fit.md", "parameters.csv", "correlation.csv", "starts.csv",
                           "history.csv", "summary.json", "calibrated.toml"})
    EXPECT_TRUE(fs::is_regular_file(out / name)) << name;
  EXPECT_FALSE(fs::exists(out / "samples.csv"));  // only with --posterior-samples
  const auto fit = first_row(out / "fit.csv");
  ASSERT_EQ(fit.size(), 10u);
  EXPECT_EQ(fit[0], "SV");
  const double fitted = csv::parse_number(fit[7], "fit.csv");
  EXPECT_NEAR(fitted, 62.0, 0.2);  // one parameter for one target: the fit meets it
  const auto parameter = first_row(out / "parameters.csv");
  ASSERT_EQ(parameter.size(), 10u);
  EXPECT_EQ(parameter[0], "heart.lv.E_active_mmHg_per_ml");
  const double estimate = csv::parse_number(parameter[5], "parameters.csv");
  EXPECT_GT(estimate, 2.42);  // a larger stroke volume needs a stronger ventricle
  const double sd = csv::parse_number(parameter[6], "parameters.csv");
  // One target of SD 2 ml, and SV moves by about 3 ml per mmHg/ml of E_active here: SD ~ 0.7.
  EXPECT_GT(sd, 0.3);
  EXPECT_LT(sd, 1.5);
  EXPECT_NEAR(csv::parse_number(parameter[7], "parameters.csv"), estimate - 1.96 * sd, 1e-4);
  // The interval is clipped to the bounds [1.5, 3.5].
  EXPECT_NEAR(csv::parse_number(parameter[8], "parameters.csv"),
              std::min(estimate + 1.96 * sd, 3.5), 1e-4);
  EXPECT_EQ(parameter[9], "no");
  EXPECT_EQ(first_row(out / "correlation.csv"),
            (std::vector<std::string>{"heart.lv.E_active_mmHg_per_ml", "1"}));
  ConfigRequest request;
  request.file = out / "calibrated.toml";
  const Parameters p = load_parameters(request);
  EXPECT_NEAR(p.heart.lv.E_active_mmHg_per_ml, estimate, 1e-5 * estimate);
  EXPECT_EQ(p.simulation.beats, 20);
  EXPECT_EQ(p.simulation.transient_beats, 10);
  EXPECT_EQ(p.simulation.seed, 3u);
  EXPECT_DOUBLE_EQ(p.rhythm.hr_bpm, 75.0);
  // history.csv: every evaluation, the first at the start.
  const auto history = first_row(out / "history.csv");
  ASSERT_EQ(history.size(), 8u);
  EXPECT_EQ(history[0], "1");  // the start
  EXPECT_EQ(history[2], "point");
  EXPECT_EQ(history[4], "2.42");
  EXPECT_EQ(history[6], "ok");
}

TEST_F(CalibrateCli, StartsAndPosteriorSamplesForASweep) {
  write_case(root_);
  const auto out = root_ / "out";
  const auto r = run_afsim({"calibrate", (root_ / "cal.toml").string(), "--out", out.string(),
                            "--starts", "3", "--posterior-samples", "40", "--quiet"},
                           root_);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "");  // --quiet
  // starts.csv: the file's start, two hypercube points, the best marked once.
  std::istringstream starts(read_text(out / "starts.csv"));
  std::string line;
  std::getline(starts, line);
  int rows = 0, best = 0;
  while (std::getline(starts, line)) {
    const auto cells = csv::split_cells(line);
    ++rows;
    EXPECT_EQ(cells[1], rows == 1 ? "file" : "hypercube");
    best += cells[cells.size() - 2] == "yes";
  }
  EXPECT_EQ(rows, 3);
  EXPECT_EQ(best, 1);
  const auto summary = nlohmann::json::parse(read_text(out / "summary.json"));
  EXPECT_EQ(summary["settings"]["starts"], 3);
  EXPECT_EQ(summary["seed"], 3);
  EXPECT_EQ(summary["command"], "calibrate");
  const double estimate = summary["parameters"][0]["estimate"];
  const double sd = summary["parameters"][0]["sd"];
  // samples.csv is a design afsim sweep reads: 40 sets around the estimate with its SD.
  const Design d = read_design_csv(out / "samples.csv");
  ASSERT_EQ(d.columns, (std::vector<std::string>{"heart.lv.E_active_mmHg_per_ml"}));
  ASSERT_EQ(d.rows.size(), 40u);
  double mean = 0;
  for (const auto& row : d.rows) {
    const double x = std::stod(row[0]);
    EXPECT_GE(x, 1.5);
    EXPECT_LE(x, 3.5);
    mean += x / 40;
  }
  // Truncation to [1.5, 3.5] moves the mean by at most a fraction of the SD; 4 standard errors.
  EXPECT_NEAR(mean, estimate, 4 * sd / std::sqrt(40.0) + 0.2 * sd);
  // The same command again: the same starts and samples (one seed for everything).
  const auto again =
      run_afsim({"calibrate", (root_ / "cal.toml").string(), "--out", (root_ / "again").string(),
                 "--starts", "3", "--posterior-samples", "40", "--quiet"},
                root_);
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_EQ(read_text(root_ / "again" / "samples.csv"), read_text(out / "samples.csv"));
  EXPECT_EQ(read_text(root_ / "again" / "starts.csv"), read_text(out / "starts.csv"));
}

TEST_F(CalibrateCli, BadInputIsOneLineExitTwoAndNothingWritten) {
  std::string bad = kCalibration;
  bad.replace(bad.find("sd = 2"), 6, "sd = -1");
  write_case(root_, bad);
  const auto out = root_ / "out";
  const auto r =
      run_afsim({"calibrate", (root_ / "cal.toml").string(), "--out", out.string()}, root_);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "afsim: error: " + (root_ / "cal.toml").string() +
                       ":14: 'sd' = -1 must be > 0 (the measurement's uncertainty, in ml)\n");
  EXPECT_FALSE(fs::exists(out));
  const auto missing = run_afsim({"calibrate", (root_ / "nope.toml").string()}, root_);
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("nope.toml: cannot read the calibration file"), std::string::npos);
}

TEST_F(CalibrateCli, RefusesAnotherCommandsDirectory) {
  write_case(root_);
  write_text(root_ / "beats.csv", "beat\n");  // `afsim run`'s outputs
  const auto r =
      run_afsim({"calibrate", (root_ / "cal.toml").string(), "--out", root_.string()}, root_);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("holds the outputs of `afsim run`"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(root_ / "fit.csv"));
}

TEST_F(CalibrateCli, InterruptExits130AndLeavesTheEarlierFit) {
  std::string long_case = kCalibration;
  long_case.replace(long_case.find("beats = 20"), 10, "beats = 1000000");
  write_case(root_, long_case);
  const auto out = root_ / "out";
  fs::create_directories(out);
  write_text(out / "fit.csv", "old\n");
  write_text(out / "notes.txt", "the user's\n");
  testing_support::Process p(
      {"calibrate", (root_ / "cal.toml").string(), "--out", out.string(), "--quiet"}, root_);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (!catches_signal(p.pid(), SIGINT) && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // into the first evaluation
  const auto t0 = std::chrono::steady_clock::now();
  ::kill(p.pid(), SIGINT);
  const auto r = p.wait();
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(r.exit_code, 130) << r.err;
  EXPECT_EQ(r.err, "afsim: interrupted; no output written\n");
  EXPECT_LT(seconds, 2.0);  // between two beats, not at the end of a million
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(out)) names.insert(e.path().filename().string());
  EXPECT_EQ(names, (std::set<std::string>{"fit.csv", "notes.txt"}));
  EXPECT_EQ(read_text(out / "fit.csv"), "old\n");
}

}  // namespace
}  // namespace afsim
