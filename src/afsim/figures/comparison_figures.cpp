// Figures of a comparison directory: indexes against heart rate for AF and NSR, and P_lv(t)
// of both rhythms (see comparison_figures.hpp).
#include "afsim/figures/comparison_figures.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "afsim/figures/csv_columns.hpp"
#include "afsim/figures/figure_set.hpp"
#include "afsim/figures/gnuplot_script.hpp"
#include "afsim/output/rate_directory.hpp"

namespace afsim {
namespace {

namespace fs = std::filesystem;
using gnuplot::gp_string;
using gnuplot::hr_text;
using gnuplot::kAfColour;
using gnuplot::kCommonStyle;
using gnuplot::kNsrColour;
using gnuplot::num;
using gnuplot::unit_token;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr std::string_view kCredit = "Written by afsim (afsim compare).";
constexpr double kSeriesWindowS = 5.0;  // compare_lv_pressure_series: first seconds
constexpr double kShiftBpm = 0.8;       // AF drawn this far left of the HR, NSR as far right
constexpr const char* kAfTitle = "AF";
constexpr const char* kNsrTitle = "sinus rhythm (NSR)";

using Panel = gnuplot::IndexPanel;

constexpr std::array<Panel, 6> kPanels = {{
    {"SV", "compare_sv", "SV", "stroke volume"},
    {"EF", "compare_ef", "EF", "ejection fraction"},
    {"CO", "compare_co", "CO", "cardiac output"},
    {"P_sas", "compare_p_sas", "P_{sas}", "mean systemic arterial pressure"},
    {"SW", "compare_sw", "SW", "stroke work"},
    {"PVA_min", "compare_pva_min", "PVA/min", "pressure volume area per minute"},
}};

std::string capitalised(std::string s) {
  if (!s.empty()) s[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(s[0])));
  return s;
}

/// The table's columns of the heart rates to draw, in order.
std::vector<std::size_t> columns_of(const ComparisonTable& t, const std::vector<double>& hrs) {
  std::vector<std::size_t> cols;
  for (double hr : hrs) {
    const int c = t.column_of(hr);
    if (c < 0) throw std::runtime_error("compare.csv has no column for " + hr_text(hr) + " bpm");
    cols.push_back(static_cast<std::size_t>(c));
  }
  return cols;
}

const ComparisonRow& required_row(const ComparisonTable& t, const std::string& key) {
  const ComparisonRow* r = t.find(key);
  if (!r) throw std::runtime_error("compare.csv has no row '" + key + "'");
  if (r->cells.size() < t.heart_rates_bpm.size())
    throw std::runtime_error("compare.csv row '" + key + "' has fewer cells than heart rates");
  return *r;
}

std::string ylabel(const ComparisonRow& r, const Panel& p) {
  return gnuplot::panel_ylabel(p, r.unit);
}

/// x axis over the heart rates (tics at each when there are at most 12) and the shift dx.
std::string hr_axis(const std::vector<double>& h) {
  return gnuplot::hr_axis(
      h, kShiftBpm,
      "AF is drawn dx bpm left of the heart rate and NSR dx right, so the error bars stay apart");
}

/// Plot clauses of one index: AF then NSR as yerrorlines, means in columns m and m + 2.
std::string panel_plot(const std::string& file, std::size_t m, bool titles) {
  std::ostringstream p;
  const auto title = [&](const char* t) { return titles ? "title " + gp_string(t) : "notitle"; };
  p << "plot \\\n  " << gp_string(file) << " using ($1-dx):" << m << ":" << m + 1
    << " with yerrorlines lc rgb " << gp_string(kAfColour) << " lw 2 pt 7 ps 1.1 "
    << title(kAfTitle) << ", \\\n  " << gp_string(file) << " using ($1+dx):" << m + 2 << ":"
    << m + 3 << " with yerrorlines lc rgb " << gp_string(kNsrColour) << " lw 2 pt 5 ps 1.0 "
    << title(kNsrTitle);
  return p.str();
}

/// Key inside the plot, in the top corner away from the trend of the AF means, with head room.
std::string panel_key(const ComparisonRow& r, const std::vector<std::size_t>& cols) {
  const bool falling =
      cols.size() >= 2 && r.cells[cols.back()].af_mean < r.cells[cols.front()].af_mean;
  return gnuplot::key_away_from_trend(falling);
}

FigureJob make_panel(const ComparisonFigureInputs& in, const Panel& panel, char letter) {
  const ComparisonTable& t = *in.table;
  const std::vector<std::size_t> cols = columns_of(t, in.hr_bpm);
  const ComparisonRow& r = required_row(t, panel.key);
  FigureJob job;
  job.name = panel.file;
  const std::string file = job.name + ".dat";
  const std::string what =
      std::string(panel.title) + " (" + panel.key + ") versus heart rate, AF and sinus rhythm";
  const std::string u = unit_token(r.unit);
  std::ostringstream d;
  d << "# " << job.name << ": " << what << " (compare.csv)\n"
    << "# diff_pct = 100 (af_mean - nsr_mean) / |nsr_mean|\n"
    << "# hr[bpm] af_mean[" << u << "] af_sd[" << u << "] nsr_mean[" << u << "] nsr_sd[" << u
    << "] diff_pct[%]\n";
  for (std::size_t i = 0; i < cols.size(); ++i) {
    const ComparisonCell& c = r.cells[cols[i]];
    d << num(in.hr_bpm[i]) << ' ' << num(c.af_mean) << ' ' << num(c.af_sd) << ' ' << num(c.nsr_mean)
      << ' ' << num(c.nsr_sd) << ' ' << num(c.diff_pct) << '\n';
  }
  job.data_files.emplace_back(file, d.str());
  std::ostringstream set;
  set << kCommonStyle << "set title "
      << gp_string("(" + std::string(1, letter) + ") " + capitalised(panel.title) +
                   ", AF and sinus rhythm (mean ± SD)")
      << "\n"
      << hr_axis(in.hr_bpm) << "set ylabel " << gp_string(ylabel(r, panel)) << "\n"
      << "set bars small\n"
      << panel_key(r, cols);
  job.script = gnuplot::single_plot_script(job.name, what, {file}, {}, set.str(),
                                           panel_plot(file, 2, true), kCredit);
  return job;
}

FigureJob make_indexes_vs_hr(const ComparisonFigureInputs& in) {
  const ComparisonTable& t = *in.table;
  const std::vector<std::size_t> cols = columns_of(t, in.hr_bpm);
  FigureJob job;
  job.name = "compare_indexes_vs_hr";
  const std::string file = job.name + ".dat";
  const std::string what = "key indexes versus heart rate, AF and sinus rhythm with the same heart";
  std::vector<const ComparisonRow*> rows;
  std::ostringstream d;
  d << "# " << job.name << ": " << what << ", mean and SD per heart rate (compare.csv)\n"
    << "# hr[bpm]";
  for (const auto& p : kPanels) {
    rows.push_back(&required_row(t, p.key));
    const std::string u = unit_token(rows.back()->unit);
    for (const char* col : {"_af_mean[", "_af_sd[", "_nsr_mean[", "_nsr_sd["})
      d << ' ' << p.key << col << u << ']';
  }
  d << '\n';
  for (std::size_t i = 0; i < cols.size(); ++i) {
    d << num(in.hr_bpm[i]);
    for (const ComparisonRow* r : rows) {
      const ComparisonCell& c = r->cells[cols[i]];
      d << ' ' << num(c.af_mean) << ' ' << num(c.af_sd) << ' ' << num(c.nsr_mean) << ' '
        << num(c.nsr_sd);
    }
    d << '\n';
  }
  job.data_files.emplace_back(file, d.str());

  const gnuplot::Canvas canvas{1000, 1150};
  std::ostringstream s;
  s << gnuplot::multiplot_start(job.name, what, {file}, canvas, kCredit)
    << "set xtics\nset ytics\nset yrange [*:*]\n"
    << kCommonStyle << hr_axis(in.hr_bpm) << "set bars small\n"
    << "set multiplot layout 3,2 title "
    << gp_string("AF beside sinus rhythm with the same heart (mean ± SD)") << " font ',15'"
    << " margins 0.11, 0.985, 0.06, 0.925 spacing 0.12, 0.085\n";
  for (std::size_t i = 0; i < kPanels.size(); ++i) {
    const Panel& p = kPanels[i];
    const char letter = static_cast<char>('a' + i);
    s << gnuplot::multiplot_panel_start(letter, p, ylabel(*rows[i], p), i + 2 >= kPanels.size());
    // The key (AF, NSR) in the first panel only; every panel gets the same head room.
    if (i == 0)
      s << panel_key(*rows[i], cols);
    else
      s << "unset key\nset offsets 0, 0, graph 0.30, graph 0.05\n";
    s << panel_plot(file, 2 + 4 * i, i == 0) << "\n";
  }
  s << gnuplot::kMultiplotEnd;
  job.script = s.str();
  return job;
}

FigureJob make_lv_pressure_series(const fs::path& dir, const ComparisonFigureInputs& in) {
  FigureJob job;
  job.name = "compare_lv_pressure_series";
  const std::string file = job.name + ".dat";
  const double hr = in.trace_hr_bpm;
  const std::array<const char*, 2> rhythms = {"af", "nsr"};
  std::array<std::vector<std::vector<double>>, 2> data;
  double window = kSeriesWindowS;
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (std::size_t k = 0; k < rhythms.size(); ++k) {
    const std::string rel = std::string(rhythms[k]) + "/" + heart_rate_dir_name(hr) + "/trace.csv";
    const fs::path path = dir / rhythms[k] / heart_rate_dir_name(hr) / "trace.csv";
    if (!fs::exists(path))
      throw std::runtime_error(rel + " not found (the comparison must write traces, " +
                               "--trace-beats > 0)");
    double t0 = kNaN;
    auto cols =
        read_csv_columns(path, rel, {"t_s", "P_lv_mmHg"}, [&](const std::vector<double>& r) {
          if (std::isnan(t0)) t0 = r[0];
          return r[0] - t0 <= kSeriesWindowS + 1e-9;
        });
    for (double& t : cols[0]) t -= t0;
    window = std::min(window, cols[0].back());
    data[k] = std::move(cols);
  }
  if (!(window > 0)) throw std::runtime_error("a trace.csv holds a single sample");

  const std::string what = "left ventricular pressure time series at " + hr_text(hr) +
                           " bpm, AF and sinus rhythm with the same heart";
  std::ostringstream d;
  d << "# " << job.name << ": " << what << ": P_lv_mmHg of af/" << heart_rate_dir_name(hr)
    << "/trace.csv and nsr/" << heart_rate_dir_name(hr) << "/trace.csv over the first "
    << num(window) << " s,\n# time from the start of each trace; block 0 AF, block 1 NSR "
    << "(gnuplot `index i`)\n# t[s] P_lv[mmHg]\n";
  for (std::size_t k = 0; k < rhythms.size(); ++k) {
    if (k) d << "\n\n";
    d << "# block " << k << ": " << (k ? "NSR" : "AF") << ", " << hr_text(hr) << " bpm\n";
    const auto& cols = data[k];
    for (std::size_t r = 0; r < cols[0].size() && cols[0][r] <= window + 1e-9; ++r) {
      d << num(cols[0][r]) << ' ' << num(cols[1][r]) << '\n';
      lo = std::min(lo, cols[1][r]);
      hi = std::max(hi, cols[1][r]);
    }
  }
  job.data_files.emplace_back(file, d.str());
  // One pressure axis for both panels, in steps of 20 mmHg.
  const double y0 = std::min(0.0, 20 * std::floor(lo / 20));
  const double y1 = 20 * std::ceil((hi + 0.04 * (hi - lo)) / 20);

  const gnuplot::Canvas canvas{900, 800};
  std::ostringstream s;
  s << gnuplot::multiplot_start(job.name, what, {file}, canvas, kCredit) << kCommonStyle
    << "unset key\n"
    << "set xrange [0:" << num(window) << "]\nset yrange [" << num(y0) << ":" << num(y1)
    << "]\nset ylabel 'P_{lv} [mmHg]'\n"
    << "set multiplot layout 2,1 title "
    << gp_string("Left ventricular pressure at " + hr_text(hr) + " bpm") << " font ',15'"
    << " margins 0.1, 0.97, 0.09, 0.9 spacing 0, 0.08\n";
  for (std::size_t k = 0; k < rhythms.size(); ++k) {
    s << "\n# block " << k << "\n"
      << "set title " << gp_string(k ? kNsrTitle : kAfTitle)
      << "\n"
      // The panels share the time axis: its numbers and label under the bottom one only.
      << (k ? "set xlabel 't [s]'\nset format x '%g'\n" : "unset xlabel\nset format x ''\n")
      << "plot " << gp_string(file) << " index " << k << " using 1:2 with lines lc rgb "
      << gp_string(k ? kNsrColour : kAfColour) << " lw 2 notitle\n";
  }
  s << gnuplot::kMultiplotEnd;
  job.script = s.str();
  return job;
}

}  // namespace

void render_comparison_figures(const fs::path& compare_dir, const ComparisonFigureInputs& in) {
  require_gnuplot();
  if (in.hr_bpm.empty()) throw std::runtime_error("figures: the comparison has no heart rates");
  if (!in.table) throw std::runtime_error("figures: no comparison table (inputs.table is null)");
  std::vector<FigureJob> jobs;
  // Indexes versus heart rate need two rates at least: one rate is a point, not a curve (its
  // numbers are compare.csv's).
  if (in.hr_bpm.size() >= 2) {
    add_figure(jobs, "compare_indexes_vs_hr", [&] { return make_indexes_vs_hr(in); });
    for (std::size_t i = 0; i < kPanels.size(); ++i)
      add_figure(jobs, kPanels[i].file,
                 [&, i] { return make_panel(in, kPanels[i], static_cast<char>('a' + i)); });
  }
  if (in.trace_hr_bpm > 0)
    add_figure(jobs, "compare_lv_pressure_series",
               [&] { return make_lv_pressure_series(compare_dir, in); });
  if (jobs.empty()) return;
  render_figure_set(compare_dir, "figures", std::move(jobs));
}

}  // namespace afsim
