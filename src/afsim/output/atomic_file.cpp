#include "afsim/output/atomic_file.hpp"

#include <unistd.h>

#include <atomic>
#include <fstream>
#include <system_error>

namespace afsim {

namespace {
std::atomic<unsigned> counter{0};
}  // namespace

AtomicFile::AtomicFile(std::filesystem::path target) : target_(std::move(target)) {
  tmp_ = target_.parent_path() /
         ("." + target_.filename().string() + ".tmp-" + std::to_string(::getpid()) + "-" +
          std::to_string(counter.fetch_add(1)));
  out_.open(tmp_, std::ios::binary | std::ios::trunc);
  if (!out_) throw OutputError(target_.string() + ": cannot create output file");
}

AtomicFile::~AtomicFile() {
  if (!committed_) {
    out_.close();
    std::error_code ec;
    std::filesystem::remove(tmp_, ec);
  }
}

void AtomicFile::commit() {
  out_.flush();
  if (!out_) throw OutputError(target_.string() + ": write failed");
  out_.close();
  std::error_code ec;
  std::filesystem::rename(tmp_, target_, ec);
  if (ec) throw OutputError(target_.string() + ": cannot rename temporary file: " + ec.message());
  committed_ = true;
}

void write_file_atomically(const std::filesystem::path& target, const std::string& content) {
  AtomicFile f(target);
  f.stream() << content;
  f.commit();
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
  // Probe with a real file: access(2) says yes to root even where writes fail.
  const auto probe = dir / (".afsim-probe-" + std::to_string(::getpid()));
  {
    std::ofstream f(probe);
    if (!f) {
      remove_empty_directories(created);
      throw OutputError(dir.string() + ": output directory is not writable");
    }
  }
  std::filesystem::remove(probe, ec);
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
