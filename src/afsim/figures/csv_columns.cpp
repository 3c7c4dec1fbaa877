// Named numeric columns of a CSV file (see csv_columns.hpp).
#include "afsim/figures/csv_columns.hpp"

#include <algorithm>
#include <charconv>
#include <fstream>
#include <stdexcept>
#include <string_view>
#include <system_error>

#include "afsim/model/number_text.hpp"

namespace afsim {
namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r'))
    s.remove_suffix(1);
  return s;
}

std::vector<std::string_view> split_commas(std::string_view line) {
  std::vector<std::string_view> cells;
  std::size_t start = 0;
  while (true) {
    const std::size_t end = line.find(',', start);
    cells.push_back(trim(line.substr(start, end == std::string_view::npos ? end : end - start)));
    if (end == std::string_view::npos) break;
    start = end + 1;
  }
  return cells;
}

}  // namespace

std::vector<std::vector<double>> read_csv_columns(
    const std::filesystem::path& file, const std::string& label,
    const std::vector<std::string>& names,
    const std::function<bool(const std::vector<double>&)>& keep) {
  if (names.empty()) throw std::invalid_argument(label + ": no column asked for");
  std::ifstream in(file);
  if (!in) throw std::runtime_error(label + ": cannot open " + file.string());
  std::vector<std::vector<double>> columns(names.size());
  std::vector<std::size_t> index;
  std::vector<double> row(names.size());
  std::string line;
  std::size_t line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    const std::string_view text = trim(line);
    if (text.empty() || text.front() == '#') continue;
    const auto cells = split_commas(text);
    if (index.empty()) {
      for (const auto& name : names) {
        const auto it = std::find(cells.begin(), cells.end(), name);
        if (it == cells.end())
          throw std::runtime_error(label + ": no column '" + name + "' in the header line");
        index.push_back(static_cast<std::size_t>(it - cells.begin()));
      }
      continue;
    }
    for (std::size_t c = 0; c < names.size(); ++c) {
      if (index[c] >= cells.size())
        throw std::runtime_error(label + " line " + std::to_string(line_no) + ": missing " +
                                 names[c]);
      const std::string_view cell = cells[index[c]];
      double v = 0;
      const auto [ptr, ec] = parse_double(cell.data(), cell.data() + cell.size(), v);
      if (ec != std::errc() || ptr != cell.data() + cell.size())
        throw std::runtime_error(label + " line " + std::to_string(line_no) + ": bad " + names[c] +
                                 " value '" + std::string(cell) + "'");
      row[c] = v;
    }
    if (keep && !keep(row)) break;
    for (std::size_t c = 0; c < names.size(); ++c) columns[c].push_back(row[c]);
  }
  if (index.empty()) throw std::runtime_error(label + ": no header line");
  if (columns.front().empty()) throw std::runtime_error(label + ": no data rows");
  return columns;
}

}  // namespace afsim
