#pragma once
// An output file that appears complete or not at all: it is written to a hidden temporary
// name in the same directory and renamed over the target by commit(). If commit() never
// runs (error, exception, interruption) the destructor removes the temporary.
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace afsim {

class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class AtomicFile {
 public:
  explicit AtomicFile(std::filesystem::path target);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::ostream& stream() { return out_; }
  /// Flushes, closes and renames onto the target; throws OutputError on any I/O failure.
  void commit();
  const std::filesystem::path& target() const { return target_; }
  const std::filesystem::path& temporary() const { return tmp_; }

 private:
  std::filesystem::path target_;
  std::filesystem::path tmp_;
  std::ofstream out_;
  bool committed_ = false;
};

/// Writes `content` to `target` atomically.
void write_file_atomically(const std::filesystem::path& target, const std::string& content);

/// Creates `dir` (and parents) and checks it is writable; throws OutputError naming it.
/// Returns the directories this call created, deepest first (empty if `dir` existed).
std::vector<std::filesystem::path> prepare_output_directory(const std::filesystem::path& dir);

/// Removes the given directories, deepest first, as long as they are empty.
void remove_empty_directories(const std::vector<std::filesystem::path>& dirs) noexcept;

}  // namespace afsim
