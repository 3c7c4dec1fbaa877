#include "afsim/output/comparison_table.hpp"

#include <cmath>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "afsim/output/csv_cells.hpp"
#include "afsim/output/paper_number.hpp"

namespace afsim {

using csv::format_number;

const ComparisonRow* ComparisonTable::find(std::string_view key) const {
  return csv::find_row(rows, key);
}

int ComparisonTable::column_of(double hr_bpm) const {
  return csv::column_of_heart_rate(heart_rates_bpm, hr_bpm);
}

double relative_difference_pct(double af, double nsr) {
  if (!std::isfinite(af) || !std::isfinite(nsr) || nsr == 0) return std::nan("");
  return (af - nsr) / std::fabs(nsr) * 100.0;
}

namespace {
constexpr const char* kColumnPrefixes[] = {"af_mean_", "af_sd_", "nsr_mean_", "nsr_sd_",
                                           "diff_pct_"};
constexpr std::size_t kColumnsPerRate = std::size(kColumnPrefixes);
}  // namespace

std::string format_comparison_csv(const ComparisonTable& t,
                                  const std::vector<std::string>& comments) {
  std::ostringstream os;
  for (const auto& c : comments) os << "# " << c << '\n';
  os << "key,unit";
  for (double hr : t.heart_rates_bpm)
    for (const char* prefix : kColumnPrefixes) os << ',' << prefix << format_number(hr);
  os << '\n';
  for (const auto& r : t.rows) {
    os << r.key << ',' << r.unit;
    for (const auto& c : r.cells)
      os << ',' << format_number(c.af_mean) << ',' << format_number(c.af_sd) << ','
         << format_number(c.nsr_mean) << ',' << format_number(c.nsr_sd) << ','
         << format_number(c.diff_pct);
    os << '\n';
  }
  return os.str();
}

std::string format_comparison_md(const ComparisonTable& t,
                                 const std::vector<std::string>& comments) {
  std::ostringstream os;
  for (const auto& c : comments) os << "<!-- " << c << " -->\n";
  os << "# AF beside sinus rhythm (mean ± SD; diff = (AF - NSR) / |NSR|)\n";
  for (std::size_t h = 0; h < t.heart_rates_bpm.size(); ++h) {
    os << "\n## " << format_number(t.heart_rates_bpm[h]) << " bpm\n\n"
       << "| index | unit | AF | NSR | diff % |\n|---|---|---|---|---|\n";
    for (const auto& r : t.rows) {
      const ComparisonCell& c = r.cells[h];
      std::ostringstream diff;
      if (std::isfinite(c.diff_pct))
        diff << std::showpos << std::fixed << std::setprecision(1) << c.diff_pct;
      else
        diff << "n/a";
      os << "| " << r.key << " | " << r.unit << " | " << paper_number(c.af_mean) << " ± "
         << paper_number(c.af_sd) << " | " << paper_number(c.nsr_mean) << " ± "
         << paper_number(c.nsr_sd) << " | " << diff.str() << " |\n";
    }
  }
  return os.str();
}

ComparisonTable parse_comparison_csv(std::string_view text, const std::string& source) {
  ComparisonTable t;
  const auto header = [&](const std::vector<std::string>& cells, const std::string& where) {
    if (cells.size() < 2 + kColumnsPerRate || cells[0] != "key" || cells[1] != "unit" ||
        (cells.size() - 2) % kColumnsPerRate != 0)
      throw std::runtime_error(
          where +
          ": expected header key,unit,af_mean_<hr>,af_sd_<hr>,nsr_mean_<hr>,nsr_sd_<hr>,"
          "diff_pct_<hr>,...");
    for (std::size_t c = 2; c < cells.size(); c += kColumnsPerRate) {
      const std::string rate = cells[c].substr(std::string_view(kColumnPrefixes[0]).size());
      for (std::size_t k = 0; k < kColumnsPerRate; ++k)
        if (cells[c + k] != kColumnPrefixes[k] + rate)
          throw std::runtime_error(where + ": column '" + cells[c + k] + "' should be '" +
                                   kColumnPrefixes[k] + rate + "'");
      t.heart_rates_bpm.push_back(csv::parse_number(rate, where));
    }
  };
  const auto row = [&](const std::vector<std::string>& cells, const std::string& where) {
    const std::size_t expected = 2 + kColumnsPerRate * t.heart_rates_bpm.size();
    if (cells.size() != expected)
      throw std::runtime_error(where + ": expected " + std::to_string(expected) + " columns, got " +
                               std::to_string(cells.size()));
    ComparisonRow r;
    r.key = cells[0];
    r.unit = cells[1];
    for (std::size_t c = 2; c < cells.size(); c += kColumnsPerRate)
      r.cells.push_back({csv::parse_number(cells[c], where), csv::parse_number(cells[c + 1], where),
                         csv::parse_number(cells[c + 2], where),
                         csv::parse_number(cells[c + 3], where),
                         csv::parse_number(cells[c + 4], where)});
    t.rows.push_back(std::move(r));
  };
  csv::for_each_table_line(text, source, header, row);
  return t;
}

}  // namespace afsim
