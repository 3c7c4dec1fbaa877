// Tests of the RR histogram and the analytic RR densities (rr_histogram.hpp) against hand
// counts and the closed-form densities.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "afsim/figures/rr_histogram.hpp"
#include "afsim/input/rr_file.hpp"
#include "afsim/rhythm/af_rr_law.hpp"
#include "afsim/rhythm/emg_distribution.hpp"

namespace afsim {
namespace {

constexpr double kPi = 3.14159265358979323846;

RhythmParameters af_rhythm() {
  RhythmParameters r;
  r.kind = RhythmKind::af;
  r.af_cv = 0.24;
  r.af_gamma_slope_per_s2 = -9.2;
  r.af_gamma_intercept_per_s = 14.6;
  r.af_exponential_variance_share = 0.5175;
  return r;
}

TEST(RrHistogram, CountsTenMillisecondBins) {
  // Values away from bin edges: 0.805 in [0.80, 0.81), 0.815 and 0.8149 in [0.81, 0.82),
  // 0.905 in [0.90, 0.91).
  const RrHistogram h = rr_histogram({0.815, 0.805, 0.905, 0.8149}, "t");
  EXPECT_EQ(h.first_bin, 80);
  ASSERT_EQ(h.counts.size(), 11u);
  EXPECT_EQ(h.counts[0], 1);
  EXPECT_EQ(h.counts[1], 2);
  EXPECT_EQ(h.counts[10], 1);
  for (std::size_t b = 2; b < 10; ++b) EXPECT_EQ(h.counts[b], 0) << b;
  EXPECT_EQ(h.n, 4u);
  EXPECT_DOUBLE_EQ(h.min_s, 0.805);
  EXPECT_DOUBLE_EQ(h.max_s, 0.905);

  // Rows: an empty bin each side, density = count / (4 * 0.01) = 25 per count; integral 1.
  std::istringstream rows(rr_histogram_rows(h));
  std::vector<std::vector<double>> r;
  double left = 0, right = 0, count = 0, density = 0, area = 0;
  while (rows >> left >> right >> count >> density) {
    r.push_back({left, right, count, density});
    area += density * (right - left);
  }
  ASSERT_EQ(r.size(), 13u);
  EXPECT_NEAR(r.front()[0], 0.79, 1e-12);
  EXPECT_EQ(r.front()[2], 0);
  EXPECT_NEAR(r[2][0], 0.81, 1e-12);
  EXPECT_EQ(r[2][2], 2);
  EXPECT_NEAR(r[2][3], 50.0, 1e-9);
  EXPECT_NEAR(r.back()[0], 0.91, 1e-12);
  EXPECT_EQ(r.back()[2], 0);
  EXPECT_NEAR(area, 1.0, 1e-9);
}

TEST(RrHistogram, RejectsBadIntervals) {
  EXPECT_THROW(rr_histogram({}, "t"), std::runtime_error);
  try {
    rr_histogram({0.8, -0.1}, "beats.csv");
    FAIL() << "expected an exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "beats.csv: RR_s value -0.1 is not a positive number");
  }
  EXPECT_THROW(rr_histogram({0.8, std::nan("")}, "t"), std::runtime_error);
  EXPECT_THROW(rr_histogram({0.01, 2000.0}, "t"), std::runtime_error) << "200000 bins";
}

TEST(RrDensity, AfIsTheEmgOfTheRateLaw) {
  const RrDensity d = rr_density(af_rhythm(), 75);
  ASSERT_TRUE(d.pdf);
  const EmgDistribution e = EmgDistribution::from_rate_law(0.8, 0.24, -9.2, 14.6);
  EXPECT_DOUBLE_EQ(d.mean_s, 0.8);
  EXPECT_DOUBLE_EQ(d.sd_s, e.sd_s());
  EXPECT_NEAR(d.sd_s, 0.192, 1e-12) << "cv * mean";
  for (double x : {0.3, 0.6, 0.8, 1.2, 2.0}) EXPECT_DOUBLE_EQ(d.pdf(x), e.pdf(x)) << x;
  RhythmParameters outside = af_rhythm();
  outside.af_cv = 0.05;
  EXPECT_THROW(rr_density(outside, 75), std::invalid_argument);
}

TEST(RrDensity, AfFollowsTheRhythmsAfLaw) {
  // scarsoglio2014 does not exist at 180 bpm; exponential_share does (gamma = 1/(sqrt(s) cv mu)).
  RhythmParameters r = af_rhythm();
  EXPECT_THROW(rr_density(r, 180), std::invalid_argument);
  r.af_law = AfRrLaw::exponential_share;
  const RrDensity d = rr_density(r, 180);
  ASSERT_TRUE(d.pdf);
  const EmgDistribution e = af_rr_distribution(r, 60.0 / 180);
  EXPECT_NEAR(e.gamma_per_s, 1.0 / (std::sqrt(0.5175) * 0.24 / 3), 1e-9);
  EXPECT_DOUBLE_EQ(d.pdf(0.35), e.pdf(0.35));
  EXPECT_NEAR(d.sd_s, 0.24 / 3, 1e-12);
}

TEST(RrDensity, NsrIsGaussianAndFixedOrRecordedHaveNone) {
  RhythmParameters r;
  r.kind = RhythmKind::nsr;
  r.nsr_cv = 0.075;
  const RrDensity d = rr_density(r, 60);
  ASSERT_TRUE(d.pdf);
  const double sigma = 0.075;
  EXPECT_DOUBLE_EQ(d.sd_s, sigma);
  EXPECT_NEAR(d.pdf(1.0), 1.0 / (sigma * std::sqrt(2 * kPi)), 1e-12);
  EXPECT_NEAR(d.pdf(1.0 + sigma), d.pdf(1.0) * std::exp(-0.5), 1e-12);
  r.nsr_cv = 0;
  EXPECT_FALSE(rr_density(r, 60).pdf) << "no spread, no density";
  r.kind = RhythmKind::fixed;
  EXPECT_FALSE(rr_density(r, 60).pdf);
  EXPECT_DOUBLE_EQ(rr_density(r, 60).mean_s, 1.0);
  EXPECT_EQ(rr_density(r, 60).title, "fixed RR");
  r.kind = RhythmKind::recorded;
  // A recorded rhythm is its series: without one it has no generator, with one no density.
  EXPECT_THROW(rr_density(r, 60), std::invalid_argument);
  r.recorded = std::make_shared<const RrSeries>(
      rr_series_from_intervals({0.9, 1.1}, "two", "two intervals"));
  const RrDensity rec = rr_density(r, 60);
  EXPECT_FALSE(rec.pdf);
  EXPECT_TRUE(rec.recorded);
  EXPECT_EQ(rec.title, "recorded RR");
}

TEST(RrDensity, TheLawsNamesComeFromTheGenerator) {
  RhythmParameters r;
  r.kind = RhythmKind::nsr;
  r.nsr_cv = 0.075;
  const RrDensity nsr = rr_density(r, 60);
  EXPECT_EQ(nsr.title, "sinus rhythm");
  EXPECT_EQ(nsr.name, "Gaussian");
  EXPECT_EQ(nsr.key, "Gaussian");
  EXPECT_FALSE(nsr.recorded);
  r = af_rhythm();
  const RrDensity af = rr_density(r, 75);
  EXPECT_EQ(af.title, "AF");
  EXPECT_EQ(af.name, "EMG rate law");
  EXPECT_EQ(af.key, "EMG");
  EXPECT_EQ(af.detail, std::string("EMG, rhythm.af_law = ") + to_string(r.af_law));
}

}  // namespace
}  // namespace afsim
