// The fit (src/afsim/calibration/fit.hpp) on a known truth: targets made by a run at parameter
// values set away from the preset; the fit from the preset's values recovers them. Small: 2
// parameters, 4 targets, 60 collected beats after 20 transient, one rate (a few seconds).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>
#include <vector>

#include "afsim/calibration/calibration_file.hpp"
#include "afsim/calibration/fit.hpp"
#include "afsim/calibration/multistart.hpp"
#include "afsim/calibration/residuals.hpp"
#include "afsim/calibration/uncertainty.hpp"
#include "support/temp_dir_fixture.hpp"

namespace afsim {
namespace {

using CalibrationFit = testing_support::TempDirFixture;

constexpr double kTrueElastance = 2.75;   // heart.lv.E_active_mmHg_per_ml (preset 2.42)
constexpr double kTrueResistance = 0.60;  // systemic.arterioles_R_mmHg_s_per_ml (preset 0.5)

CalibrationFile small_case(const std::filesystem::path& dir) {
  std::ofstream(dir / "base.toml") << "base = \"anselmino2015-af\"\n[simulation]\n"
                                   << "transient_beats = 20\n";
  std::ofstream(dir / "cal.toml") << R"(base = "base.toml"
beats = 60
seed = 11
hr_bpm = [75]

[[parameter]]
key = "heart.lv.E_active_mmHg_per_ml"
lower = 1.5
upper = 3.5

[[parameter]]
key = "systemic.arterioles_R_mmHg_s_per_ml"
lower = 0.25
upper = 1.0
scale = "log"

[[target]]
index = "SV"
value = 1
sd = 1
[[target]]
index = "P_sas"
value = 1
sd = 1
[[target]]
index = "EF"
value = 1
sd = 1
[[target]]
index = "P_sas"
statistic = "sd"
value = 1
sd = 1
)";
  return load_calibration_file(dir / "cal.toml");
}

/// The mitral valve's maximum opening angle in [1, UPPER] deg fitted to a stroke volume of
/// 90 +- 1 ml (20 beats after 10 transient at 75 bpm, seed 3); `upper_and_start` ends its
/// [[parameter]] table ("upper = 89\n", optionally "start = ...\n").
CalibrationFile mitral_angle_case(const std::filesystem::path& dir,
                                  const std::string& upper_and_start) {
  std::ofstream(dir / "base.toml") << "base = \"anselmino2015-af\"\n[simulation]\n"
                                   << "transient_beats = 10\n";
  std::ofstream(dir / "cal.toml") << "base = \"base.toml\"\nbeats = 20\nseed = 3\nhr_bpm = [75]\n\n"
                                  << "[[parameter]]\nkey = \"valves.mitral.theta_max_deg\"\n"
                                  << "lower = 1\n"
                                  << upper_and_start
                                  << "\n[[target]]\nindex = \"SV\"\nvalue = 90\nsd = 1\n";
  return load_calibration_file(dir / "cal.toml");
}

TEST(CalibrationFitUnits, NormalisedCoordinatesRoundTrip) {
  CalibrationParameter lin{"k", 1.5, 3.5, ParameterScale::linear, 2, ""};
  CalibrationParameter log{"k", 0.25, 1.0, ParameterScale::log, 0.5, ""};
  EXPECT_DOUBLE_EQ(to_unit(lin, 2.5), 0.5);
  EXPECT_DOUBLE_EQ(to_unit(log, 0.5), 0.5);  // the geometric middle
  EXPECT_DOUBLE_EQ(from_unit(lin, 1.0), 3.5);
  EXPECT_DOUBLE_EQ(from_unit(log, 0.0), 0.25);
  EXPECT_NEAR(from_unit(log, to_unit(log, 0.37)), 0.37, 1e-15);
}

TEST_F(CalibrationFit, AnEvaluationTheLoaderRejectsIsAFailureNamingTheParameter) {
  const CalibrationFile f = small_case(root_);
  const Evaluation e = TargetResiduals(f).evaluate({-1.0, 0.5});
  EXPECT_FALSE(e.ok);
  EXPECT_TRUE(e.residuals.empty());
  EXPECT_NE(e.error.find("cal.toml:6: key 'heart.lv.E_active_mmHg_per_ml' = -1 is out of range"),
            std::string::npos)
      << e.error;
}

TEST_F(CalibrationFit, RecoversKnownParametersFromThePresetsValues) {
  CalibrationFile f = small_case(root_);
  // The targets: the model at the truth, with a 2 % measurement SD each.
  const Evaluation truth = TargetResiduals(f).evaluate({kTrueElastance, kTrueResistance});
  ASSERT_TRUE(truth.ok) << truth.error;
  for (std::size_t i = 0; i < f.targets.size(); ++i) {
    f.targets[i].value = truth.model[i];
    f.targets[i].sd = 0.02 * std::abs(truth.model[i]);
  }
  const FitResult r = fit_calibration(f);
  for (const auto& h : r.history) EXPECT_TRUE(h.evaluation.ok) << h.evaluation.error;
  EXPECT_DOUBLE_EQ(r.start[0], 2.42);
  EXPECT_DOUBLE_EQ(r.start[1], 0.5);
  EXPECT_GT(r.at_start.cost, 1.0);  // the start is several SDs away
  ASSERT_EQ(r.estimate.size(), 2u);
  EXPECT_NEAR(r.estimate[0], kTrueElastance, 0.01 * kTrueElastance);
  EXPECT_NEAR(r.estimate[1], kTrueResistance, 0.01 * kTrueResistance);
  EXPECT_LT(r.at_estimate.cost, 1e-3);
  EXPECT_EQ(r.failed_evaluations, 0u);
  EXPECT_EQ(r.jacobian.size(), 8u);  // 4 targets x 2 parameters, at the estimate
  // SV rises with the LV's contractility, and mean arterial pressure with the resistance.
  EXPECT_GT(r.jacobian[0 * 2 + 0], 0.0);
  EXPECT_GT(r.jacobian[1 * 2 + 1], 0.0);
  std::printf(
      "known truth: E_active %.6f (truth %.4f), arterioles_R %.6f (truth %.4f), cost "
      "%.3g -> %.3g, %d iterations, %zu evaluations, %s\n",
      r.estimate[0], kTrueElastance, r.estimate[1], kTrueResistance, r.at_start.cost,
      r.at_estimate.cost, r.iterations, r.history.size(), r.termination.c_str());
}

TEST_F(CalibrationFit, WithNoiseTheIntervalsCoverTheTruth) {
  CalibrationFile f = small_case(root_);
  const Evaluation truth = TargetResiduals(f).evaluate({kTrueElastance, kTrueResistance});
  ASSERT_TRUE(truth.ok) << truth.error;
  // Measurement errors of a few SDs' size, fixed (so the test is the same everywhere).
  const double noise_in_sds[] = {0.8, -1.1, 0.5, -0.4};
  for (std::size_t i = 0; i < f.targets.size(); ++i) {
    f.targets[i].sd = 0.02 * std::abs(truth.model[i]);
    f.targets[i].value = truth.model[i] + noise_in_sds[i] * f.targets[i].sd;
  }
  const FitResult r = fit_calibration(f);
  const ParameterUncertainty u = gauss_newton_uncertainty(f, r);
  ASSERT_FALSE(u.singular);
  EXPECT_TRUE(u.identifiable);
  EXPECT_LT(u.condition, 10.0);
  const double truth_values[] = {kTrueElastance, kTrueResistance};
  for (std::size_t j = 0; j < 2; ++j) {
    EXPECT_GT(u.sd[j], 0.0);
    EXPECT_LT(std::abs(r.estimate[j] - truth_values[j]), 2 * u.sd[j])
        << f.parameters[j].key << ": " << r.estimate[j] << " +- " << u.sd[j];
    EXPECT_LT(u.lower95[j], truth_values[j]);
    EXPECT_GT(u.upper95[j], truth_values[j]);
  }
  EXPECT_DOUBLE_EQ(u.correlation[0], 1.0);
  EXPECT_DOUBLE_EQ(u.correlation[1], u.correlation[2]);
  std::printf(
      "noisy known truth: E_active %.4f +- %.4f (truth %.4f), arterioles_R %.4f +- %.4f "
      "(truth %.4f), correlation %.3f, condition %.3g\n",
      r.estimate[0], u.sd[0], kTrueElastance, r.estimate[1], u.sd[1], kTrueResistance,
      u.correlation[1], u.condition);
}

TEST_F(CalibrationFit, TwoResistancesInSeriesAreNotIdentifiable) {
  // The systemic arterioles and capillaries lie in series with no compliance between them: the
  // targets see only their sum, so the data cannot separate them.
  std::ofstream(root_ / "base.toml") << "base = \"anselmino2015-af\"\n[simulation]\n"
                                     << "transient_beats = 10\n";
  std::ofstream(root_ / "cal.toml") << R"(base = "base.toml"
beats = 20
seed = 3
hr_bpm = [75]

[[parameter]]
key = "systemic.arterioles_R_mmHg_s_per_ml"
lower = 0.2
upper = 1.0

[[parameter]]
key = "systemic.capillaries_R_mmHg_s_per_ml"
lower = 0.3
upper = 0.9
scale = "log"

[[target]]
index = "P_sas"
value = 105
sd = 3
[[target]]
index = "SV"
value = 55
sd = 3
)";
  const CalibrationFile f = load_calibration_file(root_ / "cal.toml");
  const FitResult r = fit_calibration(f);
  const ParameterUncertainty u = gauss_newton_uncertainty(f, r);
  // The Jacobian's columns on two threads: the same fit, evaluation for evaluation.
  FitOptions two_threads;
  two_threads.threads = 2;
  const FitResult r2 = fit_calibration(f, two_threads);
  EXPECT_EQ(r2.estimate, r.estimate);
  ASSERT_EQ(r2.history.size(), r.history.size());
  for (std::size_t k = 0; k < r.history.size(); ++k) {
    EXPECT_EQ(r2.history[k].kind, r.history[k].kind);
    EXPECT_EQ(r2.history[k].evaluation.residuals, r.history[k].evaluation.residuals);
  }
  EXPECT_FALSE(u.identifiable);
  EXPECT_EQ(weakest_direction_words(f, u),
            "systemic.arterioles_R_mmHg_s_per_ml and systemic.capillaries_R_mmHg_s_per_ml trade "
            "off: fix or measure one");
  EXPECT_GT(u.condition, 10 * kIdentifiableCondition);
  EXPECT_LT(u.correlation[1], -0.999);  // more of one, less of the other: the same sum
  // The weakest direction moves both, in opposite senses, by about as much.
  EXPECT_NEAR(std::abs(u.weakest_direction[0]), std::sqrt(0.5), 0.01);
  EXPECT_NEAR(u.weakest_direction[0], -u.weakest_direction[1], 0.02);
  // Each SD is wider than the whole range: the data say nothing about either alone.
  EXPECT_GT(u.sd[0], 0.8);
  EXPECT_GT(u.sd[1], 0.6);
  std::printf(
      "series resistances: %.4f + %.4f (sum %.4f), SDs %.3f %.3f, condition %.3g, "
      "correlation %.6f\n",
      r.estimate[0], r.estimate[1], r.estimate[0] + r.estimate[1], u.sd[0], u.sd[1], u.condition,
      u.correlation[1]);
}

TEST_F(CalibrationFit, AFailedEvaluationIsAFailedStepAndTheFitGoesOn) {
  // The mitral valve's opening angle: below theta_min_deg (5 deg) the loader refuses the set, and
  // the first step toward the target stroke volume (larger: a smaller opening angle) lands at
  // the lower bound, 1 deg, there. Ceres shrinks the step and finds the angle that meets it.
  const FitResult r = fit_calibration(mitral_angle_case(root_, "upper = 89\n"));
  ASSERT_GE(r.failed_evaluations, 1u);
  // The first failure is at the bound; a shrunk step may still land below 5 deg (how close
  // depends on the solver's last digits), and is refused the same way.
  std::size_t failed = 0;
  for (const auto& h : r.history)
    if (!h.evaluation.ok) {
      EXPECT_TRUE(h.evaluation.residuals.empty());
      EXPECT_NE(
          h.evaluation.error.find(failed == 0 ? "cal.toml: at valves.mitral.theta_max_deg = 1: "
                                              : "cal.toml: at valves.mitral.theta_max_deg = "),
          std::string::npos)
          << h.evaluation.error;
      ++failed;
      EXPECT_NE(h.evaluation.error.find("must be below theta_max_deg"), std::string::npos)
          << h.evaluation.error;
    }
  EXPECT_EQ(failed, r.failed_evaluations);
  EXPECT_TRUE(r.at_estimate.ok);
  EXPECT_GT(r.estimate[0], 5.0);
  EXPECT_LT(r.estimate[0], 75.0);
  ASSERT_EQ(r.at_estimate.model.size(), 1u);
  EXPECT_NEAR(r.at_estimate.model[0], 90.0, 0.1);  // within 0.1 of the target's SD
}

TEST_F(CalibrationFit, StartsAreTheFileStartThenOnePointPerStratum) {
  const CalibrationFile f = small_case(root_);
  const auto points = start_points(f, 5);
  ASSERT_EQ(points.size(), 5u);
  EXPECT_EQ(points[0], (std::vector<double>{2.42, 0.5}));  // the base's values
  // The other four: in each parameter's scale, one point in each quarter of its range.
  for (std::size_t j = 0; j < 2; ++j) {
    std::vector<int> strata(4, 0);
    for (std::size_t i = 1; i < 5; ++i) {
      const double z = to_unit(f.parameters[j], points[i][j]);
      ASSERT_GT(z, 0.0);
      ASSERT_LT(z, 1.0);
      ++strata[static_cast<std::size_t>(z * 4)];
    }
    EXPECT_EQ(strata, (std::vector<int>{1, 1, 1, 1})) << f.parameters[j].key;
  }
  EXPECT_EQ(start_points(f, 5), points);  // the file's seed: the same starts every time
}

TEST_F(CalibrationFit, AFailedStartIsRecordedAndTheOthersGoOn) {
  // theta_max in [1, 9] deg from 8.5: the hypercube's two points lie in [1, 5) and [5, 9); the
  // first is below theta_min_deg (5 deg), where the loader refuses the set, so that start fails
  // at its own point. The target (SV 90 ml) pulls the angle to its upper bound.
  const CalibrationFile f = mitral_angle_case(root_, "upper = 9\nstart = 8.5\n");
  MultistartOptions options;
  options.starts = 3;
  const MultistartResult r = fit_from_starts(f, options);
  ASSERT_EQ(r.starts.size(), 3u);
  EXPECT_EQ(r.starts[0].origin, "file");
  EXPECT_EQ(r.starts[1].origin, "hypercube");
  std::size_t failed = 0;
  for (const auto& s : r.starts) {
    if (!s.failed) continue;
    ++failed;
    EXPECT_LT(s.fit.start[0], 5.0);
    EXPECT_NE(s.fit.termination.find("the start point fails"), std::string::npos)
        << s.fit.termination;
    ASSERT_EQ(s.fit.history.size(), 1u);  // its one evaluation, recorded
    EXPECT_FALSE(s.fit.history[0].evaluation.ok);
  }
  EXPECT_EQ(failed, 1u);
  EXPECT_FALSE(r.starts[r.best].failed);
  for (const auto& s : r.starts)
    if (!s.failed) {
      EXPECT_LE(r.best_fit().at_estimate.cost, s.fit.at_estimate.cost);
    }
  // SV 90 is out of reach: the estimate sits at the upper bound, flagged, its interval one-sided.
  EXPECT_NEAR(r.best_fit().estimate[0], 9.0, 0.09);
  EXPECT_TRUE(r.uncertainty.at_bound[0]);
  EXPECT_DOUBLE_EQ(r.uncertainty.upper95[0], 9.0);
  EXPECT_LT(r.uncertainty.lower95[0], 9.0);
}

TEST_F(CalibrationFit, SixParametersFromNoisyTargetsEachWithinTwoSdsOfTheTruth) {
  // The speed benchmark's case (bench/calibration-6x12.toml) at 200 beats after 20 transient:
  // six parameters, twelve mean targets with an SD of 3 % each, made by a run at the truth and
  // moved by fixed measurement errors (in SDs, chosen before the test was first run).
  std::ofstream(root_ / "base.toml") << "base = \"anselmino2015-af\"\n[simulation]\n"
                                     << "transient_beats = 20\n";
  std::string text = "base = \"base.toml\"\nbeats = 200\nseed = 5\nhr_bpm = [75]\n";
  struct Key {
    const char* key;
    double lower, upper;
    const char* scale;
    double truth;
  };
  const Key keys[] = {{"heart.lv.E_active_mmHg_per_ml", 1.5, 3.5, "linear", 2.7},
                      {"heart.lv.E_passive_mmHg_per_ml", 0.04, 0.15, "log", 0.085},
                      {"systemic.arterioles_R_mmHg_s_per_ml", 0.25, 1.2, "log", 0.6},
                      {"systemic.artery.C_ml_per_mmHg", 0.5, 3.2, "log", 1.2},
                      {"initial.V_lv_ml", 250, 500, "linear", 380},
                      {"pulmonary.capillaries_R_mmHg_s_per_ml", 0.03, 0.3, "log", 0.09}};
  for (const auto& k : keys)
    text += std::string("[[parameter]]\nkey = \"") + k.key +
            "\"\nlower = " + std::to_string(k.lower) + "\nupper = " + std::to_string(k.upper) +
            "\nscale = \"" + k.scale + "\"\n";
  const char* indexes[] = {"SV",     "EF",   "V_lved",     "V_lves",     "P_sas_syst", "P_sas_dias",
                           "P_lved", "P_la", "P_pas_syst", "P_pas_dias", "CO",         "SW"};
  for (const char* index : indexes)
    text += std::string("[[target]]\nindex = \"") + index + "\"\nvalue = 1\nsd = 1\n";
  std::ofstream(root_ / "cal.toml") << text;
  CalibrationFile f = load_calibration_file(root_ / "cal.toml");
  std::vector<double> truth;
  for (const auto& k : keys) truth.push_back(k.truth);
  const Evaluation at_truth = TargetResiduals(f).evaluate(truth);
  ASSERT_TRUE(at_truth.ok) << at_truth.error;
  const double noise_in_sds[] = {0.3, -0.9, 1.2, -0.2, 0.6, -1.4, 0.1, 0.8, -0.5, 1.0, -0.7, 0.4};
  for (std::size_t i = 0; i < f.targets.size(); ++i) {
    f.targets[i].sd = 0.03 * std::abs(at_truth.model[i]);
    f.targets[i].value = at_truth.model[i] + noise_in_sds[i] * f.targets[i].sd;
  }
  MultistartOptions options;
  options.threads = 2;
  const MultistartResult r = fit_from_starts(f, options);
  const ParameterUncertainty& u = r.uncertainty;
  EXPECT_TRUE(u.identifiable) << u.condition;
  std::printf("six parameters, noisy targets: cost %.3g -> %.3g, %zu evaluations, condition %.3g\n",
              r.best_fit().at_start.cost, r.best_fit().at_estimate.cost,
              r.best_fit().history.size(), u.condition);
  for (std::size_t j = 0; j < truth.size(); ++j) {
    const double x = r.best_fit().estimate[j];
    std::printf(
        "  %-40s truth %-7g start %-7g estimate %-9.5g sd %-9.3g (%+.2f sd) 95%% [%.4g, %.4g]\n",
        keys[j].key, truth[j], r.best_fit().start[j], x, u.sd[j], (x - truth[j]) / u.sd[j],
        u.lower95[j], u.upper95[j]);
    EXPECT_LT(std::abs(x - truth[j]), 2 * u.sd[j]) << keys[j].key;
    EXPECT_LE(u.lower95[j], truth[j]) << keys[j].key;
    EXPECT_GE(u.upper95[j], truth[j]) << keys[j].key;
  }
}

}  // namespace
}  // namespace afsim
