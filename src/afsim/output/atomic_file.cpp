#include "afsim/output/atomic_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <charconv>
#include <cstring>
#include <system_error>

namespace afsim {

namespace {
std::atomic<unsigned> counter{0};
constexpr std::size_t kBufferBytes = 1 << 16;

std::string reason(int err) { return std::strerror(err); }
}  // namespace

FdStreamBuf::FdStreamBuf(int fd) : fd_(fd), buf_(kBufferBytes) {
  setp(buf_.data(), buf_.data() + buf_.size());
}

bool FdStreamBuf::write_out(const char* p, std::size_t n) {
  while (n > 0 && error_ == 0) {
    const ssize_t w = ::write(fd_, p, n);
    if (w < 0) {
      if (errno == EINTR) continue;
      error_ = errno;
    } else {
      p += w;
      n -= static_cast<std::size_t>(w);
    }
  }
  return error_ == 0;
}

bool FdStreamBuf::flush_all() {
  const auto n = static_cast<std::size_t>(pptr() - pbase());
  const bool ok = error_ == 0 && write_out(pbase(), n);
  setp(buf_.data(), buf_.data() + buf_.size());  // after a failure, later output is dropped
  return ok;
}

FdStreamBuf::int_type FdStreamBuf::overflow(int_type ch) {
  if (!flush_all()) return traits_type::eof();
  if (!traits_type::eq_int_type(ch, traits_type::eof())) {
    *pptr() = traits_type::to_char_type(ch);
    pbump(1);
  }
  return traits_type::not_eof(ch);
}

int FdStreamBuf::sync() { return flush_all() ? 0 : -1; }

std::streamsize FdStreamBuf::xsputn(const char* s, std::streamsize n) {
  if (error_ != 0) return 0;
  const auto room = epptr() - pptr();
  if (n <= room) {
    std::memcpy(pptr(), s, static_cast<std::size_t>(n));
    pbump(static_cast<int>(n));
    return n;
  }
  if (!flush_all()) return 0;
  if (static_cast<std::size_t>(n) >= buf_.size())
    return write_out(s, static_cast<std::size_t>(n)) ? n : 0;
  std::memcpy(pptr(), s, static_cast<std::size_t>(n));
  pbump(static_cast<int>(n));
  return n;
}

long atomic_file_writer_pid(std::string_view name) {
  const std::size_t mark = name.rfind(".tmp-");
  if (name.size() < 2 || name[0] != '.' || mark == std::string_view::npos || mark < 2) return 0;
  const char* const end = name.data() + name.size();
  const char* const first = name.data() + mark + 5;  // "<pid>-<n>"
  int pid = 0;                                       // a pid_t: a number past its range is no pid
  unsigned long n = 0;
  const auto [dash, pid_ec] = std::from_chars(first, end, pid);
  if (pid_ec != std::errc{} || pid <= 0 || dash == end || *dash != '-') return 0;
  const auto [last, n_ec] = std::from_chars(dash + 1, end, n);  // unsigned: no sign accepted
  return n_ec == std::errc{} && last == end ? pid : 0;
}

AtomicFile::AtomicFile(std::filesystem::path target) : target_(std::move(target)) {
  const std::filesystem::path dir =
      target_.parent_path().empty() ? std::filesystem::path(".") : target_.parent_path();
  tmp_ = target_.parent_path() /
         ("." + target_.filename().string() + ".tmp-" + std::to_string(::getpid()) + "-" +
          std::to_string(counter.fetch_add(1)));
  // An unnamed file first: nothing of it shows in the directory until commit(), which names it
  // through /proc (without /proc, in a bare chroot, the named temporary instead).
  static const bool proc_fd = ::access("/proc/self/fd", X_OK) == 0;
  fd_ = proc_fd ? ::open(dir.c_str(), O_TMPFILE | O_WRONLY | O_CLOEXEC, 0666) : -1;
  unnamed_ = fd_ >= 0;
  if (!unnamed_) {
    fd_ = ::open(tmp_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd_ < 0) fail("cannot write", errno);
    linked_ = true;
  }
  buf_ = std::make_unique<FdStreamBuf>(fd_);
  out_.rdbuf(buf_.get());
}

AtomicFile::~AtomicFile() {
  if (!committed_) discard();
}

void AtomicFile::discard() noexcept {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  if (linked_) ::unlink(tmp_.c_str());
  linked_ = false;
}

void AtomicFile::fail(const char* what, int err) const {
  throw OutputError(target_.string() + ": " + what + ": " + reason(err));
}

void AtomicFile::check() const {
  if (buf_ && buf_->error() != 0) fail("cannot write", buf_->error());
}

void AtomicFile::prepare() {
  if (prepared_ || committed_) return;
  if (!buf_->flush_all() || !out_) {
    const int err = buf_->error() != 0 ? buf_->error() : EIO;
    discard();
    fail("cannot write", err);
  }
  if (unnamed_) {
    // Give the unnamed file its temporary name (linkat through /proc needs no capability,
    // AT_EMPTY_PATH would); this fails like any create in a full or read-only directory.
    const std::string self = "/proc/self/fd/" + std::to_string(fd_);
    if (::linkat(AT_FDCWD, self.c_str(), AT_FDCWD, tmp_.c_str(), AT_SYMLINK_FOLLOW) != 0) {
      const int err = errno;
      discard();
      fail("cannot write", err);
    }
    linked_ = true;
  }
  // Delayed-allocation file systems (and NFS) may report the lack of space only on close.
  const int closed = ::close(fd_);
  const int close_err = errno;
  fd_ = -1;
  if (closed != 0 && close_err != EINTR) {
    discard();
    fail("cannot write", close_err);
  }
  prepared_ = true;
}

void AtomicFile::commit() {
  if (committed_) return;
  prepare();
  if (::rename(tmp_.c_str(), target_.c_str()) != 0) {
    const int err = errno;
    discard();
    fail("cannot write", err);
  }
  linked_ = false;
  committed_ = true;
}

void write_file_atomically(const std::filesystem::path& target, const std::string& content) {
  AtomicFile f(target);
  f.stream() << content;
  f.commit();
}

void write_files_atomically(
    const std::vector<std::pair<std::filesystem::path, std::string>>& files) {
  std::vector<std::unique_ptr<AtomicFile>> open;
  for (const auto& [target, content] : files) {
    open.push_back(std::make_unique<AtomicFile>(target));
    open.back()->stream() << content;
    open.back()->prepare();
  }
  for (auto& f : open) f->commit();
}

std::vector<std::filesystem::path> prepare_output_directory(const std::filesystem::path& dir) {
  if (dir.empty()) throw OutputError("output directory: empty path");
  std::error_code ec;
  const bool existed = std::filesystem::exists(dir, ec);
  if (existed && !std::filesystem::is_directory(dir, ec))
    throw OutputError(dir.string() + ": output path exists and is not a directory");
  std::vector<std::filesystem::path> created;
  if (!existed) {
    for (auto p = std::filesystem::absolute(dir, ec); !p.empty() && !std::filesystem::exists(p, ec);
         p = p.parent_path())
      created.push_back(p);
    if (!std::filesystem::create_directories(dir, ec)) {
      remove_empty_directories(created);
      throw OutputError(dir.string() + ": cannot create output directory: " + ec.message());
    }
  }
  // Probe with a real file: access(2) says yes to root even where writes fail. An unnamed one
  // (O_TMPFILE) where the file system has them, so that nothing is left behind even if the
  // directory turns read-only right after; else a named one, removed at once.
  int fd = ::open(dir.c_str(), O_TMPFILE | O_WRONLY | O_CLOEXEC, 0600);
  const bool unnamed_unsupported =
      fd < 0 && (errno == EOPNOTSUPP || errno == EISDIR || errno == EINVAL);
  const auto probe = dir / (".afsim-probe-" + std::to_string(::getpid()));
  if (unnamed_unsupported)
    fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0600);
  if (fd < 0) {
    const int err = errno;
    remove_empty_directories(created);
    throw OutputError(dir.string() + ": output directory is not writable: " + reason(err));
  }
  ::close(fd);
  if (unnamed_unsupported) std::filesystem::remove(probe, ec);
  return created;
}

void remove_empty_directories(const std::vector<std::filesystem::path>& dirs) noexcept {
  for (const auto& d : dirs) {
    std::error_code ec;
    if (std::filesystem::is_directory(d, ec) && std::filesystem::is_empty(d, ec))
      std::filesystem::remove(d, ec);
  }
}

}  // namespace afsim
