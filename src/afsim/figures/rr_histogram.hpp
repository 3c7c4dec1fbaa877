#pragma once
// RR-interval histograms and the analytic RR density of a rhythm, for the RR figures (Fig 1
// of the study, rr_histogram of a run).
//
// Histogram: bins [k, k + 1) * bin_s (k integer, so the edges are the same in every figure),
// density = count / (n * bin_s) [1/s], which integrates to 1.
// Density of the rhythm law at mean RR mu = 60 / hr_bpm (docs/model.md section 7):
//   af   the EMG of the rhythm's AF RR law, af_rr_distribution(rhythm, mu) (rhythm/af_rr_law.hpp;
//        the default scarsoglio2014 is EmgDistribution::from_rate_law, bit for bit)
//   nsr  the Gaussian N(mu, (nsr_cv mu)^2) (none when nsr_cv = 0)
//   fixed, recorded  none
// Both ignore the refractory floor rr_min_s (redrawn draws below it), which removes a
// negligible tail at the study's rates.
#include <functional>
#include <string>
#include <vector>

#include "afsim/model/parameters.hpp"

namespace afsim {

inline constexpr double kRrHistogramBinS = 0.010;  ///< bin width of the RR figures [s]

struct RrHistogram {
  double bin_s = kRrHistogramBinS;
  long first_bin = 0;  ///< index of the first bin: [k, k + 1) * bin_s
  std::vector<long> counts;
  std::size_t n = 0;
  double min_s = 0, max_s = 0;
};

/// Histogram of `rr` (non-empty). Throws std::runtime_error starting with `label` for a value
/// that is not a positive number or a span of more than 100000 bins.
RrHistogram rr_histogram(const std::vector<double>& rr, const std::string& label,
                         double bin_s = kRrHistogramBinS);

/// Rows "left[s] right[s] count density[1/s]", one per bin, padded with an empty bin on each
/// side so that gnuplot's `steps` closes the outline.
std::string rr_histogram_rows(const RrHistogram& h);

struct RrDensity {
  std::function<double(double)> pdf;  ///< [1/s]; empty where the rhythm has no analytic law
  double mean_s = 0;                  ///< 60 / hr_bpm
  double sd_s = 0;                    ///< standard deviation of the law (0 without one)
  std::string name;                   ///< the law's name ("EMG rate law"; "" without one)
  std::string key;                    ///< its name in a figure's key ("EMG")
  std::string detail;                 ///< for a data file's comment
  std::string title;                  ///< the rhythm in words ("AF", "fixed RR")
  bool recorded = false;              ///< the intervals are a recording played back
};

/// The analytic RR density of `rhythm` at `hr_bpm`, as its generator states it
/// (rhythm/rr_generator.hpp: RrGenerator::law, title, recorded), so the figures do not switch
/// on the rhythm's kind. Throws std::invalid_argument where the rhythm cannot exist at hr_bpm
/// (the AF RR law outside its rates, a recorded rhythm without its series).
RrDensity rr_density(const RhythmParameters& rhythm, double hr_bpm);

}  // namespace afsim
