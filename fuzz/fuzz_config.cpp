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
#include "toml_known_bugs.hpp"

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
  if (afsim::fuzz::hits_toml_whitespace_bug(config)) return 0;
  for (const auto& o : overrides)
    if (afsim::fuzz::hits_toml_whitespace_bug(o)) return 0;
  request.overrides.assign(overrides.begin(), overrides.end());
  afsim::fuzz::toml_assert_handler = afsim::fuzz::on_toml_assert;
  afsim::fuzz::known_toml_bug_hit = false;

  afsim::Parameters p;
  try {
    p = afsim::load_parameters_from_text(config, "fuzz.toml", request);
  } catch (const afsim::ConfigError& e) {
    if (afsim::fuzz::known_toml_bug_hit &&
        std::string_view(e.what()).find("TOML syntax error") == std::string_view::npos)
      fail("toml++ did not reject a document after a known precondition violation",
           std::string(e.what()) + "\n" + std::string(input));
    return 0;  // rejected input: the expected failure
  }
  if (afsim::fuzz::known_toml_bug_hit)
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
