#pragma once
// Fidelity of a Table 1 against the published one (Anselmino et al. 2015):
//   mean_diff_pct = (afsim - paper) / paper x 100, within target if |.| <= 5 %
//   sd_diff_pct   = (afsim_sd - paper_sd) / paper_sd x 100, within target if |.| <= 25 %
//   trend: sign(mean at the last HR - mean at the first HR) agrees with the paper's
//   bold:  (|max % variation| > 15 %) agrees with the paper's classification
// Only heart rates present in both tables are compared; trend and bold need the paper's
// first and last heart rates (50 and 130 bpm) among them.
#include <string>
#include <vector>

#include "afsim/output/table1_csv.hpp"

namespace afsim {

struct FidelityTargets {
  double mean_pct = 5.0;
  double sd_pct = 25.0;
};

struct FidelityCell {
  double hr_bpm = 0;
  double paper_mean = 0, afsim_mean = 0, mean_diff_pct = 0;
  double paper_sd = 0, afsim_sd = 0, sd_diff_pct = 0;
  bool mean_ok = false, sd_ok = false;
};

struct FidelityRow {
  std::string key, unit;
  std::vector<FidelityCell> cells;
  bool has_trend = false;
  int paper_trend = 0, afsim_trend = 0;  ///< -1, 0, +1
  double paper_max_var_pct = 0, afsim_max_var_pct = 0;
  bool paper_bold = false, afsim_bold = false;
  bool trend_ok() const { return has_trend && paper_trend == afsim_trend; }
  bool bold_ok() const { return has_trend && paper_bold == afsim_bold; }
};

struct FidelityReport {
  FidelityTargets targets;
  std::vector<FidelityRow> rows;
  int means_total = 0, means_ok = 0;
  int sds_total = 0, sds_ok = 0;
  int trends_total = 0, trends_ok = 0;
  int bold_total = 0, bold_ok = 0;
  std::vector<double> paper_hr_bpm;       ///< the paper's heart rates (50, 70, 90, 110, 130)
  std::vector<double> compared_hr_bpm;    ///< the simulated rates the paper has
  std::vector<double> uncompared_hr_bpm;  ///< the simulated rates the paper lacks
  /// "143/145 means within 5 %, 120/145 SDs within 25 %, 29/29 trends, 28/29 bold classes
  /// agree"; with rates the paper lacks, it says which were compared ("at 90 bpm (the paper
  /// has no 60 bpm): 29/29 means ..., trends and bold classes need 50 and 130 bpm"), and
  /// "nothing to compare" when the paper has none of them.
  std::string summary_line() const;
};

FidelityReport compare_with_reference(const Table1& afsim, const Table1& paper,
                                      const FidelityTargets& targets = {});

std::string format_fidelity_csv(const FidelityReport& r, const std::vector<std::string>& comments);
std::string format_fidelity_md(const FidelityReport& r, const std::vector<std::string>& preamble);
/// Table 1 as in the paper: "mean ± SD" per heart rate, bold rows where |max var| > 15 %.
std::string format_table1_md(const Table1& t, const std::vector<std::string>& preamble);

}  // namespace afsim
