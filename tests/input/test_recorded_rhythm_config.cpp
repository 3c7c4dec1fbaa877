// The recorded rhythm in the configuration (config_loader.hpp): rhythm.kind = "recorded" with
// rhythm.rr_file / rr_column / rr_unit; path resolution (config file's directory, working
// directory for overrides); hr_bpm and simulation.beats from the file; the errors; the
// parameters_to_toml round trip; the read_rr_file hook.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <memory>
#include <string>

#include "afsim/input/config_loader.hpp"
#include "afsim/input/rr_file.hpp"
#include "afsim/rhythm/rr_series.hpp"
#include "support/temp_dir_fixture.hpp"

namespace afsim {
namespace {

namespace fs = std::filesystem;

class RecordedRhythmConfig : public testing_support::TempDirFixture {
 protected:
  fs::path write(const fs::path& rel, const std::string& text) {
    const fs::path p = root_ / rel;
    fs::create_directories(p.parent_path());
    std::ofstream out(p, std::ios::binary | std::ios::trunc);
    out << text;
    EXPECT_TRUE(out.good()) << p;
    return p;
  }
  ConfigRequest config(const fs::path& rel, const std::string& body) {
    ConfigRequest r;
    r.file = write(rel, "base = \"anselmino2015-af\"\n" + body);
    return r;
  }
  static std::string error_of(const ConfigRequest& req) {
    try {
      load_parameters(req);
      ADD_FAILURE() << "no ConfigError";
    } catch (const ConfigError& e) {
      const std::string msg = e.what();
      EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
      return msg;
    }
    return {};
  }
};

constexpr const char* kRecorded = "[rhythm]\nkind = \"recorded\"\nrr_file = \"data/rr.txt\"\n";

TEST_F(RecordedRhythmConfig, RelativePathResolvesAgainstTheConfigFilesDirectory) {
  write("configs/data/rr.txt", "# three beats\n0.6\n0.8\n1.0\n");
  const Parameters p = load_parameters(config("configs/run.toml", kRecorded));
  EXPECT_EQ(p.rhythm.kind, RhythmKind::recorded);
  EXPECT_EQ(p.rhythm.rr_file, (root_ / "configs" / "data" / "rr.txt").string());
  ASSERT_NE(p.rhythm.recorded, nullptr);
  EXPECT_EQ(p.rhythm.recorded->intervals_s, (std::vector<double>{0.6, 0.8, 1.0}));
  EXPECT_EQ(p.rhythm.recorded->source, p.rhythm.rr_file);
  // The file fixes the rate and the beat count (the preset's 75 bpm and 5000 beats go).
  EXPECT_EQ(p.rhythm.hr_bpm, 60.0 / p.rhythm.recorded->statistics.mean_s);
  EXPECT_NEAR(p.rhythm.hr_bpm, 75.0, 1e-12);
  EXPECT_EQ(p.simulation.beats, 3);
}

TEST_F(RecordedRhythmConfig, OverridePathResolvesAgainstTheWorkingDirectory) {
  write("cwd/rr.txt", "800\n1000\n");
  const fs::path before = fs::current_path();
  fs::current_path(root_ / "cwd");
  ConfigRequest r;
  r.overrides = {"rhythm.kind = \"recorded\"", "rhythm.rr_file = \"rr.txt\"",
                 "rhythm.rr_unit = \"ms\""};
  Parameters p;
  EXPECT_NO_THROW(p = load_parameters(r));
  fs::current_path(before);
  EXPECT_EQ(p.rhythm.rr_file, (root_ / "cwd" / "rr.txt").string());
  ASSERT_NE(p.rhythm.recorded, nullptr);
  EXPECT_EQ(p.rhythm.recorded->intervals_s, (std::vector<double>{0.8, 1.0}));
}

TEST_F(RecordedRhythmConfig, CsvColumnAndUnit) {
  write("configs/data/rr.txt", "t_s,rr_ms\n0,600\n0.6,800\n");
  const Parameters p = load_parameters(config(
      "configs/run.toml", std::string(kRecorded) + "rr_column = \"rr_ms\"\nrr_unit = \"ms\"\n"));
  EXPECT_EQ(p.rhythm.recorded->intervals_s, (std::vector<double>{0.6, 0.8}));
  EXPECT_EQ(p.rhythm.rr_column, "rr_ms");
  EXPECT_EQ(p.rhythm.rr_unit, RrUnit::ms);
}

TEST_F(RecordedRhythmConfig, RoundTripFromAnotherDirectory) {
  write("configs/data/rr.txt", "0.6\n0.8\n1.0\n");
  const Parameters p = load_parameters(config("configs/run.toml", kRecorded));
  const std::string dump = parameters_to_toml(p);
  // The dump holds the absolute path, so it loads the same file from anywhere.
  ConfigRequest again;
  again.file = write("elsewhere/dump.toml", dump);
  const Parameters q = load_parameters(again);
  EXPECT_EQ(parameters_to_toml(q), dump);
  EXPECT_EQ(q.rhythm.recorded->sha256, p.rhythm.recorded->sha256);
}

TEST_F(RecordedRhythmConfig, BeatsGivenByTheUserMustBeTheIntervalCount) {
  write("configs/data/rr.txt", "0.6\n0.8\n1.0\n");
  const auto path = (root_ / "configs" / "data" / "rr.txt").string();
  EXPECT_EQ(
      error_of(config("configs/run.toml", std::string(kRecorded) + "[simulation]\nbeats = 100\n")),
      (root_ / "configs" / "run.toml").string() +
          ":6: simulation.beats = 100, but a recorded rhythm collects every interval of " + path +
          ": 3 (leave simulation.beats out, or set it to 3)");
  ConfigRequest r = config("configs/run.toml", kRecorded);
  r.overrides = {"simulation.beats = 2"};
  EXPECT_EQ(error_of(r),
            "--set 'simulation.beats = 2':1: simulation.beats = 2, but a recorded "
            "rhythm collects every interval of " +
                path + ": 3 (leave simulation.beats out, or set it to 3)");
  r.overrides = {"simulation.beats = 3"};
  EXPECT_EQ(load_parameters(r).simulation.beats, 3);
}

TEST_F(RecordedRhythmConfig, RecordedWithoutFile) {
  ConfigRequest r;
  r.overrides = {"rhythm.kind = \"recorded\""};
  EXPECT_EQ(error_of(r),
            "rhythm.kind = \"recorded\" needs rhythm.rr_file, a file of RR intervals (afsim run "
            "--rr-file FILE)");
}

TEST_F(RecordedRhythmConfig, FileWithAnotherKind) {
  write("configs/data/rr.txt", "0.8\n");
  const auto path = (root_ / "configs" / "data" / "rr.txt").string();
  const auto cfg = (root_ / "configs" / "run.toml").string();
  EXPECT_EQ(error_of(config("configs/run.toml", "[rhythm]\nrr_file = \"data/rr.txt\"\n")),
            cfg + ": rhythm.rr_file = \"" + path +
                "\" is set, but rhythm.kind = \"af\": set rhythm.kind = \"recorded\" to play the "
                "file back, or rr_file = \"\"");
}

TEST_F(RecordedRhythmConfig, BadFileGivesFileAndLine) {
  write("configs/data/rr.txt", "0.8\n812\n");
  const std::string msg = error_of(config("configs/run.toml", kRecorded));
  EXPECT_EQ(msg, (root_ / "configs" / "data" / "rr.txt").string() +
                     ":2: RR interval 812 s is implausible: expected 0.2 to 3 s (20 to 300 bpm); "
                     "it looks like milliseconds: use --rr-unit ms (rhythm.rr_unit = \"ms\")");
  EXPECT_THROW(load_parameters(config("configs/run.toml", kRecorded)), RrFileError);
}

TEST_F(RecordedRhythmConfig, MissingFile) {
  EXPECT_EQ(
      error_of(config("configs/run.toml", kRecorded)),
      (root_ / "configs" / "data" / "rr.txt").string() + ": cannot read RR file (no such file)");
}

TEST_F(RecordedRhythmConfig, MeanRateOutsideTheHeartRateRange) {
  // 0.21 s is a plausible interval, but a mean of 285.7 bpm is above rhythm.hr_bpm's 250.
  write("configs/data/rr.txt", "0.21\n0.21\n");
  EXPECT_EQ(error_of(config("configs/run.toml", kRecorded)),
            (root_ / "configs" / "data" / "rr.txt").string() +
                ": the mean RR 0.21 s is a heart rate of 285.7 bpm, outside the range of "
                "rhythm.hr_bpm: [20, 250] bpm");
}

TEST_F(RecordedRhythmConfig, TextKeysMustBeOneLineStrings) {
  ConfigRequest r;
  r.overrides = {"rhythm.rr_file = 3"};
  EXPECT_EQ(error_of(r),
            "--set 'rhythm.rr_file = 3':1: key 'rhythm.rr_file' must be a string, "
            "got an integer");
  r.overrides = {"rhythm.rr_column = \"a\\nb\""};
  EXPECT_EQ(error_of(r),
            "--set 'rhythm.rr_column = \"a\\nb\"':1: key 'rhythm.rr_column' must be "
            "one line without control characters");
  r.overrides = {"rhythm.rr_unit = \"min\""};
  EXPECT_EQ(error_of(r),
            "--set 'rhythm.rr_unit = \"min\"':1: key 'rhythm.rr_unit' = \"min\" is "
            "not one of s, ms");
}

TEST_F(RecordedRhythmConfig, ReaderHookReplacesTheFileSystem) {
  ConfigRequest r;
  r.overrides = {"rhythm.kind = \"recorded\"", "rhythm.rr_file = \"/nonexistent/rr.txt\""};
  fs::path asked;
  r.read_rr_file = [&asked](const fs::path& p) {
    asked = p;
    return std::string("0.5\n1.0\n");
  };
  const Parameters p = load_parameters(r);
  EXPECT_EQ(asked, fs::path("/nonexistent/rr.txt"));
  EXPECT_EQ(p.rhythm.recorded->intervals_s, (std::vector<double>{0.5, 1.0}));
  EXPECT_EQ(p.rhythm.recorded->sha256, sha256_hex("0.5\n1.0\n"));
  EXPECT_EQ(p.simulation.beats, 2);
  EXPECT_DOUBLE_EQ(p.rhythm.hr_bpm, 80.0);
}

TEST_F(RecordedRhythmConfig, ValidationCatchesAChangedCount) {
  ConfigRequest r;
  r.overrides = {"rhythm.kind = \"recorded\"", "rhythm.rr_file = \"/x/rr.txt\""};
  r.read_rr_file = [](const fs::path&) { return std::string("0.5\n1.0\n"); };
  Parameters p = load_parameters(r);
  EXPECT_NO_THROW(validate_parameters(p));
  p.simulation.beats = 5;
  EXPECT_THROW(validate_parameters(p), ConfigError);
  p = load_parameters(r);
  p.rhythm.hr_bpm = 90;  // e.g. a rate study setting its heart rate
  EXPECT_THROW(validate_parameters(p), ConfigError);
}

// A series that is not a file plays back as the loader plays back rhythm.rr_file.
TEST(UseRecordedSeries, SetsTheRhythmItsRateAndBeatsOrNamesTheSource) {
  Parameters p = load_parameters({});
  use_recorded_series(p, std::make_shared<const RrSeries>(
                             rr_series_from_intervals({0.6, 0.8, 1.0}, "rr", "<rr array>")));
  EXPECT_EQ(p.rhythm.kind, RhythmKind::recorded);
  EXPECT_EQ(p.rhythm.rr_file, "<rr array>");
  EXPECT_DOUBLE_EQ(p.rhythm.hr_bpm, 75.0);
  EXPECT_EQ(p.simulation.beats, 3);
  ASSERT_NE(p.rhythm.recorded, nullptr);
  EXPECT_EQ(p.rhythm.recorded->intervals_s.size(), 3u);
  try {
    use_recorded_series(p, std::make_shared<const RrSeries>(
                               rr_series_from_intervals({0.21, 0.21}, "rr", "<rr array>")));
    ADD_FAILURE() << "no RrFileError";
  } catch (const RrFileError& e) {
    EXPECT_EQ(std::string(e.what()),
              "<rr array>: the mean RR 0.21 s is a heart rate of 285.7 bpm, outside the range of "
              "rhythm.hr_bpm: [20, 250] bpm");
  }
}

}  // namespace
}  // namespace afsim
