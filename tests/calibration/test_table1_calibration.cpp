// Table 1 as the data (docs/calibration-table1.md), cut down for CI: the example
// examples/calibration/table1-means.toml (the six hand-calibrated keys of anselmino2015-af, each
// from its Korakianitis & Shi 2006 value, against Table 1's means with a 2.5 % SD each) at 2 of
// its 5 rates (50 and 130 bpm: 58 of its 145 targets) and 200 collected beats instead of 1000.
// The fit from K&S must end at least as close to Table 1 as the hand calibration (the preset's
// values, evaluated on the same targets), identify the six keys, and return the two keys that
// K&S and the hand calibration set far apart, LV E_passive (0.1 vs 0.07) and the pulmonary
// capillary R (0.25 vs 0.07), to the hand values within their 95 % intervals.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "afsim/calibration/calibration_file.hpp"
#include "afsim/calibration/fit.hpp"
#include "afsim/calibration/residuals.hpp"
#include "afsim/calibration/uncertainty.hpp"

namespace afsim {
namespace {

const std::filesystem::path kExample =
    std::filesystem::path(AFSIM_SOURCE_DIR) / "examples" / "calibration" / "table1-means.toml";

/// The example's text with `beats` collected beats, the rates 50 and 130 bpm, and only the
/// targets at those rates.
std::string reduced_example(int beats) {
  std::ifstream in(kExample);
  std::stringstream text;
  text << in.rdbuf();
  std::string s = text.str();
  s = std::regex_replace(s, std::regex("\nbeats = 1000\n"),
                         "\nbeats = " + std::to_string(beats) + "\n");
  s = std::regex_replace(s, std::regex("\nhr_bpm = \\[50, 70, 90, 110, 130\\]\n"),
                         "\nhr_bpm = [50, 130]\n");
  // Drop the [[target]] tables at 70, 90 and 110 bpm (each ends with its hr_bpm line).
  s = std::regex_replace(s, std::regex("\\[\\[target\\]\\]\n[^\\[]*?hr_bpm = (70|90|110)\n"), "");
  return s;
}

TEST(Table1Calibration, FromKorakianitisShiTheFitReachesTheHandCalibration) {
  const CalibrationFile f =
      load_calibration_text(reduced_example(200), kExample.string(), kExample.parent_path());
  ASSERT_EQ(f.hr_bpm, (std::vector<double>{50, 130}));
  ASSERT_EQ(f.targets.size(), 58u);
  ASSERT_EQ(f.parameters.size(), 6u);
  // The hand calibration: the preset's values of the six keys, in the file's order.
  const Parameters& p = f.base_parameters;
  const std::vector<double> hand = {p.heart.pressure_offset_mmHg,
                                    p.heart.la.E_passive_mmHg_per_ml,
                                    p.heart.lv.E_active_mmHg_per_ml,
                                    p.heart.lv.E_passive_mmHg_per_ml,
                                    p.pulmonary.capillaries_R_mmHg_s_per_ml,
                                    p.initial.V_lv_ml};
  ASSERT_EQ(hand, (std::vector<double>{1.0, 0.15, 2.42, 0.07, 0.07, 355.0}));
  ASSERT_EQ(f.parameters[3].key, "heart.lv.E_passive_mmHg_per_ml");
  ASSERT_EQ(f.parameters[4].key, "pulmonary.capillaries_R_mmHg_s_per_ml");

  FitOptions options;
  options.threads = 2;
  const FitResult r = fit_calibration(f, options);
  const Evaluation at_hand = TargetResiduals(f).evaluate(hand);
  ASSERT_TRUE(at_hand.ok) << at_hand.error;
  const ParameterUncertainty u = gauss_newton_uncertainty(f, r);
  std::printf(
      "K&S start cost %.6g, hand cost %.6g, fitted cost %.6g; %d iterations, %zu "
      "evaluations (%zu failed), condition %.4g, %s\n",
      r.at_start.cost, at_hand.cost, r.at_estimate.cost, r.iterations, r.history.size(),
      r.failed_evaluations, u.condition, r.termination.c_str());
  for (std::size_t j = 0; j < hand.size(); ++j)
    std::printf("  %-40s start %-7g hand %-7g fitted %.6g +- %.4g\n", f.parameters[j].key.c_str(),
                r.start[j], hand[j], r.estimate[j], u.sd[j]);

  EXPECT_TRUE(r.converged) << r.termination;
  EXPECT_EQ(r.failed_evaluations, 0u);
  // K&S is far from Table 1 (P_pas 30 against 18.7 mmHg, among others); the fit is no farther
  // from it than the hand calibration, on the hand calibration's own criterion.
  EXPECT_GT(r.at_start.cost, 100 * at_hand.cost);
  EXPECT_LE(r.at_estimate.cost, at_hand.cost);
  EXPECT_TRUE(u.identifiable) << u.condition;
  // The keys K&S sets far from the hand values come back to them.
  for (std::size_t j : {3u, 4u}) {
    EXPECT_LT(u.lower95[j], hand[j]) << f.parameters[j].key << " " << r.estimate[j];
    EXPECT_GT(u.upper95[j], hand[j]) << f.parameters[j].key << " " << r.estimate[j];
  }
}

}  // namespace
}  // namespace afsim
