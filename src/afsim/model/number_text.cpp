#include "afsim/model/number_text.hpp"

#include <clocale>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <system_error>

namespace afsim {

namespace {
bool is_digit(char c) { return c >= '0' && c <= '9'; }
char lower(char c) { return c >= 'A' && c <= 'Z' ? static_cast<char>(c - 'A' + 'a') : c; }

/// Whether [p, last) starts with `word` (lowercase), in any case.
bool starts_with_word(const char* p, const char* last, const char* word) {
  for (; *word; ++word, ++p)
    if (p == last || lower(*p) != *word) return false;
  return true;
}

/// The end of "inf", "infinity", "nan" or "nan(chars)" at p, or p when none.
const char* special_end(const char* p, const char* last) {
  if (starts_with_word(p, last, "infinity")) return p + 8;
  if (starts_with_word(p, last, "inf")) return p + 3;
  if (!starts_with_word(p, last, "nan")) return p;
  const char* q = p + 3;
  if (q == last || *q != '(') return q;
  const char* r = q + 1;
  while (r != last && (is_digit(*r) || (lower(*r) >= 'a' && lower(*r) <= 'z') || *r == '_')) ++r;
  return r != last && *r == ')' ? r + 1 : q;
}
}  // namespace

std::from_chars_result parse_double(const char* first, const char* last, double& value) {
  const char* p = first;
  const bool negative = p != last && *p == '-';
  if (negative) ++p;
  if (const char* end = special_end(p, last); end != p) {
    const bool nan = lower(*p) == 'n';
    const double v = nan ? std::nan("") : HUGE_VAL;
    value = negative ? -v : v;
    return {end, std::errc{}};
  }
  bool nonzero = false;
  std::size_t digits = 0;
  for (; p != last && is_digit(*p); ++p, ++digits) nonzero = nonzero || *p != '0';
  if (p != last && *p == '.') {
    ++p;
    for (; p != last && is_digit(*p); ++p, ++digits) nonzero = nonzero || *p != '0';
  }
  if (digits == 0) return {first, std::errc::invalid_argument};
  if (p != last && (*p == 'e' || *p == 'E')) {
    const char* q = p + 1;
    if (q != last && (*q == '+' || *q == '-')) ++q;
    if (q != last && is_digit(*q)) {
      while (q != last && is_digit(*q)) ++q;
      p = q;
    }
  }
  std::string text(first, p);
  // strtod reads the decimal point of LC_NUMERIC; the text's is always '.'.
  const char point = *std::localeconv()->decimal_point;
  if (point != '.')
    for (char& c : text)
      if (c == '.') c = point;
  const double v = std::strtod(text.c_str(), nullptr);
  if (std::isinf(v) || (v == 0 && nonzero)) return {p, std::errc::result_out_of_range};
  value = v;
  return {p, std::errc{}};
}

std::string format_double_shortest(double v) {
  if (std::isnan(v)) return std::signbit(v) ? "-nan" : "nan";
  if (std::isinf(v)) return v < 0 ? "-inf" : "inf";
  if (v == 0) return std::signbit(v) ? "-0" : "0";
  const bool negative = v < 0;
  const double a = std::fabs(v);
  // The fewest significant digits that read back to a: d.ddd...e[+-]XX.
  char buf[40];
  for (int precision = 0; precision < 17; ++precision) {
    std::snprintf(buf, sizeof buf, "%.*e", precision, a);
    double back = 0;
    const std::string text(buf);
    if (parse_double(text.data(), text.data() + text.size(), back).ec == std::errc{} && back == a)
      break;
  }
  const std::string sci(buf);
  const std::size_t e = sci.find('e');
  std::string digits = sci.substr(0, 1) + (e > 1 ? sci.substr(2, e - 2) : "");
  const int exponent = std::atoi(sci.c_str() + e + 1);
  const int n = static_cast<int>(digits.size());
  // Scientific: d[.ddd]e+XX with at least two exponent digits, as printf writes it.
  std::string scientific = digits.substr(0, 1);
  if (n > 1) scientific += "." + digits.substr(1);
  char exp_text[16];
  std::snprintf(exp_text, sizeof exp_text, "e%c%02d", exponent < 0 ? '-' : '+', std::abs(exponent));
  scientific += exp_text;
  std::string fixed;
  if (exponent < 0) {
    fixed = "0." + std::string(static_cast<std::size_t>(-exponent - 1), '0') + digits;
  } else if (n <= exponent + 1) {
    // A whole number: its exact digits (as to_chars writes it: 1152921504606846976, not ...7000).
    char whole[400];
    std::snprintf(whole, sizeof whole, "%.0f", a);
    fixed = whole;
  } else {
    fixed = digits.substr(0, static_cast<std::size_t>(exponent + 1)) + "." +
            digits.substr(static_cast<std::size_t>(exponent + 1));
  }
  const std::string& shortest = scientific.size() < fixed.size() ? scientific : fixed;
  return negative ? "-" + shortest : shortest;
}

}  // namespace afsim
