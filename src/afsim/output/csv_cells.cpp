#include "afsim/output/csv_cells.hpp"

#include <charconv>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "afsim/model/number_text.hpp"

namespace afsim::csv {

std::vector<std::string> split_cells(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream is(line);
  while (std::getline(is, cell, ',')) out.push_back(cell);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

void for_each_table_line(
    std::string_view text, const std::string& source,
    const std::function<void(const std::vector<std::string>&, const std::string&)>& header,
    const std::function<void(const std::vector<std::string>&, const std::string&)>& row) {
  std::istringstream in{std::string(text)};
  std::string line;
  int line_no = 0;
  bool seen_header = false;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    const std::string where = source + ":" + std::to_string(line_no);
    const auto cells = split_cells(line);
    if (seen_header) {
      row(cells, where);
    } else {
      header(cells, where);
      seen_header = true;
    }
  }
  if (!seen_header) throw std::runtime_error(source + ": no header line");
}

double parse_number(const std::string& s, const std::string& where) {
  double v = 0;
  const char* b = s.data();
  const char* e = s.data() + s.size();
  while (b < e && *b == ' ') ++b;
  const auto [p, ec] = parse_double(b, e, v);
  if (ec != std::errc() || p != e)
    throw std::runtime_error(where + ": '" + s + "' is not a number");
  return v;
}

std::string format_number(double v) {
  if (!std::isfinite(v)) return "nan";
  std::ostringstream os;
  os.precision(6);
  os << v;
  return os.str();
}

int column_of_heart_rate(const std::vector<double>& heart_rates_bpm, double hr_bpm) {
  for (std::size_t i = 0; i < heart_rates_bpm.size(); ++i)
    if (std::fabs(heart_rates_bpm[i] - hr_bpm) < 1e-9) return static_cast<int>(i);
  return -1;
}

}  // namespace afsim::csv
