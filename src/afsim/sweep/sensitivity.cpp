#include "afsim/sweep/sensitivity.hpp"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "afsim/analysis/index_catalog.hpp"
#include "afsim/figures/gnuplot_runner.hpp"
#include "afsim/output/atomic_file.hpp"
#include "afsim/sweep/cases_table.hpp"

namespace afsim {

Design sensitivity_design(const SensitivitySpec& spec) {
  std::vector<DesignRange> ranges;
  for (const auto& r : spec.ranges) ranges.push_back({r.key, r.lo, r.hi, 0});
  Design d;
  for (const auto& r : spec.ranges) d.columns.push_back(r.key);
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
                                 const std::vector<SensitivityRow>& rows) {
  std::ostringstream os;
  const int pct = static_cast<int>(std::lround(spec.confidence * 100));
  os << "# Sobol indices\n\nFirst-order S1 (Saltelli et al. 2010) and total ST (Jansen 1999) "
        "indices of the mean of each index, N = "
     << spec.n << " base samples (" << spec.n * (spec.ranges.size() + 2) << " runs), " << pct
     << " % percentile-bootstrap intervals over " << spec.resamples << " resamples, seed "
     << spec.seed << ".\n\nParameters (uniform ranges):\n\n";
  for (const auto& r : spec.ranges) os << "- `" << r.key << "`: " << r.lo << " to " << r.hi << "\n";
  for (const auto& row : rows) {
    os << "\n## " << row.output << " (" << row.unit << "), variance " << std::setprecision(4)
       << row.indices.variance << ", " << row.indices.n_used
       << " base samples used\n\n| parameter | S1 | " << pct << " % CI | ST | " << pct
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

namespace {
/// Short parameter label for the bar chart: the key without its first section and its unit
/// ("heart.lv.E_active_mmHg_per_ml" -> "lv.E_active"); the keys are in the table.
std::string short_label(const std::string& key) {
  const auto pos = key.find('.');
  std::string s = pos == std::string::npos ? key : key.substr(pos + 1);
  std::size_t cut = s.size();
  for (const char* unit : {"_mmHg", "_ml", "_per_", "_s_per"})
    if (const auto u = s.find(unit); u != std::string::npos && u > 0) cut = std::min(cut, u);
  return s.substr(0, cut);
}
}  // namespace

std::string write_sensitivity_outputs(const std::filesystem::path& out, const SensitivitySpec& spec,
                                      const std::vector<SensitivityRow>& rows,
                                      const std::vector<std::string>& figure_outputs) {
  write_file_atomically(out / "sobol.csv", sensitivity_csv(spec, rows));
  write_file_atomically(out / "sobol.md", sensitivity_markdown(spec, rows));
  if (figure_outputs.empty()) return {};
  const auto dir = out / "figures";
  prepare_output_directory(dir);
  std::ostringstream gp;
  const std::size_t panels = figure_outputs.size();
  const std::size_t cols = panels <= 2 ? panels : (panels <= 4 ? 2 : 3);
  const std::size_t lines = (panels + cols - 1) / cols;
  gp << "# afsim sensitivity: first-order (S1) and total (ST) Sobol indices with bootstrap "
        "intervals\nset terminal pngcairo size "
     << 520 * cols << "," << 500 * lines << " font 'sans,9' noenhanced\nset output 'sobol.png'\n"
     << "set style data histogram\nset style histogram errorbars gap 1 lw 1\n"
     << "set style fill solid 0.6 border -1\nset boxwidth 0.9\nset yrange [-0.1:1.05]\n"
     << "set lmargin 12\nset bmargin 6\nset grid ytics\nset xtics rotate by 35 right\nset key top "
        "right\nset datafile "
        "separator ','\nset multiplot layout "
     << lines << "," << cols << "\n";
  for (const auto& name : figure_outputs) {
    const SensitivityRow* row = nullptr;
    for (const auto& r : rows)
      if (r.output == name) row = &r;
    if (!row) throw ConfigError("--figure: no index '" + name + "'");
    std::string dat = "# parameter,S1,S1_lo,S1_hi,ST,ST_lo,ST_hi\n";
    for (std::size_t i = 0; i < spec.ranges.size(); ++i) {
      const auto& f = row->indices.first[i];
      const auto& t = row->indices.total[i];
      dat += short_label(spec.ranges[i].key);
      for (double v : {f.value, f.lo, f.hi, t.value, t.lo, t.hi}) dat += "," + shortest_number(v);
      dat += "\n";
    }
    write_file_atomically(dir / ("sobol_" + name + ".dat"), dat);
    gp << "set title '" << name << " (" << row->unit << ")'\nplot 'sobol_" << name
       << ".dat' using 2:3:4:xtic(1) title 'S1 (first order)' lc rgb '#4477aa', '' using 5:6:7 "
          "title 'ST (total)' lc rgb '#ee6677'\n";
  }
  gp << "unset multiplot\n";
  write_file_atomically(dir / "sobol.gp", gp.str());
  const auto exe = gnuplot::find_executable();
  if (exe.empty()) return "gnuplot not found: figures/sobol.gp written, sobol.png not rendered";
  const auto outcome = gnuplot::run_scripts(exe, {{dir, "sobol.gp", dir / "sobol.gnuplot.log"}},
                                            std::chrono::seconds(60));
  if (!outcome.at(0).ok) return "gnuplot failed on figures/sobol.gp: " + outcome[0].reason;
  std::error_code ec;
  std::filesystem::remove(dir / "sobol.gnuplot.log", ec);
  return {};
}

}  // namespace afsim
