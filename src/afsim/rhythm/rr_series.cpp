#include "afsim/rhythm/rr_series.hpp"

#include <algorithm>
#include <limits>

#include "afsim/analysis/running_stats.hpp"

namespace afsim {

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

}  // namespace afsim
