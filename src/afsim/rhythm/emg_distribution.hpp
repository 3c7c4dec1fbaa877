#pragma once
// Exponentially modified Gaussian (EMG) model of AF RR intervals (docs/model.md section 7.2).
//
//   RR = X + Y,  X ~ N(mu_G, sigma_G^2) [s],  Y ~ Exp(gamma) [gamma in 1/s, mean 1/gamma s]
//
// Rate law (Scarsoglio et al. 2014), from the mean RR mu [s] and the coefficient of variation cv:
//   gamma   = slope * mu + intercept      slope = -9.2 1/s^2, intercept = 14.6 1/s
//   sigma   = cv * mu                     total RR standard deviation [s]
//   sigma_G = sqrt(sigma^2 - 1/gamma^2)   [s]
//   mu_G    = mu - 1/gamma                [s]
// Admissible only where gamma > 0 and sigma^2 > 1/gamma^2, i.e. cv * mu * gamma(mu) > 1; for
// cv = 0.24 this is HR = 60/mu in about (49.4, 160.8) bpm.
//
// Moments: mean mu_G + 1/gamma, variance sigma_G^2 + 1/gamma^2, skewness 2 / (gamma sigma)^3,
// excess kurtosis 6 / (gamma sigma)^4.
// Density: f(x) = (gamma/2) exp((gamma/2)(2 mu_G + gamma sigma_G^2 - 2x))
//                 * erfc((mu_G + gamma sigma_G^2 - x) / (sqrt(2) sigma_G))   [1/s]
#include <utility>

namespace afsim {

struct EmgDistribution {
  double mean_s = 0;         ///< mu, mean RR
  double cv = 0;             ///< sigma / mu
  double gamma_per_s = 0;    ///< rate of the exponential component
  double mu_gauss_s = 0;     ///< mean of the Gaussian component
  double sigma_gauss_s = 0;  ///< standard deviation of the Gaussian component

  /// Applies the rate law above. Throws std::invalid_argument (message with the mean RR, the
  /// heart rate 60/mu and the admissible heart-rate range) when gamma <= 0 or
  /// sigma^2 - 1/gamma^2 <= 0, or when an input is not finite / mean or cv is not positive.
  static EmgDistribution from_rate_law(double mean_rr_s, double cv, double gamma_slope_per_s2,
                                       double gamma_intercept_per_s);

  /// The moments below are computed from (gamma, sigma_G), not from the stored cv.
  double sd_s() const;         ///< sqrt(sigma_G^2 + 1/gamma^2)
  double variance_s2() const;  ///< sigma_G^2 + 1/gamma^2
  double skewness() const;     ///< 2 / (gamma sd)^3
  /// Probability density at rr_s [1/s]. Finite (never NaN) for every finite rr_s: for large
  /// erfc arguments the equivalent form (gamma/2) exp(-(x - mu_G)^2 / (2 sigma_G^2)) erfcx(z) is
  /// used, so exp(+large) * erfc(large) = inf * 0 never occurs.
  double pdf(double rr_s) const;
};

/// Open heart-rate interval (lo_bpm, hi_bpm) on which the rate law gives gamma > 0 and
/// sigma_G^2 > 0, for the given cv and gamma = slope * mu + intercept. Found by bisection on mu.
/// If the admissible set in mu is unbounded above (slope >= 0), lo_bpm is 0. Throws
/// std::invalid_argument if the inputs are not finite, cv <= 0, or no heart rate is admissible.
std::pair<double, double> emg_admissible_hr_range_bpm(double cv, double gamma_slope_per_s2,
                                                      double gamma_intercept_per_s);

}  // namespace afsim
