#include "afsim/sweep/sensitivity.hpp"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "afsim/analysis/index_catalog.hpp"
#include "afsim/output/atomic_file.hpp"
#include "afsim/sweep/cases_table.hpp"

namespace afsim {

Design sensitivity_design(const SensitivitySpec& spec) {
  Design d;
  for (const auto& r : spec.ranges) {
    d.columns.push_back(r.key);
    // Messages name the option, not the design.csv that is not written yet.
    d.column_options.push_back("--range '" + r.key + "=" + shortest_number(r.lo) + ":" +
                               shortest_number(r.hi) + "'");
  }
  check_design_columns(d);
  for (const auto& point : saltelli_points(spec.ranges, spec.n, spec.seed)) {
    std::vector<std::string> row;
    for (std::size_t i = 0; i < point.size(); ++i)
      row.push_back(design_value_text(spec.ranges[i].key, point[i]));
    d.rows.push_back(std::move(row));
    d.lines.push_back(d.rows.size() + 1);
  }
  return d;
}

nlohmann::json sensitivity_origin(const SensitivitySpec& spec) {
  nlohmann::json ranges = nlohmann::json::array();
  for (const auto& r : spec.ranges) ranges.push_back({{"key", r.key}, {"lo", r.lo}, {"hi", r.hi}});
  return {{"generator", "saltelli"},
          {"method",
           "Saltelli sampling (A, B, AB_i) from RandomStream(seed, 0x534f424f4c); rows per base "
           "sample j: A_j, B_j, AB_1j..AB_dj (docs/sweeps.md)"},
          {"ranges", ranges},
          {"n", spec.n},
          {"seed", spec.seed},
          {"bootstrap_resamples", spec.resamples},
          {"confidence", spec.confidence}};
}

SensitivitySpec sensitivity_spec_from_origin(const nlohmann::json& o) {
  SensitivitySpec spec;
  for (const auto& r : o.at("ranges"))
    spec.ranges.push_back(
        {r.at("key").get<std::string>(), r.at("lo").get<double>(), r.at("hi").get<double>()});
  spec.n = o.at("n").get<std::size_t>();
  spec.seed = o.at("seed").get<std::uint64_t>();
  spec.resamples = o.at("bootstrap_resamples").get<std::size_t>();
  spec.confidence = o.at("confidence").get<double>();
  return spec;
}

std::vector<SensitivityRow> sensitivity_table(const SensitivitySpec& spec,
                                              const std::vector<CaseRecord>& records) {
  const std::size_t d = spec.ranges.size();
  std::vector<SensitivityRow> rows;
  for (std::size_t k = 0; k < kIndexCount; ++k) {
    std::vector<double> y;
    y.reserve(records.size());
    for (const auto& r : records) y.push_back(r.ok ? r.indexes[k].mean : std::nan(""));
    SensitivityRow row;
    row.output = std::string(index_catalog()[k].key);
    row.unit = std::string(index_catalog()[k].unit);
    row.indices = sobol_indices(y, d, spec.resamples, spec.seed, spec.confidence);
    rows.push_back(std::move(row));
  }
  return rows;
}

SensitivityDrops sensitivity_drops(const SensitivitySpec& spec,
                                   const std::vector<CaseRecord>& records) {
  const std::size_t stride = spec.ranges.size() + 2;
  SensitivityDrops d;
  d.runs = records.size();
  d.base_samples = records.size() / stride;
  std::vector<bool> dropped(d.base_samples, false);
  for (std::size_t k = 0; k < records.size(); ++k) {
    if (records[k].ok) continue;
    ++d.failed_runs;
    if (k / stride < dropped.size()) dropped[k / stride] = true;
    if (d.first_failed_case == 0) {
      d.first_failed_case = records[k].index + 1;
      d.first_message = records[k].message;
    }
  }
  d.base_samples_dropped =
      static_cast<std::size_t>(std::count(dropped.begin(), dropped.end(), true));
  return d;
}

std::string SensitivityDrops::summary() const {
  if (failed_runs == 0) return {};
  return std::to_string(failed_runs) + " of " + std::to_string(runs) +
         " runs failed (the first, case " + std::to_string(first_failed_case) + ": " +
         first_message + "): " + std::to_string(base_samples_dropped) + " of the " +
         std::to_string(base_samples) + " base samples left out, the indices use " +
         std::to_string(base_samples_used());
}

void check_sensitivity_figure_outputs(const std::vector<std::string>& figure_outputs) {
  for (const auto& name : figure_outputs) {
    bool known = false;
    std::string list;
    for (const auto& info : index_catalog()) {
      known = known || info.key == name;
      list += (list.empty() ? "" : ", ") + std::string(info.key);
    }
    if (!known) throw ConfigError("--figure: no index '" + name + "' (the indexes: " + list + ")");
  }
}

namespace {
std::string fixed(double v, int digits = 3) {
  if (!std::isfinite(v)) return "nan";
  std::ostringstream os;
  os << std::fixed << std::setprecision(digits) << v;
  return os.str();
}
}  // namespace

std::string sensitivity_csv(const SensitivitySpec& spec, const std::vector<SensitivityRow>& rows) {
  std::string s = "output,unit,parameter,S1,S1_lo,S1_hi,ST,ST_lo,ST_hi,variance,n_used\n";
  for (const auto& row : rows)
    for (std::size_t i = 0; i < spec.ranges.size(); ++i) {
      const auto& f = row.indices.first[i];
      const auto& t = row.indices.total[i];
      s += row.output + "," + row.unit + "," + spec.ranges[i].key;
      for (double v : {f.value, f.lo, f.hi, t.value, t.lo, t.hi, row.indices.variance})
        s += "," + shortest_number(v);
      s += "," + std::to_string(row.indices.n_used) + "\n";
    }
  return s;
}

std::string sensitivity_markdown(const SensitivitySpec& spec,
                                 const std::vector<SensitivityRow>& rows,
                                 const SensitivityDrops& drops) {
  std::ostringstream os;
  const int pct = static_cast<int>(std::lround(spec.confidence * 100));
  os << "# Sobol indices\n\nFirst-order S1 (Saltelli et al. 2010) and total ST (Jansen 1999) "
        "indices of the mean of each index, N = "
     << spec.n << " base samples (" << spec.n * (spec.ranges.size() + 2) << " runs), " << pct
     << " % percentile-bootstrap intervals over " << spec.resamples << " resamples, seed "
     << spec.seed << ".\n\nParameters (uniform ranges):\n\n";
  for (const auto& r : spec.ranges) os << "- `" << r.key << "`: " << r.lo << " to " << r.hi << "\n";
  if (drops.failed_runs == 0)
    os << "\nEvery run succeeded: all " << spec.n << " base samples are used.\n";
  else
    os << "\nFailed runs: " << drops.summary() << ".\n";
  for (const auto& row : rows) {
    os << "\n## " << row.output << " (" << row.unit << "), variance " << std::setprecision(4)
       << row.indices.variance << ", " << row.indices.n_used << " base samples used\n\n";
    // A share of no variance is no number: say why the row's indices are nan.
    if (row.indices.variance == 0)
      os << "The output takes one value over the whole design: none of the parameters moves it, "
            "and its indices are undefined (nan).\n\n";
    os << "| parameter | S1 | " << pct << " % CI | ST | " << pct
       << " % CI |\n|---|---|---|---|---|\n";
    for (std::size_t i = 0; i < spec.ranges.size(); ++i) {
      const auto& f = row.indices.first[i];
      const auto& t = row.indices.total[i];
      os << "| `" << spec.ranges[i].key << "` | " << fixed(f.value) << " | [" << fixed(f.lo) << ", "
         << fixed(f.hi) << "] | " << fixed(t.value) << " | [" << fixed(t.lo) << ", " << fixed(t.hi)
         << "] |\n";
    }
  }
  return os.str();
}

void write_sensitivity_outputs(const std::filesystem::path& out, const SensitivitySpec& spec,
                               const std::vector<SensitivityRow>& rows,
                               const SensitivityDrops& drops) {
  write_files_atomically({{out / "sobol.csv", sensitivity_csv(spec, rows)},
                          {out / "sobol.md", sensitivity_markdown(spec, rows, drops)}});
}

}  // namespace afsim
