#pragma once
// An output file that appears complete or not at all. Where the file system supports it
// (O_TMPFILE: ext4, xfs, btrfs, tmpfs) the data go to an unnamed file in the target's directory
// that commit() links under a hidden temporary name and renames over the target, so a failure
// or a kill before commit() leaves no name behind; elsewhere the data go to a hidden
// ".<name>.tmp-<pid>-<n>" that the destructor removes if commit() never runs. Every I/O failure
// (no space, file-size limit, a directory made read-only) is an OutputError naming the target
// and the system's reason: "PATH: cannot write: No space left on device".
#include <filesystem>
#include <memory>
#include <ostream>
#include <stdexcept>
#include <streambuf>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace afsim {

class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The pid in an AtomicFile's temporary name ".<name>.tmp-<pid>-<n>", or 0 if `file_name` is
/// not such a name (a user's file, however it is called otherwise).
long atomic_file_writer_pid(std::string_view file_name);

/// A buffered streambuf over a file descriptor that keeps the errno of its first failed write
/// (std::ofstream loses it), after which it discards everything.
class FdStreamBuf final : public std::streambuf {
 public:
  explicit FdStreamBuf(int fd);
  /// Writes out the buffer; false (and error() set) on failure.
  bool flush_all();
  int error() const { return error_; }

 protected:
  int_type overflow(int_type ch) override;
  int sync() override;
  std::streamsize xsputn(const char* s, std::streamsize n) override;

 private:
  bool write_out(const char* p, std::size_t n);
  int fd_;
  int error_ = 0;
  std::vector<char> buf_;
};

class AtomicFile {
 public:
  explicit AtomicFile(std::filesystem::path target);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::ostream& stream() { return out_; }
  /// Throws OutputError if a write has failed so far (so a long run stops at the first failed
  /// write instead of simulating on to a file it cannot finish).
  void check() const;
  /// Flushes and closes the data under the temporary name, every write done: what is left to
  /// commit() is the rename. Commands writing several files prepare them all before they commit
  /// any, so a full disk fails before any earlier output is replaced.
  void prepare();
  /// prepare() if not done, then renames onto the target; throws OutputError on any I/O failure
  /// (the temporary is removed, the target is left as it was).
  void commit();
  const std::filesystem::path& target() const { return target_; }
  const std::filesystem::path& temporary() const { return tmp_; }

 private:
  [[noreturn]] void fail(const char* what, int err) const;
  void discard() noexcept;
  std::filesystem::path target_;
  std::filesystem::path tmp_;
  int fd_ = -1;
  bool unnamed_ = false;  ///< O_TMPFILE: tmp_ exists only once commit() linked it
  bool linked_ = false;   ///< tmp_ names the file on disk
  std::unique_ptr<FdStreamBuf> buf_;
  std::ostream out_{nullptr};
  bool prepared_ = false;
  bool committed_ = false;
};

/// Writes `content` to `target` atomically.
void write_file_atomically(const std::filesystem::path& target, const std::string& content);

/// Writes every (target, content) atomically, all written out before any is renamed into place:
/// a full disk or a file-size limit leaves every earlier target as it was.
void write_files_atomically(
    const std::vector<std::pair<std::filesystem::path, std::string>>& files);

/// Creates `dir` (and parents) and checks it is writable; throws OutputError naming it.
/// Returns the directories this call created, deepest first (empty if `dir` existed).
std::vector<std::filesystem::path> prepare_output_directory(const std::filesystem::path& dir);

/// Removes the given directories, deepest first, as long as they are empty.
void remove_empty_directories(const std::vector<std::filesystem::path>& dirs) noexcept;

}  // namespace afsim
