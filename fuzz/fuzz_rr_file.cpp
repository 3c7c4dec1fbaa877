// libFuzzer target for the RR-file parser (parse_rr_text and make_rr_series of
// src/afsim/input/rr_file.hpp, the code path of `afsim run --rr-file FILE`), in memory.
//
// Input: an RR file. If its first line is `format:` followed by words, they select the format
// and the rest of the input is the file: `csv` reads the CSV column "RR", `ms` the unit ms:
//
//   format: csv ms
//   time_s,RR,label
//   0.000,812,N
//
// Any other input is a whole plain-text file in s. RrFileError is the expected outcome of bad
// input. A finding is anything else (another exception, a crash, a sanitizer report, a leak, a
// timeout), an error message that is not one printable line "fuzz.rr:LINE: ..." (or
// "fuzz.rr: ..."), a LINE past the end of the input, or an accepted file whose intervals are
// not all plausible or whose series (statistics, checksum) does not match them.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>
#include <vector>

#include "afsim/input/rr_file.hpp"

namespace {

constexpr std::string_view kSource = "fuzz.rr";
constexpr std::string_view kFormatPrefix = "format:";

[[noreturn]] void fail(const char* what, std::string_view detail) {
  std::fprintf(stderr, "fuzz_rr_file: %s\n%.*s\n", what, static_cast<int>(detail.size()),
               detail.data());
  std::abort();
}

void check_message(std::string_view msg, std::string_view text) {
  for (const char c : msg)
    if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) > 0x7E)
      fail("error message is not one printable line", msg);
  if (msg.substr(0, kSource.size()) != kSource || msg.size() <= kSource.size() + 2)
    fail("error message does not start with the source", msg);
  const std::string_view rest = msg.substr(kSource.size());
  if (rest.substr(0, 2) == ": ") return;  // about the whole file
  if (rest.front() != ':') fail("error message: no ':' after the source", msg);
  std::size_t line = 0, i = 1;
  for (; i < rest.size() && rest[i] >= '0' && rest[i] <= '9'; ++i)
    line = line * 10 + static_cast<std::size_t>(rest[i] - '0');
  if (i == 1 || rest.substr(i, 2) != ": ") fail("error message: no 'LINE: ' after the source", msg);
  std::size_t lines = 1;
  for (const char c : text) lines += c == '\n';
  if (line < 1 || line > lines) fail("error message names a line outside the input", msg);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  std::string_view text = input;
  afsim::RrFileFormat format;
  if (input.substr(0, kFormatPrefix.size()) == kFormatPrefix) {
    const std::size_t nl = input.find('\n');
    const std::string_view first = input.substr(0, nl);
    text = nl == std::string_view::npos ? std::string_view{} : input.substr(nl + 1);
    if (first.find("csv") != std::string_view::npos) format.column = "RR";
    if (first.find("ms") != std::string_view::npos) format.unit = afsim::RrUnit::ms;
  }

  std::vector<double> rr;
  try {
    rr = afsim::parse_rr_text(text, kSource, format);
  } catch (const afsim::RrFileError& e) {
    check_message(e.what(), text);
    return 0;  // rejected input: the expected failure
  }
  if (rr.empty()) fail("accepted a file without intervals", text);
  for (const double v : rr)
    if (!(v >= afsim::kMinPlausibleRr_s && v <= afsim::kMaxPlausibleRr_s))
      fail("accepted an implausible interval", text);

  const afsim::RrSeries s = afsim::make_rr_series(text, std::string(kSource), format);
  const afsim::RrSeriesStatistics& st = s.statistics;
  if (s.intervals_s != rr) fail("make_rr_series parsed other intervals", text);
  if (st.count != static_cast<std::int64_t>(rr.size()) || s.size_bytes != text.size() ||
      s.sha256.size() != 64)
    fail("make_rr_series: count, size or checksum inconsistent", text);
  // The mean lies between min and max (up to rounding); cv = sd / mean.
  if (!(st.min_s <= st.max_s) || !(st.mean_s >= st.min_s * (1 - 1e-12)) ||
      !(st.mean_s <= st.max_s * (1 + 1e-12)))
    fail("make_rr_series: mean outside [min, max]", text);
  if (rr.size() > 1 && !(st.sd_s >= 0 && st.cv == st.sd_s / st.mean_s))
    fail("make_rr_series: sd or cv inconsistent", text);
  return 0;
}
