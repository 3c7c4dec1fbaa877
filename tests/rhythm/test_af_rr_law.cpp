// Tests of the AF RR laws (rhythm/af_rr_law.hpp, `rhythm.af_law`): each law's EMG parameters
// against hand-computed values, the mean and cv of every law, the heart-rate ranges where each
// exists, the sample moments of draws, and the error text naming the law for AF at any rate.
//
// Hand values (Python, double precision, cv = 0.24, a = -9.2 1/s^2, b = 14.6 1/s):
//   location, 50 bpm (mu = 1.2 s): gamma = ((b + a mu) + sqrt((b + a mu)^2 - 4a)) / 2 with
//     b + a mu = 3.56: gamma = 5.296873611604489, mu_G = 1.0112093900429904,
//     sigma_G = 0.21749047241674807; check mu_G + 1/(b + a mu_G) = 1.2.
//   location, 130 bpm: gamma = 11.176967455457179, mu_G = 0.37206875484161084,
//     sigma_G = 0.065306922058742.
//   constant 7.24 1/s: 50 bpm mu_G = 1.061878453038674, sigma_G = 0.2527181003905542;
//     90 bpm mu_G = 0.5285451197053407, sigma_G = 0.08076161380885238.
//   share 0.5175: 40 bpm gamma = 3.861378038093978, mu_G = 1.2410250977411132,
//     sigma_G = 0.2500639918100965; 170 bpm gamma = 16.410856661899405,
//     mu_G = 0.2920059053508502, sigma_G = 0.058838586308257994; skewness 2 s^1.5 =
//     0.7445528439942997 at every rate.
//   ranges: location 34.344817909100364 < HR < 175.89518209089962 bpm (roots of
//     a x^2 + b x - (1/cv - 1) mapped by mu = x + 1/(a x + b)); constant HR < 60 cv gamma =
//     104.256 bpm.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "afsim/input/config_loader.hpp"
#include "afsim/model/parameters.hpp"
#include "afsim/rhythm/af_rr_law.hpp"
#include "afsim/rhythm/emg_distribution.hpp"
#include "afsim/rhythm/rr_generator.hpp"
#include "support/sample_moments.hpp"

namespace afsim {
namespace {

using testing_support::draw;
using testing_support::emg_standard_errors;
using testing_support::sample_moments;

constexpr double kCv = 0.24;
constexpr double kSlope = -9.2;      // 1/s^2
constexpr double kIntercept = 14.6;  // 1/s
constexpr double kTol = 1e-9;

RhythmParameters af_rhythm(AfRrLaw law, double hr_bpm) {
  RhythmParameters r;
  r.kind = RhythmKind::af;
  r.af_law = law;
  r.hr_bpm = hr_bpm;
  r.af_cv = kCv;
  r.af_gamma_slope_per_s2 = kSlope;
  r.af_gamma_intercept_per_s = kIntercept;
  r.af_gamma_constant_per_s = 7.24;
  r.af_exponential_variance_share = 0.5175;
  r.rr_min_s = 0.0;
  return r;
}

EmgDistribution law_at(AfRrLaw law, double hr_bpm) {
  return af_rr_distribution(af_rhythm(law, hr_bpm), 60.0 / hr_bpm);
}

struct Expected {
  AfRrLaw law;
  double hr_bpm, gamma_per_s, mu_gauss_s, sigma_gauss_s;
};

std::string what_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST(AfRrLaw, EmgParametersMatchHandComputedValues) {
  const Expected cases[] = {
      {AfRrLaw::scarsoglio2014, 50, 3.56, 0.9191011235955056, 0.06355958806264085},
      {AfRrLaw::scarsoglio2014, 130, 10.353846153846153, 0.36495599497085385, 0.05423697665729567},
      {AfRrLaw::scarsoglio2014_location, 50, 5.296873611604489, 1.0112093900429904,
       0.21749047241674807},
      {AfRrLaw::scarsoglio2014_location, 130, 11.176967455457179, 0.37206875484161084,
       0.065306922058742},
      {AfRrLaw::constant_gamma, 50, 7.24, 1.061878453038674, 0.2527181003905542},
      {AfRrLaw::constant_gamma, 90, 7.24, 0.5285451197053407, 0.08076161380885238},
      {AfRrLaw::exponential_share, 40, 3.861378038093978, 1.2410250977411132, 0.2500639918100965},
      {AfRrLaw::exponential_share, 170, 16.410856661899405, 0.2920059053508502,
       0.058838586308257994},
  };
  for (const Expected& c : cases) {
    SCOPED_TRACE(std::string(to_string(c.law)) + " at " + std::to_string(c.hr_bpm) + " bpm");
    const EmgDistribution d = law_at(c.law, c.hr_bpm);
    EXPECT_NEAR(d.gamma_per_s, c.gamma_per_s, kTol);
    EXPECT_NEAR(d.mu_gauss_s, c.mu_gauss_s, kTol);
    EXPECT_NEAR(d.sigma_gauss_s, c.sigma_gauss_s, kTol);
  }
  // The location reading satisfies its defining equation gamma = a mu_G + b.
  for (double hr : {50.0, 130.0}) {
    const EmgDistribution d = law_at(AfRrLaw::scarsoglio2014_location, hr);
    EXPECT_NEAR(d.gamma_per_s, kSlope * d.mu_gauss_s + kIntercept, 1e-12);
  }
  // The share law's skewness 2 s^1.5 does not depend on the rate.
  for (double hr : {40.0, 75.0, 170.0})
    EXPECT_NEAR(law_at(AfRrLaw::exponential_share, hr).skewness(), 0.7445528439942997, 1e-12);
}

TEST(AfRrLaw, DefaultLawIsTheRateLawBitForBit) {
  for (double hr : {50.0, 70.0, 75.0, 90.0, 110.0, 130.0, 160.0}) {
    const EmgDistribution d = law_at(AfRrLaw::scarsoglio2014, hr);
    const EmgDistribution e = EmgDistribution::from_rate_law(60.0 / hr, kCv, kSlope, kIntercept);
    EXPECT_EQ(d.gamma_per_s, e.gamma_per_s);
    EXPECT_EQ(d.mu_gauss_s, e.mu_gauss_s);
    EXPECT_EQ(d.sigma_gauss_s, e.sigma_gauss_s);
    EXPECT_EQ(d.mean_s, e.mean_s);
  }
}

TEST(AfRrLaw, EveryLawHasTheMeanAndCvItIsGiven) {
  const AfRrLaw laws[] = {AfRrLaw::scarsoglio2014, AfRrLaw::scarsoglio2014_location,
                          AfRrLaw::constant_gamma, AfRrLaw::exponential_share};
  for (AfRrLaw law : laws) {
    for (double hr : {50.0, 60.0, 75.0, 90.0, 100.0}) {  // inside every law's range
      SCOPED_TRACE(std::string(to_string(law)) + " at " + std::to_string(hr) + " bpm");
      const double mu = 60.0 / hr;
      const EmgDistribution d = law_at(law, hr);
      EXPECT_EQ(d.mean_s, mu);
      EXPECT_EQ(d.cv, kCv);
      EXPECT_NEAR(d.mu_gauss_s + 1.0 / d.gamma_per_s, mu, 1e-15 * mu * 4);
      EXPECT_NEAR(d.sd_s() / mu, kCv, 1e-14);
    }
  }
}

TEST(AfRrLaw, HeartRateRangesWhereEachLawExists) {
  const auto sc = af_rr_law_hr_range_bpm(af_rhythm(AfRrLaw::scarsoglio2014, 75));
  EXPECT_NEAR(sc.first, 49.43, 0.01);
  EXPECT_NEAR(sc.second, 160.81, 0.01);
  const auto loc = af_rr_law_hr_range_bpm(af_rhythm(AfRrLaw::scarsoglio2014_location, 75));
  EXPECT_NEAR(loc.first, 34.344817909100364, kTol);
  EXPECT_NEAR(loc.second, 175.89518209089962, kTol);
  const auto cg = af_rr_law_hr_range_bpm(af_rhythm(AfRrLaw::constant_gamma, 75));
  EXPECT_EQ(cg.first, 0.0);
  EXPECT_NEAR(cg.second, 104.256, kTol);
  const auto es = af_rr_law_hr_range_bpm(af_rhythm(AfRrLaw::exponential_share, 75));
  EXPECT_EQ(es.first, 0.0);
  EXPECT_EQ(es.second, std::numeric_limits<double>::infinity());

  // The distribution exists just inside each finite bound and not just outside.
  const std::pair<AfRrLaw, std::pair<double, double>> bounded[] = {
      {AfRrLaw::scarsoglio2014, sc},
      {AfRrLaw::scarsoglio2014_location, loc},
      {AfRrLaw::constant_gamma, {0.0, cg.second}}};
  for (const auto& [law, range] : bounded) {
    SCOPED_TRACE(to_string(law));
    for (double bound : {range.first, range.second}) {
      if (bound == 0.0) continue;
      const double inside = bound == range.first ? bound * (1 + 1e-6) : bound * (1 - 1e-6);
      const double outside = bound == range.first ? bound * (1 - 1e-6) : bound * (1 + 1e-6);
      EXPECT_NO_THROW(law_at(law, inside)) << inside;
      EXPECT_THROW(law_at(law, outside), std::invalid_argument) << outside;
    }
  }
  for (double hr : {5.0, 20.0, 40.0, 170.0, 250.0, 400.0})
    EXPECT_NO_THROW(law_at(AfRrLaw::exponential_share, hr)) << hr;
  // A slope of 0 makes the location reading a constant gamma = b.
  RhythmParameters flat = af_rhythm(AfRrLaw::scarsoglio2014_location, 75);
  flat.af_gamma_slope_per_s2 = 0.0;
  EXPECT_NEAR(af_rr_law_hr_range_bpm(flat).second, 60 * kCv * kIntercept, kTol);
  EXPECT_EQ(af_rr_distribution(flat, 0.8).gamma_per_s, kIntercept);
}

TEST(AfRrLaw, InvalidLawParametersAreRefused) {
  RhythmParameters r = af_rhythm(AfRrLaw::scarsoglio2014_location, 75);
  r.af_gamma_slope_per_s2 = 1.0;  // two or no roots
  EXPECT_THROW(af_rr_distribution(r, 0.8), std::invalid_argument);
  EXPECT_THROW(af_rr_law_hr_range_bpm(r), std::invalid_argument);
  r = af_rhythm(AfRrLaw::constant_gamma, 75);
  r.af_gamma_constant_per_s = 0.0;
  EXPECT_THROW(af_rr_distribution(r, 0.8), std::invalid_argument);
  EXPECT_THROW(af_rr_law_hr_range_bpm(r), std::invalid_argument);
  r = af_rhythm(AfRrLaw::exponential_share, 75);
  for (double s : {0.0, -0.1, 1.5, std::numeric_limits<double>::quiet_NaN()}) {
    r.af_exponential_variance_share = s;
    EXPECT_THROW(af_rr_distribution(r, 0.8), std::invalid_argument) << s;
    EXPECT_THROW(af_rr_law_hr_range_bpm(r), std::invalid_argument) << s;
  }
  // s = 1: all variance exponential, a shifted exponential (sigma_G = 0).
  r.af_exponential_variance_share = 1.0;
  const EmgDistribution d = af_rr_distribution(r, 0.8);
  EXPECT_EQ(d.sigma_gauss_s, 0.0);
  EXPECT_NEAR(1.0 / d.gamma_per_s, kCv * 0.8, 1e-15);
  EXPECT_THROW(af_rr_distribution(af_rhythm(AfRrLaw::exponential_share, 75), 0.0),
               std::invalid_argument);
}

TEST(AfRrLaw, OutOfRangeMessagesNameTheLawForAnyRate) {
  const std::string hint = "set rhythm.af_law = \"exponential_share\" for AF at any rate";
  // From the law itself (a programmatic caller, e.g. a study with its own base).
  const std::string sc = what_of([] { law_at(AfRrLaw::scarsoglio2014, 45); });
  EXPECT_NE(sc.find("(49.4, 160.8) bpm"), std::string::npos) << sc;
  EXPECT_NE(sc.find(hint), std::string::npos) << sc;
  const std::string cg = what_of([] { law_at(AfRrLaw::constant_gamma, 130); });
  EXPECT_NE(cg.find("constant_gamma"), std::string::npos) << cg;
  EXPECT_NE(cg.find("(0.0, 104.3) bpm"), std::string::npos) << cg;
  EXPECT_NE(cg.find(hint), std::string::npos) << cg;
  const std::string loc = what_of([] { law_at(AfRrLaw::scarsoglio2014_location, 30); });
  EXPECT_NE(loc.find("(34.3, 175.9) bpm"), std::string::npos) << loc;
  EXPECT_NE(loc.find(hint), std::string::npos) << loc;
  // From the configuration loader.
  for (const char* hr : {"rhythm.hr_bpm = 45", "rhythm.hr_bpm = 170"}) {
    ConfigRequest req;
    req.overrides = {hr};
    const std::string msg = what_of([&] { load_parameters(req); });
    EXPECT_NE(msg.find("rhythm.hr_bpm"), std::string::npos) << msg;
    EXPECT_NE(msg.find("49.4"), std::string::npos) << msg;
    EXPECT_NE(msg.find(hint), std::string::npos) << msg;
    req.overrides.push_back("rhythm.af_law = \"exponential_share\"");
    EXPECT_NO_THROW(load_parameters(req)) << hr;
  }
  ConfigRequest req;
  req.overrides = {"rhythm.hr_bpm = 130", "rhythm.af_law = \"constant_gamma\""};
  const std::string msg = what_of([&] { load_parameters(req); });
  EXPECT_NE(msg.find("constant_gamma"), std::string::npos) << msg;
  EXPECT_NE(msg.find(hint), std::string::npos) << msg;
}

// Draws of the new laws have the moments of their EMG: mean, SD and skewness within 4 asymptotic
// standard errors (tests/support/sample_moments.hpp) for n = 100000 (a false alarm about 1 in
// 10^4 per check; the seed is fixed, so the test is deterministic).
TEST(AfRrLaw, SampleMomentsOfTheNewLawsMatchTheory) {
  constexpr int n = 100000;
  const std::pair<AfRrLaw, double> cases[] = {{AfRrLaw::scarsoglio2014_location, 50},
                                              {AfRrLaw::scarsoglio2014_location, 130},
                                              {AfRrLaw::constant_gamma, 50},
                                              {AfRrLaw::exponential_share, 40},
                                              {AfRrLaw::exponential_share, 170}};
  std::uint64_t stream_id = 0;
  for (const auto& [law, hr] : cases) {
    SCOPED_TRACE(std::string(to_string(law)) + " at " + std::to_string(hr) + " bpm");
    const auto generator = make_rr_generator(af_rhythm(law, hr), 2025, stream_id++);
    const auto* emg = dynamic_cast<const EmgRrGenerator*>(generator.get());
    ASSERT_NE(emg, nullptr);
    const EmgDistribution& d = emg->distribution();
    EXPECT_EQ(d.gamma_per_s, law_at(law, hr).gamma_per_s);  // the factory uses the law
    const auto m = sample_moments(draw(*generator, n));
    const auto se = emg_standard_errors(d, n);
    EXPECT_NEAR(m.mean, 60.0 / hr, 4 * se.mean);
    EXPECT_NEAR(m.sd, kCv * 60.0 / hr, 4 * se.sd);
    EXPECT_NEAR(m.skewness, d.skewness(), 4 * se.skewness);
  }
}

}  // namespace
}  // namespace afsim
