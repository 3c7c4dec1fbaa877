#pragma once
// Runs gnuplot scripts as child processes without a shell (posix_spawn): the working
// directory is set for the child only, stdin is /dev/null (a stray `pause` cannot hang),
// stdout is discarded and stderr goes to a log file that the caller can quote on failure.
#include <chrono>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace afsim::gnuplot {

/// Absolute path of the first regular, executable file `name` in a directory of PATH
/// (empty components are skipped; PATH unset means /usr/bin:/bin), or an empty path.
std::filesystem::path find_executable(std::string_view name = "gnuplot");

struct ScriptJob {
  std::filesystem::path directory;   ///< working directory of the child
  std::string script;                ///< script file name, relative to `directory`
  std::filesystem::path stderr_log;  ///< file receiving the child's stderr
};

struct ScriptOutcome {
  bool ok = false;
  std::string reason;  ///< why it failed (exit status, signal, timeout; log excerpt)
};

/// Starts every job at once, waits for all of them (a job still running after `timeout`
/// is killed) and returns one outcome per job, in order. Never leaves a child running.
std::vector<ScriptOutcome> run_scripts(const std::filesystem::path& executable,
                                       const std::vector<ScriptJob>& jobs,
                                       std::chrono::milliseconds timeout);

/// The first lines of a log file joined with " | " (at most `max_chars`), for messages.
std::string log_excerpt(const std::filesystem::path& log, std::size_t max_chars = 600);

}  // namespace afsim::gnuplot
