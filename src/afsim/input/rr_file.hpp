#pragma once
// RR files: a recorded series of RR intervals for RhythmKind::recorded (README.md, "Recorded RR
// series"). The text parser (parse_rr_text) is separate from reading the file, so that the fuzz
// target (fuzz/fuzz_rr_file.cpp) and the tests call it on text in memory.
//
// Text, line by line ('\n' or "\r\n"; a UTF-8 byte order mark at the start is ignored). A '#'
// (outside a quoted CSV field) starts a comment that runs to the end of the line; spaces and
// tabs around fields are ignored; lines left empty are skipped. Two layouts:
//
//   plain (format.column empty): every line holds one RR interval, or two fields separated by
//     spaces or tabs: a start time and the interval, as PhysioNet's `ann2rr -V s` prints them
//     ("12.344<TAB>0.812": -V puts the time of the interval's beginning before the interval).
//     All lines have the same number of fields; the start times must increase. Their unit is
//     not checked (they are only read to recognise the layout).
//   numbered column (format.column = a number N >= 1, "2"): every line holds the same number of
//     fields separated by spaces or tabs, no header; the intervals are field N (from 1), e.g.
//     column 2 of `ann2rr -V -v` (start time, interval, end time).
//   CSV (format.column = NAME, not a number): the first line is a header of comma-separated column
//   names
//     (RFC 4180: a field may be double-quoted, "" is a quote inside it); NAME must appear in it
//     exactly once; every following line has as many fields, and the intervals are the NAME
//     column.
//
// Values are decimal numbers (parse_double, model/number_text.hpp: 0.812, 812, 8.12e-1) in
// format.unit. A value is plausible if it lies in [kMinPlausibleRr_s, kMaxPlausibleRr_s] in s
// (200-3000 in ms); a file is never rescaled by guessing its unit: an implausible value is an
// error, and the message says when the value is plausible in the other unit ("it looks like
// milliseconds").
//
// Every error is an RrFileError "SOURCE:LINE: what is wrong" (one line; characters of the file
// that are not printable ASCII are shown as \xHH, long fields are shortened).
#include <cstddef>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "afsim/input/config_loader.hpp"
#include "afsim/model/parameters.hpp"
#include "afsim/rhythm/rr_series.hpp"

namespace afsim {

/// A bad RR file. An input error like a bad config (so the CLI exits with 2).
class RrFileError : public ConfigError {
 public:
  using ConfigError::ConfigError;
};

// Physiological bounds of one RR interval: 0.2 s is a heart rate of 300 bpm (about the fastest
// AV conduction of AF or flutter with 1:1 conduction), 3 s is 20 bpm (a pause longer than that
// is an asystole, not a beat of a rhythm). Also what tells seconds from milliseconds: the two
// ranges [0.2, 3] and [200, 3000] do not overlap.
inline constexpr double kMinPlausibleRr_s = 0.2;
inline constexpr double kMaxPlausibleRr_s = 3.0;
/// The most intervals a file may hold: the upper bound of simulation.beats.
inline constexpr std::size_t kMaxRrIntervals = 100'000'000;

struct RrFileFormat {
  std::string column;  ///< CSV column name, or the number of a whitespace column; empty: plain
  RrUnit unit = RrUnit::s;
};

/// The intervals of `text` in s, in file order (at least one). `source` names the text in
/// messages. Throws RrFileError.
std::vector<double> parse_rr_text(std::string_view text, std::string_view source,
                                  const RrFileFormat& format);

/// The series of an RR file's contents `bytes`: its intervals (parse_rr_text), their
/// statistics, the SHA-256 and size of `bytes`. Throws RrFileError.
RrSeries make_rr_series(std::string_view bytes, std::string source, const RrFileFormat& format);

/// The series of intervals held in memory (the Python module's arrays), checked as the lines
/// of an RR file are: at least one, at most kMaxRrIntervals, each plausible in s (an
/// RrFileError "<name>[i] = v s is implausible: expected 0.2 to 3 s", saying when v looks like
/// milliseconds). `source` names the series in outputs; the checksum is the SHA-256 of the
/// intervals' bytes (IEEE doubles, native order).
RrSeries rr_series_from_intervals(std::vector<double> rr_s, const std::string& name,
                                  std::string source);

/// Statistics of `rr_s` (Welford, analysis/running_stats.hpp; NaN mean, SD, cv, min and max for
/// an empty span).
RrSeriesStatistics rr_series_statistics(std::span<const double> rr_s);

/// The contents of the RR file at `path`. Throws RrFileError if it is not a readable regular
/// file.
std::string read_rr_file_bytes(const std::filesystem::path& path);

/// SHA-256 of `bytes` as 64 lowercase hex digits (OpenSSL's libcrypto).
std::string sha256_hex(std::string_view bytes);

}  // namespace afsim
