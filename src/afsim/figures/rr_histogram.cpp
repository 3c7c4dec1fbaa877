// RR histograms and analytic RR densities (see rr_histogram.hpp).
#include "afsim/figures/rr_histogram.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "afsim/figures/gnuplot_script.hpp"
#include "afsim/rhythm/rr_generator.hpp"

namespace afsim {

RrHistogram rr_histogram(const std::vector<double>& rr, const std::string& label, double bin_s) {
  using gnuplot::num;
  if (rr.empty()) throw std::runtime_error(label + ": no RR intervals");
  RrHistogram h;
  h.bin_s = bin_s;
  for (double v : rr)
    if (!std::isfinite(v) || v <= 0)
      throw std::runtime_error(label + ": RR_s value " + num(v) + " is not a positive number");
  h.min_s = *std::min_element(rr.begin(), rr.end());
  h.max_s = *std::max_element(rr.begin(), rr.end());
  h.first_bin = static_cast<long>(std::floor(h.min_s / bin_s));
  const long last = static_cast<long>(std::floor(h.max_s / bin_s));
  if (last - h.first_bin > 100'000)
    throw std::runtime_error(label + ": RR_s spans " + num(h.min_s) + " to " + num(h.max_s) +
                             " s, too wide for a histogram");
  h.counts.assign(static_cast<std::size_t>(last - h.first_bin + 1), 0);
  for (double v : rr) {
    const long k = std::clamp(static_cast<long>(std::floor(v / bin_s)), h.first_bin, last);
    ++h.counts[static_cast<std::size_t>(k - h.first_bin)];
  }
  h.n = rr.size();
  return h;
}

std::string rr_histogram_rows(const RrHistogram& h) {
  using gnuplot::num;
  std::ostringstream s;
  const double norm = 1.0 / (static_cast<double>(h.n) * h.bin_s);
  const auto row = [&](long k, long count) {
    s << num(static_cast<double>(k) * h.bin_s) << ' ' << num(static_cast<double>(k + 1) * h.bin_s)
      << ' ' << count << ' ' << num(static_cast<double>(count) * norm) << '\n';
  };
  row(h.first_bin - 1, 0);
  for (std::size_t b = 0; b < h.counts.size(); ++b)
    row(h.first_bin + static_cast<long>(b), h.counts[b]);
  row(h.first_bin + static_cast<long>(h.counts.size()), 0);
  return s.str();
}

RrDensity rr_density(const RhythmParameters& r, double hr_bpm) {
  RhythmParameters at = r;
  at.hr_bpm = hr_bpm;
  const std::unique_ptr<RrGenerator> g = make_rr_generator(at, 0, 0);
  RrDensity d;
  d.mean_s = 60.0 / hr_bpm;
  d.title = g->title();
  d.recorded = g->recorded();
  if (const auto law = g->law()) {
    d.pdf = law->pdf;
    d.sd_s = law->sd_s;
    d.name = law->name;
    d.key = law->key;
    d.detail = law->detail;
  }
  return d;
}

}  // namespace afsim
