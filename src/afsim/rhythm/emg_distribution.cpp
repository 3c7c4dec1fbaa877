#include "afsim/rhythm/emg_distribution.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>

namespace afsim {
namespace {

constexpr double kSecondsPerMinute = 60.0;

std::string format_double(const char* fmt, double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, fmt, value);
  return buffer;
}

/// Scaled complementary error function exp(z^2) erfc(z) for z >= 5, by the Laplace continued
/// fraction erfc(z) = exp(-z^2)/sqrt(pi) * 1/(z + (1/2)/(z + 1/(z + (3/2)/(z + ...)))),
/// evaluated backwards. 80 levels give full double precision for z >= 5.
double erfcx_large(double z) {
  constexpr double kInvSqrtPi = 0.56418958354775628695;
  if (std::isinf(z)) return 0.0;
  double t = z;
  for (int k = 80; k >= 1; --k) {
    t = z + 0.5 * static_cast<double>(k) / t;
  }
  return kInvSqrtPi / t;
}

/// q(mu) = cv * mu * gamma(mu) - 1; the rate law is admissible exactly where q > 0 (mu > 0).
double admissibility_margin(double mu_s, double cv, double slope, double intercept) {
  return cv * mu_s * (slope * mu_s + intercept) - 1.0;
}

/// Root of q on [a, b] with sign(q(a)) != sign(q(b)), by bisection to machine precision.
double bisect_margin(double a, double b, double cv, double slope, double intercept) {
  const bool a_positive = admissibility_margin(a, cv, slope, intercept) > 0.0;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (a + b);
    if (mid <= a || mid >= b) break;
    if ((admissibility_margin(mid, cv, slope, intercept) > 0.0) == a_positive) {
      a = mid;
    } else {
      b = mid;
    }
  }
  return 0.5 * (a + b);
}

}  // namespace

std::pair<double, double> emg_admissible_hr_range_bpm(double cv, double gamma_slope_per_s2,
                                                      double gamma_intercept_per_s) {
  const double slope = gamma_slope_per_s2;
  const double intercept = gamma_intercept_per_s;
  if (!std::isfinite(cv) || !std::isfinite(slope) || !std::isfinite(intercept) || !(cv > 0.0)) {
    throw std::invalid_argument(
        "emg_admissible_hr_range_bpm: cv must be positive and slope/intercept finite (cv " +
        format_double("%g", cv) + ", slope " + format_double("%g", slope) + " 1/s^2, intercept " +
        format_double("%g", intercept) + " 1/s)");
  }
  const auto none_admissible = [&]() {
    // "gamma = -45.6 * mu - 98.5", not "... * mu + -98.5".
    const std::string plus_intercept = intercept < 0.0 ? " - " + format_double("%g", -intercept)
                                                       : " + " + format_double("%g", intercept);
    return std::invalid_argument("EMG rate law gamma = " + format_double("%g", slope) + " * mu" +
                                 plus_intercept + " with cv " + format_double("%g", cv) +
                                 " is admissible at no heart rate");
  };
  if (slope < 0.0) {
    // q is a concave parabola in mu with q(0) = -1 and q(-intercept/slope) = -1 (gamma = 0).
    if (!(intercept > 0.0)) throw none_admissible();
    const double mu_vertex_s = -intercept / (2.0 * slope);
    const double mu_gamma_zero_s = -intercept / slope;
    if (!(admissibility_margin(mu_vertex_s, cv, slope, intercept) > 0.0)) throw none_admissible();
    const double mu_lo_s = bisect_margin(0.0, mu_vertex_s, cv, slope, intercept);
    const double mu_hi_s = bisect_margin(mu_vertex_s, mu_gamma_zero_s, cv, slope, intercept);
    return {kSecondsPerMinute / mu_hi_s, kSecondsPerMinute / mu_lo_s};
  }
  // slope >= 0: for mu > 0, q starts at -1 and, once positive, stays positive (convex or
  // linear); admissible mu is (root, inf). Bracket the root by doubling.
  if (slope == 0.0 && !(intercept > 0.0)) throw none_admissible();
  double mu_upper_s = 1.0;
  while (!(admissibility_margin(mu_upper_s, cv, slope, intercept) > 0.0)) {
    mu_upper_s *= 2.0;
    if (mu_upper_s > 1e300) throw none_admissible();
  }
  const double mu_lo_s = bisect_margin(0.0, mu_upper_s, cv, slope, intercept);
  return {0.0, kSecondsPerMinute / mu_lo_s};
}

EmgDistribution EmgDistribution::from_rate_law(double mean_rr_s, double cv,
                                               double gamma_slope_per_s2,
                                               double gamma_intercept_per_s) {
  if (!std::isfinite(mean_rr_s) || !(mean_rr_s > 0.0) || !std::isfinite(cv) || !(cv > 0.0) ||
      !std::isfinite(gamma_slope_per_s2) || !std::isfinite(gamma_intercept_per_s)) {
    throw std::invalid_argument(
        "EmgDistribution::from_rate_law: mean RR and cv must be positive and finite, slope and "
        "intercept finite (mean RR " +
        format_double("%g", mean_rr_s) + " s, cv " + format_double("%g", cv) + ", slope " +
        format_double("%g", gamma_slope_per_s2) + " 1/s^2, intercept " +
        format_double("%g", gamma_intercept_per_s) + " 1/s)");
  }
  const double gamma_per_s = gamma_slope_per_s2 * mean_rr_s + gamma_intercept_per_s;
  const double sigma_s = cv * mean_rr_s;
  const double sigma_gauss_sq_s2 =
      gamma_per_s > 0.0 ? sigma_s * sigma_s - 1.0 / (gamma_per_s * gamma_per_s) : 0.0;
  if (!(gamma_per_s > 0.0) || !(sigma_gauss_sq_s2 > 0.0)) {
    std::string range;
    try {
      const auto [lo_bpm, hi_bpm] =
          emg_admissible_hr_range_bpm(cv, gamma_slope_per_s2, gamma_intercept_per_s);
      range = "the rate law is admissible only for heart rates in (" +
              format_double("%.1f", lo_bpm) + ", " + format_double("%.1f", hi_bpm) + ") bpm";
    } catch (const std::invalid_argument&) {
      range = "the rate law is admissible at no heart rate";
    }
    const std::string why =
        !(gamma_per_s > 0.0)
            ? "gamma = " + format_double("%.4g", gamma_per_s) + " 1/s <= 0"
            : "sigma^2 - 1/gamma^2 = " + format_double("%.4g", sigma_gauss_sq_s2) +
                  " s^2 <= 0 (gamma = " + format_double("%.4g", gamma_per_s) +
                  " 1/s, sigma = cv * mu = " + format_double("%.4g", sigma_s) + " s)";
    throw std::invalid_argument(
        "EMG RR distribution undefined at mean RR " + format_double("%.4f", mean_rr_s) +
        " s (heart rate " + format_double("%.1f", kSecondsPerMinute / mean_rr_s) + " bpm): " + why +
        "; for cv " + format_double("%g", cv) + ", " + range);
  }
  EmgDistribution d;
  d.mean_s = mean_rr_s;
  d.cv = cv;
  d.gamma_per_s = gamma_per_s;
  d.mu_gauss_s = mean_rr_s - 1.0 / gamma_per_s;
  d.sigma_gauss_s = std::sqrt(sigma_gauss_sq_s2);
  return d;
}

double EmgDistribution::variance_s2() const {
  return sigma_gauss_s * sigma_gauss_s + 1.0 / (gamma_per_s * gamma_per_s);
}

double EmgDistribution::sd_s() const { return std::sqrt(variance_s2()); }

double EmgDistribution::skewness() const {
  const double gs = gamma_per_s * sd_s();
  return 2.0 / (gs * gs * gs);
}

double EmgDistribution::pdf(double rr_s) const {
  const double g = gamma_per_s;
  if (!(sigma_gauss_s > 0.0)) {
    // Degenerate Gaussian part: shifted exponential.
    return rr_s < mu_gauss_s ? 0.0 : g * std::exp(-g * (rr_s - mu_gauss_s));
  }
  const double s = sigma_gauss_s;
  const double a = rr_s - mu_gauss_s;
  const double z = (g * s * s - a) / (std::sqrt(2.0) * s);
  if (z < 5.0) {
    // Direct form. Its exponent equals z^2 - a^2/(2 s^2) <= z^2 < 25 for z >= 0 and is negative
    // for z < 0, so exp() cannot overflow and erfc(z) is in (0, 2].
    const double exponent = 0.5 * g * (g * s * s - 2.0 * a);
    return 0.5 * g * std::exp(exponent) * std::erfc(z);
  }
  // erfc(z) = exp(-z^2) erfcx(z); the exponents combine to -a^2 / (2 s^2).
  return 0.5 * g * std::exp(-a * a / (2.0 * s * s)) * erfcx_large(z);
}

}  // namespace afsim
