#pragma once
// The AF-vs-sinus-rhythm table of `afsim compare` (README.md, "AF beside sinus rhythm"):
//   '#' comment lines, then the header
//   key,unit,af_mean_<hr>,af_sd_<hr>,nsr_mean_<hr>,nsr_sd_<hr>,diff_pct_<hr>,...
// one row per index (catalogue order), the five columns repeated per heart rate, and
//   diff_pct = 100 (af_mean - nsr_mean) / |nsr_mean|   (nan where nsr_mean = 0)
// the relative difference of the AF mean from the sinus-rhythm mean at the same heart rate.
#include <string>
#include <string_view>
#include <vector>

namespace afsim {

struct ComparisonCell {
  double af_mean = 0, af_sd = 0;
  double nsr_mean = 0, nsr_sd = 0;
  double diff_pct = 0;
};

struct ComparisonRow {
  std::string key;
  std::string unit;
  std::vector<ComparisonCell> cells;  ///< one per heart rate, in column order
};

struct ComparisonTable {
  std::vector<double> heart_rates_bpm;
  std::vector<ComparisonRow> rows;
  const ComparisonRow* find(std::string_view key) const;
  /// Column of `hr_bpm`, or -1.
  int column_of(double hr_bpm) const;
};

/// 100 (af - nsr) / |nsr|; nan when nsr is 0 or either value is not finite.
double relative_difference_pct(double af, double nsr);

/// CSV with the given '#' comment lines (each without the leading '#').
std::string format_comparison_csv(const ComparisonTable& t,
                                  const std::vector<std::string>& comments);
/// Markdown: one table per heart rate (index, unit, AF mean +- SD, NSR mean +- SD, diff %).
std::string format_comparison_md(const ComparisonTable& t,
                                 const std::vector<std::string>& comments);
/// Parses format_comparison_csv's output back (tests, plotting); throws std::runtime_error
/// naming `source` and the line on bad input.
ComparisonTable parse_comparison_csv(std::string_view text, const std::string& source);

}  // namespace afsim
