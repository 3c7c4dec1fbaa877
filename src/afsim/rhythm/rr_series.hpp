#pragma once
// A recorded RR series: the intervals of an RR file (input/rr_file.hpp) in s, where they came
// from (path, SHA-256 and size of the file, so that a run can be reproduced), and their
// statistics. RhythmKind::recorded plays it back (RecordedRrGenerator, rr_generator.hpp).
//
// The statistics are computed where a series is made (input/rr_file.hpp, rr_series_statistics):
// mean, sample SD (n - 1 denominator; NaN for one interval), cv = SD / mean, min, max.
#include <cstdint>
#include <string>
#include <vector>

namespace afsim {

struct RrSeriesStatistics {
  std::int64_t count = 0;
  double mean_s = 0;
  double sd_s = 0;
  double cv = 0;
  double min_s = 0;
  double max_s = 0;
};

struct RrSeries {
  std::string source;  ///< the file (as resolved by the config loader) or another source name
  std::vector<double> intervals_s;
  std::string sha256;            ///< SHA-256 of the file's bytes, 64 lowercase hex digits
  std::uint64_t size_bytes = 0;  ///< size of the file
  RrSeriesStatistics statistics;
};

}  // namespace afsim
