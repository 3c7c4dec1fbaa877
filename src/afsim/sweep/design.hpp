#pragma once
// A sweep design (docs/sweeps.md): named columns and one row per case, each cell the TOML text
// of a value, as `--set KEY=VALUE` takes it.
//
// Columns are configuration keys ("heart.lv.E_active_mmHg_per_ml") or the short names of the
// `afsim run` options: hr (rhythm.hr_bpm), rhythm (rhythm.kind, a bare name), seed
// (simulation.seed), beats (simulation.beats) and preset (the base preset of the case, a bare
// name). A file is CSV without quoting: a header line, then one line per case; cells are split
// at ',' and trimmed of spaces; blank lines and lines starting with '#' are skipped (their line
// numbers still count in messages). Errors are DesignError "FILE:LINE:COLUMN: what is wrong"
// (LINE as an editor counts it, COLUMN the 1-based cell number); in a generated design they
// name the option instead: "--grid 'KEY=LO:HI:N': case 3 (300.0): what is wrong".
//
// Generated designs:
//   grid  full factorial over axes KEY=LO:HI:N, value k of an axis lo + k (hi - lo) / (N - 1)
//         (N = 1: lo), the last axis varying fastest;
//   LHS   Latin hypercube (McKay, Beckman & Conover 1979) of N cases over ranges KEY=LO:HI:
//         column j is lo + (hi - lo) (pi_j(i) + u_ij) / N, pi_j a random permutation of
//         0..N-1 (Fisher-Yates), u_ij uniform in (0, 1); both drawn from
//         RandomStream(seed, stream 0x4c4853 "LHS") column by column, so a seed gives the same
//         design on every platform.
// Values are written with the shortest text that reads back to the same double (std::to_chars)
// and always as a TOML float ("2.0", "1e-05"), except the integer columns seed and beats.
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "afsim/input/config_loader.hpp"

namespace afsim {

/// A malformed design; an input error (a ConfigError: exit code 2). The message is one line: a
/// control character of a quoted cell or column name is written as \xHH.
class DesignError : public ConfigError {
 public:
  explicit DesignError(const std::string& message) : ConfigError(printable_in_message(message)) {}
};

struct Design {
  std::vector<std::string> columns;
  std::vector<std::vector<std::string>> rows;  ///< rows[i][j]: column j of case i (TOML text)
  std::string source = "design.csv";           ///< names the design in messages
  std::vector<std::size_t> lines;              ///< line of each row in `source` (1 = header)
  /// A generated design (--grid, --range): the option that made each column, e.g.
  /// "--grid 'hr=60:120:3'", named in messages instead of a file the user never wrote.
  /// Empty for a design file.
  std::vector<std::string> column_options;
};

/// Where a message about `column` (0-based) of case `row` (0-based; npos: the header) points:
/// "SOURCE:LINE:COLUMN: " for a file, "OPTION: " (the header) or "OPTION: case N (VALUE): " for
/// a generated design.
std::string design_cell_where(const Design& d, std::size_t row, std::size_t column);
/// Where a message about case `row` as a whole points: "SOURCE:LINE: " for a file,
/// "case N (KEY = VALUE, ...): " for a generated design.
std::string design_row_where(const Design& d, std::size_t row);

/// Parses a design file's text; checks the header (known keys, no duplicates, including an
/// alias and its key) and the shape of every row (cell count, no empty cell). Values are
/// checked against the schema by case_parameters().
Design parse_design_csv(std::string_view text, const std::string& source_name);
/// Reads and parses a file (DesignError if it cannot be read).
Design read_design_csv(const std::filesystem::path& file);
/// The design as a file that parse_design_csv reads back to the same columns and rows.
std::string design_to_csv(const Design& d);

/// Checks the columns: each a configuration key or an alias, no key twice. Throws DesignError
/// "SOURCE:1:COLUMN: ..." (a generated design: "OPTION: ...").
void check_design_columns(const Design& d);

struct DesignRange {
  std::string key;
  double lo = 0, hi = 0;
  std::int64_t n = 0;  ///< grid points (grid axes only)
  std::string option;  ///< the option it came from, e.g. "--grid 'hr=60:120:3'" (messages)
};
/// "KEY=LO:HI" (with_count false) or "KEY=LO:HI:N"; DesignError naming `option` and the text.
DesignRange parse_design_range(const std::string& text, bool with_count, const std::string& option);

Design grid_design(const std::vector<DesignRange>& axes);
/// Every row of `rows` with every row of `each` (`each` varying fastest), the columns of both:
/// e.g. the parameter sets of a calibration's samples.csv at every rate of a --grid. A generated
/// design: its messages name a file's column by "SOURCE column NAME", a generated one by its
/// option. DesignError when a column is in both.
Design cross_designs(const Design& rows, const Design& each);

/// The random part of a Latin hypercube of n points in `dimensions` dimensions: for point i
/// and dimension j the stratum pi_j(i) (a permutation of 0..n-1 per dimension) and the offset
/// u_ij in (0, 1) within it, drawn as lhs_design describes (RandomStream(seed, stream "LHS"),
/// dimension by dimension). lhs_design and the starts of a calibration both use it.
struct LatinHypercube {
  std::size_t points = 0, dimensions = 0;
  std::vector<std::size_t> stratum;  ///< [i * dimensions + j]
  std::vector<double> offset;        ///< [i * dimensions + j]
  /// The point's coordinate in (0, 1): (stratum + offset) / points.
  double unit(std::size_t i, std::size_t j) const;
};
LatinHypercube latin_hypercube(std::size_t points, std::size_t dimensions, std::uint64_t seed);
Design lhs_design(const std::vector<DesignRange>& ranges, std::int64_t n, std::uint64_t seed);

/// The configuration key a column stands for ("hr" -> "rhythm.hr_bpm"; "preset" -> "preset",
/// which is no key but the base of the case); other names unchanged.
std::string design_column_key(const std::string& column);

/// A value of column `column` as design text (see above).
std::string design_value_text(const std::string& column, double v);

}  // namespace afsim
