#pragma once
// Named numeric columns of afsim's CSV outputs (beats.csv, trace.csv: '#' comment lines, one
// header line, comma-separated numbers; output/run_output.hpp), read for the figures.
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace afsim {

/// The columns `names` of a CSV file (one vector per name, in the order asked), read row by
/// row until `keep` returns false for a row (that row is not stored). Blank and '#' lines are
/// skipped; the first other line is the header. Throws std::runtime_error starting with
/// `label` (the file as the messages name it): cannot open, no column 'x' in the header line,
/// "line n: missing x", "line n: bad x value 'v'" (the whole cell must be a number), no header
/// line, no data rows.
std::vector<std::vector<double>> read_csv_columns(
    const std::filesystem::path& file, const std::string& label,
    const std::vector<std::string>& names,
    const std::function<bool(const std::vector<double>&)>& keep = {});

}  // namespace afsim
