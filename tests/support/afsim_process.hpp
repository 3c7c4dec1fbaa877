#pragma once
// Running the afsim binary from tests: spawn it (no shell), capture stdout and stderr through
// files, wait, and report exit code or signal. Also small text-file helpers.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <system_error>
#include <vector>

extern char** environ;

namespace afsim::testing_support {

namespace fs = std::filesystem;

struct RunResult {
  int exit_code = -1;  ///< WEXITSTATUS, or -1 if the process did not exit normally
  int signal = 0;      ///< terminating signal, if any
  std::string out;     ///< stdout
  std::string err;     ///< stderr
};

inline std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

inline void write_text(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out << text;
  ASSERT_TRUE(out.good()) << "cannot write " << p;
}

/// Waits for the child `pid` (then -1) and returns its exit code or signal and what it wrote to
/// the files that captured its stdout and stderr, which are removed.
inline RunResult collect_child(pid_t& pid, const fs::path& out_path, const fs::path& err_path) {
  RunResult r;
  if (pid <= 0) return r;
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  pid = -1;
  if (WIFEXITED(status)) r.exit_code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) r.signal = WTERMSIG(status);
  r.out = read_text(out_path);
  r.err = read_text(err_path);
  std::error_code ec;
  fs::remove(out_path, ec);
  fs::remove(err_path, ec);
  return r;
}

/// A started afsim child whose stdout and stderr go to files in `capture_dir`, killed if still
/// running when destroyed. Subclasses say how it starts (Process: posix_spawn).
class ChildProcess {
 public:
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;
  ~ChildProcess() {
    if (pid_ > 0) {
      ::kill(pid_, SIGKILL);
      wait();
    }
  }

  pid_t pid() const { return pid_; }

  RunResult wait() { return collect_child(pid_, out_path_, err_path_); }

 protected:
  explicit ChildProcess(const fs::path& capture_dir)
      : out_path_(capture_dir / ".afsim-stdout"), err_path_(capture_dir / ".afsim-stderr") {}

  /// AFSIM_BINARY and `args` as the strings behind an argv (argv_of points into them).
  static std::vector<std::string> command_line(const std::vector<std::string>& args) {
    std::vector<std::string> argv_s{AFSIM_BINARY};
    argv_s.insert(argv_s.end(), args.begin(), args.end());
    return argv_s;
  }
  static std::vector<char*> argv_of(std::vector<std::string>& argv_s) {
    std::vector<char*> argv;
    for (auto& s : argv_s) argv.push_back(s.data());
    argv.push_back(nullptr);
    return argv;
  }

  fs::path out_path_, err_path_;
  pid_t pid_ = -1;
};

class Process : public ChildProcess {
 public:
  Process(const std::vector<std::string>& args, const fs::path& capture_dir)
      : ChildProcess(capture_dir) {
    std::vector<std::string> argv_s = command_line(args);
    std::vector<char*> argv = argv_of(argv_s);
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 1, out_path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_addopen(&fa, 2, err_path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int rc = posix_spawn(&pid_, AFSIM_BINARY, &fa, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&fa);
    if (rc != 0) {
      pid_ = -1;
      ADD_FAILURE() << "posix_spawn(" << AFSIM_BINARY << ") failed: " << rc;
    }
  }
};

inline RunResult run_afsim(const std::vector<std::string>& args, const fs::path& capture_dir) {
  Process p(args, capture_dir);
  return p.wait();
}

/// Whether process `pid` catches signal `sig` (Linux: the SigCgt mask of /proc/PID/status), so
/// a test sends its signal only once the handler is in place.
inline bool catches_signal(pid_t pid, int sig) {
  std::ifstream status("/proc/" + std::to_string(pid) + "/status");
  for (std::string line; std::getline(status, line);)
    if (line.rfind("SigCgt:", 0) == 0) {
      const unsigned long long mask = std::stoull(line.substr(7), nullptr, 16);
      return (mask >> (sig - 1)) & 1u;
    }
  return false;
}

/// Whether process `pid` has a file open directly in `dir` (its /proc/PID/fd links): an output
/// file being written there. AtomicFile's unnamed temporaries (O_TMPFILE) show no name in the
/// directory, but their link reads "DIR/#INODE (deleted)".
inline bool has_file_open_in(pid_t pid, const fs::path& dir) {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator("/proc/" + std::to_string(pid) + "/fd", ec)) {
    std::error_code link_ec;
    const fs::path target = fs::read_symlink(e.path(), link_ec);
    if (!link_ec && target.parent_path() == dir) return true;
  }
  return false;
}

}  // namespace afsim::testing_support
