#pragma once
// Cells of the simple CSV tables afsim writes and reads back (table1.csv, compare.csv): no
// quoting, ',' separated, numbers with 6 significant digits and "nan" for non-finite values.
#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace afsim::csv {

/// The cells of one line; a trailing ',' gives a last empty cell.
std::vector<std::string> split_cells(const std::string& line);
/// The number in `cell` (leading spaces allowed, nothing after it); std::runtime_error
/// "<where>: '<cell>' is not a number" otherwise.
double parse_number(const std::string& cell, const std::string& where);
/// 6 significant digits, "nan" for a non-finite value.
std::string format_number(double v);

/// Calls header(cells, where) for the first line of `text` that is neither empty nor a '#'
/// comment, and row(cells, where) for every such line after it ("\r\n" endings accepted;
/// `where` is "<source>:<line>" for messages). std::runtime_error "<source>: no header line"
/// if there is none.
void for_each_table_line(
    std::string_view text, const std::string& source,
    const std::function<void(const std::vector<std::string>&, const std::string&)>& header,
    const std::function<void(const std::vector<std::string>&, const std::string&)>& row);

/// The row of a table whose `key` is `key`, or null (the tables' rows are few: a linear scan).
template <class Row>
const Row* find_row(const std::vector<Row>& rows, std::string_view key) {
  for (const auto& r : rows)
    if (r.key == key) return &r;
  return nullptr;
}
/// The column of heart rate `hr_bpm` among a table's heart rates (within 1e-9 bpm), or -1.
int column_of_heart_rate(const std::vector<double>& heart_rates_bpm, double hr_bpm);

}  // namespace afsim::csv
