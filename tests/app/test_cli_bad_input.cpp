// Black-box tests of the afsim binary on bad input. For every class of bad input the program
// must exit with code 2, print exactly one line on stderr that names the problem (key, option
// or path), print nothing on stdout, and leave no file behind in the output directory (nor
// create it). Run failures (exit 1) and interruptions (exit 130) must leave no output either.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "support/afsim_process.hpp"
#include "support/temp_dir_fixture.hpp"

extern char** environ;

namespace {

namespace fs = std::filesystem;

using afsim::testing_support::catches_signal;
using afsim::testing_support::Process;
using afsim::testing_support::read_text;
using afsim::testing_support::run_afsim;
using afsim::testing_support::RunResult;
using afsim::testing_support::write_text;

std::string join(const std::vector<std::string>& args) {
  std::string s = "afsim";
  for (const auto& a : args) s += " '" + a + "'";
  return s;
}

/// Every entry (hidden files included) of a directory, for failure messages.
std::vector<std::string> listing(const fs::path& dir) {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec))
    names.push_back(e.path().filename().string());
  return names;
}

std::string describe(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return "[" + s + "]";
}

/// The single line of `err` (without its newline); fails the test if there is not exactly one.
std::string single_line(const std::string& err, const std::string& what) {
  EXPECT_FALSE(err.empty()) << what << ": nothing on stderr";
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1)
      << what << ": stderr is not exactly one line:\n"
      << err;
  EXPECT_TRUE(!err.empty() && err.back() == '\n') << what << ": stderr line is not terminated";
  std::string line = err.substr(0, err.find('\n'));
  EXPECT_FALSE(line.empty()) << what;
  return line;
}

class CliBadInput : public afsim::testing_support::TempDirFixture {
 protected:
  /// Writes a config file made of `base = "anselmino2015-af"` and `body`; returns its path.
  fs::path based_config(const std::string& name, const std::string& body) {
    const fs::path p = root_ / name;
    write_text(p, "base = \"anselmino2015-af\"\n" + body);
    return p;
  }

  /// Runs `args` once with a not yet existing (nested) --out path and once with an existing
  /// empty --out directory. Both times: exit 2, exactly one stderr line (the same) containing
  /// every `needle`, empty stdout, and no file left behind. Returns the stderr line.
  std::string expect_input_error(const std::vector<std::string>& args,
                                 const std::vector<std::string>& needles) {
    const fs::path parent = root_ / "results";
    const fs::path out = parent / "out";
    std::string first;
    for (const bool existing : {false, true}) {
      if (existing) fs::create_directories(out);
      std::vector<std::string> full = args;
      full.push_back("--out");
      full.push_back(out.string());
      const std::string what = join(full) + (existing ? " [existing out dir]" : "");
      const RunResult r = run_afsim(full, root_);
      EXPECT_EQ(r.exit_code, 2) << what << "\nstderr: " << r.err;
      EXPECT_EQ(r.signal, 0) << what;
      EXPECT_EQ(r.out, "") << what << ": stdout should be empty on an input error";
      const std::string line = single_line(r.err, what);
      EXPECT_EQ(line.rfind("afsim: error: ", 0), 0u) << what << ": " << line;
      for (const auto& n : needles)
        EXPECT_NE(line.find(n), std::string::npos)
            << what << ": message does not mention '" << n << "': " << line;
      if (existing) {
        EXPECT_TRUE(fs::is_directory(out)) << what;
        EXPECT_TRUE(listing(out).empty()) << what << ": left " << describe(listing(out));
        EXPECT_EQ(line, first) << what << ": message depends on the state of --out";
      } else {
        EXPECT_FALSE(fs::exists(parent)) << what << ": created " << parent;
        first = line;
        std::cout << "[ stderr   ] " << line << '\n';
      }
    }
    fs::remove_all(parent);
    return first;
  }
};

constexpr const char* kShort[] = {"--beats", "2", "--transient", "0", "--quiet"};
std::vector<std::string> short_run(std::vector<std::string> extra) {
  std::vector<std::string> a{"run"};
  a.insert(a.end(), std::begin(kShort), std::end(kShort));
  a.insert(a.end(), extra.begin(), extra.end());
  return a;
}

// ---------------------------------------------------------------------------------------------
// Messages that say what was meant (issue "What a new user trips over", items 6, 7, 9)

TEST_F(CliBadInput, UnquotedStringSaysStringsNeedQuotes) {
  expect_input_error(short_run({"--set", "rhythm.af_law=exponential_share"}),
                     {"a string value needs quotes: --set 'rhythm.af_law=\"exponential_share\"'"});
  const fs::path cfg = based_config("bare.toml", "[rhythm]\nkind = af   # AF\n");
  expect_input_error({"run", "--config", cfg.string()},
                     {cfg.string() + ":3: a string value needs quotes: kind = \"af\""});
}

TEST_F(CliBadInput, OptionValuesAreCheckedInPlainWords) {
  expect_input_error(short_run({"--seed", "-1"}),
                     {"--seed: must be a whole number from 0 to 9223372036854775807, got -1"});
  expect_input_error({"run", "--beats", "1e3"},
                     {"--beats: must be a whole number from 1 to 100000000, got '1e3'"});
  expect_input_error(short_run({"--hr", "abc"}),
                     {"--hr: must be a number from 20 to 250 bpm, got 'abc'"});
  expect_input_error(short_run({"--hr", "75", "--hr", "80"}),
                     {"--hr: given 2 times; give it once (afsim study and compare take a list: "
                      "--hr 50,70)"});
  expect_input_error({"study", "--hr", "50,x", "--no-figures"},
                     {"--hr: must be a number from 20 to 250 bpm, got 'x'"});
}

TEST_F(CliBadInput, HintsNameTheKeyThatWasMeant) {
  // A key in the wrong section: the key of that name elsewhere, not the nearest spelling.
  const fs::path cfg = based_config("misplaced.toml", "[heart.lv]\nhr_bpm = 80.0\n");
  expect_input_error({"run", "--config", cfg.string()},
                     {"unknown key 'heart.lv.hr_bpm' (did you mean 'rhythm.hr_bpm'?)"});
  expect_input_error(short_run({"--set", "valves.model=\"ideal\""}),
                     {"set simulation.closure = \"auto\""});
  const fs::path base = root_ / "base.toml";
  write_text(base, "base = \"anselmino-af\"\n");
  expect_input_error({"run", "--config", base.string()},
                     {base.string() + ":1: unknown preset 'anselmino-af' as base (did you mean "
                                      "'anselmino2015-af'?"});
}

// ---------------------------------------------------------------------------------------------
// Config-file keys and values

TEST_F(CliBadInput, UnknownConfigKeySuggestsClosestValidKey) {
  const auto cfg = based_config("typo.toml", "[heart.lv]\nE_activ_mmHg_per_ml = 2.5\n");
  expect_input_error({"run", "--config", cfg.string()},
                     {cfg.string() + ":3", "unknown key", "'heart.lv.E_activ_mmHg_per_ml'",
                      "did you mean 'heart.lv.E_active_mmHg_per_ml'"});
}

TEST_F(CliBadInput, UnknownSectionKeySuggestsClosestValidKey) {
  const auto cfg = based_config("section.toml", "[hart.lv]\nE_active_mmHg_per_ml = 2.5\n");
  expect_input_error({"run", "--config", cfg.string()},
                     {"'hart.lv.E_active_mmHg_per_ml'", "'heart.lv.E_active_mmHg_per_ml'"});
}

TEST_F(CliBadInput, UnknownKeyViaSetSuggestsClosestValidKey) {
  expect_input_error(
      {"run", "--set", "heart.lv.E_activ_mmHg_per_ml=2.5"},
      {"--set", "'heart.lv.E_activ_mmHg_per_ml'", "did you mean 'heart.lv.E_active_mmHg_per_ml'"});
}

TEST_F(CliBadInput, StringWhereNumberRequired) {
  const auto cfg = based_config("type.toml", "[systemic.artery]\nC_ml_per_mmHg = \"1.6\"\n");
  expect_input_error(
      {"run", "--config", cfg.string()},
      {cfg.string() + ":3", "systemic.artery.C_ml_per_mmHg", "must be a number", "string"});
}

TEST_F(CliBadInput, FloatWhereIntegerRequired) {
  const auto cfg = based_config("int.toml", "[simulation]\nbeats = 20.5\n");
  expect_input_error({"run", "--config", cfg.string()},
                     {cfg.string() + ":3", "simulation.beats", "integer"});
}

TEST_F(CliBadInput, NumberWhereBooleanRequired) {
  expect_input_error({"run", "--set", "activation.atria_active=1"},
                     {"activation.atria_active", "true or false"});
}

TEST_F(CliBadInput, UnknownChoiceValue) {
  expect_input_error({"run", "--set", "valves.model=\"magic\""},
                     {"valves.model", "magic", "dynamic", "ideal"});
}

TEST_F(CliBadInput, ArrayValueIsRejected) {
  expect_input_error({"run", "--set", "heart.lv.V0_ml=[1, 2]"},
                     {"heart.lv.V0_ml", "unsupported type"});
}

TEST_F(CliBadInput, NegativeCompliance) {
  const auto cfg = based_config("negc.toml", "[systemic.artery]\nC_ml_per_mmHg = -1\n");
  expect_input_error(
      {"run", "--config", cfg.string()},
      {cfg.string() + ":3", "systemic.artery.C_ml_per_mmHg", "-1", "out of range", "> 0 ml/mmHg"});
}

TEST_F(CliBadInput, ZeroCompliance) {
  expect_input_error({"run", "--set", "pulmonary.veins.C_ml_per_mmHg=0"},
                     {"pulmonary.veins.C_ml_per_mmHg", "out of range", "> 0"});
}

TEST_F(CliBadInput, ZeroResistanceWherePositiveRequired) {
  const auto cfg = based_config("zeror.toml", "[systemic.veins]\nR_mmHg_s_per_ml = 0.0\n");
  expect_input_error(
      {"run", "--config", cfg.string()},
      {cfg.string() + ":3", "systemic.veins.R_mmHg_s_per_ml", "out of range", "> 0 mmHg s/ml"});
}

TEST_F(CliBadInput, NegativeResistanceWherePositiveRequired) {
  const auto cfg = based_config("negr.toml", "[pulmonary.veins]\nR_mmHg_s_per_ml = -0.5\n");
  expect_input_error(
      {"run", "--config", cfg.string()},
      {cfg.string() + ":3", "pulmonary.veins.R_mmHg_s_per_ml", "-0.5", "out of range"});
}

TEST_F(CliBadInput, NegativeResistanceWhereNonNegativeRequired) {
  const auto cfg = based_config("negr0.toml", "[systemic.artery]\nR_mmHg_s_per_ml = -0.05\n");
  expect_input_error({"run", "--config", cfg.string()},
                     {cfg.string() + ":3", "systemic.artery.R_mmHg_s_per_ml", ">= 0"});
}

TEST_F(CliBadInput, ThetaMinEqualToThetaMax) {
  const auto cfg = based_config("theta_eq.toml",
                                "[valves.aortic]\ntheta_min_deg = 60.0\ntheta_max_deg = 60.0\n");
  expect_input_error({"run", "--config", cfg.string()},
                     {"valves.aortic", "theta_min_deg", "theta_max_deg", "60"});
}

TEST_F(CliBadInput, ThetaMinAboveThetaMax) {
  const auto cfg = based_config("theta_gt.toml",
                                "[valves.mitral]\ntheta_min_deg = 70.0\ntheta_max_deg = 50.0\n");
  expect_input_error({"run", "--config", cfg.string()},
                     {"valves.mitral", "theta_min_deg", "theta_max_deg", "70", "50"});
}

TEST_F(CliBadInput, NanValue) {
  const auto cfg = based_config("nan.toml", "[heart.lv]\nE_active_mmHg_per_ml = nan\n");
  expect_input_error({"run", "--config", cfg.string()},
                     {cfg.string() + ":3", "heart.lv.E_active_mmHg_per_ml", "nan"});
}

TEST_F(CliBadInput, InfValue) {
  const auto cfg = based_config("inf.toml", "[systemic.artery]\nC_ml_per_mmHg = inf\n");
  expect_input_error({"run", "--config", cfg.string()},
                     {cfg.string() + ":3", "systemic.artery.C_ml_per_mmHg", "inf"});
}

TEST_F(CliBadInput, NegativeInfValueViaSet) {
  expect_input_error({"run", "--set", "contractility.offset_mmHg_per_ml=-inf"},
                     {"contractility.offset_mmHg_per_ml", "-inf"});
}

TEST_F(CliBadInput, ClosureAngleNeedsDynamicValves) {
  const auto cfg = based_config("closure.toml",
                                "[valves]\nmodel = \"ideal\"\n[simulation]\nclosure = \"angle\"\n");
  expect_input_error({"run", "--config", cfg.string()},
                     {"simulation.closure", "angle", "valves.model", "dynamic", "ideal"});
}

TEST_F(CliBadInput, DifferenceQuotientJacobianIsForCvodesOnly) {
  expect_input_error({"run", "--set", "solver.jacobian=\"difference_quotient\""},
                     {"solver.jacobian", "difference_quotient", "cvodes", "rodas4", "analytic"});
  expect_input_error(
      {"run", "--set", "solver.jacobian=\"difference_quotient\"", "--set",
       "solver.method=\"dopri5\""},
      {"solver.jacobian", "difference_quotient", "cvodes", "dopri5 uses no Jacobian"});
}

TEST_F(CliBadInput, RrMinNotBelowMeanRr) {
  expect_input_error({"run", "--rhythm", "fixed", "--hr", "250", "--set", "rhythm.rr_min_s=0.3"},
                     {"rhythm.rr_min_s", "mean RR"});
}

// ---------------------------------------------------------------------------------------------
// Heart rate and beat counts

TEST_F(CliBadInput, HeartRateBelowAfRange) {
  expect_input_error({"run", "--hr", "45"}, {"rhythm.hr_bpm", "45", "49.4", "160.8", "bpm"});
}

TEST_F(CliBadInput, HeartRateAboveAfRange) {
  expect_input_error({"run", "--rhythm", "af", "--hr", "170"},
                     {"rhythm.hr_bpm", "170", "49.4", "160.8", "bpm"});
}

TEST_F(CliBadInput, HeartRateAboveAfRangeInConfig) {
  const auto cfg = based_config("hr.toml", "[rhythm]\nkind = \"af\"\nhr_bpm = 170.0\n");
  expect_input_error({"run", "--config", cfg.string()}, {"rhythm.hr_bpm", "49.4", "160.8"});
}

TEST_F(CliBadInput, HeartRateOutsideOptionRange) {
  expect_input_error({"run", "--rhythm", "fixed", "--hr", "300"}, {"--hr", "300"});
}

TEST_F(CliBadInput, ZeroBeatsOnCommandLine) {
  expect_input_error({"run", "--beats", "0"}, {"--beats", "0"});
}

TEST_F(CliBadInput, ZeroBeatsInConfig) {
  const auto cfg = based_config("beats.toml", "[simulation]\nbeats = 0\n");
  expect_input_error({"run", "--config", cfg.string()},
                     {cfg.string() + ":3", "simulation.beats", "out of range"});
}

TEST_F(CliBadInput, ZeroBeatsViaSet) {
  expect_input_error({"run", "--set", "simulation.beats=0"}, {"simulation.beats", "out of range"});
}

TEST_F(CliBadInput, NegativeTransientOnCommandLine) {
  expect_input_error({"run", "--transient", "-1"}, {"--transient"});
}

// ---------------------------------------------------------------------------------------------
// Files, presets and syntax

TEST_F(CliBadInput, MalformedTomlNamesFileAndLine) {
  const auto cfg = based_config("syntax.toml", "[heart.lv\nE_active_mmHg_per_ml = 2.5\n");
  expect_input_error({"run", "--config", cfg.string()}, {cfg.string() + ":2", "syntax error"});
}

TEST_F(CliBadInput, MalformedTomlValueNamesFileAndLine) {
  const auto cfg =
      based_config("syntax2.toml", "[heart.lv]\nV0_ml = 5.0\nE_active_mmHg_per_ml = = 2.5\n");
  expect_input_error({"run", "--config", cfg.string()}, {cfg.string() + ":4", "syntax error"});
}

TEST_F(CliBadInput, MalformedSetValue) {
  expect_input_error({"run", "--set", "heart.lv.V0_ml=abc"},
                     {"--set", "heart.lv.V0_ml=abc", "syntax error"});
}

TEST_F(CliBadInput, UnknownPresetOption) {
  expect_input_error({"run", "--preset", "nosuch"}, {"--preset", "nosuch", "anselmino2015-af"});
}

TEST_F(CliBadInput, UnknownPresetAsBase) {
  const fs::path cfg = root_ / "base.toml";
  write_text(cfg, "base = \"nosuch\"\n");
  expect_input_error(
      {"run", "--config", cfg.string()},
      {"unknown preset", "'nosuch'", "anselmino2015-af", "nsr", "korakianitis-shi-2006"});
}

TEST_F(CliBadInput, BaseThatIsNotAString) {
  const fs::path cfg = root_ / "base3.toml";
  write_text(cfg, "base = 3\n");
  expect_input_error({"run", "--config", cfg.string()}, {cfg.string() + ":1", "base"});
}

TEST_F(CliBadInput, NameThatIsNotAString) {
  const fs::path cfg = root_ / "name1.toml";
  write_text(cfg, "base = \"nsr\"\nname = 7\n");
  expect_input_error({"run", "--config", cfg.string()}, {cfg.string() + ":2", "'name'"});
}

TEST_F(CliBadInput, NameWithALineBreak) {
  // It would split the provenance comment line of every CSV output.
  const fs::path cfg = root_ / "name2.toml";
  write_text(cfg, "base = \"nsr\"\nname = \"two\\nlines\"\n");
  expect_input_error({"run", "--config", cfg.string()},
                     {cfg.string() + ":2", "'name'", "one line"});
}

TEST_F(CliBadInput, BaseViaSetIsRejected) {
  expect_input_error(short_run({"--set", "base=\"nsr\""}), {"--set 'base=\"nsr\"'", "'base'"});
}

TEST_F(CliBadInput, MissingKeyInConfigWithoutBase) {
  const fs::path cfg = root_ / "nobase.toml";
  write_text(cfg, "[heart.lv]\nE_active_mmHg_per_ml = 2.5\n");
  expect_input_error({"run", "--config", cfg.string()},
                     {"missing key", "'heart.pressure_offset_mmHg'", "base"});
}

TEST_F(CliBadInput, CompleteConfigMissingOneKey) {
  // The full dump of a preset is a complete config; drop its hr_bpm line.
  const RunResult dump = run_afsim({"params", "--preset", "anselmino2015-af"}, root_);
  ASSERT_EQ(dump.exit_code, 0) << dump.err;
  std::istringstream in(dump.out);
  std::string text, line;
  int dropped = 0;
  while (std::getline(in, line)) {
    if (line.rfind("hr_bpm = ", 0) == 0) {
      ++dropped;
      continue;
    }
    text += line + '\n';
  }
  ASSERT_EQ(dropped, 1);
  ASSERT_EQ(text.find("base ="), std::string::npos);
  const fs::path cfg = root_ / "complete-minus-hr.toml";
  write_text(cfg, text);
  expect_input_error({"run", "--config", cfg.string()}, {"missing key", "'rhythm.hr_bpm'"});
}

TEST_F(CliBadInput, NonexistentConfigFile) {
  const fs::path cfg = root_ / "no-such-dir" / "missing.toml";
  expect_input_error({"run", "--config", cfg.string()}, {"--config", cfg.string()});
}

TEST_F(CliBadInput, DirectoryAsConfigFile) {
  const fs::path cfg = root_ / "configs";
  fs::create_directories(cfg);
  expect_input_error({"run", "--config", cfg.string()}, {"--config", cfg.string(), "directory"});
}

TEST_F(CliBadInput, PresetAndConfigTogether) {
  const auto cfg = based_config("ok.toml", "");
  expect_input_error({"run", "--preset", "nsr", "--config", cfg.string()},
                     {"--preset", "--config"});
}

// ---------------------------------------------------------------------------------------------
// Command-line syntax

TEST_F(CliBadInput, SetWithoutEquals) {
  expect_input_error({"run", "--set", "rhythm.hr_bpm"}, {"--set", "'rhythm.hr_bpm'", "KEY=VALUE"});
}

TEST_F(CliBadInput, UnknownOption) { expect_input_error({"run", "--bogus"}, {"--bogus"}); }

TEST_F(CliBadInput, NonNumericHeartRate) {
  expect_input_error({"run", "--hr", "abc"}, {"--hr", "abc"});
}

TEST_F(CliBadInput, NonNumericBeats) {
  expect_input_error({"run", "--beats", "many"}, {"--beats", "many"});
}

TEST_F(CliBadInput, InvalidRhythm) {
  expect_input_error({"run", "--rhythm", "sinus"}, {"--rhythm", "sinus", "af", "nsr", "fixed"});
}

TEST_F(CliBadInput, MissingOptionValue) {
  // --out is appended after --hr, so --hr gets no number.
  expect_input_error({"run", "--beats", "2", "--hr"}, {"--hr"});
}

TEST_F(CliBadInput, SweepWithoutOut) {
  const RunResult r =
      run_afsim({"sweep", "--grid", "rhythm.hr_bpm=70:80:2", "--beats", "2"}, root_);
  EXPECT_EQ(r.exit_code, 2);
  const std::string line = single_line(r.err, "afsim sweep without --out");
  EXPECT_NE(line.find("--out"), std::string::npos) << line;
  std::cout << "[ stderr   ] " << line << '\n';
}

TEST_F(CliBadInput, UnknownSubcommandIsNamed) {
  const RunResult r = run_afsim({"simulate", "--beats", "2"}, root_);
  EXPECT_EQ(r.exit_code, 2);
  const std::string line = single_line(r.err, "afsim simulate");
  std::cout << "[ stderr   ] " << line << '\n';
  EXPECT_NE(line.find("simulate"), std::string::npos)
      << "the message should name the unknown command: " << line;
}

TEST_F(CliBadInput, ParamsCommandReportsInputErrorsTheSameWay) {
  const auto cfg = based_config("negc.toml", "[systemic.artery]\nC_ml_per_mmHg = -1\n");
  const RunResult r = run_afsim({"params", "--config", cfg.string()}, root_);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.out, "");
  const std::string line = single_line(r.err, "afsim params");
  EXPECT_NE(line.find("systemic.artery.C_ml_per_mmHg"), std::string::npos) << line;
}

// ---------------------------------------------------------------------------------------------
// Recorded RR series (--rr-file, rhythm.rr_file): "file:line: what is wrong", exit 2, no output

TEST_F(CliBadInput, RrFileValueLooksLikeMilliseconds) {
  const fs::path f = root_ / "rr-ms.txt";
  write_text(f, "# RR [ms]\n812\n790\n");
  EXPECT_EQ(expect_input_error({"run", "--rr-file", f.string()}, {f.string() + ":2"}),
            "afsim: error: " + f.string() +
                ":2: RR interval 812 s is implausible: expected 0.2 to 3 s (20 to 300 bpm); it "
                "looks like milliseconds: use --rr-unit ms (rhythm.rr_unit = \"ms\")");
}

TEST_F(CliBadInput, RrFileValueLooksLikeSeconds) {
  const fs::path f = root_ / "rr-s.txt";
  write_text(f, "0.812\n0.790\n");
  EXPECT_EQ(
      expect_input_error({"run", "--rr-file", f.string(), "--rr-unit", "ms"}, {f.string() + ":1"}),
      "afsim: error: " + f.string() +
          ":1: RR interval 0.812 ms is implausible: expected 200 to 3000 ms (20 to 300 bpm); it "
          "looks like seconds: use --rr-unit s (rhythm.rr_unit = \"s\")");
}

TEST_F(CliBadInput, RrFileIntervalOutsideThePhysiologicalRange) {
  const fs::path f = root_ / "pause.txt";
  write_text(f, "0.8\n0.9\n4.2\n");
  expect_input_error({"run", "--rr-file", f.string()},
                     {f.string() + ":3: RR interval 4.2 s is implausible: expected 0.2 to 3 s"});
}

TEST_F(CliBadInput, RrFileValueIsNotANumber) {
  const fs::path f = root_ / "word.txt";
  write_text(f, "0.8\nN\n");
  expect_input_error({"run", "--rr-file", f.string()}, {f.string() + ":2: 'N' is not a number"});
}

TEST_F(CliBadInput, RrFileValueIsNotFinite) {
  const fs::path f = root_ / "nan.txt";
  write_text(f, "0.8\nnan\n");
  expect_input_error({"run", "--rr-file", f.string()},
                     {f.string() + ":2: 'nan' is not a finite number"});
}

TEST_F(CliBadInput, RrFileLineWithThreeFields) {
  const fs::path f = root_ / "three.txt";
  write_text(f, "12.344\tN\t0.812\n");
  expect_input_error({"run", "--rr-file", f.string()},
                     {f.string() + ":1: 3 fields; expected one RR interval a line, or two"});
}

TEST_F(CliBadInput, RrFileCsvWithoutColumn) {
  const fs::path f = root_ / "rr.csv";
  write_text(f, "t_s,rr_s\n0.0,0.8\n");
  expect_input_error({"run", "--rr-file", f.string()},
                     {f.string() + ":1: 't_s,rr_s' has commas", "--rr-column NAME"});
}

TEST_F(CliBadInput, RrFileMixedLayouts) {
  const fs::path f = root_ / "mixed.txt";
  write_text(f, "0.8\n12.3 0.9\n");
  expect_input_error({"run", "--rr-file", f.string()},
                     {f.string() + ":2: 2 fields, but line 1 has 1"});
}

TEST_F(CliBadInput, RrFileAnn2rrStartTimesNotIncreasing) {
  const fs::path f = root_ / "ann2rr.txt";
  write_text(f, "12.344\t0.812\n11.000\t0.790\n");
  expect_input_error(
      {"run", "--rr-file", f.string()},
      {f.string() + ":2: start time 11.000 is not after the previous line's 12.344"});
}

TEST_F(CliBadInput, RrFileWithoutIntervals) {
  const fs::path f = root_ / "empty.txt";
  write_text(f, "# nothing recorded\n\n");
  expect_input_error({"run", "--rr-file", f.string()}, {f.string() + ": no RR intervals"});
}

TEST_F(CliBadInput, RrFileCsvColumnMissing) {
  const fs::path f = root_ / "holter.csv";
  write_text(f, "time_s,RR_ms\n0.0,812\n");
  expect_input_error(
      {"run", "--rr-file", f.string(), "--rr-column", "rr"},
      {f.string() + ":1: no column 'rr' in the CSV header (columns: time_s, RR_ms)"});
}

TEST_F(CliBadInput, RrFileCsvRowWithTooFewFields) {
  const fs::path f = root_ / "short.csv";
  write_text(f, "time_s,RR_ms\n0.0,812\n0.812\n");
  expect_input_error({"run", "--rr-file", f.string(), "--rr-column", "RR_ms", "--rr-unit", "ms"},
                     {f.string() + ":3: 1 field, but the CSV header (line 1) has 2"});
}

TEST_F(CliBadInput, RrFileCsvEmptyValue) {
  const fs::path f = root_ / "gap.csv";
  write_text(f, "time_s,RR_ms\n0.0,812\n0.812,\n");
  expect_input_error({"run", "--rr-file", f.string(), "--rr-column", "RR_ms", "--rr-unit", "ms"},
                     {f.string() + ":3: column 'RR_ms' is empty"});
}

TEST_F(CliBadInput, RrFileDoesNotExist) {
  const fs::path f = root_ / "no-such.txt";
  expect_input_error({"run", "--rr-file", f.string()}, {"--rr-file", "File does not exist"});
}

TEST_F(CliBadInput, RrFileWithBeats) {
  const fs::path f = root_ / "rr.txt";
  write_text(f, "0.8\n");
  expect_input_error({"run", "--rr-file", f.string(), "--beats", "10"},
                     {"--beats excludes --rr-file"});
}

TEST_F(CliBadInput, RrFileWithHeartRate) {
  const fs::path f = root_ / "rr.txt";
  write_text(f, "0.8\n");
  expect_input_error({"run", "--rr-file", f.string(), "--hr", "90"}, {"--hr excludes --rr-file"});
}

TEST_F(CliBadInput, RrFileWithRhythm) {
  const fs::path f = root_ / "rr.txt";
  write_text(f, "0.8\n");
  expect_input_error({"run", "--rr-file", f.string(), "--rhythm", "af"},
                     {"--rhythm excludes --rr-file"});
}

TEST_F(CliBadInput, RrColumnWithoutRrFile) {
  expect_input_error({"run", "--rr-column", "RR"}, {"--rr-column requires --rr-file"});
}

TEST_F(CliBadInput, RrUnitNotSOrMs) {
  const fs::path f = root_ / "rr.txt";
  write_text(f, "0.8\n");
  expect_input_error({"run", "--rr-file", f.string(), "--rr-unit", "min"},
                     {"--rr-unit", "min not in {s,ms}"});
}

TEST_F(CliBadInput, RecordedRhythmWithoutRrFile) {
  expect_input_error({"run", "--rhythm", "recorded"},
                     {"rhythm.kind = \"recorded\" needs rhythm.rr_file"});
}

TEST_F(CliBadInput, RrFileInConfigWithAnotherRhythm) {
  write_text(root_ / "rr.txt", "0.8\n");
  const auto cfg = based_config("rr-af.toml", "[rhythm]\nrr_file = \"rr.txt\"\n");
  expect_input_error({"run", "--config", cfg.string()},
                     {cfg.string() + ": rhythm.rr_file = \"" + (root_ / "rr.txt").string() +
                      "\" is set, but rhythm.kind = \"af\""});
}

TEST_F(CliBadInput, RrFileInConfigIsMissing) {
  const auto cfg =
      based_config("rr-missing.toml", "[rhythm]\nkind = \"recorded\"\nrr_file = \"data/rr.txt\"\n");
  expect_input_error({"run", "--config", cfg.string()}, {(root_ / "data" / "rr.txt").string() +
                                                         ": cannot read RR file (no such file)"});
}

TEST_F(CliBadInput, RecordedRhythmWithOtherBeatsInConfig) {
  write_text(root_ / "rr.txt", "0.8\n0.9\n");
  const auto cfg = based_config(
      "rr-beats.toml",
      "[rhythm]\nkind = \"recorded\"\nrr_file = \"rr.txt\"\n[simulation]\nbeats = 5\n");
  expect_input_error({"run", "--config", cfg.string()},
                     {cfg.string() +
                      ":6: simulation.beats = 5, but a recorded rhythm collects "
                      "every interval of " +
                      (root_ / "rr.txt").string() + ": 2"});
}

TEST_F(CliBadInput, RrFileMeanHeartRateAboveTheRange) {
  const fs::path f = root_ / "fast.txt";
  write_text(f, "0.21\n0.22\n");
  expect_input_error({"run", "--rr-file", f.string()},
                     {f.string() + ": the mean RR 0.215 s is a heart rate of 279.1 bpm, outside "
                                   "the range of rhythm.hr_bpm: [20, 250] bpm"});
}

TEST_F(CliBadInput, StudyWithRrFile) {
  const fs::path f = root_ / "rr.txt";
  write_text(f, "0.8\n0.9\n");
  // Not offered by `study --help` (nor --rhythm recorded), but named if given.
  expect_input_error({"study", "--rr-file", f.string(), "--quiet", "--no-figures"},
                     {"--rr-file: the rate study sets the heart rate of each run, but a recorded "
                      "RR series has its own: play it back with afsim run --rr-file, or beside "
                      "sinus rhythm with afsim compare --rr-file"});
}

// ---------------------------------------------------------------------------------------------
// Unwritable output locations

TEST_F(CliBadInput, OutputPathBelowARegularFile) {
  const fs::path file = root_ / "file.txt";
  write_text(file, "keep me\n");
  const fs::path out = file / "out";
  const RunResult r = run_afsim(short_run({"--out", out.string()}), root_);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(r.out, "");
  const std::string line = single_line(r.err, "--out below a regular file");
  EXPECT_NE(line.find(out.string()), std::string::npos) << line;
  std::cout << "[ stderr   ] " << line << '\n';
  EXPECT_TRUE(fs::is_regular_file(file));
  EXPECT_EQ(read_text(file), "keep me\n");
  EXPECT_EQ(describe(listing(root_)), "[file.txt]");
}

TEST_F(CliBadInput, OutputPathIsARegularFile) {
  const fs::path file = root_ / "results.txt";
  write_text(file, "keep me\n");
  const RunResult r = run_afsim(short_run({"--out", file.string()}), root_);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(r.out, "");
  const std::string line = single_line(r.err, "--out is a regular file");
  EXPECT_NE(line.find(file.string()), std::string::npos) << line;
  EXPECT_NE(line.find("not a directory"), std::string::npos) << line;
  std::cout << "[ stderr   ] " << line << '\n';
  EXPECT_TRUE(fs::is_regular_file(file));
  EXPECT_EQ(read_text(file), "keep me\n");
  EXPECT_EQ(describe(listing(root_)), "[results.txt]");
}

// ---------------------------------------------------------------------------------------------
// Failures after the output directory was prepared: no output, no directories left behind.

const std::vector<std::string> kSolverFailure = {"--set", "solver.max_steps_per_beat=100",
                                                 "--set", "solver.rtol=1e-9",
                                                 "--set", "solver.atol=1e-9"};

TEST_F(CliBadInput, SimulationFailureLeavesNoOutput) {
  const fs::path out = root_ / "out";
  auto args = short_run(kSolverFailure);
  args.insert(args.end(), {"--out", out.string()});
  const RunResult r = run_afsim(args, root_);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  const std::string line = single_line(r.err, "solver failure");
  EXPECT_NE(line.find("simulation failed"), std::string::npos) << line;
  EXPECT_FALSE(fs::exists(out)) << "left " << describe(listing(out));
}

// A heart that does not beat (a 100x slip of the LV's passive elastance: the ventricle never
// ejects, so no beat has an end-systole) is a failed run, not a table of NaN.
TEST_F(CliBadInput, HeartThatDoesNotBeatIsARunFailure) {
  const fs::path out = root_ / "out";
  const RunResult r = run_afsim({"run", "--set", "heart.lv.E_passive_mmHg_per_ml=14", "--beats",
                                 "20", "--transient", "5", "--out", out.string()},
                                root_);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  const std::string line = single_line(r.err, "no complete beat");
  EXPECT_NE(line.find("simulation failed: no collected beat is complete: of 20 beats, 20 had no "
                      "aortic valve closure (end-systole)"),
            std::string::npos)
      << line;
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_FALSE(fs::exists(out)) << "left " << describe(listing(out));
}

// Without gnuplot, a command that draws figures stops before simulating (exit 2, the way out in
// its one line) instead of simulating everything and failing with exit 1 and no tables.
TEST_F(CliBadInput, MissingGnuplotIsRefusedBeforeSimulating) {
  const char* old_path = std::getenv("PATH");
  const std::string saved = old_path ? old_path : "";
  ::setenv("PATH", (root_ / "no-such-bin").c_str(), 1);
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"study", "--hr", "75", "--beats", "3", "--transient", "1"}, "add --no-figures"},
      {{"compare", "--hr", "75", "--beats", "3", "--transient", "1"}, "add --no-figures"},
      {{"run", "--beats", "3", "--transient", "1", "--figures"}, "leave out --figures"}};
  for (const auto& [args, way_out] : cases) {
    const fs::path out = root_ / ("out-" + args[0]);
    std::vector<std::string> a = args;
    a.insert(a.end(), {"--out", out.string()});
    const RunResult r = run_afsim(a, root_);
    EXPECT_EQ(r.exit_code, 2) << join(a) << ": " << r.err;
    const std::string line = single_line(r.err, join(a));
    EXPECT_NE(line.find("gnuplot not found: install gnuplot-nox (scripts/install-deps.sh), or " +
                        way_out),
              std::string::npos)
        << line;
    EXPECT_FALSE(fs::exists(out)) << join(a);
  }
  ::setenv("PATH", saved.c_str(), 1);
}

TEST_F(CliBadInput, StepLimitHoldsPerBeatInAStudyWithTraces) {
  // The study samples traces every millisecond, i.e. one CVode call per sample: the limit must
  // still count the steps of the whole beat (it used to apply to each call and never trip).
  const fs::path out = root_ / "study";
  std::vector<std::string> args = {"study",       "--hr", "50,70",   "--beats",      "2",
                                   "--transient", "0",    "--quiet", "--no-figures", "--out",
                                   out.string()};
  args.insert(args.end(), kSolverFailure.begin(), kSolverFailure.end());
  const RunResult r = run_afsim(args, root_);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  const std::string line = single_line(r.err, "step limit in a study");
  EXPECT_NE(line.find("heart rate 50 bpm"), std::string::npos) << line;
  EXPECT_NE(line.find("solver.max_steps_per_beat = 100"), std::string::npos) << line;
  // The count is the beat's, not that of the last of its calls (which shared the budget).
  EXPECT_NE(line.find(": 100 steps since the beat's onset at t = 0 s"), std::string::npos) << line;
  EXPECT_FALSE(fs::exists(out)) << "left " << describe(listing(out));
}

TEST_F(CliBadInput, SimulationFailureKeepsExistingFiles) {
  const fs::path out = root_ / "out";
  fs::create_directories(out);
  write_text(out / "summary.json", "old\n");
  auto args = short_run(kSolverFailure);
  args.insert(args.end(), {"--out", out.string()});
  const RunResult r = run_afsim(args, root_);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_EQ(describe(listing(out)), "[summary.json]");
  EXPECT_EQ(read_text(out / "summary.json"), "old\n");
}

TEST_F(CliBadInput, SimulationFailureRemovesCreatedParentDirectories) {
  const fs::path top = root_ / "a";
  const fs::path out = top / "b" / "out";
  auto args = short_run(kSolverFailure);
  args.insert(args.end(), {"--out", out.string()});
  const RunResult r = run_afsim(args, root_);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_FALSE(fs::exists(out));
  EXPECT_FALSE(fs::exists(top)) << "the run created " << top << " and did not remove it";
}

/// Starts a long command writing into `out`, waits until it is simulating, sends `sig`;
/// returns the result. `seconds_to_exit` receives the time from the signal to the exit.

RunResult interrupt_long_command(std::vector<std::string> args, const fs::path& out,
                                 const fs::path& root, int sig, double* seconds_to_exit = nullptr) {
  args.insert(args.end(), {"--out", out.string()});
  Process p(args, root);
  // The output directory appears after the signal handlers are installed and the parameters
  // are valid, but it may exist already (a rerun into an old directory): wait for the handler
  // itself too, then give the run a moment to enter the beat loop. (A fixed delay alone let a
  // slow start under ASan be killed by the signal before the handler was in place.)
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while ((!fs::exists(out) || !catches_signal(p.pid(), sig)) &&
         std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const auto t0 = std::chrono::steady_clock::now();
  if (p.pid() > 0) ::kill(p.pid(), sig);
  RunResult r = p.wait();
  if (seconds_to_exit)
    *seconds_to_exit = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

RunResult interrupt_long_run(const fs::path& out, const fs::path& root, int sig) {
  return interrupt_long_command({"run", "--beats", "1000000", "--transient", "0", "--quiet"}, out,
                                root, sig);
}

/// Whether `pid` has its beats.csv temporary open in `dir` (has_file_open_in): the run is past
/// its output-directory lock and simulating.
bool writing_beats(pid_t pid, const fs::path& dir) {
  return afsim::testing_support::has_file_open_in(pid, dir);
}

// One writer per output directory (output/output_directory.hpp, OutputDirectoryLock): a second
// command into a directory being written exits 2 naming the writer and changes nothing; a
// writer killed with SIGKILL leaves no stale lock.
TEST_F(CliBadInput, SecondWriterOfAnOutputDirectoryIsRefused) {
  const fs::path out = root_ / "out";
  fs::create_directories(out);
  write_text(out / "notes.txt", "mine\n");
  {
    Process first(
        {"run", "--beats", "1000000", "--transient", "0", "--quiet", "--out", out.string()}, root_);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (!writing_beats(first.pid(), out) && std::chrono::steady_clock::now() < deadline)
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    ASSERT_TRUE(writing_beats(first.pid(), out)) << "the first run did not start writing";
    const auto before = listing(out);
    for (const std::vector<std::string>& second :
         {std::vector<std::string>{"run", "--beats", "2", "--transient", "0", "--quiet"},
          std::vector<std::string>{"study", "--hr", "75", "--beats", "2", "--transient", "0",
                                   "--quiet", "--no-figures", "--force"}}) {
      std::vector<std::string> args = second;
      args.insert(args.end(), {"--out", out.string()});
      const RunResult r = run_afsim(args, root_);
      EXPECT_EQ(r.exit_code, 2) << join(args) << ": " << r.err;
      const std::string line = single_line(r.err, join(args));
      EXPECT_NE(line.find(out.string() + " is being written by another afsim (pid " +
                          std::to_string(first.pid()) + ")"),
                std::string::npos)
          << line;
      EXPECT_EQ(listing(out), before) << join(args);
    }
    ::kill(first.pid(), SIGKILL);
    first.wait();
  }
  // The kernel released the killed writer's lock: the next run writes.
  const RunResult after = run_afsim(
      {"run", "--beats", "2", "--transient", "0", "--quiet", "--out", out.string()}, root_);
  EXPECT_EQ(after.exit_code, 0) << after.err;
  EXPECT_TRUE(fs::exists(out / "beats.csv"));
  EXPECT_EQ(read_text(out / "notes.txt"), "mine\n");
}

TEST_F(CliBadInput, InterruptLeavesNoOutputAndExits130) {
  const fs::path out = root_ / "out";
  fs::create_directories(out);
  write_text(out / "summary.json", "old\n");
  for (const int sig : {SIGINT, SIGTERM}) {
    const RunResult r = interrupt_long_run(out, root_, sig);
    EXPECT_EQ(r.signal, 0) << "killed by signal " << r.signal;
    EXPECT_EQ(r.exit_code, 130) << r.err;
    const std::string line = single_line(r.err, "interrupted run");
    EXPECT_NE(line.find("interrupted"), std::string::npos) << line;
    EXPECT_EQ(describe(listing(out)), "[summary.json]");
    EXPECT_EQ(read_text(out / "summary.json"), "old\n");
  }
}

TEST_F(CliBadInput, InterruptRemovesCreatedOutputDirectories) {
  const fs::path top = root_ / "a";
  const fs::path out = top / "out";
  const RunResult r = interrupt_long_run(out, root_, SIGINT);
  EXPECT_EQ(r.exit_code, 130) << r.err;
  EXPECT_FALSE(fs::exists(out)) << "left " << describe(listing(out));
  EXPECT_FALSE(fs::exists(top)) << "the run created " << top << " and did not remove it";
}

TEST_F(CliBadInput, InterruptedStudyStopsWithinASecondAndLeavesNothing) {
  // Two heart rates on two threads, both in their beat loops when the signal arrives.
  const fs::path top = root_ / "a";
  const fs::path out = top / "study";
  double seconds = 0;
  const RunResult r =
      interrupt_long_command({"study", "--beats", "1000000", "--transient", "0", "--hr", "50,130",
                              "--threads", "2", "--quiet", "--no-figures"},
                             out, root_, SIGINT, &seconds);
  EXPECT_EQ(r.signal, 0) << "killed by signal " << r.signal;
  EXPECT_EQ(r.exit_code, 130) << r.err;
  const std::string line = single_line(r.err, "interrupted study");
  EXPECT_NE(line.find("interrupted"), std::string::npos) << line;
  EXPECT_LT(seconds, 1.0);  // issue 5: an interrupted run stops within a second
  EXPECT_FALSE(fs::exists(out)) << "left " << describe(listing(out));
  EXPECT_FALSE(fs::exists(top)) << "the study created " << top << " and did not remove it";
}

// afsim compare refuses bad input before it creates anything, like run and study.
TEST_F(CliBadInput, CompareRefusesAHeartRateOutsideTheAfLawNamingTheRhythm) {
  expect_input_error({"compare", "--hr", "60,40", "--quiet"},
                     {"AF --hr 40", "49.4", "rhythm.af_law = \"exponential_share\""});
}

TEST_F(CliBadInput, CompareRefusesAnUnknownKey) {
  expect_input_error({"compare", "--set", "heart.lv.E_activ_mmHg_per_ml=2", "--quiet"},
                     {"heart.lv.E_activ_mmHg_per_ml", "E_active_mmHg_per_ml"});
}

TEST_F(CliBadInput, CompareSetsTheRhythmsItself) {
  expect_input_error({"compare", "--rhythm", "nsr"}, {"--rhythm"});
  expect_input_error({"compare", "--hr", "0"}, {"--hr"});
  expect_input_error({"compare", "--hr", "60,90", "--trace-hr", "75"},
                     {"--trace-hr 75", "is not one of the heart rates of --hr"});
  expect_input_error({"compare", "--trace-beats", "0"}, {"--trace-beats 0", "--no-figures"});
}

// afsim sweep and afsim sensitivity check the whole design, and name what the user typed, before
// anything runs (issue 24, item 8: a generated design is no file the user wrote).
TEST_F(CliBadInput, SweepDesignFileUnknownKeyNamesFileLineColumn) {
  write_text(root_ / "d.csv", "hr,heart.lv.E_activ_mmHg_per_ml\n70,2\n");
  expect_input_error({"sweep", "--design", (root_ / "d.csv").string(), "--quiet"},
                     {(root_ / "d.csv").string() + ":1:2: unknown key",
                      "did you mean 'heart.lv.E_active_mmHg_per_ml'"});
}

TEST_F(CliBadInput, SweepGridUnknownKeyNamesTheOption) {
  const auto line =
      expect_input_error({"sweep", "--grid", "heart.lv.E_activ_mmHg_per_ml=2:3:3", "--quiet"},
                         {"--grid 'heart.lv.E_activ_mmHg_per_ml=2:3:3': unknown key",
                          "did you mean 'heart.lv.E_active_mmHg_per_ml'"});
  EXPECT_EQ(line.find("design.csv"), std::string::npos) << line;
}

TEST_F(CliBadInput, SweepGridValueOutOfRangeNamesTheOptionAndCase) {
  expect_input_error(
      {"sweep", "--grid", "hr=70:80:2", "--grid", "heart.lv.E_active_mmHg_per_ml=-1:1:3",
       "--quiet"},
      {"--grid 'heart.lv.E_active_mmHg_per_ml=-1:1:3': case 1 (-1.0): key", "out of range"});
}

TEST_F(CliBadInput, SweepLhsRangeUnknownKeyNamesTheOption) {
  expect_input_error({"sweep", "--lhs", "3", "--range", "heart.lv.V0_mll=1:2", "--quiet"},
                     {"--range 'heart.lv.V0_mll=1:2': unknown key", "'heart.lv.V0_ml'"});
}

TEST_F(CliBadInput, SweepThreadsAboveTheCap) {
  expect_input_error({"sweep", "--grid", "hr=70:80:2", "--threads", "300", "--quiet"},
                     {"--threads", "1 to 256"});
}

// Whatever an option's value holds, the message is one line: a control character of the value
// it quotes is written as \xHH (the CLI11 message of --preset, and every message afsim prints).
TEST_F(CliBadInput, PresetWithALineBreakIsOneLine) {
  expect_input_error(short_run({"--preset", "a\nb"}), {"--preset: a\\x0Ab not in {"});
  const fs::path cfg = root_ / "base.toml";
  write_text(cfg, "base = \"a\\nb\"\n");
  expect_input_error({"run", "--config", cfg.string()},
                     {cfg.string() + ":1: unknown preset 'a\\x0Ab' as base (did you mean"});
}

// The design file of `afsim sweep --design` (issue 22, item 5: the classes of
// fuzz/corpus/sweep_design/bad-*): FILE:LINE[:COLUMN] and what is wrong, before any case runs.
TEST_F(CliBadInput, SweepDesignEmptyFileHasNoHeader) {
  write_text(root_ / "d.csv", "# only a comment\n");
  expect_input_error({"sweep", "--design", (root_ / "d.csv").string(), "--quiet"},
                     {(root_ / "d.csv").string() + ":1: no header line (a design is CSV: KEY,"});
}

TEST_F(CliBadInput, SweepDesignHeaderWithoutCases) {
  write_text(root_ / "d.csv", "hr,seed\n");
  expect_input_error({"sweep", "--design", (root_ / "d.csv").string(), "--quiet"},
                     {(root_ / "d.csv").string() + ":2: no cases (one line per case)"});
}

TEST_F(CliBadInput, SweepDesignRowWithTooFewCells) {
  write_text(root_ / "d.csv", "hr,seed\n70,1\n80\n");
  expect_input_error({"sweep", "--design", (root_ / "d.csv").string(), "--quiet"},
                     {(root_ / "d.csv").string() + ":3:2: 1 cell, but the header has 2"});
}

TEST_F(CliBadInput, SweepDesignEmptyCell) {
  write_text(root_ / "d.csv", "hr,seed\n70,\n");
  expect_input_error({"sweep", "--design", (root_ / "d.csv").string(), "--quiet"},
                     {(root_ / "d.csv").string() + ":2:2: empty value for 'seed'"});
}

TEST_F(CliBadInput, SweepDesignEmptyColumnName) {
  write_text(root_ / "d.csv", ",seed\n70,1\n");
  expect_input_error({"sweep", "--design", (root_ / "d.csv").string(), "--quiet"},
                     {(root_ / "d.csv").string() + ":1:1: empty column name"});
}

TEST_F(CliBadInput, SweepDesignKeySetTwice) {
  write_text(root_ / "d.csv", "hr,rhythm.hr_bpm\n70,80\n");
  expect_input_error({"sweep", "--design", (root_ / "d.csv").string(), "--quiet"},
                     {(root_ / "d.csv").string() +
                      ":1:2: column 'rhythm.hr_bpm' sets rhythm.hr_bpm again (column 1: 'hr')"});
}

TEST_F(CliBadInput, SweepDesignCellOfTheWrongType) {
  write_text(root_ / "d.csv", "hr,beats\n70,2.5\n");
  expect_input_error({"sweep", "--design", (root_ / "d.csv").string(), "--quiet"},
                     {(root_ / "d.csv").string() +
                      ":2:2: key 'simulation.beats' must be an integer, got a float"});
}

TEST_F(CliBadInput, SweepDesignCellWithAnUnterminatedString) {
  write_text(root_ / "d.csv", "hr,rhythm.af_law\n70,\"scarsoglio2014\n");
  expect_input_error({"sweep", "--design", (root_ / "d.csv").string(), "--quiet"},
                     {(root_ / "d.csv").string() + ":2:2: TOML syntax error: "});
}

TEST_F(CliBadInput, SweepDesignUnknownPresetInACell) {
  write_text(root_ / "d.csv", "preset,hr\nnone,70\n");
  expect_input_error({"sweep", "--design", (root_ / "d.csv").string(), "--quiet"},
                     {(root_ / "d.csv").string() + ":2:1: unknown preset 'none' (available: "});
}

TEST_F(CliBadInput, SweepDesignRelationOfARowNamesItsLine) {
  write_text(root_ / "d.csv",
             "valves.mitral.theta_min_deg,valves.mitral.theta_max_deg\n5,75\n80,10\n");
  expect_input_error({"sweep", "--design", (root_ / "d.csv").string(), "--quiet"},
                     {(root_ / "d.csv").string() + ":3: valves.mitral: theta_min_deg",
                      "must be below theta_max_deg"});
}

TEST_F(CliBadInput, SweepDesignControlCharacterIsWrittenAsHex) {
  write_text(root_ / "d.csv", std::string("hr,rhythm\n70,\"a\0b\"\n", 19));
  expect_input_error({"sweep", "--design", (root_ / "d.csv").string(), "--quiet"},
                     {(root_ / "d.csv").string() + ":2:2: key 'rhythm.kind' = \"a\\x00b\" is not "
                                                   "one of af, nsr, fixed, recorded"});
}

// The calibration file of `afsim calibrate FILE` (issue 22, item 5: the classes of
// fuzz/corpus/calibration_file/bad-*): FILE[:LINE] and what is wrong, before anything runs.
const std::string kCalibrationParameter =
    "[[parameter]]\nkey = \"heart.lv.E_active_mmHg_per_ml\"\nlower = 1.5\nupper = 3.5\n";
const std::string kCalibrationTarget = "[[target]]\nindex = \"SV\"\nvalue = 58.0\nsd = 3.0\n";

TEST_F(CliBadInput, CalibrationFileWithoutBase) {
  write_text(root_ / "cal.toml", kCalibrationParameter + kCalibrationTarget);
  expect_input_error(
      {"calibrate", (root_ / "cal.toml").string()},
      {(root_ / "cal.toml").string() + ": missing 'base' (a preset name or a file)"});
}

TEST_F(CliBadInput, CalibrationFileBaseFileNotFound) {
  write_text(root_ / "cal.toml",
             "base = \"missing.toml\"\n" + kCalibrationParameter + kCalibrationTarget);
  expect_input_error({"calibrate", (root_ / "cal.toml").string()},
                     {(root_ / "cal.toml").string() + ":1: base config file '" +
                      (root_ / "missing.toml").string() + "' not found"});
}

TEST_F(CliBadInput, CalibrationFileTomlSyntaxError) {
  write_text(root_ / "cal.toml", "base = \"anselmino2015-af\"\n[[parameter]\nkey = \"x\n");
  expect_input_error({"calibrate", (root_ / "cal.toml").string()},
                     {(root_ / "cal.toml").string() + ":2: TOML syntax error: "});
}

TEST_F(CliBadInput, CalibrationFileUnknownKeySaysWhatWasMeant) {
  write_text(root_ / "cal.toml", "base = \"anselmino2015-af\"\nbeat = 3\n" + kCalibrationParameter +
                                     kCalibrationTarget);
  expect_input_error({"calibrate", (root_ / "cal.toml").string()},
                     {(root_ / "cal.toml").string() +
                      ":2: unknown key 'beat' in the file (did you mean 'beats'?)"});
}

TEST_F(CliBadInput, CalibrationFileValueOfTheWrongType) {
  write_text(root_ / "cal.toml", "base = \"anselmino2015-af\"\nbeats = 6.5\n" +
                                     kCalibrationParameter + kCalibrationTarget);
  expect_input_error(
      {"calibrate", (root_ / "cal.toml").string()},
      {(root_ / "cal.toml").string() + ":2: 'beats' must be an integer, got a float"});
}

TEST_F(CliBadInput, CalibrationFileKeyFittedTwice) {
  write_text(root_ / "cal.toml", "base = \"anselmino2015-af\"\n" + kCalibrationParameter +
                                     kCalibrationParameter + kCalibrationTarget +
                                     kCalibrationTarget);
  expect_input_error({"calibrate", (root_ / "cal.toml").string()},
                     {(root_ / "cal.toml").string() + ":6: key 'heart.lv.E_active_mmHg_per_ml' is "
                                                      "fitted twice"});
}

TEST_F(CliBadInput, CalibrationFileWithoutTargets) {
  write_text(root_ / "cal.toml", "base = \"anselmino2015-af\"\n" + kCalibrationParameter);
  expect_input_error(
      {"calibrate", (root_ / "cal.toml").string()},
      {(root_ / "cal.toml").string() + ": no [[target]]: give at least one measured index"});
}

TEST_F(CliBadInput, CalibrationFileControlCharacterIsWrittenAsHex) {
  write_text(root_ / "cal.toml", "base = \"anselmino2015-af\"\n\"beats\\u0001\" = 3\n" +
                                     kCalibrationParameter + kCalibrationTarget);
  expect_input_error({"calibrate", (root_ / "cal.toml").string()},
                     {(root_ / "cal.toml").string() + ":2: unknown key 'beats\\x01' in the file"});
}

TEST_F(CliBadInput, SensitivityRangeUnknownKeyNamesTheOption) {
  expect_input_error({"sensitivity", "--range", "heart.lv.E_activ_mmHg_per_ml=2:3", "--range",
                      "hr=60:70", "--n", "2", "--quiet"},
                     {"--range 'heart.lv.E_activ_mmHg_per_ml=2:3': unknown key",
                      "did you mean 'heart.lv.E_active_mmHg_per_ml'"});
}

TEST_F(CliBadInput, SensitivityUnknownFigureIndex) {
  expect_input_error({"sensitivity", "--range", "heart.lv.E_active_mmHg_per_ml=2:3", "--range",
                      "hr=60:70", "--n", "2", "--figure", "SV,S_V", "--quiet"},
                     {"--figure: no index 'S_V'", "SW_PVA"});
}

TEST_F(CliBadInput, InterruptedCompareLeavesNothing) {
  const fs::path top = root_ / "a";
  const fs::path out = top / "cmp";
  double seconds = 0;
  const RunResult r = interrupt_long_command({"compare", "--beats", "1000000", "--transient", "0",
                                              "--hr", "70", "--threads", "2", "--quiet"},
                                             out, root_, SIGINT, &seconds);
  EXPECT_EQ(r.exit_code, 130) << r.err;
  EXPECT_LT(seconds, 1.0);
  EXPECT_FALSE(fs::exists(top)) << "left " << describe(listing(top));
}

}  // namespace
