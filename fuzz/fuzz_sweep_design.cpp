// libFuzzer target for the design file of `afsim sweep --design FILE` (parse_design_csv,
// check_design_columns and case_parameters of src/afsim/sweep/, docs/sweeps.md "Design files"),
// in memory: no file is read or written.
//
// Input: a design CSV, e.g.
//
//   hr,heart.lv.E_active_mmHg_per_ml,seed
//   70,2.5,1
//
// Each case is resolved from the default preset as `afsim sweep` does (case_parameters: the
// base request, then one override per column); the first kMaxCases cases are resolved (a later
// case goes through the same code). DesignError (a ConfigError) is the expected outcome of bad
// input. A finding is anything else (another exception, a crash, a sanitizer report, a leak, a
// timeout), an error message that is not one line of printable text starting with
// "fuzz.csv:LINE:" or "fuzz.csv: " with LINE inside the input (COLUMN, when given, inside the
// header or the row), or an accepted design that design_to_csv does not write back to the same
// columns and cells.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <string_view>

#include "afsim/sweep/case_parameters.hpp"
#include "afsim/sweep/design.hpp"
#include "toml_known_bugs.hpp"

namespace {

constexpr std::string_view kSource = "fuzz.csv";
constexpr std::size_t kMaxCases = 8;

std::string read_fuzz_rr_file(const std::filesystem::path&) { return "0.8\n0.65\n1.05\n"; }

[[noreturn]] void fail(const char* what, std::string_view detail) {
  std::fprintf(stderr, "fuzz_sweep_design: %s\n%.*s\n", what, static_cast<int>(detail.size()),
               detail.data());
  std::abort();
}

/// One line of printable text (UTF-8 beyond ASCII and tab are text; other control characters
/// are not).
void check_printable(std::string_view msg) {
  for (const char c : msg)
    if ((static_cast<unsigned char>(c) < 0x20 && c != '\t') || c == 0x7F)
      fail("error message is not one line of printable text", msg);
}

std::size_t number_at(std::string_view s, std::size_t& i) {
  std::size_t n = 0;
  const std::size_t start = i;
  for (; i < s.size() && s[i] >= '0' && s[i] <= '9' && i - start < 12; ++i)
    n = n * 10 + static_cast<std::size_t>(s[i] - '0');
  return i == start ? 0 : n;
}

void check_message(std::string_view msg, std::string_view text, std::size_t max_cells) {
  check_printable(msg);
  if (msg.substr(0, kSource.size()) != kSource) fail("error message does not name the file", msg);
  const std::string_view rest = msg.substr(kSource.size());
  if (rest.substr(0, 2) == ": ") return;  // about the whole file
  if (rest.empty() || rest.front() != ':') fail("error message: no ':' after the file", msg);
  std::size_t i = 1;
  const std::size_t line = number_at(rest, i);
  std::size_t lines = 1;
  for (const char c : text) lines += c == '\n';
  // "no cases" points at line 2 of a one-line file: where the first case is missing.
  if (line < 1 || line > lines + 1) fail("error message names a line outside the input", msg);
  if (rest.substr(i, 2) == ": ") return;
  if (i >= rest.size() || rest[i] != ':') fail("error message: no ': ' after the line", msg);
  ++i;
  const std::size_t column = number_at(rest, i);
  if (column < 1 || column > max_cells + 1 || rest.substr(i, 2) != ": ")
    fail("error message names a column outside the input", msg);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  // A cell is TOML text: skip the inputs that only reproduce toml++'s known undefined behaviour.
  if (afsim::fuzz::hits_toml_whitespace_bug(text)) return 0;
  afsim::fuzz::toml_assert_handler = afsim::fuzz::on_toml_assert;
  std::size_t max_cells = 0;  // the most cells of any line: bounds a message's COLUMN
  for (std::size_t start = 0, cells = 1; start <= text.size(); ++start) {
    if (start == text.size() || text[start] == '\n') {
      max_cells = std::max(max_cells, cells);
      cells = 1;
    } else if (text[start] == ',') {
      ++cells;
    }
  }

  afsim::Design d;
  try {
    d = afsim::parse_design_csv(text, std::string(kSource));
    afsim::check_design_columns(d);
  } catch (const afsim::ConfigError& e) {
    check_message(e.what(), text, max_cells);
    return 0;
  }
  if (d.columns.empty() || d.rows.empty()) fail("accepted a design without columns or cases", text);
  for (const auto& row : d.rows)
    if (row.size() != d.columns.size()) fail("accepted a row of another width", text);
  if (d.lines.size() != d.rows.size()) fail("a row without its line", text);

  // design_to_csv writes a design that reads back to the same columns and cells.
  try {
    const afsim::Design again = afsim::parse_design_csv(afsim::design_to_csv(d), "again.csv");
    if (again.columns != d.columns || again.rows != d.rows)
      fail("design_to_csv does not read back to the same design", afsim::design_to_csv(d));
  } catch (const afsim::ConfigError& e) {
    fail("design_to_csv output is refused", std::string(e.what()) + "\n" + afsim::design_to_csv(d));
  }

  afsim::ConfigRequest base;
  base.read_rr_file = read_fuzz_rr_file;
  for (std::size_t row = 0; row < d.rows.size() && row < kMaxCases; ++row) {
    afsim::fuzz::known_toml_bug_hit = false;
    try {
      (void)afsim::case_parameters(base, d, row);
    } catch (const afsim::ConfigError& e) {
      check_message(e.what(), text, max_cells);
      return 0;
    }
    if (afsim::fuzz::known_toml_bug_hit)
      fail("toml++ accepted a cell after a known precondition violation", text);
  }
  return 0;
}
