// Black-box tests of the afsim binary when an output write fails: past the file-size limit
// (RLIMIT_FSIZE, with SIGXFSZ at its default disposition: afsim ignores it to report EFBIG), on
// a full file system (a small tmpfs) and in a directory made read-only while the run runs. Each
// must exit 2 (README.md "Exit codes"), print exactly one stderr line
// "afsim: error: PATH: cannot write: REASON", leave no temporary file, and leave the earlier
// complete outputs in the directory byte for byte as they were; a sweep stays resumable.
#include <dirent.h>
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/mount.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "support/afsim_process.hpp"
#include "support/temp_dir_fixture.hpp"

namespace {

namespace fs = std::filesystem;

using afsim::testing_support::has_file_open_in;
using afsim::testing_support::read_text;
using afsim::testing_support::run_afsim;
using afsim::testing_support::RunResult;
using afsim::testing_support::write_text;

struct Limits {
  std::optional<rlim_t> file_size_bytes;  ///< RLIMIT_FSIZE of the child
  std::optional<uid_t> uid;               ///< run as this user (and its group = uid)
};

/// afsim started by fork + exec with `limits` applied in the child, stdout and stderr captured
/// in files under `capture_dir` (opened before any uid change).
class LimitedProcess : public afsim::testing_support::ChildProcess {
 public:
  LimitedProcess(const std::vector<std::string>& args, const fs::path& capture_dir,
                 const Limits& limits)
      : ChildProcess(capture_dir) {
    std::vector<std::string> argv_s = command_line(args);
    std::vector<char*> argv = argv_of(argv_s);
    const int out = ::open(out_path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    const int err = ::open(err_path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    pid_ = ::fork();
    if (pid_ == 0) {
      // Only async-signal-safe calls between fork and exec.
      ::dup2(out, 1);
      ::dup2(err, 2);
      ::signal(SIGXFSZ, SIG_DFL);  // as from a shell: afsim must cope with the default itself
      if (limits.file_size_bytes) {
        const struct rlimit rl { *limits.file_size_bytes, *limits.file_size_bytes };
        if (::setrlimit(RLIMIT_FSIZE, &rl) != 0) ::_exit(126);
      }
      if (limits.uid && (::setgid(*limits.uid) != 0 || ::setuid(*limits.uid) != 0)) ::_exit(126);
      ::execv(AFSIM_BINARY, argv.data());
      ::_exit(127);
    }
    ::close(out);
    ::close(err);
    if (pid_ < 0) ADD_FAILURE() << "fork failed: " << std::strerror(errno);
  }
};

RunResult run_limited(const std::vector<std::string>& args, const fs::path& capture_dir,
                      const Limits& limits) {
  LimitedProcess p(args, capture_dir, limits);
  return p.wait();
}

/// Every file under `dir` (hidden ones included), by path relative to it, with its contents.
std::map<std::string, std::string> snapshot(const fs::path& dir) {
  std::map<std::string, std::string> files;
  std::error_code ec;
  for (const auto& e : fs::recursive_directory_iterator(dir, ec))
    if (e.is_regular_file()) files[fs::relative(e.path(), dir).string()] = read_text(e.path());
  return files;
}

std::string names(const std::map<std::string, std::string>& files) {
  std::string s;
  for (const auto& [name, content] : files) s += (s.empty() ? "" : ", ") + name;
  return "[" + s + "]";
}

/// The temporaries AtomicFile could leave: ".<name>.tmp-<pid>-<n>" anywhere under `dir`.
std::vector<std::string> temporaries(const fs::path& dir) {
  std::vector<std::string> found;
  std::error_code ec;
  for (const auto& e : fs::recursive_directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (name.starts_with(".") && name.find(".tmp-") != std::string::npos)
      found.push_back(e.path().string());
  }
  return found;
}

/// The failed command: exit 2, nothing on stdout, exactly the one line
/// "afsim: error: <file>: cannot write: <reason>", not killed by a signal.
void expect_write_error(const RunResult& r, const fs::path& file, const std::string& reason) {
  EXPECT_EQ(r.signal, 0) << "killed by signal " << r.signal << "; stderr:\n" << r.err;
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(r.err, "afsim: error: " + file.string() + ": cannot write: " + reason + "\n");
}

const std::vector<std::string> kRunArgs = {"run", "--beats", "20", "--transient", "1", "--quiet"};
const std::vector<std::string> kStudyArgs = {"study",   "--hr",        "75", "--beats",
                                             "10",      "--transient", "1",  "--no-figures",
                                             "--quiet", "--threads",   "1"};
const std::vector<std::string> kSweepArgs = {
    "sweep", "--grid", "rhythm.hr_bpm=70:80:2", "--beats", "3", "--transient", "1", "--threads",
    "1",     "--quiet"};

std::vector<std::string> with_out(std::vector<std::string> args, const fs::path& out) {
  args.push_back("--out");
  args.push_back(out.string());
  return args;
}

class CliIoErrors : public afsim::testing_support::TempDirFixture {
 protected:
  void TearDown() override {
    for (auto it = mounts_.rbegin(); it != mounts_.rend(); ++it) ::umount2(it->c_str(), MNT_DETACH);
    TempDirFixture::TearDown();
  }

  /// A tmpfs of `size` at root_/name; nullopt (the caller skips) where mounting is refused.
  std::optional<fs::path> small_tmpfs(const std::string& name, const std::string& size) {
    const fs::path dir = root_ / name;
    fs::create_directories(dir);
    if (::mount("tmpfs", dir.c_str(), "tmpfs", 0, ("size=" + size + ",mode=0777").c_str()) != 0)
      return std::nullopt;
    mounts_.push_back(dir);
    return dir;
  }

  /// A first, complete run of `args` into `out` (no limits); its files are the earlier outputs.
  std::map<std::string, std::string> earlier_outputs(const std::vector<std::string>& args,
                                                     const fs::path& out) {
    const RunResult r = run_afsim(with_out(args, out), root_);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return snapshot(out);
  }

  std::vector<fs::path> mounts_;
};

constexpr rlim_t kSmallFileLimit = 4096;

TEST_F(CliIoErrors, RunPastFileSizeLimitReportsFileAndKeepsEarlierOutputs) {
  // The earlier run traced: the new one, untraced, would remove that trace.csv once its own
  // files are written, and must keep it when they cannot be.
  const fs::path out = root_ / "out";
  auto traced = kRunArgs;
  traced.insert(traced.end(), {"--trace-beats", "2"});
  const auto before = earlier_outputs(traced, out);
  ASSERT_EQ(names(before), "[beats.csv, summary.json, trace.csv]");
  const RunResult r = run_limited(with_out(kRunArgs, out), root_, {kSmallFileLimit, {}});
  expect_write_error(r, out / "beats.csv", std::strerror(EFBIG));
  EXPECT_EQ(std::strerror(EFBIG), std::string("File too large"));
  EXPECT_EQ(temporaries(out), std::vector<std::string>{});
  EXPECT_EQ(snapshot(out), before) << "now " << names(snapshot(out));
}

TEST_F(CliIoErrors, RunPastFileSizeLimitInNewDirectoryLeavesNothing) {
  const fs::path out = root_ / "new" / "out";
  const RunResult r = run_limited(with_out(kRunArgs, out), root_, {kSmallFileLimit, {}});
  expect_write_error(r, out / "beats.csv", "File too large");
  EXPECT_FALSE(fs::exists(root_ / "new")) << "the directories afsim created are removed";
}

TEST_F(CliIoErrors, RunTraceStopsAtFirstFailedWrite) {
  // trace.csv outgrows the limit during the simulation: the run stops there (not after it).
  const fs::path out = root_ / "out";
  const auto before = earlier_outputs(kRunArgs, out);
  auto args = with_out(kRunArgs, out);
  args.insert(args.end(), {"--trace-beats", "10"});
  const RunResult r = run_limited(args, root_, {kSmallFileLimit, {}});
  expect_write_error(r, out / "trace.csv", "File too large");
  EXPECT_EQ(temporaries(out), std::vector<std::string>{});
  EXPECT_EQ(snapshot(out), before) << "now " << names(snapshot(out));
}

TEST_F(CliIoErrors, StudyPastFileSizeLimitKeepsEarlierOutputs) {
  const fs::path out = root_ / "out";
  const auto before = earlier_outputs(kStudyArgs, out);
  ASSERT_TRUE(before.count("table1.csv") && before.count("hr_75/trace.csv")) << names(before);
  const RunResult r = run_limited(with_out(kStudyArgs, out), root_, {kSmallFileLimit, {}});
  // The traced beats outgrow the limit first, while the study runs.
  expect_write_error(r, out / "hr_75" / "trace.csv", "File too large");
  EXPECT_EQ(temporaries(out), std::vector<std::string>{});
  EXPECT_EQ(snapshot(out), before) << "now " << names(snapshot(out));
}

TEST_F(CliIoErrors, StudyTablesPastFileSizeLimitKeepEarlierOutputs) {
  // Without traces every per-rate file fits, and the tables' summary.json does not: the
  // per-rate files are committed, the tables fail whole (table1.csv stays the earlier one).
  const fs::path out = root_ / "out";
  auto args = kStudyArgs;
  args.insert(args.end(), {"--trace-beats", "0"});
  const auto before = earlier_outputs(args, out);
  const std::string summary = before.at("summary.json");
  ASSERT_GT(summary.size(), before.at("hr_75/summary.json").size());
  const rlim_t limit = (before.at("hr_75/summary.json").size() + summary.size()) / 2;
  const RunResult r = run_limited(with_out(args, out), root_, {limit, {}});
  expect_write_error(r, out / "summary.json", "File too large");
  EXPECT_EQ(temporaries(out), std::vector<std::string>{});
  const auto after = snapshot(out);
  for (const char* f : {"table1.csv", "table1.md", "fidelity.csv", "fidelity.md", "summary.json"})
    EXPECT_EQ(after.at(f), before.at(f)) << f;
}

TEST_F(CliIoErrors, SweepPastFileSizeLimitStaysResumable) {
  const fs::path out = root_ / "out";
  // The manifest ("running") fits in 2 KiB, a case record does not.
  const RunResult r = run_limited(with_out(kSweepArgs, out), root_, {2048, {}});
  expect_write_error(r, out / "cases" / "000001.json", "File too large");
  EXPECT_EQ(temporaries(out), std::vector<std::string>{});
  const auto after = snapshot(out);
  EXPECT_EQ(names(after), "[design.csv, manifest.json]");
  EXPECT_NE(after.at("manifest.json").find("\"running\""), std::string::npos);
  const RunResult resumed = run_afsim({"sweep", "--resume", out.string(), "--quiet"}, root_);
  EXPECT_EQ(resumed.exit_code, 0) << resumed.err;
  const auto done = snapshot(out);
  EXPECT_EQ(names(done),
            "[cases.csv, cases/000001.json, cases/000002.json, design.csv, "
            "manifest.json]");
  EXPECT_EQ(done.at("design.csv"), after.at("design.csv"));
}

TEST_F(CliIoErrors, RunOnFullFileSystemReportsNoSpace) {
  const auto fs_dir = small_tmpfs("full", "64k");
  if (!fs_dir) GTEST_SKIP() << "cannot mount a tmpfs here (" << std::strerror(errno) << ")";
  const fs::path out = *fs_dir / "out";
  const auto before = earlier_outputs(kRunArgs, out);
  // Fill what is left, so the next run's first write-out finds no space.
  {
    std::ofstream fill(*fs_dir / "filler", std::ios::binary);
    const std::string block(4096, 'x');
    while (fill.write(block.data(), block.size())) {
    }
  }
  const auto filled = snapshot(*fs_dir);
  const RunResult r = run_limited(with_out(kRunArgs, out), root_, {});
  expect_write_error(r, out / "beats.csv", std::strerror(ENOSPC));
  EXPECT_EQ(temporaries(out), std::vector<std::string>{});
  EXPECT_EQ(snapshot(out), before) << "now " << names(snapshot(out));
  EXPECT_EQ(snapshot(*fs_dir), filled);
}

TEST_F(CliIoErrors, StudyOnFullFileSystemReportsNoSpace) {
  const auto fs_dir = small_tmpfs("full", "64k");
  if (!fs_dir) GTEST_SKIP() << "cannot mount a tmpfs here (" << std::strerror(errno) << ")";
  const fs::path out = *fs_dir / "out";
  // The traced beats (hundreds of KB) outgrow 64 KiB while the study runs.
  const RunResult r = run_limited(with_out(kStudyArgs, out), root_, {});
  expect_write_error(r, out / "hr_75" / "trace.csv", "No space left on device");
  EXPECT_FALSE(fs::exists(out)) << names(snapshot(out));
}

TEST_F(CliIoErrors, SweepOnFullFileSystemStaysResumable) {
  const auto fs_dir = small_tmpfs("full", "64k");
  if (!fs_dir) GTEST_SKIP() << "cannot mount a tmpfs here (" << std::strerror(errno) << ")";
  const fs::path out = *fs_dir / "out";
  // Leave room for the design and the manifest, not for a case record (tmpfs counts pages).
  {
    std::ofstream fill(*fs_dir / "filler", std::ios::binary);
    const std::string block(4096, 'x');
    for (int i = 0; i < 14; ++i) fill.write(block.data(), block.size());
  }
  const RunResult r = run_limited(with_out(kSweepArgs, out), root_, {});
  expect_write_error(r, out / "cases" / "000001.json", "No space left on device");
  EXPECT_EQ(temporaries(out), std::vector<std::string>{});
  EXPECT_EQ(names(snapshot(out)), "[design.csv, manifest.json]");
  fs::remove(*fs_dir / "filler");
  const RunResult resumed = run_afsim({"sweep", "--resume", out.string(), "--quiet"}, root_);
  EXPECT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_EQ(snapshot(out).size(), 5u) << names(snapshot(out));
}

TEST_F(CliIoErrors, RunInDirectoryMadeReadOnlyMidwayReportsFile) {
  // As root permission bits do not stop writes, so afsim runs as nobody here; a remount
  // read-only is refused (EBUSY) while afsim holds its files open for writing.
  const uid_t nobody = 65534;
  const bool as_root = ::geteuid() == 0;
  const fs::path out = root_ / "out";
  fs::create_directories(out);
  ::chmod(root_.c_str(), 0755);  // nobody must reach out/ whatever the umask
  ::chmod(out.c_str(), 0777);
  const auto run_args = with_out(kRunArgs, out);
  if (as_root) {
    const RunResult probe = run_limited({"--version"}, root_, {{}, nobody});
    if (probe.exit_code != 0) GTEST_SKIP() << "cannot run afsim as uid " << nobody;
  }
  const Limits limits{{}, as_root ? std::optional<uid_t>(nobody) : std::nullopt};
  {
    const RunResult r = run_limited(run_args, root_, limits);
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  const auto before = snapshot(out);
  auto args = run_args;
  args[2] = "500";  // --beats: 0.3 s, ample to make the directory read-only while it runs
  LimitedProcess p(args, root_, limits);
  const auto t0 = std::chrono::steady_clock::now();
  while (!has_file_open_in(p.pid(), out) &&
         std::chrono::steady_clock::now() - t0 < std::chrono::seconds(20))
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  ASSERT_EQ(::chmod(out.c_str(), 0555), 0);
  const RunResult r = p.wait();
  ::chmod(out.c_str(), 0755);
  // The first file the directory refuses: summary.json, created after the simulation, when the
  // change came while beats.csv (open since the start, unnamed) was being written; beats.csv
  // itself when it came before its file was opened (the wait above may see the directory's
  // writability probe open instead, as it did under the sanitizers). Either way one line, no
  // temporary, no probe left, the earlier outputs as they were.
  const std::string refused =
      r.err.find("/beats.csv:") != std::string::npos ? "beats.csv" : "summary.json";
  expect_write_error(r, out / refused, std::strerror(EACCES));
  EXPECT_EQ(temporaries(out), std::vector<std::string>{});
  EXPECT_EQ(snapshot(out), before) << "now " << names(snapshot(out));
}

}  // namespace
