#include "afsim/model/number_text.hpp"

#include <clocale>
#include <cmath>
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

}  // namespace afsim
