#include "afsim/figures/gnuplot_runner.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <thread>

extern char** environ;

namespace afsim::gnuplot {
namespace {

namespace fs = std::filesystem;

bool is_executable_file(const fs::path& p) {
  struct stat st {};
  return ::stat(p.c_str(), &st) == 0 && S_ISREG(st.st_mode) && ::access(p.c_str(), X_OK) == 0;
}

// Owns the posix_spawn attribute objects for one call.
class SpawnSetup {
 public:
  SpawnSetup() {
    ::posix_spawn_file_actions_init(&actions_);
    ::posix_spawnattr_init(&attr_);
  }
  ~SpawnSetup() {
    ::posix_spawn_file_actions_destroy(&actions_);
    ::posix_spawnattr_destroy(&attr_);
  }
  SpawnSetup(const SpawnSetup&) = delete;
  SpawnSetup& operator=(const SpawnSetup&) = delete;
  posix_spawn_file_actions_t* actions() { return &actions_; }
  posix_spawnattr_t* attr() { return &attr_; }

 private:
  posix_spawn_file_actions_t actions_;
  posix_spawnattr_t attr_;
};

// Starts one child; returns its pid, or -1 with `error` set.
pid_t spawn_script(const fs::path& executable, const ScriptJob& job, std::string& error) {
  SpawnSetup s;
  int rc = 0;
  // The log path is absolute so that the order of chdir and open does not matter.
  const std::string log = fs::absolute(job.stderr_log).string();
  const std::string dir = fs::absolute(job.directory).string();
  rc = rc ? rc : ::posix_spawn_file_actions_addopen(s.actions(), 0, "/dev/null", O_RDONLY, 0);
  rc = rc ? rc : ::posix_spawn_file_actions_addopen(s.actions(), 1, "/dev/null", O_WRONLY, 0);
  rc = rc ? rc
          : ::posix_spawn_file_actions_addopen(s.actions(), 2, log.c_str(),
                                               O_WRONLY | O_CREAT | O_TRUNC, 0644);
  rc = rc ? rc : ::posix_spawn_file_actions_addchdir_np(s.actions(), dir.c_str());
  // The child starts with default dispositions and an empty signal mask, whatever the
  // parent's threads have blocked or handled.
  sigset_t none, defaults;
  sigemptyset(&none);
  sigemptyset(&defaults);
  sigaddset(&defaults, SIGINT);
  sigaddset(&defaults, SIGTERM);
  sigaddset(&defaults, SIGPIPE);
  rc = rc ? rc : ::posix_spawnattr_setsigmask(s.attr(), &none);
  rc = rc ? rc : ::posix_spawnattr_setsigdefault(s.attr(), &defaults);
  rc = rc ? rc
          : ::posix_spawnattr_setflags(
                s.attr(), static_cast<short>(POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF));
  if (rc != 0) {
    error = std::string("cannot prepare gnuplot: ") + std::strerror(rc);
    return -1;
  }
  std::string arg0 = "gnuplot", arg1 = job.script;
  char* argv[] = {arg0.data(), arg1.data(), nullptr};
  pid_t pid = -1;
  rc = ::posix_spawn(&pid, executable.c_str(), s.actions(), s.attr(), argv, environ);
  if (rc != 0) {
    error = "cannot start " + executable.string() + ": " + std::strerror(rc);
    return -1;
  }
  return pid;
}

// Blocking wait that retries on EINTR; returns the wait status, or -1 if the child is gone.
int wait_blocking(pid_t pid) {
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return -1;
  }
  return status;
}

}  // namespace

fs::path find_executable(std::string_view name) {
  const char* env = std::getenv("PATH");
  const std::string path = env ? env : "/usr/bin:/bin";
  std::size_t start = 0;
  while (start <= path.size()) {
    std::size_t end = path.find(':', start);
    if (end == std::string::npos) end = path.size();
    const std::string dir = path.substr(start, end - start);
    if (!dir.empty()) {
      const fs::path candidate = fs::path(dir) / name;
      if (is_executable_file(candidate)) return fs::absolute(candidate);
    }
    start = end + 1;
  }
  return {};
}

std::string log_excerpt(const fs::path& log, std::size_t max_chars) {
  std::ifstream in(log);
  std::string line, out;
  while (std::getline(in, line) && out.size() < max_chars) {
    while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
    const auto first = line.find_first_not_of(' ');
    if (first == std::string::npos) continue;
    if (!out.empty()) out += " | ";
    out += line.substr(first);
  }
  if (out.size() > max_chars) out = out.substr(0, max_chars) + "...";
  return out;
}

std::vector<ScriptOutcome> run_scripts(const fs::path& executable,
                                       const std::vector<ScriptJob>& jobs,
                                       std::chrono::milliseconds timeout) {
  enum class State { failed_to_start, running, exited, timed_out };
  std::vector<ScriptOutcome> out(jobs.size());
  std::vector<pid_t> pids(jobs.size(), -1);
  std::vector<State> state(jobs.size(), State::failed_to_start);
  std::vector<int> status(jobs.size(), 0);
  std::size_t running = 0;
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    pids[i] = spawn_script(executable, jobs[i], out[i].reason);
    if (pids[i] > 0) {
      state[i] = State::running;
      ++running;
    }
  }
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (running > 0) {
    bool progressed = false;
    for (std::size_t i = 0; i < jobs.size(); ++i) {
      if (state[i] != State::running) continue;
      int st = 0;
      const pid_t r = ::waitpid(pids[i], &st, WNOHANG);
      if (r == 0 || (r < 0 && errno == EINTR)) continue;
      state[i] = State::exited;
      status[i] = st;
      if (r < 0) out[i].reason = "lost track of gnuplot (waitpid failed)";
      --running;
      progressed = true;
    }
    if (running == 0) break;
    if (std::chrono::steady_clock::now() > deadline) {
      const auto ms = timeout.count();
      for (std::size_t i = 0; i < jobs.size(); ++i) {
        if (state[i] != State::running) continue;
        ::kill(pids[i], SIGKILL);
        wait_blocking(pids[i]);
        state[i] = State::timed_out;
        out[i].reason = "gnuplot did not finish within " + std::to_string(ms / 1000) + "." +
                        std::to_string((ms % 1000) / 100) + " s (killed)";
      }
      break;
    }
    if (!progressed) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    if (state[i] != State::exited || !out[i].reason.empty()) continue;
    const int st = status[i];
    if (WIFEXITED(st) && WEXITSTATUS(st) == 0) {
      out[i].ok = true;
      continue;
    }
    std::string why;
    if (WIFEXITED(st)) {
      why = "gnuplot exited with status " + std::to_string(WEXITSTATUS(st));
    } else if (WIFSIGNALED(st)) {
      why = "gnuplot was killed by signal " + std::to_string(WTERMSIG(st));
    } else {
      why = "gnuplot ended abnormally";
    }
    const std::string log = log_excerpt(jobs[i].stderr_log);
    if (!log.empty()) why += ": " + log;
    out[i].reason = why;
  }
  return out;
}

}  // namespace afsim::gnuplot
