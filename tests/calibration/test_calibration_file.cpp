// The calibration file (src/afsim/calibration/calibration_file.hpp): what it reads, and every bad
// input of issue 18 as one line naming the file and the line.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "afsim/calibration/calibration_file.hpp"
#include "support/temp_dir_fixture.hpp"

namespace afsim {
namespace {

// Line 1: base, 2: beats, 3: seed, 4: hr_bpm, 6-10: the parameter, 12-16: the target.
const std::string kHeader = R"(base = "anselmino2015-af"
beats = 60
seed = 7
hr_bpm = [75]
)";
const std::string kParameter = R"(
[[parameter]]
key = "heart.lv.E_active_mmHg_per_ml"
lower = 1.5
upper = 3.5
scale = "linear"
)";
const std::string kTarget = R"(
[[target]]
index = "SV"
statistic = "mean"
value = 58.0
sd = 3.0
)";

/// The message of the CalibrationError that loading `text` raises ("" if none).
std::string error_of(const std::string& text) {
  try {
    load_calibration_text(text, "cal.toml");
  } catch (const CalibrationError& e) {
    return e.what();
  }
  return "";
}

void expect_error(const std::string& text, const std::string& line_prefix,
                  const std::string& fragment) {
  const std::string message = error_of(text);
  SCOPED_TRACE(text);
  EXPECT_EQ(message.rfind(line_prefix, 0), 0u) << message;
  EXPECT_NE(message.find(fragment), std::string::npos) << message;
  EXPECT_EQ(message.find('\n'), std::string::npos) << message;
}

TEST(CalibrationFile, ReadsTheIssuesExample) {
  const auto f = load_calibration_text(kHeader + kParameter + kTarget, "cal.toml");
  ASSERT_EQ(f.parameters.size(), 1u);
  EXPECT_EQ(f.parameters[0].key, "heart.lv.E_active_mmHg_per_ml");
  EXPECT_DOUBLE_EQ(f.parameters[0].lower, 1.5);
  EXPECT_DOUBLE_EQ(f.parameters[0].upper, 3.5);
  EXPECT_EQ(f.parameters[0].scale, ParameterScale::linear);
  EXPECT_DOUBLE_EQ(f.parameters[0].start, 2.42);  // the preset's value
  EXPECT_EQ(f.parameters[0].origin, "cal.toml:6");
  ASSERT_EQ(f.targets.size(), 1u);
  EXPECT_EQ(f.targets[0].index, Index::SV);
  EXPECT_EQ(f.targets[0].statistic, TargetStatistic::mean);
  EXPECT_DOUBLE_EQ(f.targets[0].value, 58.0);
  EXPECT_DOUBLE_EQ(f.targets[0].sd, 3.0);
  EXPECT_EQ(f.targets[0].rate, 0u);
  EXPECT_EQ(f.targets[0].origin, "cal.toml:12");
  ASSERT_EQ(f.hr_bpm.size(), 1u);
  EXPECT_DOUBLE_EQ(f.hr_bpm[0], 75.0);
  EXPECT_EQ(f.base_parameters.simulation.beats, 60);
  EXPECT_EQ(f.base_parameters.simulation.seed, 7u);
  EXPECT_EQ(f.base_parameters.simulation.transient_beats, 50);  // as in the base
  EXPECT_EQ(f.fit.max_iterations, FitSettings{}.max_iterations);
}

TEST(CalibrationFile, ReadsStartScaleRatesAndFitSettings) {
  const auto f = load_calibration_text(R"(base = "anselmino2015-af"
hr_bpm = [50, 100]
[fit]
max_iterations = 7
step = 0.02
[[parameter]]
key = "systemic.arterioles_R_mmHg_s_per_ml"
lower = 0.2
upper = 1.0
scale = "log"
start = 0.6
[[target]]
index = "P_sas"
statistic = "sd"
value = 10
sd = 1
hr_bpm = 100
)",
                                       "cal.toml");
  EXPECT_EQ(f.parameters[0].scale, ParameterScale::log);
  EXPECT_DOUBLE_EQ(f.parameters[0].start, 0.6);
  EXPECT_EQ(f.targets[0].statistic, TargetStatistic::sd);
  EXPECT_EQ(f.targets[0].rate, 1u);
  EXPECT_EQ(f.rates().size(), 2u);
  EXPECT_EQ(f.fit.max_iterations, 7);
  EXPECT_DOUBLE_EQ(f.fit.step, 0.02);
  EXPECT_EQ(f.base_parameters.simulation.beats, 5000);  // no beats: the base's
}

TEST(CalibrationFile, WithoutHrBpmTheTargetsReferToTheBasesRhythm) {
  const auto f = load_calibration_text(R"(base = "nsr"
beats = 10)" + kParameter + kTarget,
                                       "cal.toml");
  ASSERT_EQ(f.rates().size(), 1u);
  EXPECT_FALSE(f.rates()[0].has_value());
}

using CalibrationFileDir = testing_support::TempDirFixture;

TEST_F(CalibrationFileDir, BaseConfigFileRelativeToTheCalibrationFile) {
  {
    std::ofstream(root_ / "patient.toml") << "base = \"anselmino2015-af\"\n[heart.lv]\n"
                                          << "E_active_mmHg_per_ml = 2.0\n";
    std::ofstream(root_ / "cal.toml")
        << "base = \"patient.toml\"\nbeats = 20\n" + kParameter + kTarget;
  }
  const auto f = load_calibration_file(root_ / "cal.toml");
  EXPECT_DOUBLE_EQ(f.parameters[0].start, 2.0);  // the base file's value
  ASSERT_TRUE(f.base.file.has_value());
  {
    std::ofstream(root_ / "bad.toml") << "base = \"anselmino2015-af\"\n[heart.lv]\n"
                                      << "E_active_mmHg_per_ml = -1\n";
    std::ofstream(root_ / "cal2.toml") << "base = \"bad.toml\"\n" + kParameter + kTarget;
  }
  try {
    load_calibration_file(root_ / "cal2.toml");
    FAIL() << "no error";
  } catch (const CalibrationError& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.rfind((root_ / "cal2.toml").string() + ":1: base 'bad.toml': ", 0), 0u) << m;
    EXPECT_NE(m.find("bad.toml:3: key 'heart.lv.E_active_mmHg_per_ml' = -1 is out of range"),
              std::string::npos)
        << m;
  }
  expect_error("base = \"missing.toml\"\n" + kParameter + kTarget, "cal.toml:1: ", "not found");
}

TEST(CalibrationFileErrors, UnknownKeysAndIndexesWithTheNearestName) {
  expect_error(kHeader + "beat = 3\n" + kParameter + kTarget,
               "cal.toml:5: ", "unknown key 'beat' in the file (did you mean 'beats'?)");
  expect_error(kHeader + R"(
[[parameter]]
key = "heart.lv.E_activ_mmHg_per_ml"
lower = 1
upper = 2
)" + kTarget,
               "cal.toml:7: ",
               "unknown key 'heart.lv.E_activ_mmHg_per_ml' (did you mean "
               "'heart.lv.E_active_mmHg_per_ml'?)");
  expect_error(kHeader + kParameter + "lowr = 1\n" + kTarget,
               "cal.toml:11: ", "unknown key 'lowr' in [[parameter]] (did you mean 'lower'?)");
  expect_error(kHeader + kParameter + R"(
[[target]]
index = "SVV"
value = 58.0
sd = 3.0
)",
               "cal.toml:13: ", "unknown index 'SVV' (did you mean 'SV'?");
  expect_error(kHeader + kParameter + kTarget + "valu = 3\n",
               "cal.toml:17: ", "unknown key 'valu' in [[target]] (did you mean 'value'?)");
  expect_error(kHeader + "[fit]\nsteps = 0.1\n" + kParameter + kTarget,
               "cal.toml:6: ", "unknown key 'steps' in [fit] (did you mean 'step'?)");
  expect_error("base = \"anselmino2015\"\n" + kParameter + kTarget,
               "cal.toml:1: ", "did you mean 'anselmino2015-af'?");
}

// A control character of a quoted key or string, which the message quotes, is written as \xHH:
// the message stays one line (as fuzz_calibration_file requires).
TEST(CalibrationFileErrors, ControlCharactersInMessagesAreEscaped) {
  EXPECT_EQ(
      error_of(kHeader + "\"heart.lv.E_active_mmHg_per_ml\\u0001\" = 1\n" + kParameter + kTarget),
      "cal.toml:5: unknown key 'heart.lv.E_active_mmHg_per_ml\\x01' in the file (did you "
      "mean 'parameter'?)");
  const std::string m = error_of(kHeader + R"(
[[parameter]]
key = "a\nb"
lower = 1
upper = 2
)" + kTarget);
  EXPECT_EQ(m.rfind("cal.toml:7: ", 0), 0u) << m;
  EXPECT_NE(m.find("a\\x0Ab"), std::string::npos) << m;
  EXPECT_EQ(m.find('\n'), std::string::npos) << m;
}

TEST(CalibrationFileErrors, KeysThatCannotBeFitted) {
  expect_error(kHeader + R"(
[[parameter]]
key = "simulation.beats"
lower = 1
upper = 2
)" + kTarget,
               "cal.toml:7: ", "is not a real number");
  expect_error(kHeader + kParameter + kParameter + kTarget + kTarget,
               "cal.toml:12: ", "fitted twice");
}

TEST(CalibrationFileErrors, BoundsOrderAndSchemaRange) {
  const auto with_bounds = [](const std::string& lower, const std::string& upper) {
    return kHeader + "\n[[parameter]]\nkey = \"heart.lv.E_passive_mmHg_per_ml\"\nlower = " + lower +
           "\nupper = " + upper + "\n" + kTarget;
  };
  // Line 6: [[parameter]], 7: key, 8: lower, 9: upper.
  expect_error(with_bounds("0.1", "0.05"),
               "cal.toml:9: ", "'upper' = 0.05 must be greater than 'lower' = 0.1");
  expect_error(with_bounds("0.1", "0.1"), "cal.toml:9: ", "must be greater than 'lower'");
  expect_error(with_bounds("0", "0.1"), "cal.toml:8: ",
               "'lower' = 0 is outside the range of 'heart.lv.E_passive_mmHg_per_ml': must be > 0 "
               "mmHg/ml");
  expect_error(kHeader + "\n[[parameter]]\nkey = \"activation.atrial_onset_fraction\"\nlower = " +
                   "0.5\nupper = 1.5\n" + kTarget,
               "cal.toml:9: ", "'upper' = 1.5 is outside the range");
  // The base's value outside the bounds needs a start; a start outside them is an error.
  expect_error(with_bounds("0.5", "1"), "cal.toml:6: ", "give 'start'");
  EXPECT_EQ(error_of(with_bounds("0.01", "0.1")), "");
  expect_error(kHeader + kParameter + "start = 4\n" + kTarget,
               "cal.toml:11: ", "'start' = 4 is outside [lower, upper] = [1.5, 3.5]");
  expect_error(kHeader + R"(
[[parameter]]
key = "heart.lv.V0_ml"
lower = 0
upper = 10
scale = "log"
)" + kTarget,
               "cal.toml:8: ", "must be > 0 with scale = \"log\"");
  std::string bad_scale = kHeader + kParameter + kTarget;
  bad_scale.replace(bad_scale.find("\"linear\""), 8, "\"logarithmic\"");
  expect_error(bad_scale, "cal.toml:10: ", "'scale' = \"logarithmic\" is not one of linear, log");
}

TEST(CalibrationFileErrors, TargetSdAndRates) {
  const auto target_with = [](const std::string& line) {
    return kHeader + kParameter + "\n[[target]]\nindex = \"SV\"\nvalue = 58\n" + line + "\n";
  };
  // Line 12: [[target]], 13: index, 14: value, 15: the given line.
  expect_error(target_with("sd = 0"), "cal.toml:15: ", "'sd' = 0 must be > 0");
  expect_error(target_with("sd = -2"), "cal.toml:15: ", "'sd' = -2 must be > 0");
  expect_error(target_with("sd = 1\nhr_bpm = 80"),
               "cal.toml:16: ", "'hr_bpm' = 80 is not one of the file's hr_bpm (75)");
  expect_error(target_with("sd = 1\nstatistic = \"median\""),
               "cal.toml:16: ", "is not one of mean, sd");
  expect_error(target_with(""), "cal.toml:12: ", "needs 'sd'");
  // Several rates: each target names its own.
  expect_error("base = \"anselmino2015-af\"\nhr_bpm = [50, 100]\n" + kParameter + kTarget,
               "cal.toml:10: ", "needs 'hr_bpm': the file lists 2 rates");
  // A rate outside the schema's range, by the loader, at the line of the rate.
  expect_error("base = \"anselmino2015-af\"\nhr_bpm = [50, 300]\n" + kParameter + kTarget,
               "cal.toml:2: ", "rhythm.hr_bpm");
  expect_error("base = \"nsr\"\n" + kParameter + kTarget + "hr_bpm = 75\n",
               "cal.toml:14: ", "needs the file's hr_bpm list");
}

TEST(CalibrationFileErrors, MoreParametersThanTargets) {
  const std::string second = R"(
[[parameter]]
key = "systemic.arterioles_R_mmHg_s_per_ml"
lower = 0.2
upper = 1.0
)";
  // The second parameter (line 12) is the one without a target.
  expect_error(kHeader + kParameter + second + kTarget,
               "cal.toml:12: ", "2 parameters but 1 targets");
  expect_error(kHeader + kTarget, "cal.toml: ", "no [[parameter]]");
  expect_error(kHeader + kParameter, "cal.toml: ", "no [[target]]");
}

TEST(CalibrationFileErrors, NonNumericValues) {
  const auto replace = [](std::string s, const std::string& from, const std::string& to) {
    s.replace(s.find(from), from.size(), to);
    return s;
  };
  const std::string good = kHeader + kParameter + kTarget;
  expect_error(replace(good, "lower = 1.5", "lower = \"1.5\""),
               "cal.toml:8: ", "'lower' must be a number, got a string");
  expect_error(replace(good, "upper = 3.5", "upper = true"),
               "cal.toml:9: ", "'upper' must be a number, got a boolean");
  expect_error(replace(good, "value = 58.0", "value = [58]"),
               "cal.toml:15: ", "'value' must be a number, got an array");
  expect_error(replace(good, "sd = 3.0", "sd = nan"), "cal.toml:16: ", "must be a finite number");
  expect_error(replace(good, "beats = 60", "beats = 6.5"),
               "cal.toml:2: ", "'beats' must be an integer, got a float");
  expect_error(replace(good, "beats = 60", "beats = 0"),
               "cal.toml:2: ", "key 'simulation.beats' = 0 is out of range");
  expect_error(replace(good, "hr_bpm = [75]", "hr_bpm = [\"fast\"]"),
               "cal.toml:4: ", "'hr_bpm' must be a number, got a string");
  expect_error(replace(good, "index = \"SV\"", "index = 3"),
               "cal.toml:13: ", "'index' must be a string, got an integer");
  expect_error(replace(good, "lower = 1.5", "lower = "), "cal.toml:8: ", "TOML syntax error");
}

}  // namespace
}  // namespace afsim
