#pragma once
// An output directory holds the outputs of one command (`afsim run`, `study`, `compare`,
// `sweep` / `sensitivity`), never a mix. Each command owns a fixed set of entries (files and
// directories, OutputCommand below); the other names in a directory are the user's and are never
// touched. Before simulating, a command claims its --out directory: a directory that holds
// another command's outputs is refused (OutputError: exit 2, nothing changed) unless --force.
// Once its simulation has succeeded, before it commits its files and draws its figures, it
// removes the entries of the earlier outputs that it will not write this time (a run's
// trace.csv from a traced run before, a study's hr_110/ from a study at other rates, every
// earlier figures/, which is drawn anew or not at all; with --force another command's files), so
// what the directory holds is exactly this command's outputs. A command whose simulation fails
// removes nothing. Two commands at the same time: OutputDirectoryLock below.
#include <filesystem>
#include <optional>
#include <set>
#include <string>

namespace afsim {

enum class OutputCommand { run, study, compare, sweep, calibrate };

/// "run", "study", "compare", "sweep", "calibrate" (the command's name as typed).
const char* to_string(OutputCommand c);

/// The command whose outputs `dir` holds, by the file only that command writes (beats.csv,
/// table1.csv or a hr_<rate>/ directory, compare.csv or af/ and nsr/, manifest.json,
/// calibrated.toml or fit.csv);
/// nullopt if none (a missing or empty directory, or only the user's files).
std::optional<OutputCommand> outputs_in(const std::filesystem::path& dir);

/// Throws OutputError ("DIR holds the outputs of `afsim study` (table1.csv): ...") when `dir`
/// holds the outputs of a command other than `command` and `force` is false.
void claim_output_directory(const std::filesystem::path& dir, OutputCommand command, bool force);

/// One writer per output directory: an exclusive flock(2) on the directory itself, held for the
/// life of the object and released by the kernel when the process ends however it ends (so a
/// killed run leaves no stale lock, and no lock file is left in the directory). Taken after the
/// directory exists and before anything in it changes; a second writer gets OutputError "DIR is
/// being written by another afsim (pid N)" (exit 2) and changes nothing.
class OutputDirectoryLock {
 public:
  explicit OutputDirectoryLock(const std::filesystem::path& dir);
  ~OutputDirectoryLock();
  OutputDirectoryLock(const OutputDirectoryLock&) = delete;
  OutputDirectoryLock& operator=(const OutputDirectoryLock&) = delete;

 private:
  int fd_ = -1;
};

/// Removes the temporaries (".<name>.tmp-<pid>-<n>", AtomicFile) that a killed afsim left in
/// `dir` and in the directories afsim owns under it (hr_<rate>/, af/, nsr/, cases/, figures/):
/// those of a pid that is no longer running. A live writer's (this process's, or one writing a
/// directory nested in this one) are kept; the user's files are never touched. Called by
/// remove_stale_outputs and by a sweep's --resume, each under the directory's lock.
void remove_dead_writers_temporaries(const std::filesystem::path& dir);

/// Before `command` commits `written` (entry names directly under dir: "beats.csv",
/// "hr_75", ...; never "figures", which is drawn anew): removes every entry that an afsim command
/// owns and that is not in `written` (only `command`'s own, unless the directory was claimed with
/// force). Inside compare's af/ and nsr/, the hr_<rate>/ directories not written are removed as
/// well (`written_rates`: the names of the heart-rate directories written there), and so are
/// the temporaries of killed writers (remove_dead_writers_temporaries). Throws OutputError
/// naming an entry that cannot be removed.
void remove_stale_outputs(const std::filesystem::path& dir, OutputCommand command, bool force,
                          const std::set<std::string>& written,
                          const std::set<std::string>& written_rates = {});

}  // namespace afsim
