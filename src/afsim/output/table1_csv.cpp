#include "afsim/output/table1_csv.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "afsim/input/embedded_data.hpp"
#include "afsim/output/csv_cells.hpp"

namespace afsim {

using csv::format_number;
using csv::split_cells;

const Table1Row* Table1::find(std::string_view key) const { return csv::find_row(rows, key); }

int Table1::column_of(double hr_bpm) const {
  return csv::column_of_heart_rate(heart_rates_bpm, hr_bpm);
}

Table1 parse_table1_csv(std::string_view text, const std::string& source) {
  Table1 t;
  const auto header = [&](const std::vector<std::string>& cells, const std::string& where) {
    if (cells.size() < 5 || cells[0] != "key" || cells[1] != "unit" ||
        cells.back() != "max_var_pct" || (cells.size() - 3) % 2 != 0)
      throw std::runtime_error(where +
                               ": expected header key,unit,mean_<hr>,sd_<hr>,...,max_var_pct");
    for (std::size_t c = 2; c + 1 < cells.size(); c += 2) {
      if (cells[c].rfind("mean_", 0) != 0 || cells[c + 1].rfind("sd_", 0) != 0 ||
          cells[c].substr(5) != cells[c + 1].substr(3))
        throw std::runtime_error(where + ": column pair '" + cells[c] + "," + cells[c + 1] +
                                 "' is not mean_<hr>,sd_<hr>");
      t.heart_rates_bpm.push_back(csv::parse_number(cells[c].substr(5), where));
    }
  };
  const auto row = [&](const std::vector<std::string>& cells, const std::string& where) {
    const std::size_t expected = 3 + 2 * t.heart_rates_bpm.size();
    if (cells.size() != expected)
      throw std::runtime_error(where + ": expected " + std::to_string(expected) + " columns, got " +
                               std::to_string(cells.size()));
    Table1Row r;
    r.key = cells[0];
    r.unit = cells[1];
    for (std::size_t i = 0; i < t.heart_rates_bpm.size(); ++i) {
      r.mean.push_back(csv::parse_number(cells[2 + 2 * i], where));
      r.sd.push_back(csv::parse_number(cells[3 + 2 * i], where));
    }
    r.max_var_pct = csv::parse_number(cells.back(), where);
    t.rows.push_back(std::move(r));
  };
  csv::for_each_table_line(text, source, header, row);
  return t;
}

std::string format_table1_csv(const Table1& t, const std::vector<std::string>& comments) {
  std::ostringstream os;
  for (const auto& c : comments) os << "# " << c << '\n';
  os << "key,unit";
  for (double hr : t.heart_rates_bpm) {
    const std::string h = format_number(hr);
    os << ",mean_" << h << ",sd_" << h;
  }
  os << ",max_var_pct\n";
  for (const auto& r : t.rows) {
    os << r.key << ',' << r.unit;
    for (std::size_t i = 0; i < r.mean.size(); ++i)
      os << ',' << format_number(r.mean[i]) << ',' << format_number(r.sd[i]);
    std::ostringstream mv;
    mv.setf(std::ios::fixed);
    mv.precision(1);
    mv << r.max_var_pct;
    os << ',' << mv.str() << '\n';
  }
  return os.str();
}

double max_variation_pct(const std::vector<double>& means) {
  double best = 0;
  if (means.empty() || means[0] == 0) return std::nan("");
  for (std::size_t i = 1; i < means.size(); ++i) {
    const double v = (means[i] - means[0]) / means[0] * 100.0;
    if (std::fabs(v) > std::fabs(best)) best = v;
  }
  return best;
}

const Table1& reference_table1() {
  static const Table1 t =
      parse_table1_csv(embedded::reference_table1_csv(), "data/reference/anselmino2015_table1.csv");
  return t;
}

}  // namespace afsim
