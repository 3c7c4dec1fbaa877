#include "afsim/sweep/cases_table.hpp"

#include <charconv>
#include <cmath>

#include "afsim/analysis/index_catalog.hpp"
#include "afsim/model/number_text.hpp"

namespace afsim {

std::string shortest_number(double v) {
  if (!std::isfinite(v)) return "nan";
  return format_double_shortest(v);
}

namespace {
std::string quoted(std::string s) {
  for (char& c : s)
    if (c == '\n' || c == '\r') c = ' ';
  if (s.find_first_of(",\"") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}
}  // namespace

std::string cases_csv(const Design& d, const std::vector<CaseRecord>& records) {
  std::string s = "case";
  for (const auto& c : d.columns) s += "," + c;
  for (const auto& info : index_catalog()) {
    const std::string unit = "[" + std::string(info.unit) + "]";
    s += "," + std::string(info.key) + "_mean" + unit + "," + std::string(info.key) + "_sd" + unit;
  }
  s += ",status,message\n";
  for (const auto& r : records) {
    s += std::to_string(r.index + 1);
    for (const auto& cell : r.inputs) s += "," + cell;
    for (const auto& st : r.indexes) {
      if (r.ok)
        s += "," + shortest_number(st.mean) + "," + shortest_number(st.sd);
      else
        s += ",,";
    }
    s += r.ok ? ",ok," : ",failed,";
    s += quoted(r.message);
    s += '\n';
  }
  return s;
}

}  // namespace afsim
