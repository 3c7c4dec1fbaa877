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
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>
#include <vector>

#include "afsim/io/config_loader.hpp"

namespace {

constexpr std::string_view kSetMarker = "--set";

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

bool is_key_start(char c) {
  return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' ||
         c == '-' || c == '"' || c == '\'';
}

/// Known toml++ bug, not afsim's: toml++ 3.3.0 (Debian 12) calls parser::parse_key() on a table
/// header whose first key character is neither a bare-key character nor a quote (`[+a]`, `[#]`,
/// `[[[1]]]`, `[` then a line break), which violates its TOML_ASSERT_ASSUME precondition: an
/// assert abort in this build (toml++ compiled without NDEBUG), formally undefined behaviour in
/// NDEBUG builds, where the Debian library in practice reports a syntax error. Fixed upstream in
/// marzer/tomlplusplus pull request 301. Documents with such a header line are skipped so that
/// the fuzzer can get past it; drop this check once the Debian package has the fix.
bool hits_toml_table_header_bug(std::string_view text) {
  if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);  // the reader skips a BOM
  for (std::size_t start = 0; start < text.size();) {
    const std::size_t nl = std::min(text.find('\n', start), text.size());
    std::string_view line = text.substr(start, nl - start);
    start = nl + 1;
    auto skip_blank = [&line] {
      const std::size_t n = line.find_first_not_of(" \t");
      line.remove_prefix(n == std::string_view::npos ? line.size() : n);
      return n != 0;
    };
    skip_blank();
    if (line.empty() || line.front() != '[') continue;
    line.remove_prefix(1);
    const bool blank = skip_blank();
    if (!line.empty() && line.front() == '[') {
      if (blank) continue;  // `[ [`: toml++ reports an error before parse_key()
      line.remove_prefix(1);
      skip_blank();
    }
    // A line break or the end right after the brackets also reaches parse_key() (`[\n`), except
    // at the very end of the document, which toml++ checks first.
    if (line.empty()) {
      if (nl < text.size()) return true;
      continue;
    }
    if (line.front() != ']' && !is_key_start(line.front())) return true;
  }
  return false;
}

/// Known toml++ bug, not afsim's: in toml++ 3.3.0 is_non_ascii_horizontal_whitespace() reaches
/// TOML_UNREACHABLE (__builtin_unreachable: undefined behaviour in every build) for the code
/// points U+00A1-U+0499, U+2F6E-U+3367 (except U+3000) and U+FC06-U+FEFE, e.g. when one follows
/// a bare key (`V0_mlé = 1`). Upstream marzer/tomlplusplus issues 190 and 295, fixed by pull
/// request 305. Documents containing such a code point anywhere are skipped (a conservative
/// test: UTF-8 sequences decoded leniently); drop this once the Debian package has the fix.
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

bool hits_known_toml_bug(std::string_view text) {
  return hits_toml_table_header_bug(text) || hits_toml_whitespace_bug(text);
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
  split_input(input, config, request.overrides);
  // Inputs that would only reproduce the two known toml++ bugs above are skipped.
  if (hits_known_toml_bug(config)) return 0;
  for (const auto& o : request.overrides)
    if (hits_known_toml_bug(o)) return 0;

  afsim::Parameters p;
  try {
    p = afsim::load_parameters_from_text(config, "fuzz.toml", request);
  } catch (const afsim::ConfigError&) {
    return 0;  // rejected input: the expected failure
  }

  const std::string dump = afsim::parameters_to_toml(p);
  try {
    const std::string again =
        afsim::parameters_to_toml(afsim::load_parameters_from_text(dump, "dump.toml"));
    if (again != dump) fail("parameters_to_toml round trip changed the document", dump);
  } catch (const afsim::ConfigError& e) {
    fail("parameters_to_toml output is rejected by the loader",
         std::string(e.what()) + "\n" + dump);
  }
  return 0;
}
