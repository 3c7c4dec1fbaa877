#include "afsim/sweep/design.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <numeric>
#include <set>
#include <sstream>

#include "afsim/model/number_text.hpp"
#include "afsim/rhythm/random_stream.hpp"

namespace afsim {

namespace {

/// `s` without the spaces, tabs and carriage returns around it. A CR is whitespace anywhere
/// around a cell, not only before the line's LF: a cell "1\r" (from "70,1\r\r\n") was passed on
/// as TOML text with the CR, and design_to_csv wrote it back as the line's CRLF, which reads
/// back without it (found by fuzz_sweep_design).
std::string trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string_view::npos) return {};
  const auto e = s.find_last_not_of(" \t\r");
  return std::string(s.substr(b, e - b + 1));
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::size_t start = 0;
  while (true) {
    const auto comma = line.find(',', start);
    cells.push_back(trim(std::string_view(line).substr(
        start, comma == std::string::npos ? std::string::npos : comma - start)));
    if (comma == std::string::npos) return cells;
    start = comma + 1;
  }
}

std::string where(const Design& d, std::size_t line, std::size_t column) {
  return d.source + ":" + std::to_string(line) + ":" + std::to_string(column) + ": ";
}

bool generated_design(const Design& d) { return d.column_options.size() == d.columns.size(); }

bool is_integer_column(const std::string& column) {
  const std::string key = design_column_key(column);
  return key == "simulation.seed" || key == "simulation.beats" ||
         key == "simulation.transient_beats";
}

}  // namespace

std::string design_column_key(const std::string& column) {
  static const std::map<std::string, std::string> aliases = {{"hr", "rhythm.hr_bpm"},
                                                             {"rhythm", "rhythm.kind"},
                                                             {"seed", "simulation.seed"},
                                                             {"beats", "simulation.beats"}};
  const auto it = aliases.find(column);
  return it == aliases.end() ? column : it->second;
}

std::string design_cell_where(const Design& d, std::size_t row, std::size_t column) {
  if (generated_design(d) && column < d.columns.size()) {
    std::string at = d.column_options[column] + ": ";
    if (row != std::string::npos && row < d.rows.size())
      at += "case " + std::to_string(row + 1) + " (" + d.rows[row].at(column) + "): ";
    return at;
  }
  if (row == std::string::npos) return where(d, 1, column + 1);
  const std::size_t line = row < d.lines.size() ? d.lines[row] : row + 2;
  return where(d, line, column + 1);
}

std::string design_row_where(const Design& d, std::size_t row) {
  if (generated_design(d) && row < d.rows.size()) {
    std::string at = "case " + std::to_string(row + 1) + " (";
    for (std::size_t j = 0; j < d.columns.size(); ++j)
      at += (j ? ", " : "") + d.columns[j] + " = " + d.rows[row].at(j);
    return at + "): ";
  }
  const std::size_t line = row < d.lines.size() ? d.lines[row] : row + 2;
  return d.source + ":" + std::to_string(line) + ": ";
}

void check_design_columns(const Design& d) {
  const auto keys = parameter_keys();
  const std::set<std::string> known(keys.begin(), keys.end());
  std::map<std::string, std::size_t> seen;  // key -> 1-based column
  for (std::size_t j = 0; j < d.columns.size(); ++j) {
    const std::string& c = d.columns[j];
    const std::string at = design_cell_where(d, std::string::npos, j);
    if (c.empty()) throw DesignError(at + "empty column name");
    const std::string key = design_column_key(c);
    if (key != "preset" && !known.count(key)) {
      // The loader's message, with its closest-key suggestion.
      std::string what = "unknown key '" + c + "'";
      try {
        ConfigRequest probe;
        probe.overrides.push_back(c + " = 0");
        load_parameters(probe);
      } catch (const ConfigError& e) {
        const std::string m = e.what();
        const auto pos = m.find("unknown key");
        if (pos != std::string::npos) what = m.substr(pos);
      }
      throw DesignError(at + what +
                        (generated_design(d)
                             ? std::string(" (a KEY is a configuration key or hr, seed, beats)")
                             : std::string(" (columns are configuration keys or hr, rhythm, "
                                           "seed, beats, preset)")));
    }
    if (const auto it = seen.find(key); it != seen.end()) {
      if (generated_design(d))
        throw DesignError(at + "sets " + key + " again (as " + d.column_options[it->second - 1] +
                          ")");
      throw DesignError(at + "column '" + c + "' sets " + key + " again (column " +
                        std::to_string(it->second) + ": '" + d.columns[it->second - 1] + "')");
    }
    seen[key] = j + 1;
  }
}

Design parse_design_csv(std::string_view text, const std::string& source_name) {
  Design d;
  d.source = source_name;
  if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);  // UTF-8 byte order mark
  std::size_t line_no = 0;
  std::size_t pos = 0;
  bool header = false;
  while (pos <= text.size()) {
    auto nl = text.find('\n', pos);
    if (nl == std::string_view::npos) nl = text.size();
    std::string line(text.substr(pos, nl - pos));
    pos = nl + 1;
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const std::string t = trim(line);
    if (t.empty() || t[0] == '#') {
      if (nl == text.size()) break;
      continue;
    }
    std::vector<std::string> cells = split(line);
    if (!header) {
      if (line_no != 1)
        throw DesignError(where(d, line_no, 1) + "the header must be the first line");
      d.columns = std::move(cells);
      check_design_columns(d);
      header = true;
    } else {
      const std::size_t m = d.columns.size();
      if (cells.size() != m)
        throw DesignError(where(d, line_no, std::min(cells.size(), m) + 1) +
                          std::to_string(cells.size()) + (cells.size() == 1 ? " cell" : " cells") +
                          ", but the header has " + std::to_string(m));
      for (std::size_t j = 0; j < m; ++j)
        if (cells[j].empty())
          throw DesignError(where(d, line_no, j + 1) + "empty value for '" + d.columns[j] + "'");
      d.rows.push_back(std::move(cells));
      d.lines.push_back(line_no);
    }
    if (nl == text.size()) break;
  }
  if (!header) throw DesignError(d.source + ":1: no header line (a design is CSV: KEY,KEY,...)");
  if (d.rows.empty()) throw DesignError(d.source + ":2: no cases (one line per case)");
  return d;
}

Design read_design_csv(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw DesignError(file.string() + ": cannot read the design file");
  std::ostringstream os;
  os << in.rdbuf();
  return parse_design_csv(os.str(), file.string());
}

std::string design_to_csv(const Design& d) {
  std::string s;
  auto row = [&s](const std::vector<std::string>& cells) {
    for (std::size_t j = 0; j < cells.size(); ++j) s += (j ? "," : "") + cells[j];
    s += '\n';
  };
  row(d.columns);
  for (const auto& r : d.rows) row(r);
  return s;
}

DesignRange parse_design_range(const std::string& text, bool with_count,
                               const std::string& option) {
  const std::string form = with_count ? "KEY=LO:HI:N" : "KEY=LO:HI";
  auto bad = [&](const std::string& why) {
    return DesignError(option + " '" + text + "': " + why + " (expected " + form + ")");
  };
  const auto eq = text.find('=');
  if (eq == std::string::npos) throw bad("no '='");
  DesignRange r;
  r.key = trim(std::string_view(text).substr(0, eq));
  r.option = option + " '" + text + "'";
  if (r.key.empty()) throw bad("no key");
  std::vector<std::string> parts;
  std::string rest = text.substr(eq + 1);
  std::size_t start = 0;
  while (true) {
    const auto c = rest.find(':', start);
    parts.push_back(trim(std::string_view(rest).substr(
        start, c == std::string::npos ? std::string::npos : c - start)));
    if (c == std::string::npos) break;
    start = c + 1;
  }
  if (parts.size() != (with_count ? 3u : 2u)) throw bad("wrong number of ':'-separated fields");
  auto number = [&](const std::string& s, const char* what) {
    double v = 0;
    const auto res = parse_double(s.data(), s.data() + s.size(), v);
    if (res.ec != std::errc() || res.ptr != s.data() + s.size() || !std::isfinite(v))
      throw bad(std::string(what) + " '" + s + "' is not a finite number");
    return v;
  };
  r.lo = number(parts[0], "LO");
  r.hi = number(parts[1], "HI");
  if (!(r.lo <= r.hi)) throw bad("LO must not be above HI");
  if (with_count) {
    std::int64_t n = 0;
    const auto& s = parts[2];
    const auto res = std::from_chars(s.data(), s.data() + s.size(), n);
    if (res.ec != std::errc() || res.ptr != s.data() + s.size() || n < 1 || n > 100000)
      throw bad("N '" + s + "' is not an integer in [1, 100000]");
    r.n = n;
  }
  return r;
}

std::string design_value_text(const std::string& column, double v) {
  if (is_integer_column(column)) return std::to_string(std::llround(v));
  std::string s = format_double_shortest(v);
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";  // a TOML float, not an integer
  return s;
}

namespace {
Design generated(const std::vector<DesignRange>& ranges) {
  Design d;
  d.source = "design.csv";
  for (const auto& r : ranges) {
    d.columns.push_back(r.key);
    d.column_options.push_back(r.option.empty() ? r.key : r.option);
  }
  check_design_columns(d);
  return d;
}
void number_lines(Design& d) {
  d.lines.resize(d.rows.size());
  std::iota(d.lines.begin(), d.lines.end(), std::size_t{2});
}
}  // namespace

Design grid_design(const std::vector<DesignRange>& axes) {
  Design d = generated(axes);
  std::size_t total = 1;
  for (const auto& a : axes) {
    total *= static_cast<std::size_t>(a.n);
    if (total > 10000000) throw DesignError("--grid: more than 10 000 000 cases");
  }
  for (std::size_t i = 0; i < total; ++i) {
    std::vector<std::string> row(axes.size());
    std::size_t rest = i;
    for (std::size_t j = axes.size(); j-- > 0;) {
      const auto& a = axes[j];
      const auto n = static_cast<std::size_t>(a.n);
      const std::size_t k = rest % n;
      rest /= n;
      const double v =
          n == 1 ? a.lo
                 : a.lo + (a.hi - a.lo) * static_cast<double>(k) / static_cast<double>(n - 1);
      row[j] = design_value_text(a.key, v);
    }
    d.rows.push_back(std::move(row));
  }
  number_lines(d);
  return d;
}

Design cross_designs(const Design& rows, const Design& each) {
  Design d;
  d.source = rows.source;
  const auto options_of = [](const Design& x) {
    if (generated_design(x)) return x.column_options;
    std::vector<std::string> o;
    for (const auto& c : x.columns) o.push_back(x.source + " column " + c);
    return o;
  };
  d.columns = rows.columns;
  d.column_options = options_of(rows);
  const auto more = options_of(each);
  for (std::size_t j = 0; j < each.columns.size(); ++j) {
    for (std::size_t k = 0; k < rows.columns.size(); ++k)
      if (design_column_key(rows.columns[k]) == design_column_key(each.columns[j]))
        throw DesignError(more[j] + ": column '" + each.columns[j] + "' is also in " +
                          d.column_options[k] + ": give it once");
    d.columns.push_back(each.columns[j]);
    d.column_options.push_back(more[j]);
  }
  for (const auto& r : rows.rows)
    for (const auto& e : each.rows) {
      std::vector<std::string> row = r;
      row.insert(row.end(), e.begin(), e.end());
      d.rows.push_back(std::move(row));
    }
  number_lines(d);
  return d;
}

double LatinHypercube::unit(std::size_t i, std::size_t j) const {
  const std::size_t k = i * dimensions + j;
  return (static_cast<double>(stratum[k]) + offset[k]) / static_cast<double>(points);
}

LatinHypercube latin_hypercube(std::size_t points, std::size_t dimensions, std::uint64_t seed) {
  LatinHypercube h;
  h.points = points, h.dimensions = dimensions;
  h.stratum.assign(points * dimensions, 0);
  h.offset.assign(points * dimensions, 0.0);
  RandomStream rng(seed, 0x4c4853);
  std::vector<std::size_t> perm(points);
  for (std::size_t j = 0; j < dimensions; ++j) {
    std::iota(perm.begin(), perm.end(), std::size_t{0});
    for (std::size_t i = points; i-- > 1;) {  // Fisher-Yates: swap i with k uniform in [0, i]
      auto k = static_cast<std::size_t>(rng.uniform_open01() * static_cast<double>(i + 1));
      k = std::min(k, i);
      std::swap(perm[i], perm[k]);
    }
    for (std::size_t i = 0; i < points; ++i) {
      h.stratum[i * dimensions + j] = perm[i];
      h.offset[i * dimensions + j] = rng.uniform_open01();
    }
  }
  return h;
}

Design lhs_design(const std::vector<DesignRange>& ranges, std::int64_t n, std::uint64_t seed) {
  if (n < 1 || n > 10000000) throw DesignError("--lhs: N must be in [1, 10 000 000]");
  Design d = generated(ranges);
  const auto count = static_cast<std::size_t>(n);
  d.rows.assign(count, std::vector<std::string>(ranges.size()));
  const LatinHypercube h = latin_hypercube(count, ranges.size(), seed);
  for (std::size_t j = 0; j < ranges.size(); ++j) {
    const auto& r = ranges[j];
    for (std::size_t i = 0; i < count; ++i) {
      const std::size_t k = i * ranges.size() + j;
      // The sweep's values as they always were: lo + (hi - lo) (stratum + offset) / N.
      const double v = r.lo + (r.hi - r.lo) * (static_cast<double>(h.stratum[k]) + h.offset[k]) /
                                  static_cast<double>(count);
      d.rows[i][j] = design_value_text(r.key, v);
    }
  }
  number_lines(d);
  return d;
}

}  // namespace afsim
