// Black-box tests of `afsim run --rr-file`: every interval of the file is one collected beat
// with exactly that RR (beats.csv), the transient runs at the file's mean RR, summary.json and
// the console report the file's RR statistics and checksum; CSV and ann2rr input; the params
// round trip; the help lists the library's rhythms.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "support/afsim_process.hpp"
#include "support/temp_dir_fixture.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

using afsim::testing_support::read_text;
using afsim::testing_support::run_afsim;
using afsim::testing_support::RunResult;
using afsim::testing_support::write_text;

// Six intervals: mean 4.92 / 6 = 0.82 s (73.17 bpm), sample SD 0.128910821888622 s
// (sqrt(0.08309 / 5)), cv 0.157208319376368, min 0.655, max 1.024.
const std::string kRrText =
    "# six beats of a test recording [s]\n0.812\n0.790\n\n1.024  # a long one\n0.655\n0.901\n"
    "0.738\n";
const std::vector<double> kRr = {0.812, 0.790, 1.024, 0.655, 0.901, 0.738};
// `sha256sum` of kRrText (87 bytes).
constexpr const char* kRrSha256 =
    "d7183f7635d7509a9599e1bb9787a10550daba11497a25b583e7ada92b067c9a";

struct BeatsCsv {
  std::vector<std::string> comments;
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
};

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string cur;
  std::istringstream in(s);
  while (std::getline(in, cur, sep)) out.push_back(cur);
  return out;
}

BeatsCsv read_beats(const fs::path& p) {
  BeatsCsv b;
  std::istringstream in(read_text(p));
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("#", 0) == 0)
      b.comments.push_back(line);
    else if (b.header.empty())
      b.header = split(line, ',');
    else
      b.rows.push_back(split(line, ','));
  }
  return b;
}

double column(const BeatsCsv& b, std::size_t row, const std::string& name) {
  for (std::size_t i = 0; i < b.header.size(); ++i)
    if (b.header[i] == name) return std::strtod(b.rows.at(row).at(i).c_str(), nullptr);
  ADD_FAILURE() << "no column " << name;
  return NAN;
}

class CliRecordedRr : public afsim::testing_support::TempDirFixture {};

TEST_F(CliRecordedRr, EveryIntervalIsOneCollectedBeatWithExactlyThatRr) {
  const fs::path rr = root_ / "rr.txt";
  write_text(rr, kRrText);
  const fs::path out = root_ / "out";
  const RunResult r = run_afsim(
      {"run", "--rr-file", rr.string(), "--transient", "3", "--out", out.string()}, root_);
  ASSERT_EQ(r.exit_code, 0) << r.err;

  const BeatsCsv b = read_beats(out / "beats.csv");
  ASSERT_EQ(b.rows.size(), kRr.size());
  const double mean = 0.82;
  for (std::size_t i = 0; i < kRr.size(); ++i) {
    // beats.csv holds 10 significant digits, so "0.812" reads back as the file's double.
    EXPECT_EQ(column(b, i, "RR_s"), kRr[i]) << "beat " << i + 1;
    EXPECT_EQ(column(b, i, "beat"), static_cast<double>(i + 1));
    EXPECT_NEAR(column(b, i, "HR_bpm"), 60.0 / kRr[i], 1e-7);
  }
  // Three transient beats at the mean RR: the first collected beat starts at 3 * 0.82 s.
  EXPECT_NEAR(column(b, 0, "onset_s"), 3 * mean, 1e-9);
  EXPECT_NEAR(column(b, 1, "onset_s"), 3 * mean + 0.812, 1e-9);
  bool provenance = false;
  for (const auto& c : b.comments) provenance = provenance || c.find(kRrSha256) != c.npos;
  EXPECT_TRUE(provenance) << "no recorded_rr provenance line in beats.csv";

  const json s = json::parse(read_text(out / "summary.json"));
  EXPECT_EQ(s["rhythm"], "recorded");
  EXPECT_EQ(s["beats"], 6);
  EXPECT_EQ(s["transient_beats"], 3);
  EXPECT_NEAR(s["hr_bpm"].get<double>(), 60.0 / mean, 1e-12);
  const json& rec = s["recorded_rr"];
  EXPECT_EQ(rec["file"], rr.string());
  EXPECT_EQ(rec["sha256"], kRrSha256);
  EXPECT_EQ(rec["size_bytes"], kRrText.size());
  EXPECT_EQ(rec["count"], 6);
  EXPECT_NEAR(rec["mean_s"].get<double>(), mean, 1e-15);
  EXPECT_NEAR(rec["sd_s"].get<double>(), 0.128910821888622, 1e-14);
  EXPECT_NEAR(rec["cv"].get<double>(), 0.157208319376368, 1e-14);
  EXPECT_EQ(rec["min_s"].get<double>(), 0.655);
  EXPECT_EQ(rec["max_s"].get<double>(), 1.024);
  // The run's own RR statistics over the collected beats are the file's.
  EXPECT_EQ(s["rr_mean_s"].get<double>(), rec["mean_s"].get<double>());
  EXPECT_EQ(s["rr_sd_s"].get<double>(), rec["sd_s"].get<double>());
  EXPECT_EQ(s["parameters"]["rhythm"]["kind"], "recorded");
  EXPECT_EQ(s["parameters"]["rhythm"]["rr_file"], rr.string());

  // The console reports the file's RR statistics beside the indexes.
  EXPECT_NE(r.out.find("recorded at 73.1707 bpm, 6 beats after 3 transient"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("  RR file " + rr.string() +
                       ": 6 intervals, mean 0.8200 s, SD 0.1289 s, cv 0.157, min 0.6550 s, "
                       "max 1.0240 s\n"),
            std::string::npos)
      << r.out;
}

TEST_F(CliRecordedRr, CsvColumnInMilliseconds) {
  const fs::path rr = root_ / "holter.csv";
  write_text(rr, "time_s,RR_ms,label\n0.000,812,N\n0.812,790,N\n1.602,1024,A\n");
  const fs::path out = root_ / "out";
  const RunResult r =
      run_afsim({"run", "--rr-file", rr.string(), "--rr-column", "RR_ms", "--rr-unit", "ms",
                 "--transient", "0", "--quiet", "--out", out.string()},
                root_);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const BeatsCsv b = read_beats(out / "beats.csv");
  ASSERT_EQ(b.rows.size(), 3u);
  EXPECT_EQ(column(b, 0, "RR_s"), 0.812);
  EXPECT_EQ(column(b, 1, "RR_s"), 0.790);
  EXPECT_EQ(column(b, 2, "RR_s"), 1.024);
  EXPECT_NEAR(column(b, 0, "onset_s"), 0.0, 1e-12);  // no transient
  const json s = json::parse(read_text(out / "summary.json"));
  EXPECT_EQ(s["parameters"]["rhythm"]["rr_column"], "RR_ms");
  EXPECT_EQ(s["parameters"]["rhythm"]["rr_unit"], "ms");
}

TEST_F(CliRecordedRr, Ann2rrStartTimeAndIntervalAsPrinted) {
  // `ann2rr -r afdb/04015 -a qrs -c -i s -V s` prints "start<TAB>interval".
  const fs::path rr = root_ / "04015.rr";
  write_text(rr, "12.344\t0.812\n13.156\t0.790\n13.946\t1.024\n");
  const fs::path out = root_ / "out";
  const RunResult r = run_afsim(
      {"run", "--rr-file", rr.string(), "--transient", "0", "--quiet", "--out", out.string()},
      root_);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const BeatsCsv b = read_beats(out / "beats.csv");
  ASSERT_EQ(b.rows.size(), 3u);
  EXPECT_EQ(column(b, 2, "RR_s"), 1.024);
}

TEST_F(CliRecordedRr, ParamsRoundTrip) {
  const fs::path rr = root_ / "rr.txt";
  write_text(rr, kRrText);
  const RunResult p = run_afsim({"params", "--rr-file", rr.string()}, root_);
  ASSERT_EQ(p.exit_code, 0) << p.err;
  EXPECT_NE(p.out.find("kind = \"recorded\"\n"), std::string::npos) << p.out;
  EXPECT_NE(p.out.find("rr_file = \"" + rr.string() + "\"\n"), std::string::npos) << p.out;
  EXPECT_NE(p.out.find("\nbeats = 6\n"), std::string::npos) << p.out;
  // The dump is a complete config: it loads back, from another directory, to itself.
  fs::create_directories(root_ / "elsewhere");
  const fs::path dump = root_ / "elsewhere" / "dump.toml";
  write_text(dump, p.out);
  const RunResult again = run_afsim({"params", "--config", dump.string()}, root_);
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_EQ(again.out, p.out);
}

TEST_F(CliRecordedRr, HelpListsTheLibrarysRhythmsAndTheRrOptions) {
  const RunResult h = run_afsim({"run", "--help"}, root_);
  ASSERT_EQ(h.exit_code, 0) << h.err;
  for (const char* s :
       {"af (EMG RR)", "nsr (Gaussian RR)", "fixed (RR = 60/HR)",
        "recorded (the RR intervals of --rr-file)", "--rr-file", "--rr-column", "--rr-unit"})
    EXPECT_NE(h.out.find(s), std::string::npos) << s << " not in:\n" << h.out;
}

}  // namespace
