// libFuzzer target for the calibration file of `afsim calibrate FILE` (load_calibration_text of
// src/afsim/calibration/calibration_file.hpp, docs/calibration.md "The file"), in memory.
//
// Input: a calibration file (TOML), e.g.
//
//   base = "anselmino2015-af"
//   [[parameter]]
//   key = "heart.lv.E_active_mmHg_per_ml"
//   lower = 1.5
//   upper = 3.5
//   [[target]]
//   index = "SV"
//   value = 58.0
//   sd = 3.0
//
// A relative base config file is looked up in a directory that does not exist, so that no file
// of the working directory is read (an absolute path is read as `afsim calibrate` would).
// CalibrationError (a ConfigError) is the expected outcome of bad input. A finding is anything
// else (another exception, a crash, a sanitizer report, a leak, a timeout), an error message
// that is not one line of printable text starting with "fuzz.toml:", or an accepted file that
// breaks what load_calibration_text promises: at least one parameter and one target, each
// parameter's lower < upper (lower > 0 on a log scale) with its start inside them, each target's
// value finite and sd > 0, each target's rate one of the file's rates, no key fitted twice.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <set>
#include <string>
#include <string_view>

#include "afsim/calibration/calibration_file.hpp"
#include "toml_known_bugs.hpp"

namespace {

constexpr std::string_view kSource = "fuzz.toml";

[[noreturn]] void fail(const char* what, std::string_view detail) {
  std::fprintf(stderr, "fuzz_calibration_file: %s\n%.*s\n", what, static_cast<int>(detail.size()),
               detail.data());
  std::abort();
}

void check_message(std::string_view msg) {
  for (const char c : msg)
    if ((static_cast<unsigned char>(c) < 0x20 && c != '\t') || c == 0x7F)
      fail("error message is not one line of printable text", msg);
  if (msg.substr(0, kSource.size() + 1) != std::string(kSource) + ":")
    fail("error message does not start with the file", msg);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  if (afsim::fuzz::hits_toml_whitespace_bug(text)) return 0;
  afsim::fuzz::toml_assert_handler = afsim::fuzz::on_toml_assert;
  afsim::fuzz::known_toml_bug_hit = false;

  afsim::CalibrationFile f;
  try {
    f = afsim::load_calibration_text(text, kSource, "/nonexistent-afsim-fuzz-directory");
  } catch (const afsim::ConfigError& e) {
    if (afsim::fuzz::known_toml_bug_hit &&
        std::string_view(e.what()).find("TOML syntax error") == std::string_view::npos)
      fail("toml++ did not reject a document after a known precondition violation",
           std::string(e.what()) + "\n" + std::string(text));
    check_message(e.what());
    return 0;
  }
  if (afsim::fuzz::known_toml_bug_hit)
    fail("toml++ accepted a document after a known precondition violation", text);

  if (f.parameters.empty() || f.targets.empty())
    fail("accepted without parameters or targets", text);
  std::set<std::string> keys;
  for (const auto& p : f.parameters) {
    if (!keys.insert(p.key).second) fail("accepted a key fitted twice", text);
    if (!(std::isfinite(p.lower) && std::isfinite(p.upper) && p.lower < p.upper))
      fail("accepted bounds that are not lower < upper", text);
    if (p.scale == afsim::ParameterScale::log && !(p.lower > 0))
      fail("accepted a log scale with lower <= 0", text);
    if (!(p.start >= p.lower && p.start <= p.upper))
      fail("accepted a start outside the bounds", text);
  }
  const std::size_t rates = f.rates().size();
  for (const auto& t : f.targets) {
    if (!std::isfinite(t.value) || !(t.sd > 0) || !std::isfinite(t.sd))
      fail("accepted a target whose value is not finite or whose sd is not > 0", text);
    if (t.rate >= rates) fail("accepted a target at a rate the file does not list", text);
  }
  return 0;
}
