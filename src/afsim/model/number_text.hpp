#pragma once
// Numbers as text without std::from_chars and std::to_chars for double.
//
// A decimal number read from text, as std::from_chars(first, last, double&) reads it (the
// general format): an optional '-', then digits with an optional '.' and an optional exponent
// ("1", "-0.5", ".5", "5.", "1e-3"), or "inf", "infinity", "nan", "nan(chars)" in any case; no
// leading whitespace and no '+'. It reads the longest such prefix and returns where it ended.
//
// The one number parser of the library (RR files, CSV cells, design ranges, figure inputs):
// the libc++ of Debian's emscripten (LLVM 14) has no std::from_chars for double, so this parses
// in the same way everywhere, and the native tests check it against libstdc++'s from_chars.
// The digits are converted by strtod (correctly rounded in glibc and in emscripten's musl),
// with the decimal point of the C locale whatever LC_NUMERIC says.
#include <charconv>
#include <string>

namespace afsim {

/// std::from_chars for double: ec is std::errc{} with the value set, invalid_argument (no
/// number at `first`, value untouched) or result_out_of_range (a finite number too large for a
/// double, or a non-zero one that rounds to zero; value untouched), and ptr is the end of the
/// number read (first when none).
std::from_chars_result parse_double(const char* first, const char* last, double& value);

/// The shortest text that reads back to `v`, as std::to_chars(first, last, v) writes it (the
/// plain format: the shorter of fixed and scientific notation, fixed on a tie; "2.42", "1e-05",
/// "123456", "-0", "inf", "nan"), which emscripten's libc++ lacks too. The digits are the
/// fewest that round-trip through strtod, correctly rounded by snprintf.
std::string format_double_shortest(double v);

}  // namespace afsim
