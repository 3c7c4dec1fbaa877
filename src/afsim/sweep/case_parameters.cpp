#include "afsim/sweep/case_parameters.hpp"

#include <algorithm>

#include "afsim/input/rr_file.hpp"

namespace afsim {

namespace {
std::string unquoted(const std::string& cell) {
  if (cell.size() >= 2 && cell.front() == '"' && cell.back() == '"')
    return cell.substr(1, cell.size() - 2);
  return cell;
}
}  // namespace

std::string design_cell_override(const std::string& column, const std::string& cell) {
  const std::string key = design_column_key(column);
  if (column == "rhythm") return key + " = " + toml_basic_string(unquoted(cell));
  return key + " = " + cell;
}

ConfigRequest case_request(const ConfigRequest& base, const Design& d, std::size_t row) {
  ConfigRequest req = base;
  const auto& cells = d.rows.at(row);
  for (std::size_t j = 0; j < d.columns.size(); ++j) {
    if (d.columns[j] == "preset")
      req.preset = unquoted(cells[j]);
    else
      req.overrides.push_back(design_cell_override(d.columns[j], cells[j]));
  }
  return req;
}

Parameters case_parameters(const ConfigRequest& base, const Design& d, std::size_t row) {
  const std::string at_row = design_row_where(d, row);
  const ConfigRequest req = case_request(base, d, row);
  for (std::size_t j = 0; j < d.columns.size(); ++j) {
    if (d.columns[j] != "preset") continue;
    if (base.file)
      throw DesignError(design_cell_where(d, row, j) +
                        "a preset column cannot go with --config (the file names its base)");
    const auto names = preset_names();
    if (std::find(names.begin(), names.end(), *req.preset) == names.end()) {
      std::string list;
      for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
      throw DesignError(design_cell_where(d, row, j) + "unknown preset '" + *req.preset +
                        "' (available: " + list + ")");
    }
  }
  try {
    return load_parameters(req);
  } catch (const ConfigError& e) {
    const std::string m = e.what();
    // An override's messages start with "--set '<override>':<line>: ".
    const auto& cells = d.rows.at(row);
    for (std::size_t j = 0; j < d.columns.size(); ++j) {
      if (d.columns[j] == "preset") continue;
      const std::string prefix = "--set '" + design_cell_override(d.columns[j], cells[j]) + "'";
      if (m.rfind(prefix, 0) != 0) continue;
      auto rest = m.substr(prefix.size());
      if (const auto colon = rest.find(": "); colon != std::string::npos)
        rest = rest.substr(colon + 2);
      throw DesignError(design_cell_where(d, row, j) + rest);
    }
    // A relation between values ("rhythm.hr_bpm = 45 is outside ..."): the column of its key.
    for (std::size_t j = 0; j < d.columns.size(); ++j) {
      const std::string key = design_column_key(d.columns[j]);
      if (m.rfind(key + " ", 0) == 0 || m.rfind(key + ":", 0) == 0)
        throw DesignError(design_cell_where(d, row, j) + m);
    }
    throw DesignError(at_row + m);
  }
}

std::string parameters_fingerprint(const Parameters& p) {
  return sha256_hex(parameters_to_toml(p));
}

}  // namespace afsim
