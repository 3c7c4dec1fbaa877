#pragma once
// Table 1 of Anselmino et al. 2015 as a CSV file (data/reference/anselmino2015_table1.csv):
//   '#' comment lines, then the header key,unit,mean_<hr>,sd_<hr>,...,max_var_pct
// The same reader parses the reference and afsim's table1.csv; the same writer makes it.
#include <string>
#include <string_view>
#include <vector>

namespace afsim {

struct Table1Row {
  std::string key;
  std::string unit;
  std::vector<double> mean;  ///< one per heart rate, in column order
  std::vector<double> sd;
  double max_var_pct = 0;
};

struct Table1 {
  std::vector<double> heart_rates_bpm;
  std::vector<Table1Row> rows;
  const Table1Row* find(std::string_view key) const;
  /// Column of `hr_bpm`, or -1.
  int column_of(double hr_bpm) const;
};

/// Parses a Table-1 CSV; throws std::runtime_error naming the source and line on bad input.
Table1 parse_table1_csv(std::string_view text, const std::string& source);
/// Writes a Table-1 CSV with the given '#' comment lines (each without the leading '#').
std::string format_table1_csv(const Table1& t, const std::vector<std::string>& comments);

/// Maximum % variation of the means relative to the first heart rate, with its sign
/// (docs/model.md section 10.4): the (m_i - m_0)/m_0 x 100 of largest magnitude.
double max_variation_pct(const std::vector<double>& means);
/// The paper's bold rows: |max % variation| > 15 %.
inline bool is_bold(double max_var_pct) { return max_var_pct > 15.0 || max_var_pct < -15.0; }

/// The reference table shipped in the repository (compiled in).
const Table1& reference_table1();

}  // namespace afsim
