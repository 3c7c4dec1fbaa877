// The run shortcuts (input/run_shortcuts.hpp) as typed overrides: the same parameter set as
// the --set text they stand for, in order after --set, messages that name the option, the
// recorded-rhythm rules, and the sweep's JSON form of a request (typed values survive it).
#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

#include "afsim/input/config_loader.hpp"
#include "afsim/input/run_shortcuts.hpp"
#include "afsim/sweep/sweep_runner.hpp"

namespace afsim {
namespace {

std::string error_of(const ConfigRequest& req) {
  try {
    load_parameters(req);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "no ConfigError";
}

TEST(RunShortcuts, SameParametersAsTheSetTextTheyStandFor) {
  ConfigRequest typed;
  append_run_shortcuts(typed, {"nsr", 83.25, 40, 7, 12345, {}, {}, {}});
  ConfigRequest text;
  text.overrides = {"rhythm.kind = \"nsr\"", "rhythm.hr_bpm = 83.25", "simulation.beats = 40",
                    "simulation.transient_beats = 7", "simulation.seed = 12345"};
  const Parameters a = load_parameters(typed), b = load_parameters(text);
  EXPECT_EQ(parameters_to_toml(a), parameters_to_toml(b));
  EXPECT_EQ(a.rhythm.kind, RhythmKind::nsr);
  EXPECT_EQ(a.rhythm.hr_bpm, 83.25);
  EXPECT_EQ(a.simulation.beats, 40);
  EXPECT_EQ(a.simulation.transient_beats, 7);
  EXPECT_EQ(a.simulation.seed, 12345u);
}

TEST(RunShortcuts, ComeAfterTheSetOverridesAndWin) {
  ConfigRequest r;
  r.overrides = {"rhythm.hr_bpm = 90", "simulation.seed = 1"};
  append_run_shortcuts(r, {{}, 70.0, {}, {}, {}, {}, {}, {}});
  ASSERT_EQ(r.overrides.size(), 3u);
  EXPECT_TRUE(r.overrides.back().typed());
  EXPECT_EQ(r.overrides.back().origin, "--hr");
  const Parameters p = load_parameters(r);
  EXPECT_EQ(p.rhythm.hr_bpm, 70.0);
  EXPECT_EQ(p.simulation.seed, 1u);
}

TEST(RunShortcuts, MessagesNameTheOption) {
  ConfigRequest r;
  append_run_shortcuts(r, {{}, {}, 0, {}, {}, {}, {}, {}});
  EXPECT_EQ(error_of(r), "--beats: key 'simulation.beats' = 0 is out of range: must be [1, 1e+08]");
  ConfigRequest k;
  append_run_shortcuts(k, {"flutter", {}, {}, {}, {}, {}, {}, {}});
  EXPECT_EQ(error_of(k).rfind("--rhythm: key 'rhythm.kind' = \"flutter\" is not one of af, nsr", 0),
            0u)
      << error_of(k);
  ConfigRequest s;
  EXPECT_THROW(append_run_shortcuts(
                   s, {{}, {}, {}, {}, std::numeric_limits<std::uint64_t>::max(), {}, {}, {}}),
               ConfigError);
  EXPECT_TRUE(s.overrides.empty());
}

TEST(RunShortcuts, RecordedFileSetsTheKindAndADefaultColumnAndUnit) {
  const auto dir = std::filesystem::path(::testing::TempDir()) / "afsim-run-shortcuts";
  std::filesystem::create_directories(dir);
  const auto file = dir / "rr.txt";
  std::ofstream(file) << "0.8\n1.0\n0.6\n";
  ConfigRequest r;
  append_run_shortcuts(r, {{}, {}, {}, {}, {}, file.string(), {}, {}});
  const Parameters p = load_parameters(r);
  EXPECT_EQ(p.rhythm.kind, RhythmKind::recorded);
  EXPECT_EQ(p.rhythm.rr_column, "");
  EXPECT_EQ(p.rhythm.rr_unit, RrUnit::s);
  EXPECT_EQ(p.simulation.beats, 3);
  EXPECT_DOUBLE_EQ(p.rhythm.hr_bpm, 75.0);
  // A typed --beats counts as given by the user: it must be the interval count.
  append_run_shortcuts(r, {{}, {}, 2, {}, {}, {}, {}, {}});
  EXPECT_EQ(error_of(r).rfind("--beats: simulation.beats = 2, but a recorded rhythm collects", 0),
            0u)
      << error_of(r);
  std::filesystem::remove_all(dir);
}

TEST(RunShortcuts, TypedOverridesSurviveTheSweepRequestJson) {
  ConfigRequest r;
  r.preset = "nsr";
  r.overrides = {"heart.lv.V0_ml = 6.0"};
  append_run_shortcuts(r, {"af", 75.0, 300, 20, 9, {}, {}, {}});
  r.overrides.emplace_back("activation.atria_active", true, "test");
  const ConfigRequest back = request_from_json(request_to_json(r));
  EXPECT_EQ(back.preset, r.preset);
  EXPECT_EQ(back.overrides, r.overrides);
  // 75.0 stays a float and 300 an integer, so the loader accepts both as before.
  EXPECT_EQ(parameters_to_toml(load_parameters(back)), parameters_to_toml(load_parameters(r)));
}

}  // namespace
}  // namespace afsim
