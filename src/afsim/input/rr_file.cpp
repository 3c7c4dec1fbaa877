#include "afsim/input/rr_file.hpp"

#if AFSIM_WITH_OPENSSL
#include <openssl/evp.h>
#endif

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <system_error>

#include "afsim/analysis/running_stats.hpp"
#include "afsim/model/number_text.hpp"

namespace afsim {

namespace {

constexpr double kMillisecondsPerSecond = 1000.0;
constexpr double kSecondsPerMinute = 60.0;
/// Longest field shown in a message; longer ones are cut and end in "...".
constexpr std::size_t kMaxShownChars = 40;

/// `s` for a one-line message: printable ASCII as is, other bytes as \xHH, at most
/// kMaxShownChars characters of `s`.
std::string shown(std::string_view s) {
  std::string out;
  const bool cut = s.size() > kMaxShownChars;
  for (const char c : s.substr(0, kMaxShownChars)) {
    const auto u = static_cast<unsigned char>(c);
    if (u >= 0x20 && u < 0x7F) {
      out += c;
    } else {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02X", static_cast<unsigned>(u));
      out += buf;
    }
  }
  return cut ? out + "..." : out;
}

bool is_blank(char c) { return c == ' ' || c == '\t'; }

std::string_view trim(std::string_view s) {
  while (!s.empty() && is_blank(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_blank(s.back())) s.remove_suffix(1);
  return s;
}

const char* unit_name(RrUnit unit) { return unit == RrUnit::ms ? "ms" : "s"; }

class Parser {
 public:
  Parser(std::string_view source, const RrFileFormat& format)
      : source_(source), format_(format), column_number_(column_number(format.column)) {}

  /// A column given as a number ("2"): the N-th whitespace-separated field, from 1; 0 for a
  /// CSV column name (or none).
  static std::size_t column_number(std::string_view column) {
    std::size_t n = 0;
    if (column.empty() || column.size() > 6) return 0;
    for (const char c : column) {
      if (c < '0' || c > '9') return 0;
      n = 10 * n + static_cast<std::size_t>(c - '0');
    }
    return n;
  }

  std::vector<double> parse(std::string_view text) {
    if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);
    if (column_number_ == 0 && !format_.column.empty() &&
        format_.column.find_first_not_of("0123456789") == std::string::npos)
      fail_file("column " + format_.column +
                ": columns are numbered from 1 (--rr-column, rhythm.rr_column)");
    std::size_t line_no = 0;
    while (!text.empty()) {
      const std::size_t nl = text.find('\n');
      std::string_view line = text.substr(0, nl);
      text = nl == std::string_view::npos ? std::string_view{} : text.substr(nl + 1);
      ++line_no;
      if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
      line_ = line_no;
      if (format_.column.empty())
        plain_line(line);
      else if (column_number_ > 0)
        numbered_column_line(line);
      else
        csv_line(line);
    }
    if (intervals_.empty()) {
      if (header_line_ > 0)
        fail_file("no RR intervals after the CSV header (line " + std::to_string(header_line_) +
                  ")");
      fail_file("no RR intervals (only blank lines and # comments)");
    }
    return std::move(intervals_);
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw RrFileError(std::string(source_) + ":" + std::to_string(line_) + ": " + what);
  }
  [[noreturn]] void fail_file(const std::string& what) const {
    throw RrFileError(std::string(source_) + ": " + what);
  }

  /// The number of `field`, or an error naming it (`what` prefixes the message).
  double number(std::string_view field, const std::string& what) const {
    double v = 0;
    const auto [end, ec] = parse_double(field.data(), field.data() + field.size(), v);
    if (field.empty() || end != field.data() + field.size() ||
        (ec != std::errc() && ec != std::errc::result_out_of_range))
      fail(what + "'" + shown(field) + "' is not a number");
    if (ec == std::errc::result_out_of_range || !std::isfinite(v))
      fail(what + "'" + shown(field) + "' is not a finite number");
    return v;
  }

  /// Checks the interval `field` (in format_.unit) and appends it in s.
  void add_interval(std::string_view field, const std::string& what) {
    const double v = number(field, what);
    const bool ms = format_.unit == RrUnit::ms;
    const double scale = ms ? kMillisecondsPerSecond : 1.0;
    const auto plausible = [](double rr_s) {
      return rr_s >= kMinPlausibleRr_s && rr_s <= kMaxPlausibleRr_s;
    };
    if (!plausible(v / scale)) {
      std::ostringstream os;
      os << what << "RR interval " << shown(field) << ' ' << unit_name(format_.unit)
         << " is implausible: expected " << kMinPlausibleRr_s * scale << " to "
         << kMaxPlausibleRr_s * scale << ' ' << unit_name(format_.unit) << " ("
         << kSecondsPerMinute / kMaxPlausibleRr_s << " to " << kSecondsPerMinute / kMinPlausibleRr_s
         << " bpm)";
      // Plausible in the other unit: say so instead of guessing.
      if (!ms && plausible(v / kMillisecondsPerSecond))
        os << "; it looks like milliseconds: use --rr-unit ms (rhythm.rr_unit = \"ms\")";
      else if (ms && plausible(v))
        os << "; it looks like seconds: use --rr-unit s (rhythm.rr_unit = \"s\")";
      fail(os.str());
    }
    if (intervals_.size() >= kMaxRrIntervals)
      fail("more than " + std::to_string(kMaxRrIntervals) +
           " RR intervals (the most that simulation.beats admits)");
    intervals_.push_back(v / scale);
  }

  /// The first data line sets the number of fields; every later line must have as many.
  void same_layout_as_the_first_line(std::size_t n) {
    if (fields_per_line_ == 0) {
      fields_per_line_ = n;
      first_data_line_ = line_;
    } else if (n != fields_per_line_) {
      fail(std::to_string(n) + (n == 1 ? " field" : " fields") + ", but line " +
           std::to_string(first_data_line_) + " has " + std::to_string(fields_per_line_) +
           ": every line must have the same layout");
    }
  }

  void plain_line(std::string_view line) {
    if (const std::size_t hash = line.find('#'); hash != std::string_view::npos)
      line = line.substr(0, hash);
    std::string_view fields[3];
    std::size_t n = 0;
    for (std::string_view rest = trim(line); !rest.empty(); rest = trim(rest)) {
      std::size_t end = 0;
      while (end < rest.size() && !is_blank(rest[end])) ++end;
      if (n < 3) fields[n] = rest.substr(0, end);
      ++n;
      rest.remove_prefix(end);
    }
    if (n == 0) return;
    for (std::size_t i = 0; i < n && i < 3; ++i)
      if (fields[i].find(',') != std::string_view::npos)
        fail("'" + shown(trim(line)) +
             "' has commas: for a CSV file name the column of the intervals (--rr-column NAME, "
             "rhythm.rr_column)");
    if (n > 2)
      fail(std::to_string(n) +
           " fields; expected one RR interval a line, or two (ann2rr -V: start time, RR "
           "interval); for more, give the number of the intervals' column (--rr-column 2, "
           "rhythm.rr_column = \"2\", for ann2rr -V -v: start time, RR interval, end time)");
    same_layout_as_the_first_line(n);
    if (n == 2) {
      const double t = number(fields[0], "start time ");
      if (previous_start_ && !(t > *previous_start_)) {
        std::ostringstream os;
        os << "start time " << shown(fields[0]) << " is not after the previous line's "
           << previous_start_text_ << " (two fields are ann2rr -V's start time and RR interval)";
        fail(os.str());
      }
      previous_start_ = t;
      previous_start_text_ = shown(fields[0]);
    }
    add_interval(fields[n - 1], "");
  }

  /// A line of whitespace-separated fields, the intervals in field column_number_ (from 1):
  /// every line has the same number of fields (at least column_number_).
  void numbered_column_line(std::string_view line) {
    if (const std::size_t hash = line.find('#'); hash != std::string_view::npos)
      line = line.substr(0, hash);
    std::string_view field;
    std::size_t n = 0;
    for (std::string_view rest = trim(line); !rest.empty(); rest = trim(rest)) {
      std::size_t end = 0;
      while (end < rest.size() && !is_blank(rest[end])) ++end;
      if (++n == column_number_) field = rest.substr(0, end);
      rest.remove_prefix(end);
    }
    if (n == 0) return;
    same_layout_as_the_first_line(n);
    if (n < column_number_)
      fail(std::to_string(n) + (n == 1 ? " field" : " fields") + ", but the intervals are column " +
           std::to_string(column_number_) + " (--rr-column, rhythm.rr_column)");
    add_interval(field, "column " + std::to_string(column_number_) + ": ");
  }

  /// Splits a CSV line into trimmed fields (quotes removed); drops a trailing # comment.
  /// Returns nullopt for a line without fields (blank or comment only).
  std::optional<std::vector<std::string>> csv_fields(std::string_view line) const {
    std::vector<std::string> out;
    std::string field;
    std::size_t i = 0;
    bool any = false;
    while (true) {
      while (i < line.size() && is_blank(line[i])) ++i;
      if (i < line.size() && line[i] == '"') {
        ++i;
        while (true) {
          if (i >= line.size()) fail("unterminated quoted field");
          if (line[i] == '"') {
            if (i + 1 < line.size() && line[i + 1] == '"') {
              field += '"';
              i += 2;
              continue;
            }
            ++i;
            break;
          }
          field += line[i++];
        }
        while (i < line.size() && is_blank(line[i])) ++i;
        if (i < line.size() && line[i] != ',' && line[i] != '#')
          fail("text after the closing quote of a field");
        any = true;
      } else {
        const std::size_t start = i;
        while (i < line.size() && line[i] != ',' && line[i] != '#') ++i;
        field = std::string(trim(line.substr(start, i - start)));
        any = any || !field.empty() || (i < line.size() && line[i] == ',');
      }
      out.push_back(std::move(field));
      field.clear();
      if (i < line.size() && line[i] == ',') {
        ++i;
        continue;
      }
      break;  // end of line or start of a comment
    }
    if (!any) return std::nullopt;
    return out;
  }

  void csv_line(std::string_view line) {
    const auto fields = csv_fields(line);
    if (!fields) return;
    if (header_line_ == 0) {
      header_line_ = line_;
      header_size_ = fields->size();
      std::string names;
      for (std::size_t i = 0; i < fields->size(); ++i) {
        names += (i ? ", " : "") + shown((*fields)[i]);
        if ((*fields)[i] != format_.column) continue;
        if (column_ != kNoColumn)
          fail("column '" + shown(format_.column) + "' appears twice in the CSV header");
        column_ = i;
      }
      if (column_ == kNoColumn)
        fail("no column '" + shown(format_.column) + "' in the CSV header (columns: " + names +
             ")");
      return;
    }
    if (fields->size() != header_size_)
      fail(std::to_string(fields->size()) + (fields->size() == 1 ? " field" : " fields") +
           ", but the CSV header (line " + std::to_string(header_line_) + ") has " +
           std::to_string(header_size_));
    const std::string& value = (*fields)[column_];
    const std::string what = "column '" + shown(format_.column) + "': ";
    if (value.empty()) fail("column '" + shown(format_.column) + "' is empty");
    add_interval(value, what);
  }

  static constexpr std::size_t kNoColumn = static_cast<std::size_t>(-1);
  std::string_view source_;
  const RrFileFormat& format_;
  std::vector<double> intervals_;
  std::size_t line_ = 0;
  // plain
  std::size_t fields_per_line_ = 0, first_data_line_ = 0;
  std::optional<double> previous_start_;
  std::string previous_start_text_;
  // CSV
  std::size_t header_line_ = 0, header_size_ = 0, column_ = kNoColumn;
  // numbered column
  std::size_t column_number_ = 0;
};

}  // namespace

std::vector<double> parse_rr_text(std::string_view text, std::string_view source,
                                  const RrFileFormat& format) {
  return Parser(source, format).parse(text);
}

RrSeriesStatistics rr_series_statistics(std::span<const double> rr_s) {
  RunningStats stats;
  double lo = std::numeric_limits<double>::quiet_NaN(), hi = lo;
  for (const double rr : rr_s) {
    stats.add(rr);
    lo = stats.count() == 1 ? rr : std::min(lo, rr);
    hi = stats.count() == 1 ? rr : std::max(hi, rr);
  }
  RrSeriesStatistics out;
  out.count = stats.count();
  out.mean_s = stats.mean();
  out.sd_s = stats.sd();
  out.cv = out.sd_s / out.mean_s;
  out.min_s = lo;
  out.max_s = hi;
  return out;
}

RrSeries rr_series_from_intervals(std::vector<double> rr_s, const std::string& name,
                                  std::string source) {
  if (rr_s.empty()) throw RrFileError(name + ": no RR intervals (at least one is needed)");
  if (rr_s.size() > kMaxRrIntervals)
    throw RrFileError(name + ": " + std::to_string(rr_s.size()) + " RR intervals, more than " +
                      std::to_string(kMaxRrIntervals));
  const auto plausible = [](double v) {
    return std::isfinite(v) && v >= kMinPlausibleRr_s && v <= kMaxPlausibleRr_s;
  };
  for (std::size_t i = 0; i < rr_s.size(); ++i) {
    if (plausible(rr_s[i])) continue;
    std::ostringstream os;
    os.precision(6);
    os << name << '[' << i << "] = " << rr_s[i] << " s is implausible: expected "
       << kMinPlausibleRr_s << " to " << kMaxPlausibleRr_s << " s";
    if (plausible(rr_s[i] / kMillisecondsPerSecond))
      os << "; it looks like milliseconds: divide by 1000";
    throw RrFileError(os.str());
  }
  RrSeries s;
  s.size_bytes = rr_s.size() * sizeof(double);
  s.sha256 = sha256_hex(
      std::string_view(reinterpret_cast<const char*>(rr_s.data()), rr_s.size() * sizeof(double)));
  s.statistics = rr_series_statistics(rr_s);
  s.intervals_s = std::move(rr_s);
  s.source = std::move(source);
  return s;
}

RrSeries make_rr_series(std::string_view bytes, std::string source, const RrFileFormat& format) {
  RrSeries s;
  s.intervals_s = parse_rr_text(bytes, source, format);
  s.statistics = rr_series_statistics(s.intervals_s);
  s.sha256 = sha256_hex(bytes);
  s.size_bytes = bytes.size();
  s.source = std::move(source);
  return s;
}

std::string read_rr_file_bytes(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec))
    throw RrFileError(path.string() + ": cannot read RR file (no such file)");
  if (!std::filesystem::is_regular_file(path, ec))
    throw RrFileError(path.string() + ": cannot read RR file (not a regular file)");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw RrFileError(path.string() + ": cannot read RR file");
  std::ostringstream bytes;
  bytes << in.rdbuf();
  if (in.bad()) throw RrFileError(path.string() + ": cannot read RR file");
  return bytes.str();
}

std::string sha256_hex(std::string_view bytes) {
#if !AFSIM_WITH_OPENSSL
  // A build without libcrypto (the WebAssembly one, docs/web.md) does not record the checksum.
  static_cast<void>(bytes);
  return "not computed (built without OpenSSL)";
#else
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int length = 0;
  if (EVP_Digest(bytes.data(), bytes.size(), digest, &length, EVP_sha256(), nullptr) != 1)
    throw std::runtime_error("SHA-256 of an RR file failed (OpenSSL EVP_Digest)");
  std::string hex;
  static constexpr char kDigits[] = "0123456789abcdef";
  for (unsigned int i = 0; i < length; ++i) {
    hex += kDigits[digest[i] >> 4];
    hex += kDigits[digest[i] & 0xF];
  }
  return hex;
#endif
}

}  // namespace afsim
