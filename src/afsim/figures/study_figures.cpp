// Figures 1-4 of Anselmino et al. 2015 (see study_figures.hpp). Each figure is a FigureJob
// (its data file(s) and gnuplot script), rendered all-or-nothing by render_figure_set.
#include "afsim/figures/study_figures.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <functional>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "afsim/figures/csv_columns.hpp"
#include "afsim/figures/figure_set.hpp"
#include "afsim/figures/gnuplot_script.hpp"
#include "afsim/figures/rr_histogram.hpp"
#include "afsim/output/rate_directory.hpp"

namespace afsim {
namespace {

namespace fs = std::filesystem;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kRrBinS = kRrHistogramBinS;  // Fig 1 histogram bin width [s]
constexpr double kSeriesWindowS = 5.0;        // Figs 2b/3b: first seconds of the trace
constexpr double kPaperOffsetBpm = 1.5;       // paper markers drawn this far right of the HR
using gnuplot::column_with_unit;
using gnuplot::gp_string;
using gnuplot::hr_text;
using gnuplot::kAfsimColour;
using gnuplot::kCommonStyle;
using gnuplot::kPaperColour;
using gnuplot::literal;
using gnuplot::num;
using gnuplot::single_plot_script;
using gnuplot::unit_token;
using Canvas = gnuplot::Canvas;

// One colour per heart rate (index in the study's list, the same in every figure).
const char* hr_colour(std::size_t i) { return gnuplot::palette_colour(i); }

// ---------------------------------------------------------------------------------------
// Fig 1: RR distributions

FigureJob make_fig1(const fs::path& study, const StudyFigureInputs& in) {
  FigureJob job;
  job.name = "fig1_rr_distributions";
  const std::string hist_file = job.name + "_hist.dat", pdf_file = job.name + "_pdf.dat";
  const auto& hrs = in.hr_bpm;

  std::vector<RrHistogram> hists;
  std::vector<std::function<double(double)>> pdfs;
  std::vector<RrDensity> densities;  // one per rate: the law's names come from its generator
  double lo = std::numeric_limits<double>::infinity(), hi = 0;
  for (double hr : hrs) {
    const std::string label = heart_rate_dir_name(hr) + "/beats.csv";
    const auto cols =
        read_csv_columns(study / heart_rate_dir_name(hr) / "beats.csv", label, {"RR_s"});
    hists.push_back(rr_histogram(cols[0], label, kRrBinS));
    RrDensity density;
    try {
      density = rr_density(in.base.rhythm, hr);
    } catch (const std::exception& e) {
      throw std::runtime_error("RR density at " + hr_text(hr) + " bpm: " + e.what());
    }
    pdfs.push_back(density.pdf);
    densities.push_back(density);
    const double mean = density.mean_s, sd = density.sd_s;
    lo = std::min({lo, hists.back().min_s, mean - 4 * sd});
    hi = std::max({hi, hists.back().max_s, mean + 6 * sd});
  }
  lo = std::max(0.0, std::floor(lo * 10 - 0.5) / 10);
  hi = std::ceil(hi * 10 + 0.5) / 10;

  // Histogram: one block per heart rate (gnuplot `index i`), padded with an empty bin on
  // each side so that `steps` closes the outline; x is the left edge of the bin.
  std::ostringstream h;
  h << "# Fig 1: sampled RR intervals (RR_s of hr_<hr>/beats.csv), " << kRrBinS * 1000
    << " ms bins; one block per heart rate, blocks separated by two blank lines\n"
    << "# density = count / (beats * bin width), so each block integrates to 1\n"
    << "# rr_left[s] rr_right[s] count[-] density[1/s]\n";
  for (std::size_t i = 0; i < hrs.size(); ++i) {
    const RrHistogram& g = hists[i];
    if (i) h << "\n\n";
    h << "# block " << i << ": " << hr_text(hrs[i]) << " bpm, " << g.n << " beats\n"
      << rr_histogram_rows(g);
  }

  // Analytic density on a common grid.
  std::ostringstream p;
  const std::string law =
      densities.front().pdf ? densities.front().name : "none: " + densities.front().title;
  p << "# Fig 1: analytic RR probability density (" << law << ") at each heart rate\n# rr[s]";
  for (double hr : hrs) p << " pdf_" << hr_text(hr) << "bpm[1/s]";
  p << '\n';
  const int steps = 1000;
  for (int k = 0; k <= steps; ++k) {
    const double x = lo + (hi - lo) * k / steps;
    p << num(x);
    for (const auto& f : pdfs) p << ' ' << num(f ? f(x) : kNaN);
    p << '\n';
  }
  job.data_files = {{hist_file, h.str()}, {pdf_file, p.str()}};

  const bool analytic = static_cast<bool>(pdfs.front());
  const std::string law_title = densities.front().key;
  std::ostringstream set;
  set << kCommonStyle << "set title " << gp_string("RR distributions") << "\n"
      << "set xlabel 'RR [s]'\nset ylabel 'probability density [1/s]'\n"
      << "set xrange [" << num(lo) << ":" << num(hi) << "]\nset yrange [0:*]\n"
      << "set offsets 0, 0, graph 0.06, 0\n"
      << "set key top right Left reverse\n"
      << "set style fill transparent solid 0.22 noborder\n";
  std::ostringstream plot;
  plot << "plot \\\n";
  // Every histogram first, so that no shading covers a density curve.
  for (std::size_t i = 0; i < hrs.size(); ++i) {
    const std::string c = gp_string(hr_colour(i));
    plot << "  " << gp_string(hist_file) << " index " << i << " using 1:4 with fillsteps lc rgb "
         << c << " notitle, \\\n"
         << "  " << gp_string(hist_file) << " index " << i << " using 1:4 with steps lc rgb " << c
         << " lw 0.6 notitle, \\\n";
  }
  for (std::size_t i = 0; i < hrs.size(); ++i) {
    const std::string c = gp_string(hr_colour(i));
    if (pdfs[i]) {
      plot << "  " << gp_string(pdf_file) << " using 1:" << i + 2 << " with lines lc rgb " << c
           << " lw 2.5 title " << gp_string(hr_text(hrs[i]) + " bpm") << ", \\\n";
    } else {
      plot << "  keyentry with fillsteps lc rgb " << c << " title "
           << gp_string(hr_text(hrs[i]) + " bpm") << ", \\\n";
    }
  }
  if (analytic)
    plot << "  keyentry with lines lc rgb '#333333' lw 2.5 title "
         << gp_string("analytic " + law_title + " pdf") << ", \\\n";
  plot << "  keyentry with fillsteps lc rgb '#555555' title "
       << gp_string("simulated RR, " + num(kRrBinS * 1000) + " ms bins");
  job.script = single_plot_script(job.name, "Fig 1, RR probability densities at each heart rate",
                                  {hist_file, pdf_file}, {}, set.str(), plot.str());
  return job;
}

// ---------------------------------------------------------------------------------------
// Figs 2a, 3a, 4: indexes of Table 1 versus heart rate

struct IndexSeries {
  std::string key;     ///< Table 1 key
  std::string label;   ///< enhanced-text name (P_{lv})
  const char* colour;  ///< afsim colour
  int point = 7;       ///< filled point type; the paper uses point - 1, its open twin
};

const Table1Row& required_row(const Table1& t, const std::string& key) {
  const Table1Row* r = t.find(key);
  if (!r) throw std::runtime_error("table1.csv has no row '" + key + "'");
  if (r->mean.size() < t.heart_rates_bpm.size() || r->sd.size() < t.heart_rates_bpm.size())
    throw std::runtime_error("table1.csv row '" + key + "' has fewer values than heart rates");
  return *r;
}

/// hr mean sd [mean sd ...] for the afsim table; every heart rate of the table.
std::string afsim_dat(const Table1& t, const std::vector<IndexSeries>& series,
                      std::string_view what) {
  std::ostringstream s;
  s << "# " << what << ": afsim mean and SD per heart rate (the study's table1.csv)\n# hr[bpm]";
  std::vector<const Table1Row*> rows;
  for (const auto& x : series) {
    rows.push_back(&required_row(t, x.key));
    const std::string u = unit_token(rows.back()->unit);
    s << ' ' << x.key << "_mean[" << u << "] " << x.key << "_sd[" << u << "]";
  }
  s << '\n';
  bool any = false;
  for (std::size_t c = 0; c < t.heart_rates_bpm.size(); ++c) {
    s << num(t.heart_rates_bpm[c]);
    for (const Table1Row* r : rows) {
      s << ' ' << num(r->mean[c]) << ' ' << num(r->sd[c]);
      any = any || std::isfinite(r->mean[c]);
    }
    s << '\n';
  }
  if (t.heart_rates_bpm.empty() || !any)
    throw std::runtime_error("table1.csv has no finite value of " + series.front().key);
  return s.str();
}

/// The paper's values at the heart rates of the study that the paper has; empty if none.
std::string paper_dat(const Table1& afsim, const Table1* paper,
                      const std::vector<IndexSeries>& series, std::string_view what) {
  if (!paper) return {};
  std::ostringstream s;
  s << "# " << what
    << ": Anselmino et al. 2015, Table 1 (mean and SD), at the study's heart rates\n# hr[bpm]";
  for (const auto& x : series) {
    const Table1Row* r = paper->find(x.key);
    const std::string u = unit_token(r ? r->unit : "");
    s << ' ' << x.key << "_mean[" << u << "] " << x.key << "_sd[" << u << "]";
  }
  s << '\n';
  std::size_t n = 0;
  for (double hr : afsim.heart_rates_bpm) {
    const int col = paper->column_of(hr);
    if (col < 0) continue;
    const auto c = static_cast<std::size_t>(col);
    bool any = false;
    std::ostringstream line;
    line << num(hr);
    for (const auto& x : series) {
      const Table1Row* r = paper->find(x.key);
      const double m = r && c < r->mean.size() ? r->mean[c] : kNaN;
      const double sd = r && c < r->sd.size() ? r->sd[c] : kNaN;
      any = any || std::isfinite(m);
      line << ' ' << num(m) << ' ' << num(sd);
    }
    if (!any) continue;
    s << line.str() << '\n';
    ++n;
  }
  return n ? s.str() : std::string();
}

std::string hr_axis(const Table1& t) {
  return gnuplot::hr_axis(t.heart_rates_bpm, kPaperOffsetBpm,
                          "the paper's markers are drawn dx bpm to the right so the error bars "
                          "stay apart");
}

/// Plot clauses: afsim as yerrorlines (filled points), the paper as yerrorbars (open).
std::string vs_hr_plot(const std::vector<IndexSeries>& series, const std::string& afsim_file,
                       const std::string& paper_file, bool paper_in_series_colour, bool titles) {
  std::ostringstream p;
  p << "plot \\\n";
  const bool several = series.size() > 1;
  for (std::size_t i = 0; i < series.size(); ++i) {
    const auto& x = series[i];
    const std::size_t m = 2 + 2 * i, sd = m + 1;
    p << (i ? ", \\\n" : "") << "  " << gp_string(afsim_file) << " using 1:" << m << ":" << sd
      << " with yerrorlines lc rgb " << gp_string(x.colour) << " lw 2 pt " << x.point << " ps 1.3 "
      << (titles ? "title " + gp_string(several ? x.label + " afsim" : "afsim (mean ± SD)")
                 : "notitle");
  }
  if (!paper_file.empty()) {
    for (std::size_t i = 0; i < series.size(); ++i) {
      const auto& x = series[i];
      const std::size_t m = 2 + 2 * i, sd = m + 1;
      const std::string t =
          several ? x.label + " Anselmino et al. 2015" : "Anselmino et al. 2015 (mean ± SD)";
      p << ", \\\n  " << gp_string(paper_file) << " using ($1+dx):" << m << ":" << sd
        << " with yerrorbars lc rgb " << gp_string(paper_in_series_colour ? x.colour : kPaperColour)
        << " lw 1.5 pt " << x.point - 1 << " ps 1.6 "
        << (titles ? "title " + gp_string(t) : "notitle");
    }
  }
  return p.str();
}

FigureJob make_vs_hr_figure(const std::string& name, std::string_view what,
                            const std::string& title, const std::string& ylabel,
                            const std::vector<IndexSeries>& series, const StudyFigureInputs& in,
                            const std::string& key_position) {
  // key_position empty: the legend goes below the plot, one column per index (afsim, then
  // the paper), in a bottom margin made for it (gnuplot's own would overlap the x label).
  if (!in.afsim) throw std::runtime_error("no Table 1 of the study (inputs.afsim is null)");
  FigureJob job;
  job.name = name;
  const std::string afile = name + ".dat", pfile = name + "_paper.dat";
  job.data_files.emplace_back(afile, afsim_dat(*in.afsim, series, what));
  const std::string paper = paper_dat(*in.afsim, in.paper, series, what);
  std::vector<std::string> files = {afile};
  if (!paper.empty()) {
    job.data_files.emplace_back(pfile, paper);
    files.push_back(pfile);
  }
  std::ostringstream set;
  set << kCommonStyle << "set title " << gp_string(title) << "\n"
      << hr_axis(*in.afsim) << "set ylabel " << gp_string(ylabel) << "\n"
      << "set bars small\n";
  Canvas canvas;
  if (key_position.empty()) {
    const std::size_t rows = paper.empty() ? 1 : series.size();
    canvas.height = 700;
    set << "set key outside below center "
        << (paper.empty() ? "horizontal maxcols " : "vertical maxrows ") << series.size()
        << " Left reverse width -3 samplen 2.5\nset bmargin " << num(5.5 + 1.3 * double(rows))
        << "\n";
  } else {
    set << key_position;
  }
  job.script = single_plot_script(
      name, what, files, canvas, set.str(),
      vs_hr_plot(series, afile, paper.empty() ? "" : pfile, series.size() > 1, true));
  return job;
}

std::string unit_of(const StudyFigureInputs& in, const std::string& key) {
  const Table1Row* r = in.afsim ? in.afsim->find(key) : nullptr;
  return r ? r->unit : "";
}

FigureJob make_fig2a(const StudyFigureInputs& in) {
  const std::vector<IndexSeries> s = {{"P_lv", "P_{lv}", "#0072B2", 7},
                                      {"P_lves", "P_{lves}", "#D55E00", 5},
                                      {"P_lved", "P_{lved}", "#009E73", 9}};
  return make_vs_hr_figure(
      "fig2a_lv_pressure_vs_hr", "Fig 2a, left ventricular pressure versus heart rate",
      "Left ventricular pressure (mean ± SD)",
      "left ventricular pressure [" + literal(unit_of(in, "P_lv")) + "]", s, in, "");
}

FigureJob make_fig3a(const StudyFigureInputs& in) {
  const std::vector<IndexSeries> s = {{"P_sas_syst", "P_{sas,syst}", "#D55E00", 5},
                                      {"P_sas", "P_{sas}", "#0072B2", 7},
                                      {"P_sas_dias", "P_{sas,dias}", "#009E73", 9}};
  return make_vs_hr_figure(
      "fig3a_systemic_pressure_vs_hr", "Fig 3a, systemic arterial pressure versus heart rate",
      "Systemic arterial pressure (mean ± SD)",
      "systemic arterial pressure [" + literal(unit_of(in, "P_sas")) + "]", s, in, "");
}

using Fig4Panel = gnuplot::IndexPanel;

constexpr std::array<Fig4Panel, 7> kFig4Panels = {{
    {"SV", "fig4a_sv", "SV", "stroke volume"},
    {"EF", "fig4b_ef", "EF", "ejection fraction"},
    {"SW", "fig4c_sw", "SW", "stroke work"},
    {"RPP", "fig4d_rpp", "RPP", "rate pressure product"},
    {"TTI_min", "fig4e_tti_min", "TTI/min", "tension time index per minute"},
    {"PVA_min", "fig4f_pva_min", "PVA/min", "pressure volume area per minute"},
    {"SW_PVA", "fig4g_sw_pva", "SW/PVA", "left ventricular efficiency"},
}};

std::string fig4_ylabel(const StudyFigureInputs& in, const Fig4Panel& p) {
  return gnuplot::panel_ylabel(p, unit_of(in, p.key));
}

/// Key inside the plot, in the top corner away from the trend (the data fall from top left
/// to bottom right when the index decreases with heart rate), with head room above the data.
std::string fig4_key(const StudyFigureInputs& in, const char* key) {
  const Table1Row* r = in.afsim ? in.afsim->find(key) : nullptr;
  const bool falling = r && r->mean.size() >= 2 && r->mean.back() < r->mean.front();
  return gnuplot::key_away_from_trend(falling);
}

FigureJob make_fig4_single(const StudyFigureInputs& in, const Fig4Panel& panel, char letter) {
  const std::vector<IndexSeries> s = {{panel.key, panel.label, kAfsimColour, 7}};
  const std::string what = std::string("Fig 4") + letter + ", " + panel.title + " (" + panel.label +
                           ") versus heart rate";
  std::string title = panel.title;
  title[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(title[0])));
  FigureJob job = make_vs_hr_figure(panel.file, what, "(" + std::string(1, letter) + ") " + title,
                                    fig4_ylabel(in, panel), s, in, fig4_key(in, panel.key));
  return job;
}

FigureJob make_fig4(const StudyFigureInputs& in) {
  if (!in.afsim) throw std::runtime_error("no Table 1 of the study (inputs.afsim is null)");
  FigureJob job;
  job.name = "fig4_lv_mechano_energetics";
  const std::string afile = job.name + ".dat", pfile = job.name + "_paper.dat";
  std::vector<IndexSeries> all;
  for (const auto& p : kFig4Panels) all.push_back({p.key, p.label, kAfsimColour, 7});
  const std::string what = "Fig 4, mechanic and energetic indexes of the left heart";
  job.data_files.emplace_back(afile, afsim_dat(*in.afsim, all, what));
  const std::string paper = paper_dat(*in.afsim, in.paper, all, what);
  std::vector<std::string> files = {afile};
  if (!paper.empty()) {
    job.data_files.emplace_back(pfile, paper);
    files.push_back(pfile);
  }
  const Canvas canvas{1000, 1450};
  std::ostringstream s;
  s << gnuplot::multiplot_start(job.name, what, files, canvas)
    << "set xtics\nset ytics\nset yrange [*:*]\n"
    << kCommonStyle << hr_axis(*in.afsim) << "set bars small\nunset key\n"
    << "set offsets 0, 0, graph 0.08, graph 0.08\n"
    << "set multiplot layout 4,2 title "
    << gp_string("Mechanic and energetic indexes of the left heart (mean ± SD)") << " font ',15'"
    << " margins 0.105, 0.985, 0.055, 0.94 spacing 0.115, 0.06\n";
  for (std::size_t i = 0; i < kFig4Panels.size(); ++i) {
    const auto& p = kFig4Panels[i];
    const char letter = static_cast<char>('a' + i);
    s << gnuplot::multiplot_panel_start(letter, p, fig4_ylabel(in, p), i + 2 >= kFig4Panels.size());
    // Columns of the combined files: mean of index i in column 2 + 2 i.
    const std::size_t m = 2 + 2 * i;
    s << "plot " << gp_string(afile) << " using 1:" << m << ":" << m + 1
      << " with yerrorlines lc rgb " << gp_string(kAfsimColour) << " lw 2 pt 7 ps 1.1";
    if (!paper.empty())
      s << ", \\\n  " << gp_string(pfile) << " using ($1+dx):" << m << ":" << m + 1
        << " with yerrorbars lc rgb " << gp_string(kPaperColour) << " lw 1.5 pt 6 ps 1.4";
    s << "\n";
  }
  // The eighth cell holds the legend.
  s << "\n# legend in the eighth cell\n"
    << "unset title\nunset xlabel\nunset ylabel\nunset xtics\nunset ytics\nunset border\n"
    << "unset grid\n"
    << "set xrange [0:1]\nset yrange [0:1]\n"
    << "set key center center Left reverse box lc rgb '#bbbbbb' samplen 3 spacing 1.6 width 1 "
       "font ',14'\n"
    << "plot NaN notitle, keyentry with yerrorlines lc rgb " << gp_string(kAfsimColour)
    << " lw 2 pt 7 ps 1.1 title 'afsim'";
  if (!paper.empty())
    s << ", \\\n  keyentry with yerrorbars lc rgb " << gp_string(kPaperColour)
      << " lw 1.5 pt 6 ps 1.4 title 'Anselmino et al. 2015'";
  s << "\n" << gnuplot::kMultiplotEnd;
  job.script = s.str();
  return job;
}

// ---------------------------------------------------------------------------------------
// Figs 2b, 3b: representative time series at the first and last heart rate

FigureJob make_series_figure(const fs::path& study, const StudyFigureInputs& in,
                             const std::string& name, std::string_view what,
                             const std::string& column, const std::string& title,
                             const std::string& ylabel) {
  FigureJob job;
  job.name = name;
  const std::string file = name + ".dat";
  std::vector<std::size_t> which = {0};
  if (in.hr_bpm.size() > 1) which.push_back(in.hr_bpm.size() - 1);

  std::vector<std::vector<std::vector<double>>> data;
  double window = kSeriesWindowS;
  for (std::size_t i : which) {
    const double hr = in.hr_bpm[i];
    const std::string label = heart_rate_dir_name(hr) + "/trace.csv";
    const fs::path path = study / heart_rate_dir_name(hr) / "trace.csv";
    if (!fs::exists(path))
      throw std::runtime_error(label + " not found (the study must write traces, trace beats > 0)");
    double t0 = kNaN;
    auto cols = read_csv_columns(path, label, {"t_s", column}, [&](const std::vector<double>& r) {
      if (std::isnan(t0)) t0 = r[0];
      return r[0] - t0 <= kSeriesWindowS + 1e-9;
    });
    for (double& t : cols[0]) t -= t0;
    window = std::min(window, cols[0].back());
    data.push_back(std::move(cols));
  }
  if (!(window > 0)) throw std::runtime_error("trace.csv holds a single sample");

  std::ostringstream d;
  d << "# " << what << ": " << column << " of hr_<hr>/trace.csv over the first " << num(window)
    << " s, time from the start of the trace;\n# one block per heart rate (gnuplot `index i`)\n"
    << "# t[s] " << column_with_unit(column) << "\n";
  for (std::size_t b = 0; b < which.size(); ++b) {
    if (b) d << "\n\n";
    d << "# block " << b << ": " << hr_text(in.hr_bpm[which[b]]) << " bpm\n";
    const auto& cols = data[b];
    for (std::size_t r = 0; r < cols[0].size() && cols[0][r] <= window + 1e-9; ++r)
      d << num(cols[0][r]) << ' ' << num(cols[1][r]) << '\n';
  }
  job.data_files.emplace_back(file, d.str());

  std::ostringstream set;
  set << kCommonStyle << "set title " << gp_string(title) << "\n"
      << "set xlabel 't [s]'\nset ylabel " << gp_string(ylabel) << "\n"
      << "set xrange [0:" << num(window) << "]\n"
      << "set offsets 0, 0, graph 0.22, graph 0.03\n"
      << "set key inside top right horizontal Left reverse width 1\n";
  std::ostringstream plot;
  plot << "plot \\\n";
  for (std::size_t b = 0; b < which.size(); ++b)
    plot << (b ? ", \\\n" : "") << "  " << gp_string(file) << " index " << b
         << " using 1:2 with lines lc rgb " << gp_string(hr_colour(which[b])) << " lw 2 title "
         << gp_string(hr_text(in.hr_bpm[which[b]]) + " bpm");
  job.script = single_plot_script(name, what, {file}, {}, set.str(), plot.str());
  return job;
}

}  // namespace

void render_study_figures(const fs::path& study_dir, const StudyFigureInputs& in) {
  require_gnuplot();
  if (in.hr_bpm.empty()) throw std::runtime_error("figures: the study has no heart rates");

  // Every figure's data and script, prepared in memory first.
  std::vector<FigureJob> jobs;
  const auto add = [&jobs](const std::string& name, const std::function<FigureJob()>& make) {
    add_figure(jobs, name, make);
  };
  add("fig1_rr_distributions", [&] { return make_fig1(study_dir, in); });
  add("fig2a_lv_pressure_vs_hr", [&] { return make_fig2a(in); });
  add("fig2b_lv_pressure_series", [&] {
    return make_series_figure(study_dir, in, "fig2b_lv_pressure_series",
                              "Fig 2b, representative left ventricular pressure time series",
                              "P_lv_mmHg", "Left ventricular pressure", "P_{lv} [mmHg]");
  });
  add("fig3a_systemic_pressure_vs_hr", [&] { return make_fig3a(in); });
  add("fig3b_systemic_pressure_series", [&] {
    return make_series_figure(study_dir, in, "fig3b_systemic_pressure_series",
                              "Fig 3b, representative systemic arterial pressure time series",
                              "P_sas_mmHg", "Systemic arterial pressure", "P_{sas} [mmHg]");
  });
  add("fig4_lv_mechano_energetics", [&] { return make_fig4(in); });
  for (std::size_t i = 0; i < kFig4Panels.size(); ++i)
    add(kFig4Panels[i].file,
        [&, i] { return make_fig4_single(in, kFig4Panels[i], static_cast<char>('a' + i)); });

  render_figure_set(study_dir, "figures", std::move(jobs));
}

}  // namespace afsim
