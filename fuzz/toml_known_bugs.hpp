#pragma once
// What the fuzz targets whose input goes through toml++ (fuzz_config, fuzz_calibration_file)
// share about toml++'s known bugs: the assertion handler and the whitespace test below.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string_view>

#include "toml_assert_hook.hpp"

namespace afsim::fuzz {

// Known toml++ 3.3.0 bugs (Debian 12 libtomlplusplus-dev 3.3.0+ds-1), not afsim's; fuzz/README.md
// describes them. Precondition violations: toml++'s internal assertions reach the handler
// below (fuzz/toml_assert_hook.hpp). Listed ones (by file and line of the installed headers, so
// that a new toml++ version fails loudly and gets re-checked) are let through: the parser goes
// on as in the Debian library, which is built without assertions, and must then reject the
// document with a syntax error, as that library does. Any other assertion aborts.
struct KnownTomlAssert {
  const char* file_suffix;
  int line;
  const char* what;
};
inline constexpr KnownTomlAssert kKnownTomlAsserts[] = {
    // parse_table_header() calls parse_key() on `[+a]`, `[#]`, `[[[1]]]`, `[` + line break;
    // upstream marzer/tomlplusplus pull request 301.
    {"toml++/impl/parser.inl", 3037, "is_bare_key_character(*cp) || is_string_delimiter(*cp)"},
    // parse_array() calls parse_value() on a '}' where a value is expected: `b = [}`.
    {"toml++/impl/parser.inl", 2549, "!is_value_terminator(*cp)"},
    // parse_date_time() calls parse_time() on a non-digit after the 'T': `m = 1979-05-27T:`.
    {"toml++/impl/parser.inl", 2345, "is_decimal_digit(*cp)"},
    // parse_value() scans a date followed by a space and a digit as one value: `a = 1979-02-27 0`.
    {"toml++/impl/parser.inl", 2636, "!is_value_terminator(*cp)"},
};

inline bool known_toml_bug_hit = false;  // set by the handler, per input

inline void on_toml_assert(const char* expr, const char* file, int line) {
  const std::string_view f(file);
  for (const auto& k : kKnownTomlAsserts)
    if (line == k.line && std::string_view(expr) == k.what &&
        f.size() >= std::strlen(k.file_suffix) &&
        f.substr(f.size() - std::strlen(k.file_suffix)) == k.file_suffix) {
      known_toml_bug_hit = true;
      return;
    }
  std::fprintf(stderr, "%s:%d: toml++ assertion failed: %s\n", file, line, expr);
  std::abort();
}

/// Undefined behaviour that no hook can intercept: is_non_ascii_horizontal_whitespace() reaches
/// TOML_UNREACHABLE (__builtin_unreachable, in every build) for the code points U+00A1-U+0499,
/// U+2F6E-U+3367 (except U+3000) and U+FC06-U+FEFE, e.g. when one follows a bare key
/// (`V0_mlé = 1`); upstream marzer/tomlplusplus issues 190 and 295, fixed by pull request 305.
/// Documents containing such a code point anywhere are skipped (a conservative test: UTF-8
/// sequences decoded leniently).
inline bool hits_toml_whitespace_bug(std::string_view text) {
  auto cont = [&text](std::size_t i) {
    return i < text.size() && (static_cast<unsigned char>(text[i]) & 0xC0) == 0x80;
  };
  auto bits = [&text](std::size_t i) {
    return static_cast<std::uint32_t>(static_cast<unsigned char>(text[i]) & 0x3F);
  };
  for (std::size_t i = 0; i < text.size(); ++i) {
    const auto b = static_cast<unsigned char>(text[i]);
    std::uint32_t cp = 0;
    if (b >= 0xC2 && b <= 0xDF && cont(i + 1))
      cp = (static_cast<std::uint32_t>(b & 0x1F) << 6) | bits(i + 1);
    else if (b >= 0xE0 && b <= 0xEF && cont(i + 1) && cont(i + 2))
      cp = (static_cast<std::uint32_t>(b & 0x0F) << 12) | (bits(i + 1) << 6) | bits(i + 2);
    else
      continue;
    if ((cp >= 0xA1 && cp <= 0x499) || (cp >= 0x2F6E && cp <= 0x3367 && cp != 0x3000) ||
        (cp >= 0xFC06 && cp <= 0xFEFE))
      return true;
  }
  return false;
}

}  // namespace afsim::fuzz
