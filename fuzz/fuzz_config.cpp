// libFuzzer target for the configuration loader (load_parameters_from_text, the code path of
// `afsim run --config FILE --set KEY=VALUE`), in memory: no file is written.
//
// Input: a TOML config file, optionally followed by a line that is exactly `--set` and then
// one `--set` override per line:
//
//   base = "nsr"
//   [rhythm]
//   hr_bpm = 90.0
//   --set
//   heart.lv.V0_ml = 3.0
//   rhythm.kind="af"
//
// ConfigError is the expected outcome of bad input and is ignored. Anything else (another
// exception, a crash, a sanitizer report, a leak) is a finding. An accepted config must also
// survive the documented round trip: parameters_to_toml(p) loads back to the same document.
// No file is read: a recorded rhythm's rhythm.rr_file (any path) reads kFuzzRrFile (the RR
// parser has its own target, fuzz_rr_file.cpp).
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "afsim/input/config_loader.hpp"
#include "toml_assert_hook.hpp"

namespace {

constexpr std::string_view kSetMarker = "--set";
constexpr const char* kFuzzRrFile = "# RR intervals [s]\n0.8\n0.65\n1.05\n";

std::string read_fuzz_rr_file(const std::filesystem::path&) { return kFuzzRrFile; }

/// Splits `input` at the first line equal to kSetMarker: the config text before it, and the
/// lines after it as overrides (a final newline does not add an empty override).
void split_input(std::string_view input, std::string_view& config,
                 std::vector<std::string>& overrides) {
  config = input;
  std::string_view rest;
  bool found = false;
  for (std::size_t start = 0; start <= input.size();) {
    const std::size_t nl = input.find('\n', start);
    const std::size_t end = nl == std::string_view::npos ? input.size() : nl;
    if (input.substr(start, end - start) == kSetMarker) {
      config = input.substr(0, start);
      rest = nl == std::string_view::npos ? std::string_view{} : input.substr(nl + 1);
      found = true;
      break;
    }
    if (nl == std::string_view::npos) break;
    start = nl + 1;
  }
  if (!found) return;
  while (!rest.empty()) {
    const std::size_t nl = rest.find('\n');
    overrides.emplace_back(rest.substr(0, nl));
    rest = nl == std::string_view::npos ? std::string_view{} : rest.substr(nl + 1);
  }
}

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
constexpr KnownTomlAssert kKnownTomlAsserts[] = {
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

bool known_toml_bug_hit = false;  // set by the handler, per input

void on_toml_assert(const char* expr, const char* file, int line) {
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
bool hits_toml_whitespace_bug(std::string_view text) {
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

[[noreturn]] void fail(const char* what, const std::string& detail) {
  std::fprintf(stderr, "fuzz_config: %s\n%s\n", what, detail.c_str());
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  std::string_view config;
  afsim::ConfigRequest request;
  request.read_rr_file = read_fuzz_rr_file;
  std::vector<std::string> overrides;
  split_input(input, config, overrides);
  // Inputs that would only reproduce the known toml++ undefined behaviour are skipped.
  if (hits_toml_whitespace_bug(config)) return 0;
  for (const auto& o : overrides)
    if (hits_toml_whitespace_bug(o)) return 0;
  request.overrides.assign(overrides.begin(), overrides.end());
  afsim::fuzz::toml_assert_handler = on_toml_assert;
  known_toml_bug_hit = false;

  afsim::Parameters p;
  try {
    p = afsim::load_parameters_from_text(config, "fuzz.toml", request);
  } catch (const afsim::ConfigError& e) {
    if (known_toml_bug_hit &&
        std::string_view(e.what()).find("TOML syntax error") == std::string_view::npos)
      fail("toml++ did not reject a document after a known precondition violation",
           std::string(e.what()) + "\n" + std::string(input));
    return 0;  // rejected input: the expected failure
  }
  if (known_toml_bug_hit)
    fail("toml++ accepted a document after a known precondition violation", std::string(input));

  const std::string dump = afsim::parameters_to_toml(p);
  try {
    afsim::ConfigRequest again_request;
    again_request.read_rr_file = read_fuzz_rr_file;
    const std::string again = afsim::parameters_to_toml(
        afsim::load_parameters_from_text(dump, "dump.toml", again_request));
    if (again != dump) fail("parameters_to_toml round trip changed the document", dump);
  } catch (const afsim::ConfigError& e) {
    fail("parameters_to_toml output is rejected by the loader",
         std::string(e.what()) + "\n" + dump);
  }
  return 0;
}
