// The Gauss-Newton uncertainty and the posterior samples (src/afsim/calibration/uncertainty.hpp)
// on hand-made Jacobians: no simulation, every number computed by hand in the comments.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "afsim/calibration/calibration_file.hpp"
#include "afsim/calibration/fit.hpp"
#include "afsim/calibration/uncertainty.hpp"

namespace afsim {
namespace {

/// Two parameters (E_active linear in [0.5, 10], arterioles_R log in [0.05, 5]), three
/// targets; only the file's parameters and bounds matter here.
CalibrationFile two_parameters() {
  return load_calibration_text(R"(base = "anselmino2015-af"
beats = 20
hr_bpm = [75]
[[parameter]]
key = "heart.lv.E_active_mmHg_per_ml"
lower = 0.5
upper = 10
[[parameter]]
key = "systemic.arterioles_R_mmHg_s_per_ml"
lower = 0.05
upper = 5
scale = "log"
[[target]]
index = "SV"
value = 60
sd = 3
[[target]]
index = "P_sas"
value = 100
sd = 5
[[target]]
index = "EF"
value = 60
sd = 3
)",
                               "cal.toml");
}

FitResult at(std::vector<double> estimate, std::vector<double> jacobian) {
  FitResult r;
  r.estimate = std::move(estimate);
  r.jacobian = std::move(jacobian);
  return r;
}

TEST(Uncertainty, CorrelatedPairByHand) {
  const CalibrationFile f = two_parameters();
  // J = [[1, 0], [1, 1], [0, 0]]: J^T J = [[2, 1], [1, 1]], its inverse [[1, -1], [-1, 2]]:
  // SDs 1 and sqrt 2, correlation -1/sqrt 2. Scaled to unit diagonal: [[1, c], [c, 1]] with
  // c = 1/sqrt 2, eigenvalues 1 -+ c, condition (1 + c)/(1 - c) = 5.828.
  const ParameterUncertainty u = gauss_newton_uncertainty(f, at({5.0, 0.5}, {1, 0, 1, 1, 0, 0}));
  EXPECT_NEAR(u.sd[0], 1.0, 1e-12);
  EXPECT_NEAR(u.sd[1], std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(u.correlation[1], -1 / std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(u.correlation[2], -1 / std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(u.covariance[0], 1.0, 1e-12);
  EXPECT_NEAR(u.covariance[1], -1.0, 1e-12);
  EXPECT_NEAR(u.covariance[3], 2.0, 1e-12);
  EXPECT_NEAR(u.condition, (1 + 1 / std::sqrt(2.0)) / (1 - 1 / std::sqrt(2.0)), 1e-9);
  EXPECT_TRUE(u.identifiable);
  EXPECT_FALSE(u.at_bound[0] || u.at_bound[1]);
  // Linear: 5 -+ 1.96. The log parameter's interval is symmetric in ln x: 0.5 exp(-+1.96 sqrt 2
  // / 0.5) = [0.00196, 127.5] before clipping to the bounds [0.05, 5].
  EXPECT_NEAR(u.lower95[0], 5 - 1.959964, 1e-6);
  EXPECT_NEAR(u.upper95[0], 5 + 1.959964, 1e-6);
  EXPECT_DOUBLE_EQ(u.lower95[1], 0.05);
  EXPECT_DOUBLE_EQ(u.upper95[1], 5.0);
}

TEST(Uncertainty, LogIntervalIsSymmetricInTheLogarithm) {
  const CalibrationFile f = two_parameters();
  // J = diag(2, 10) (and a zero row): SDs 0.5 and 0.1. At x = 0.5 the SD of ln x is 0.2, so
  // the interval is 0.5 exp(-+1.96 * 0.2) = [0.337854, 0.739964].
  const ParameterUncertainty u = gauss_newton_uncertainty(f, at({5.0, 0.5}, {2, 0, 0, 10, 0, 0}));
  EXPECT_NEAR(u.sd[1], 0.1, 1e-12);
  EXPECT_NEAR(u.lower95[1], 0.5 * std::exp(-1.959964 * 0.2), 1e-6);
  EXPECT_NEAR(u.upper95[1], 0.5 * std::exp(1.959964 * 0.2), 1e-6);
  EXPECT_NEAR(u.lower95[1], 0.337854, 1e-6);
  EXPECT_NEAR(u.upper95[1], 0.739964, 1e-6);
  EXPECT_DOUBLE_EQ(u.correlation[1], 0.0);
  EXPECT_NEAR(u.condition, 1.0, 1e-12);
}

TEST(Uncertainty, AParameterAtABoundIsHeldThereWithAOneSidedInterval) {
  const CalibrationFile f = two_parameters();
  // E_active at its lower bound 0.5. J = [[1, 0], [1, 1], [0, 0]] as above. The free parameter's
  // SD comes from its own column only (E_active held): 1/sqrt((J^T J)_22) = 1; E_active's is its
  // conditional SD 1/sqrt((J^T J)_11) = 1/sqrt 2, its interval [0.5, 0.5 + 1.645/sqrt 2].
  const ParameterUncertainty u = gauss_newton_uncertainty(f, at({0.5, 0.5}, {1, 0, 1, 1, 0, 0}));
  EXPECT_TRUE(u.at_bound[0]);
  EXPECT_FALSE(u.at_bound[1]);
  EXPECT_NEAR(u.sd[0], 1 / std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(u.sd[1], 1.0, 1e-12);
  EXPECT_DOUBLE_EQ(u.lower95[0], 0.5);
  EXPECT_NEAR(u.upper95[0], 0.5 + 1.644854 / std::sqrt(2.0), 1e-6);
  EXPECT_TRUE(std::isnan(u.correlation[1]));
  EXPECT_DOUBLE_EQ(u.correlation[0], 1.0);
  EXPECT_DOUBLE_EQ(u.covariance[0], 0.0);  // held: no spread in the samples
  EXPECT_NEAR(u.covariance[3], 1.0, 1e-12);
  // Identifiability still looks at both: the condition of the full matrix (5.828).
  EXPECT_NEAR(u.condition, 5.828427, 1e-6);
}

TEST(Uncertainty, ASingularJacobianHasInfiniteSdsAndNoSamples) {
  const CalibrationFile f = two_parameters();
  // Two equal columns: only the sum is seen.
  const FitResult r = at({5.0, 0.5}, {1, 1, 2, 2, 0, 0});
  const ParameterUncertainty u = gauss_newton_uncertainty(f, r);
  EXPECT_TRUE(u.singular);
  EXPECT_FALSE(u.identifiable);
  EXPECT_TRUE(std::isinf(u.sd[0]));
  EXPECT_NE(weakest_direction_words(f, u).find("trade off"), std::string::npos);
  EXPECT_THROW(posterior_samples(f, r.estimate, u, 10, 1), std::runtime_error);
}

TEST(PosteriorSamples, HaveTheEstimateAndCovarianceOfTheLaplaceApproximation) {
  const CalibrationFile f = two_parameters();
  // Covariance [[0.01, -0.01], [-0.01, 0.02]] in (E_active, arterioles_R): J^T J its inverse,
  // [[200, 100], [100, 100]] = J^T J for J = [[10, 0], [10, 10], [0, 0]].
  const FitResult r = at({5.0, 1.0}, {10, 0, 10, 10, 0, 0});
  const ParameterUncertainty u = gauss_newton_uncertainty(f, r);
  const std::size_t n = 20000;
  const auto s = posterior_samples(f, r.estimate, u, n, 7);
  ASSERT_EQ(s.size(), n);
  // E_active is linear: its samples' mean and SD. arterioles_R is log: ln x has mean ln 1 = 0,
  // SD 0.1414 / 1 (delta method), and the correlation of (x, ln y) is -1/sqrt 2.
  double m0 = 0, m1 = 0;
  for (const auto& x : s) m0 += x[0], m1 += std::log(x[1]);
  m0 /= n, m1 /= n;
  double v0 = 0, v1 = 0, c01 = 0;
  for (const auto& x : s) {
    v0 += (x[0] - m0) * (x[0] - m0);
    v1 += (std::log(x[1]) - m1) * (std::log(x[1]) - m1);
    c01 += (x[0] - m0) * (std::log(x[1]) - m1);
  }
  v0 /= n - 1, v1 /= n - 1, c01 /= n - 1;
  // Standard errors with n = 20000: a mean to 0.1 / 141 = 7e-4, a variance to 1 % (sqrt(2/n)).
  EXPECT_NEAR(m0, 5.0, 3e-3);
  EXPECT_NEAR(m1, 0.0, 4e-3);
  EXPECT_NEAR(v0, 0.01, 0.01 * 0.04);
  EXPECT_NEAR(v1, 0.02, 0.02 * 0.04);
  EXPECT_NEAR(c01 / std::sqrt(v0 * v1), -1 / std::sqrt(2.0), 0.02);
  // The same seed, the same sets; another seed, others.
  EXPECT_EQ(posterior_samples(f, r.estimate, u, 5, 7),
            std::vector<std::vector<double>>(s.begin(), s.begin() + 5));
  EXPECT_NE(posterior_samples(f, r.estimate, u, 5, 8)[0], s[0]);
}

TEST(PosteriorSamples, StayInsideTheBoundsAndHoldAParameterAtItsBound) {
  const CalibrationFile f = two_parameters();
  // E_active at 0.5 (its lower bound): held. arterioles_R near its upper bound 5 with SD 1 in
  // ln x: about half the draws fall above 5 and are drawn again.
  const FitResult r = at({0.5, 4.0}, {1, 0, 0, 4, 0, 0});
  const ParameterUncertainty u = gauss_newton_uncertainty(f, r);
  const auto s = posterior_samples(f, r.estimate, u, 2000, 3);
  for (const auto& x : s) {
    EXPECT_EQ(x[0], 0.5);
    EXPECT_GE(x[1], 0.05);
    EXPECT_LE(x[1], 5.0);
  }
}

}  // namespace
}  // namespace afsim
