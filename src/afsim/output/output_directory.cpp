#include "afsim/output/output_directory.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <charconv>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string_view>
#include <system_error>
#include <vector>

#include "afsim/model/number_text.hpp"
#include "afsim/output/atomic_file.hpp"

namespace afsim {

namespace fs = std::filesystem;

namespace {

struct Ownership {
  OutputCommand command;
  std::vector<std::string_view> entries;  ///< names directly under --out
  std::vector<std::string_view> markers;  ///< entries only this command writes
  bool rate_directories;                  ///< owns hr_<rate>/ (a marker too)
};

// The entries each command writes (README.md "Outputs", docs/sweeps.md). summary.json and
// figures/ are written by several commands, so they mark none.
const std::array<Ownership, 5>& ownerships() {
  static const std::array<Ownership, 5> table = {{
      {OutputCommand::run,
       {"beats.csv", "summary.json", "trace.csv", "figures"},
       {"beats.csv", "trace.csv"},
       false},
      {OutputCommand::study,
       {"table1.csv", "table1.md", "fidelity.csv", "fidelity.md", "summary.json", "figures"},
       {"table1.csv", "table1.md", "fidelity.csv", "fidelity.md"},
       true},
      {OutputCommand::compare,
       {"compare.csv", "compare.md", "summary.json", "figures", "af", "nsr"},
       {"compare.csv", "compare.md", "af", "nsr"},
       false},
      {OutputCommand::sweep,
       {"manifest.json", "design.csv", "cases", "cases.csv", "sobol.csv", "sobol.md", "figures"},
       {"manifest.json", "design.csv", "cases", "cases.csv", "sobol.csv", "sobol.md"},
       false},
      {OutputCommand::calibrate,
       {"fit.csv", "parameters.csv", "correlation.csv", "history.csv", "calibrated.toml"},
       {"fit.csv", "parameters.csv", "correlation.csv", "history.csv", "calibrated.toml"},
       false},
  }};
  return table;
}

/// hr_75, hr_62.5: the per-rate directories of a study and of compare's af/ and nsr/
/// (heart_rate_dir_name, rate_directory.hpp).
bool is_rate_directory(const fs::path& entry) {
  const std::string name = entry.filename().string();
  if (!name.starts_with("hr_") || name.size() == 3) return false;
  double rate = 0;
  const char* end = name.data() + name.size();
  const auto [ptr, ec] = parse_double(name.data() + 3, end, rate);
  std::error_code fs_ec;
  return ec == std::errc{} && ptr == end && fs::is_directory(entry, fs_ec);
}

bool contains(const std::vector<std::string_view>& names, const std::string& name) {
  for (const auto n : names)
    if (n == name) return true;
  return false;
}

/// The first marker entry of `o` in dir ("table1.csv", "hr_75/"), or "".
std::string marker_in(const fs::path& dir, const Ownership& o) {
  std::error_code ec;
  for (const auto m : o.markers)
    if (fs::exists(dir / m, ec)) return std::string(m) + (fs::is_directory(dir / m, ec) ? "/" : "");
  if (o.rate_directories)
    for (const auto& e : fs::directory_iterator(dir, ec))
      if (is_rate_directory(e.path())) return e.path().filename().string() + "/";
  return {};
}

void remove_entry(const fs::path& entry) {
  std::error_code ec;
  fs::remove_all(entry, ec);
  if (ec) throw OutputError(entry.string() + ": cannot remove the earlier output: " + ec.message());
}

/// The pid holding a flock on the inode of `st` (from /proc/locks), or 0 if none is listed.
long flock_holder(const struct stat& st) {
  std::ifstream locks("/proc/locks");
  const std::string device_inode = ":" + std::to_string(st.st_ino);
  for (std::string line; std::getline(locks, line);) {
    // "1: FLOCK  ADVISORY  WRITE 12345 08:01:393220 0 EOF"
    std::istringstream in(line);
    std::string id, type, mode, access, pid, where;
    if (!(in >> id >> type >> mode >> access >> pid >> where) || type != "FLOCK") continue;
    if (where.size() > device_inode.size() &&
        where.compare(where.size() - device_inode.size(), device_inode.size(), device_inode) == 0)
      return std::strtol(pid.c_str(), nullptr, 10);
  }
  return 0;
}

/// A temporary of a writer that is gone: its pid is not this process's and no process has it.
bool is_dead_writers_temporary(const fs::directory_entry& e) {
  std::error_code ec;
  if (!e.is_regular_file(ec)) return false;
  const long pid = atomic_file_writer_pid(e.path().filename().string());
  if (pid <= 0 || pid == static_cast<long>(::getpid())) return false;
  return ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH;
}

void remove_dead_temporaries_in(const fs::path& dir, bool whole_tree) {
  std::error_code ec;
  std::vector<fs::path> dead, subdirectories;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    if (is_dead_writers_temporary(e)) {
      dead.push_back(e.path());
      continue;
    }
    std::error_code dir_ec;
    if (!e.is_directory(dir_ec) || e.is_symlink(dir_ec)) continue;
    const std::string name = e.path().filename().string();
    bool owned = whole_tree || is_rate_directory(e.path());
    for (const auto& o : ownerships()) owned = owned || contains(o.entries, name);
    if (owned) subdirectories.push_back(e.path());
  }
  for (const auto& p : dead) fs::remove(p, ec);
  for (const auto& d : subdirectories) remove_dead_temporaries_in(d, true);
}

}  // namespace

void remove_dead_writers_temporaries(const fs::path& dir) {
  std::error_code ec;
  if (fs::is_directory(dir, ec)) remove_dead_temporaries_in(dir, false);
}

OutputDirectoryLock::OutputDirectoryLock(const fs::path& dir) {
  fd_ = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd_ < 0)
    throw OutputError(dir.string() + ": cannot open the output directory: " + std::strerror(errno));
  if (::flock(fd_, LOCK_EX | LOCK_NB) == 0) return;
  const int err = errno;
  struct stat st {};
  const long pid = err == EWOULDBLOCK && ::fstat(fd_, &st) == 0 ? flock_holder(st) : 0;
  ::close(fd_);
  fd_ = -1;
  if (err != EWOULDBLOCK)
    throw OutputError(dir.string() + ": cannot lock the output directory: " + std::strerror(err));
  throw OutputError(dir.string() + " is being written by another afsim" +
                    (pid > 0 ? " (pid " + std::to_string(pid) + ")" : std::string()) +
                    ": wait for it to finish, or choose another --out");
}

OutputDirectoryLock::~OutputDirectoryLock() {
  if (fd_ >= 0) ::close(fd_);  // closing the last descriptor releases the lock
}

const char* to_string(OutputCommand c) {
  switch (c) {
    case OutputCommand::run:
      return "run";
    case OutputCommand::study:
      return "study";
    case OutputCommand::compare:
      return "compare";
    case OutputCommand::sweep:
      return "sweep";
    case OutputCommand::calibrate:
      return "calibrate";
  }
  return "?";
}

std::optional<OutputCommand> outputs_in(const fs::path& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return std::nullopt;
  for (const auto& o : ownerships())
    if (!marker_in(dir, o).empty()) return o.command;
  return std::nullopt;
}

void claim_output_directory(const fs::path& dir, OutputCommand command, bool force) {
  if (force) return;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return;
  for (const auto& o : ownerships()) {
    if (o.command == command) continue;
    const std::string marker = marker_in(dir, o);
    if (marker.empty()) continue;
    throw OutputError(dir.string() + ": holds the outputs of `afsim " + to_string(o.command) +
                      "` (" + marker + "): choose another --out, or add --force to replace them " +
                      "with those of `afsim " + to_string(command) + "`");
  }
}

void remove_stale_outputs(const fs::path& dir, OutputCommand command, bool force,
                          const std::set<std::string>& written,
                          const std::set<std::string>& written_rates) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return;
  remove_dead_writers_temporaries(dir);
  std::vector<fs::path> stale;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (written.count(name)) continue;
    for (const auto& o : ownerships()) {
      if (o.command != command && !force) continue;
      if (contains(o.entries, name) || (o.rate_directories && is_rate_directory(e.path()))) {
        stale.push_back(e.path());
        break;
      }
    }
  }
  if (ec) throw OutputError(dir.string() + ": cannot list the output directory: " + ec.message());
  for (const auto& p : stale) remove_entry(p);
  if (command != OutputCommand::compare) return;
  for (const char* rhythm : {"af", "nsr"}) {
    std::vector<fs::path> stale_rates;
    for (const auto& e : fs::directory_iterator(dir / rhythm, ec))
      if (is_rate_directory(e.path()) && !written_rates.count(e.path().filename().string()))
        stale_rates.push_back(e.path());
    for (const auto& p : stale_rates) remove_entry(p);
  }
}

}  // namespace afsim
