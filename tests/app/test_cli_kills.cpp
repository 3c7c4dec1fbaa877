// Kills at any moment (issue 22 item 3, docs/reliability.md): `afsim study`, `afsim compare` and
// `afsim sweep` (small runs) are each killed with SIGKILL at 20 seeded random moments between
// their start and 1.25 times the wall time of an uninterrupted run of the same command. After
// each kill every visible file in --out must be complete: equal to the file of the same name
// that the uninterrupted run wrote (JSON files compared as parsed, without their wall times),
// a sweep's manifest.json (still "running") parsed. The only hidden file a kill may leave is
// AtomicFile's named temporary ".NAME.tmp-PID-N" of an output NAME of that directory and the
// killed process's PID: a write killed between naming the written-out file and renaming it into
// place. A killed sweep is then finished by `afsim sweep --resume` (or run again when it was
// killed before its manifest was written), which removes those temporaries, and its cases.csv,
// design.csv and case records must equal the uninterrupted run's, with no other file. (A study or a
// compare writes all its files out before renaming any, so a kill leaves all or none of them
// but for the instants between two renames; a sweep commits each case as it finishes.)
#include <gtest/gtest.h>
#include <signal.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "support/afsim_process.hpp"
#include "support/temp_dir_fixture.hpp"

namespace {

namespace fs = std::filesystem;
using afsim::testing_support::Process;
using afsim::testing_support::read_text;
using afsim::testing_support::run_afsim;
using nlohmann::json;

constexpr int kKills = 20;

/// Every regular file under `dir`, by path relative to it.
std::vector<fs::path> files_under(const fs::path& dir) {
  std::vector<fs::path> files;
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(dir, ec); !ec && it != fs::end(it);
       it.increment(ec))
    if (it->is_regular_file()) files.push_back(fs::relative(it->path(), dir));
  std::sort(files.begin(), files.end());
  return files;
}

/// Whether `relative` is AtomicFile's named temporary ".NAME.tmp-PID-N" of an output NAME of
/// the reference (in the same directory), written by the process `pid`.
bool temporary_of(const fs::path& relative, const fs::path& reference, int pid) {
  const std::string name = relative.filename().string();
  const std::string tag = ".tmp-" + std::to_string(pid) + "-";
  const auto at = name.rfind(tag);
  if (name.empty() || name.front() != '.' || at == std::string::npos || at < 2) return false;
  const std::string counter = name.substr(at + tag.size());
  if (counter.empty() || counter.find_first_not_of("0123456789") != std::string::npos) return false;
  return fs::exists(reference / relative.parent_path() / name.substr(1, at - 1));
}

bool hidden(const fs::path& relative) {
  for (const auto& part : relative)
    if (!part.empty() && part.string().front() == '.') return true;
  return false;
}

/// A JSON value without the members that differ between two runs of the same command: wall
/// times (wall_seconds, a sweep's timings).
json without_wall_times(json j) {
  if (j.is_object()) {
    j.erase("wall_seconds");
    j.erase("timings");
    for (auto& [key, value] : j.items()) value = without_wall_times(value);
  } else if (j.is_array()) {
    for (auto& value : j) value = without_wall_times(value);
  }
  return j;
}

/// Whether `file` (relative) in `dir` is complete: as parsed JSON (without wall times) or byte
/// for byte equal to the same file in `reference`; a message when it is not.
std::string incomplete(const fs::path& dir, const fs::path& reference, const fs::path& file) {
  const std::string text = read_text(dir / file);
  if (file.extension() == ".json") {
    const json j = json::parse(text, nullptr, false);
    if (j.is_discarded()) return file.string() + " does not parse as JSON";
    if (file == "manifest.json") return {};  // a killed sweep's says "running": it parses
    if (!fs::exists(reference / file)) return file.string() + " is not an output of the command";
    if (without_wall_times(j) != without_wall_times(json::parse(read_text(reference / file))))
      return file.string() + " differs from the uninterrupted run's";
    return {};
  }
  if (!fs::exists(reference / file)) return file.string() + " is not an output of the command";
  if (text != read_text(reference / file))
    return file.string() + " differs from the uninterrupted run's (" + std::to_string(text.size()) +
           " bytes)";
  return {};
}

class CliKills : public afsim::testing_support::TempDirFixture {
 protected:
  std::string path(const std::string& name) const { return (root_ / name).string(); }

  struct Counts {
    int killed = 0;         ///< died of the SIGKILL
    int finished = 0;       ///< had exited 0 before it
    int with_outputs = 0;   ///< killed with some but not all of the outputs in --out
    std::size_t files = 0;  ///< visible files checked, over every kill
    int temporaries = 0;    ///< named temporaries of interrupted writes left by a kill
    int resumed = 0;        ///< sweeps finished by --resume
    int rerun = 0;          ///< sweeps killed before their manifest, run again
  };

  /// Runs `args --out ref` to the end, then kills `args --out kill-K` at kKills moments.
  /// `after_kill(dir)` checks or finishes a killed directory.
  Counts kill_at_random_moments(const std::string& name, const std::vector<std::string>& args,
                                std::uint64_t seed) {
    const fs::path reference = root_ / "ref";
    auto with_out = [&](const fs::path& out) {
      std::vector<std::string> a = args;
      a.insert(a.end(), {"--out", out.string()});
      return a;
    };
    auto timed = [&](const fs::path& out, double& wall_s) {
      const auto t0 = std::chrono::steady_clock::now();
      const auto r = run_afsim(with_out(out), root_);
      wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      return r;
    };
    double wall = 0;
    const auto full = timed(reference, wall);
    EXPECT_EQ(full.exit_code, 0) << full.err;
    // The moments scale with the fastest of three uninterrupted runs: one slow run (a cold
    // start while other tests load the machine) would put most kills after the command ended.
    for (int k = 0; k < 2; ++k) {
      double again = 0;
      EXPECT_EQ(timed(root_ / ("timing-" + std::to_string(k)), again).exit_code, 0);
      wall = std::min(wall, again);
    }
    for (const auto& f : files_under(reference)) EXPECT_FALSE(hidden(f)) << f;

    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> moment(0.0, 1.25 * wall);
    Counts c;
    for (int k = 0; k < kKills; ++k) {
      const fs::path dir = root_ / ("kill-" + std::to_string(k));
      const double at = moment(rng);
      int pid = 0;
      {
        Process p(with_out(dir), root_);
        pid = p.pid();
        std::this_thread::sleep_for(std::chrono::duration<double>(at));
        ::kill(p.pid(), SIGKILL);
        const auto r = p.wait();
        if (r.signal == SIGKILL)
          ++c.killed;
        else if (r.exit_code == 0)
          ++c.finished;
        else
          ADD_FAILURE() << name << " killed at " << at << " s: exit " << r.exit_code << " signal "
                        << r.signal << ": " << r.err;
      }
      int visible = 0;
      for (const auto& f : files_under(dir)) {
        if (hidden(f)) {
          EXPECT_TRUE(temporary_of(f, reference, pid))
              << name << " killed at " << at << " s left " << (dir / f);
          ++c.temporaries;
          continue;
        }
        ++visible;
        ++c.files;
        const std::string why = incomplete(dir, reference, f);
        EXPECT_TRUE(why.empty()) << name << " killed at " << at << " s: " << why;
      }
      if (visible > 0 && static_cast<std::size_t>(visible) < files_under(reference).size())
        ++c.with_outputs;
      if (name == "sweep") finish_sweep(dir, reference, with_out(dir), c);
    }
    std::cout << "[kills] " << name << ": " << kKills << " SIGKILLs in (0, " << 1.25 * wall
              << ") s: " << c.killed << " killed (" << c.with_outputs
              << " with some but not all outputs), " << c.finished << " had finished; " << c.files
              << " visible files checked, " << c.temporaries
              << " temporaries of interrupted writes";
    if (name == "sweep") std::cout << "; " << c.resumed << " resumed, " << c.rerun << " rerun";
    std::cout << std::endl;
    EXPECT_GE(c.killed, kKills / 4) << "the moments must catch the command while it runs";
    return c;
  }

  void finish_sweep(const fs::path& dir, const fs::path& reference,
                    const std::vector<std::string>& fresh, Counts& c) {
    const bool resumable = fs::exists(dir / "manifest.json");
    const auto r = resumable ? run_afsim({"sweep", "--resume", dir.string(), "--quiet"}, root_)
                             : run_afsim(fresh, root_);
    ++(resumable ? c.resumed : c.rerun);
    ASSERT_EQ(r.exit_code, 0) << (resumable ? "--resume: " : "rerun: ") << r.err;
    EXPECT_EQ(read_text(dir / "cases.csv"), read_text(reference / "cases.csv"));
    for (const auto& f : files_under(reference)) {
      EXPECT_TRUE(fs::exists(dir / f)) << f;
      const std::string why = incomplete(dir, reference, f);
      EXPECT_TRUE(why.empty()) << "after " << (resumable ? "--resume" : "a rerun") << ": " << why;
    }
    EXPECT_EQ(files_under(dir), files_under(reference));
  }
};

const std::vector<std::string> kSmall = {"--beats",   "30", "--transient", "5",
                                         "--threads", "1",  "--quiet"};

std::vector<std::string> with(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

TEST_F(CliKills, StudyLeavesOnlyCompleteFiles) {
  kill_at_random_moments(
      "study",
      with({"study", "--hr", "60", "--hr", "100", "--trace-beats", "2", "--no-figures"}, kSmall),
      2201);
}

TEST_F(CliKills, CompareLeavesOnlyCompleteFiles) {
  kill_at_random_moments(
      "compare",
      with({"compare", "--hr", "60", "--hr", "100", "--trace-beats", "2", "--no-figures"}, kSmall),
      2202);
}

TEST_F(CliKills, SweepLeavesOnlyCompleteFilesAndResumesToTheSameCasesCsv) {
  const Counts c = kill_at_random_moments(
      "sweep", with({"sweep", "--grid", "hr=60:120:8", "--keep-beats"}, kSmall), 2203);
  // A sweep commits each case as it finishes: some kills must leave it midway.
  EXPECT_GE(c.with_outputs, 1);
}

}  // namespace
