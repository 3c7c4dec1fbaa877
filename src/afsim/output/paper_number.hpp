#pragma once
// Numbers in the Markdown tables (table1.md, fidelity.md, compare.md) in the style of the
// paper's Table 1: at most 4 significant digits and at most 2 decimals (9.81, 101.4, 5598);
// the CSV files keep every digit.
#include <cmath>
#include <iomanip>
#include <sstream>
#include <string>

namespace afsim {

inline std::string paper_number(double v) {
  if (!std::isfinite(v)) return "n/a";
  std::ostringstream os;
  const double a = std::fabs(v);
  const int decimals = a >= 1000 ? 0 : a >= 100 ? 1 : 2;
  os << std::fixed << std::setprecision(decimals) << v;
  return os.str();
}

}  // namespace afsim
