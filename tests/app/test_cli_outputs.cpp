// Black-box tests of the afsim binary on its success paths: the files `afsim run` writes and
// their formats (beats.csv, summary.json, trace.csv), reproducibility by seed, the `params`
// round trip of every preset, the help texts, and replacement of old outputs only on success.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "afsim/version.hpp"
#include "support/afsim_process.hpp"
#include "support/temp_dir_fixture.hpp"

extern char** environ;

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

using afsim::testing_support::read_text;
using afsim::testing_support::run_afsim;
using afsim::testing_support::RunResult;
using afsim::testing_support::write_text;

std::set<std::string> listing(const fs::path& dir) {
  std::set<std::string> names;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) names.insert(e.path().filename().string());
  return names;
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string cur;
  std::istringstream in(s);
  while (std::getline(in, cur, sep)) out.push_back(cur);
  if (!s.empty() && s.back() == sep) out.emplace_back();
  return out;
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) out.push_back(line);
  return out;
}

/// Parses a whole field as a finite double.
bool parse_finite(const std::string& field, double& value) {
  if (field.empty()) return false;
  char* end = nullptr;
  value = std::strtod(field.c_str(), &end);
  return end == field.c_str() + field.size() && std::isfinite(value);
}

/// (key, unit) of the 29 indexes of the reference table, in table order.
std::vector<std::pair<std::string, std::string>> reference_indexes() {
  const std::string text =
      read_text(fs::path(AFSIM_SOURCE_DIR) / "data" / "reference" / "anselmino2015_table1.csv");
  std::vector<std::pair<std::string, std::string>> out;
  bool header = true;
  for (const auto& line : lines_of(text)) {
    if (line.empty() || line[0] == '#') continue;
    if (header) {
      header = false;
      continue;
    }
    const auto f = split(line, ',');
    if (f.size() >= 2) out.emplace_back(f[0], f[1]);
  }
  return out;
}

const std::set<std::string> kTemporal = {"P_la", "V_la", "P_lv", "V_lv", "P_sas", "P_pas", "P_pvn"};

/// A parsed CSV output: '#' lines, header and numeric rows.
struct Csv {
  std::vector<std::string> comments;
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
};

Csv parse_csv(const fs::path& p) {
  Csv csv;
  bool have_header = false;
  std::size_t line_no = 0;
  for (const auto& line : lines_of(read_text(p))) {
    ++line_no;
    if (!have_header && !line.empty() && line[0] == '#') {
      csv.comments.push_back(line);
      continue;
    }
    if (!have_header) {
      csv.header = split(line, ',');
      have_header = true;
      continue;
    }
    const auto fields = split(line, ',');
    EXPECT_EQ(fields.size(), csv.header.size()) << p << ":" << line_no << ": " << line;
    std::vector<double> row;
    for (const auto& f : fields) {
      double v = 0;
      EXPECT_TRUE(parse_finite(f, v)) << p << ":" << line_no << ": non-numeric field '" << f << "'";
      row.push_back(v);
    }
    csv.rows.push_back(std::move(row));
  }
  return csv;
}

std::vector<double> column(const Csv& csv, const std::string& name) {
  const auto it = std::find(csv.header.begin(), csv.header.end(), name);
  EXPECT_NE(it, csv.header.end()) << "no column " << name;
  std::vector<double> out;
  if (it == csv.header.end()) return out;
  const auto i = static_cast<std::size_t>(it - csv.header.begin());
  for (const auto& r : csv.rows) out.push_back(i < r.size() ? r[i] : NAN);
  return out;
}

class CliOutputs : public afsim::testing_support::TempDirFixture {
 protected:
  /// `afsim run --beats 30 --transient 10 --seed <seed> --out <root>/<name> [extra]`.
  fs::path run_ok(const std::string& name, const std::string& seed,
                  std::vector<std::string> extra = {"--quiet"}) {
    const fs::path out = root_ / name;
    std::vector<std::string> args{"run",    "--beats", "30",    "--transient", "10",
                                  "--seed", seed,      "--out", out.string()};
    args.insert(args.end(), extra.begin(), extra.end());
    last_ = run_afsim(args, root_);
    EXPECT_EQ(last_.exit_code, 0) << "stderr: " << last_.err;
    return out;
  }

  RunResult last_;
};

// ---------------------------------------------------------------------------------------------
// afsim run

TEST_F(CliOutputs, RunWritesExactlyBeatsCsvAndSummaryJson) {
  const fs::path out = run_ok("out", "7");
  EXPECT_EQ(listing(out), (std::set<std::string>{"beats.csv", "summary.json"}));
}

TEST_F(CliOutputs, RunPrintsSummaryTableUnlessQuiet) {
  const fs::path out = run_ok("out", "7", {});
  EXPECT_NE(last_.out.find("afsim run: anselmino2015-af"), std::string::npos) << last_.out;
  EXPECT_NE(last_.out.find("30 beats after 10 transient, seed 7"), std::string::npos) << last_.out;
  for (const auto& [key, unit] : reference_indexes())
    EXPECT_NE(last_.out.find("  " + key + " "), std::string::npos) << key << "\n" << last_.out;
}

TEST_F(CliOutputs, BeatsCsvHasProvenanceHeaderAndNumericRows) {
  const fs::path out = run_ok("out", "7");
  const Csv csv = parse_csv(out / "beats.csv");

  ASSERT_FALSE(csv.comments.empty());
  std::string all_comments;
  for (const auto& c : csv.comments) all_comments += c + '\n';
  EXPECT_NE(all_comments.find(std::string("afsim ") + afsim::kVersion), std::string::npos)
      << all_comments;
  EXPECT_NE(all_comments.find("seed=7"), std::string::npos) << all_comments;
  EXPECT_NE(all_comments.find("preset=anselmino2015-af"), std::string::npos) << all_comments;
  // The parameters line is the JSON object also found in summary.json.
  json params_line;
  for (const auto& c : csv.comments)
    if (c.rfind("# parameters=", 0) == 0) params_line = json::parse(c.substr(13));
  ASSERT_TRUE(params_line.is_object()) << all_comments;
  EXPECT_EQ(params_line, json::parse(read_text(out / "summary.json")).at("parameters"));
  EXPECT_EQ(params_line.at("simulation").at("seed"), 7);

  std::vector<std::string> expected{"beat", "onset_s", "RR_s", "HR_bpm"};
  for (const auto& [key, unit] : reference_indexes()) expected.push_back(key);
  ASSERT_EQ(expected.size(), 4u + 29u);
  EXPECT_EQ(csv.header, expected);
  // The units of the columns, in their order, on the comment line right above the header.
  std::vector<std::string> units{"1", "s", "s", "bpm"};
  for (const auto& [key, unit] : reference_indexes()) units.push_back(unit);
  ASSERT_EQ(csv.comments.back().rfind("# units: ", 0), 0u) << csv.comments.back();
  EXPECT_EQ(split(csv.comments.back().substr(9), ','), units);

  ASSERT_EQ(csv.rows.size(), 30u);
  const auto beat = column(csv, "beat"), onset = column(csv, "onset_s"), rr = column(csv, "RR_s"),
             hr = column(csv, "HR_bpm");
  for (std::size_t i = 0; i < csv.rows.size(); ++i) {
    EXPECT_EQ(beat[i], static_cast<double>(i + 1)) << "row " << i;
    EXPECT_GT(rr[i], 0.0) << "row " << i;
    EXPECT_NEAR(hr[i], 60.0 / rr[i], 1e-6 * hr[i]) << "row " << i;
    if (i > 0) {
      EXPECT_NEAR(onset[i], onset[i - 1] + rr[i - 1], 1e-8) << "row " << i;
    }
  }
}

TEST_F(CliOutputs, SummaryJsonHasIndexesAndRunMetadata) {
  const fs::path out = run_ok("out", "7");
  const json s = json::parse(read_text(out / "summary.json"));

  ASSERT_TRUE(s.contains("indexes") && s["indexes"].is_object());
  const auto ref = reference_indexes();
  ASSERT_EQ(ref.size(), 29u);
  EXPECT_EQ(s["indexes"].size(), 29u);
  for (const auto& [key, unit] : ref) {
    ASSERT_TRUE(s["indexes"].contains(key)) << key;
    const json& e = s["indexes"][key];
    EXPECT_EQ(e.size(), 4u) << key << ": " << e.dump();
    EXPECT_TRUE(e.contains("mean") && e["mean"].is_number()) << key << ": " << e.dump();
    EXPECT_TRUE(e.contains("sd") && e["sd"].is_number()) << key << ": " << e.dump();
    EXPECT_EQ(e.value("unit", ""), unit) << key;
    EXPECT_EQ(e.value("kind", ""), kTemporal.count(key) ? "temporal" : "per_beat") << key;
  }

  EXPECT_EQ(s.at("seed"), 7);
  EXPECT_EQ(s.at("version"), afsim::kVersion);
  EXPECT_EQ(s.at("preset"), "anselmino2015-af");
  EXPECT_TRUE(s.at("parameters").is_object());
  EXPECT_EQ(s.at("parameters").at("simulation").at("beats"), 30);
  EXPECT_EQ(s.at("parameters").at("simulation").at("transient_beats"), 10);
  EXPECT_EQ(s.at("beats"), 30);
  EXPECT_EQ(s.at("transient_beats"), 10);
  EXPECT_TRUE(s.at("wall_seconds").is_number());
  EXPECT_GE(s.at("wall_seconds").get<double>(), 0.0);
  const json& solver = s.at("solver");
  for (const char* k : {"steps", "rhs_evaluations", "jacobian_evaluations", "events"}) {
    ASSERT_TRUE(solver.contains(k)) << k;
    EXPECT_TRUE(solver[k].is_number_integer()) << k;
    EXPECT_GT(solver[k].get<std::int64_t>(), 0) << k;
  }
}

TEST_F(CliOutputs, SummaryPerBeatStatisticsMatchBeatsCsv) {
  const fs::path out = run_ok("out", "7");
  const json s = json::parse(read_text(out / "summary.json"));
  const Csv csv = parse_csv(out / "beats.csv");
  ASSERT_EQ(csv.rows.size(), 30u);
  for (const auto& [key, unit] : reference_indexes()) {
    if (kTemporal.count(key)) continue;
    const auto x = column(csv, key);
    double mean = 0;
    for (double v : x) mean += v;
    mean /= static_cast<double>(x.size());
    double ss = 0;
    for (double v : x) ss += (v - mean) * (v - mean);
    const double sd = std::sqrt(ss / static_cast<double>(x.size() - 1));
    const double tol = 1e-7 * (std::abs(mean) + 1e-3);
    EXPECT_NEAR(s["indexes"][key]["mean"].get<double>(), mean, tol) << key;
    EXPECT_NEAR(s["indexes"][key]["sd"].get<double>(), sd, tol + 1e-7 * sd) << key;
  }
  const auto rr = column(csv, "RR_s");
  double total = 0;
  for (double v : rr) total += v;
  EXPECT_NEAR(s.at("collected_time_s").get<double>(), total, 1e-7);
  EXPECT_NEAR(s.at("rr_mean_s").get<double>(), total / 30.0, 1e-8);
}

TEST_F(CliOutputs, SameSeedIsReproducibleDifferentSeedIsNot) {
  const fs::path a = run_ok("a", "7"), b = run_ok("b", "7"), c = run_ok("c", "8");
  EXPECT_EQ(read_text(a / "beats.csv"), read_text(b / "beats.csv"));
  json ja = json::parse(read_text(a / "summary.json"));
  json jb = json::parse(read_text(b / "summary.json"));
  ja.erase("wall_seconds");
  jb.erase("wall_seconds");
  EXPECT_EQ(ja, jb);

  const auto rr_a = column(parse_csv(a / "beats.csv"), "RR_s");
  const auto rr_c = column(parse_csv(c / "beats.csv"), "RR_s");
  ASSERT_EQ(rr_a.size(), 30u);
  ASSERT_EQ(rr_c.size(), 30u);
  EXPECT_NE(rr_a, rr_c);
  EXPECT_EQ(json::parse(read_text(c / "summary.json")).at("seed"), 8);
}

TEST_F(CliOutputs, TraceCsvOnlyWithTraceBeats) {
  const fs::path out = run_ok("out", "7", {"--quiet", "--trace-beats", "2"});
  EXPECT_EQ(listing(out), (std::set<std::string>{"beats.csv", "summary.json", "trace.csv"}));
  const Csv trace = parse_csv(out / "trace.csv");
  ASSERT_FALSE(trace.header.empty());
  EXPECT_EQ(trace.header.front(), "t_s");
  for (const char* name : {"V_lv_ml", "P_sas_mmHg", "Q_sas_mlps", "theta_ao_rad", "P_lv_mmHg",
                           "Q_ao_mlps", "V_la_ml", "P_la_mmHg", "Q_mi_mlps"})
    EXPECT_NE(std::find(trace.header.begin(), trace.header.end(), name), trace.header.end())
        << name;
  const std::set<std::string> unique(trace.header.begin(), trace.header.end());
  EXPECT_EQ(unique.size(), trace.header.size()) << "duplicate trace column";
  std::string comments;
  for (const auto& c : trace.comments) comments += c + '\n';
  EXPECT_NE(comments.find("seed=7"), std::string::npos) << comments;

  // Samples cover the first two collected beats, at most --trace-dt (1 ms) apart.
  const auto t = column(trace, "t_s");
  ASSERT_GT(t.size(), 100u);
  for (std::size_t i = 1; i < t.size(); ++i) {
    ASSERT_GT(t[i], t[i - 1]) << "row " << i;
    ASSERT_LE(t[i] - t[i - 1], 1e-3 + 1e-9) << "row " << i;
  }
  const Csv beats = parse_csv(out / "beats.csv");
  const auto onset = column(beats, "onset_s");
  ASSERT_GE(onset.size(), 3u);
  EXPECT_NEAR(t.front(), onset[0], 1e-6);
  // The last sample of a beat is the last onset + k dt below t_end - dt/2.
  EXPECT_NEAR(t.back(), onset[2], 1.5e-3 + 1e-9);
}

// ---------------------------------------------------------------------------------------------
// afsim params

TEST_F(CliOutputs, ParamsOutputRoundTripsForEveryPreset) {
  for (const std::string preset : {"anselmino2015-af", "nsr", "korakianitis-shi-2006"}) {
    const RunResult first = run_afsim({"params", "--preset", preset}, root_);
    ASSERT_EQ(first.exit_code, 0) << preset << ": " << first.err;
    EXPECT_EQ(first.err, "") << preset;
    EXPECT_NE(first.out.find("name = \"" + preset + "\""), std::string::npos) << preset;
    const fs::path file = root_ / (preset + ".toml");
    write_text(file, first.out);
    const RunResult second = run_afsim({"params", "--config", file.string()}, root_);
    ASSERT_EQ(second.exit_code, 0) << preset << ": " << second.err;
    EXPECT_EQ(second.out, first.out) << preset;
  }
}

TEST_F(CliOutputs, PresetsCommandListsThePresets) {
  const RunResult r = run_afsim({"presets"}, root_);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "anselmino2015-af\nnsr\nkorakianitis-shi-2006\n");
}

// ---------------------------------------------------------------------------------------------
// Help

TEST_F(CliOutputs, HelpMentionsCommandsAndEveryRunOption) {
  const RunResult top = run_afsim({"--help"}, root_);
  EXPECT_EQ(top.exit_code, 0) << top.err;
  for (const char* s : {"run", "params", "presets", "Exit codes", "130"})
    EXPECT_NE(top.out.find(s), std::string::npos) << s << "\n" << top.out;

  const RunResult run = run_afsim({"run", "--help"}, root_);
  EXPECT_EQ(run.exit_code, 0) << run.err;
  for (const char* opt : {"--preset", "--config", "--set", "--rhythm", "--hr", "--beats",
                          "--transient", "--seed", "--out", "--trace-beats"})
    EXPECT_NE(run.out.find(opt), std::string::npos) << opt << "\n" << run.out;

  // Defaults are shown, and where they come from when it is the preset.
  for (const char* d : {"--out TEXT=run", "s=0.001", "default: the preset's simulation.beats"})
    EXPECT_NE(run.out.find(d), std::string::npos) << d << "\n" << run.out;
  const RunResult study = run_afsim({"study", "--help"}, root_);
  for (const char* d : {"--out TEXT=results", "[50,70,90,110,130]"})
    EXPECT_NE(study.out.find(d), std::string::npos) << d << "\n" << study.out;
  // study offers neither --rr-file nor the recorded rhythm (it sets the rate of each run).
  EXPECT_EQ(study.out.find("--rr-file"), std::string::npos) << study.out;
  EXPECT_EQ(study.out.find("recorded"), std::string::npos) << study.out;
  EXPECT_NE(run.out.find("recorded"), std::string::npos) << run.out;

  const RunResult params = run_afsim({"params", "--help"}, root_);
  EXPECT_EQ(params.exit_code, 0) << params.err;
  for (const char* opt :
       {"--preset", "--config", "--set", "--rhythm", "--hr", "--beats", "--transient", "--seed"})
    EXPECT_NE(params.out.find(opt), std::string::npos) << opt << "\n" << params.out;
}

TEST_F(CliOutputs, VersionFlag) {
  const RunResult r = run_afsim({"--version"}, root_);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find(afsim::kVersion), std::string::npos) << r.out;
}

// ---------------------------------------------------------------------------------------------
// Old outputs are replaced only on success

TEST_F(CliOutputs, ExistingOutputsReplacedOnlyOnSuccess) {
  const fs::path out = root_ / "out";
  fs::create_directories(out);
  write_text(out / "summary.json", "old summary\n");
  write_text(out / "notes.txt", "mine\n");

  const RunResult bad = run_afsim({"run", "--beats", "30", "--transient", "10", "--set",
                                   "systemic.artery.C_ml_per_mmHg=-1", "--out", out.string()},
                                  root_);
  EXPECT_EQ(bad.exit_code, 2) << bad.err;
  EXPECT_EQ(listing(out), (std::set<std::string>{"notes.txt", "summary.json"}));
  EXPECT_EQ(read_text(out / "summary.json"), "old summary\n");

  run_ok("out", "7");
  EXPECT_EQ(listing(out), (std::set<std::string>{"beats.csv", "notes.txt", "summary.json"}));
  EXPECT_EQ(json::parse(read_text(out / "summary.json")).at("seed"), 7);
  EXPECT_EQ(read_text(out / "notes.txt"), "mine\n");
}

// ---------------------------------------------------------------------------------------------
// An output directory holds one command's outputs (output/output_directory.hpp)

TEST_F(CliOutputs, SecondRunReplacesTheFirstRunsTraceAndFigures) {
  const fs::path out = run_ok("out", "7", {"--quiet", "--trace-beats", "2", "--figures"});
  ASSERT_TRUE(fs::exists(out / "trace.csv"));
  ASSERT_TRUE(fs::is_directory(out / "figures"));
  write_text(out / "notes.txt", "mine\n");
  run_ok("out", "8");
  // Only what the second run wrote, and the user's own file.
  EXPECT_EQ(listing(out), (std::set<std::string>{"beats.csv", "notes.txt", "summary.json"}));
  EXPECT_EQ(json::parse(read_text(out / "summary.json")).at("seed"), 8);
}

TEST_F(CliOutputs, StudyIntoARunDirectoryIsRefusedUnlessForced) {
  const fs::path out = run_ok("out", "7", {"--quiet", "--trace-beats", "1"});
  const std::string beats = read_text(out / "beats.csv");
  const std::vector<std::string> study = {
      "study",         "--hr", "75",           "--beats", "5",     "--transient", "2",
      "--trace-beats", "0",    "--no-figures", "--quiet", "--out", out.string()};
  const RunResult refused = run_afsim(study, root_);
  EXPECT_EQ(refused.exit_code, 2) << refused.err;
  EXPECT_NE(refused.err.find("holds the outputs of `afsim run` (beats.csv): choose another --out, "
                             "or add --force"),
            std::string::npos)
      << refused.err;
  EXPECT_EQ(std::count(refused.err.begin(), refused.err.end(), '\n'), 1) << refused.err;
  EXPECT_EQ(listing(out), (std::set<std::string>{"beats.csv", "summary.json", "trace.csv"}));
  EXPECT_EQ(read_text(out / "beats.csv"), beats);

  std::vector<std::string> forced = study;
  forced.push_back("--force");
  const RunResult r = run_afsim(forced, root_);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(listing(out), (std::set<std::string>{"fidelity.csv", "fidelity.md", "hr_75",
                                                 "summary.json", "table1.csv", "table1.md"}));
  // And back: a run into the study's directory is refused the same way.
  const RunResult back = run_afsim(
      {"run", "--beats", "5", "--transient", "2", "--quiet", "--out", out.string()}, root_);
  EXPECT_EQ(back.exit_code, 2) << back.err;
  EXPECT_NE(back.err.find("holds the outputs of `afsim study`"), std::string::npos) << back.err;
}

TEST_F(CliOutputs, StudyAtOtherRatesRemovesTheEarlierRates) {
  const fs::path out = root_ / "study";
  const auto study = [&](const std::string& hrs) {
    const RunResult r =
        run_afsim({"study", "--hr", hrs, "--beats", "4", "--transient", "1", "--trace-beats", "0",
                   "--no-figures", "--quiet", "--out", out.string()},
                  root_);
    EXPECT_EQ(r.exit_code, 0) << r.err;
  };
  study("70,90");
  EXPECT_TRUE(fs::is_directory(out / "hr_70"));
  study("90");
  EXPECT_FALSE(fs::exists(out / "hr_70"));
  EXPECT_TRUE(fs::is_directory(out / "hr_90"));
}

// A study killed between naming a file and renaming it leaves ".NAME.tmp-PID-N" (AtomicFile;
// tests/app/test_cli_kills.cpp). The next command in that directory removes the temporaries of
// writers that are gone, at the top and in the rate directories, and keeps a live writer's and
// the user's own hidden files.
TEST_F(CliOutputs, NextCommandRemovesTheTemporariesOfAKilledWriter) {
  const fs::path out = root_ / "study";
  const auto study = [&] {
    const RunResult r =
        run_afsim({"study", "--hr", "70", "--beats", "4", "--transient", "1", "--trace-beats", "0",
                   "--no-figures", "--quiet", "--out", out.string()},
                  root_);
    ASSERT_EQ(r.exit_code, 0) << r.err;
  };
  study();
  // A pid no process has: a child that has exited and been reaped.
  const pid_t dead = ::fork();
  if (dead == 0) ::_exit(0);
  ASSERT_GT(dead, 0);
  ASSERT_EQ(::waitpid(dead, nullptr, 0), dead);
  const std::string d = std::to_string(dead), live = std::to_string(::getpid());
  const std::vector<fs::path> gone = {out / (".table1.csv.tmp-" + d + "-0"),
                                      out / "hr_70" / (".beats.csv.tmp-" + d + "-3")};
  const std::vector<fs::path> kept = {out / (".fidelity.csv.tmp-" + live + "-1"),  // alive
                                      out / ".notes.tmp-draft", out / ".tmp-1-2",
                                      out / "hr_70" / ".my.tmp-12x-1"};
  for (const auto& f : gone) std::ofstream(f) << "half";
  for (const auto& f : kept) std::ofstream(f) << "mine";
  study();
  for (const auto& f : gone) EXPECT_FALSE(fs::exists(f)) << f;
  for (const auto& f : kept) EXPECT_TRUE(fs::exists(f)) << f;
}

// A method run looser than its validated tolerances is said so (solver/validated_tolerances.hpp).
TEST_F(CliOutputs, MethodOutsideItsValidatedToleranceIsAWarning) {
  run_ok("dopri5", "7", {"--quiet", "--set", "solver.method=\"dopri5\""});
  EXPECT_NE(last_.err.find("afsim: warning: solver.method = \"dopri5\" runs at rtol 0.0001, atol "
                           "0.0001, looser than its validated rtol 1e-06, atol 1e-06"),
            std::string::npos)
      << last_.err;
  run_ok("cvodes", "7", {"--quiet", "--set", "solver.method=\"cvodes\""});
  EXPECT_NE(last_.err.find("add --set solver.rtol=1e-05 --set solver.atol=3e-06"),
            std::string::npos)
      << last_.err;
  for (const std::vector<std::string>& ok :
       {std::vector<std::string>{"--quiet"},
        std::vector<std::string>{"--quiet", "--set", "solver.method=\"cvodes\"", "--set",
                                 "solver.rtol=1e-5", "--set", "solver.atol=3e-6"}}) {
    run_ok("validated", "7", ok);
    EXPECT_EQ(last_.err.find("warning: solver.method"), std::string::npos) << last_.err;
  }
}

// With ideal valves the validated tolerances are tighter (P_lves at the flow closure): the
// default Rodas4 setting warns there, and names the setting that passes.
TEST_F(CliOutputs, IdealValvesHaveTheirOwnValidatedTolerance) {
  const std::vector<std::string> ideal = {"--quiet", "--set", "valves.model=\"ideal\"", "--set",
                                          "simulation.closure=\"auto\""};
  run_ok("ideal", "7", ideal);
  EXPECT_NE(last_.err.find("afsim: warning: solver.method = \"rodas4\" runs at rtol 0.0001, atol "
                           "0.0001, looser than its validated rtol 1e-05, atol 1e-06 with ideal "
                           "valves"),
            std::string::npos)
      << last_.err;
  EXPECT_NE(last_.err.find("add --set solver.rtol=1e-05 --set solver.atol=1e-06"),
            std::string::npos)
      << last_.err;
  std::vector<std::string> tight = ideal;
  for (const char* kv : {"solver.rtol=1e-5", "solver.atol=1e-6"}) {
    tight.push_back("--set");
    tight.push_back(kv);
  }
  run_ok("ideal-validated", "7", tight);
  EXPECT_EQ(last_.err.find("warning: solver.method"), std::string::npos) << last_.err;
}

}  // namespace
