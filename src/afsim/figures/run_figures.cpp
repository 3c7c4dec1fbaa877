// Figures of one run directory: PV loops, RR series, RR histogram (see run_figures.hpp).
#include "afsim/figures/run_figures.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "afsim/figures/csv_columns.hpp"
#include "afsim/figures/figure_set.hpp"
#include "afsim/figures/gnuplot_script.hpp"
#include "afsim/figures/rr_histogram.hpp"
#include "afsim/rhythm/rr_generator.hpp"

namespace afsim {
namespace {

namespace fs = std::filesystem;
using gnuplot::gp_string;
using gnuplot::kCommonStyle;
using gnuplot::num;

constexpr std::string_view kCredit = "Written by afsim (afsim run --figures).";
constexpr std::size_t kMaxDiscreteBeats = gnuplot::kPalette.size();  // one colour each
constexpr std::size_t kMaxMarkedBeats = 200;  // rr_series: points up to this many beats
// Times of beats.csv and trace.csv are printed with 10 significant digits (about 1e-8 s at
// 100 s), so onset + RR of one beat and the next onset may differ by that much.
constexpr double kTimeTolS = 1e-6;
constexpr const char* kRrColour = "#0072B2";
constexpr const char* kPdfColour = "#D55E00";

/// A number with 4 significant digits, for titles and keys.
std::string short_num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

/// "AF, 75 bpm": the rhythm (in its generator's words) and its mean heart rate, for the titles.
std::string rhythm_text(const RhythmParameters& r) {
  std::string title = to_string(r.kind);  // a rhythm whose generator cannot be made here
  try {
    title = make_rr_generator(r, 0, 0)->title();
  } catch (const std::exception&) {
  }
  return title + ", " + short_num(r.hr_bpm) + " bpm";
}

struct Beats {
  std::vector<double> beat, onset_s, rr_s;
};

/// The key of beat row r's PV loop: the interval that filled the volume it ejects, the RR
/// *before* it (RR_s of row r - 1), not its own RR_s, which is the filling at the loop's end
/// (docs/python.md, "PV loops and beats.csv"). The first collected beat's filling interval is
/// not in beats.csv: the last transient beat's, or none when the run starts from the initial
/// state.
std::string pv_loop_title(const Beats& beats, std::size_t r, const Parameters& p) {
  const std::string beat = "beat " + num(beats.beat[r]);
  if (r > 0) return beat + ", preceding RR " + short_num(beats.rr_s[r - 1]) + " s";
  return beat +
         (p.simulation.transient_beats > 0 ? ", after the transient" : ", from the initial state");
}

Beats read_beats(const fs::path& run_dir) {
  auto cols = read_csv_columns(run_dir / "beats.csv", "beats.csv", {"beat", "onset_s", "RR_s"});
  return {std::move(cols[0]), std::move(cols[1]), std::move(cols[2])};
}

// ---------------------------------------------------------------------------------------
// pv_loops

FigureJob make_pv_loops(const fs::path& run_dir, const Parameters& p, const Beats& beats) {
  FigureJob job;
  job.name = "pv_loops";
  const std::string file = job.name + ".dat";

  // The trace is read up to the end of the last beat that may be drawn.
  const std::size_t max_beats = std::min(beats.beat.size(), kMaxPvLoopBeats);
  const double t_stop = beats.onset_s[max_beats - 1] + beats.rr_s[max_beats - 1];
  auto tr =
      read_csv_columns(run_dir / "trace.csv", "trace.csv", {"t_s", "V_lv_ml", "P_lv_mmHg"},
                       [&](const std::vector<double>& r) { return r[0] <= t_stop + kTimeTolS; });
  const auto& t = tr[0];
  const auto& v = tr[1];
  const auto& pr = tr[2];
  if (t.size() < 2) throw std::runtime_error("trace.csv holds a single sample");
  const double dt_s = t[1] - t[0];
  // A beat is complete when the trace covers its span to within the sampling rule of
  // HeartIntegrator::run_beat: samples on a grid from each onset strictly before
  // end - dt/2 (the next beat's onset sample closes it), so the last traced beat's last sample
  // may precede its end by up to 1.5 dt.
  const double tol = std::max(kTimeTolS, 1.51 * dt_s);

  struct Block {
    std::size_t beat_row;
    std::size_t first, last;  // samples [first, last]
  };
  std::vector<Block> blocks;
  std::size_t k = 0;
  for (std::size_t b = 0; b < max_beats; ++b) {
    const double on = beats.onset_s[b], end = on + beats.rr_s[b];
    if (on < t.front() - kTimeTolS || end > t.back() + tol) continue;
    while (k < t.size() && t[k] < on - kTimeTolS) ++k;
    std::size_t last = k;
    while (last + 1 < t.size() && t[last + 1] <= end + kTimeTolS) ++last;
    if (last >= k + 2) blocks.push_back({b, k, last});
  }
  if (blocks.empty())
    throw std::runtime_error("trace.csv (t_s " + num(t.front()) + " to " + num(t.back()) +
                             " s) covers no complete beat of beats.csv");

  const bool discrete = blocks.size() <= kMaxDiscreteBeats;
  const std::string what = "left ventricular pressure-volume loops of the traced beats";
  std::ostringstream d;
  d << "# pv_loops: " << what << " (V_lv_ml, P_lv_mmHg of trace.csv); beat n spans [onset_s,\n"
    << "# onset_s + RR_s] of beats.csv: it ejects the volume filled during the RR before it\n"
    << "# (RR_s of beat n - 1) and ends filled during its own RR_s; one block per beat\n"
    << "# (gnuplot `index i`)\n"
    << "# V_lv[ml] P_lv[mmHg] beat[-] t[s]\n";
  for (std::size_t i = 0; i < blocks.size(); ++i) {
    const Block& bl = blocks[i];
    if (i) d << "\n\n";
    d << "# block " << i << ": beat " << num(beats.beat[bl.beat_row]) << ", onset "
      << num(beats.onset_s[bl.beat_row]) << " s, RR " << num(beats.rr_s[bl.beat_row]) << " s";
    if (bl.beat_row > 0) d << ", preceding RR " << num(beats.rr_s[bl.beat_row - 1]) << " s";
    d << '\n';
    for (std::size_t s = bl.first; s <= bl.last; ++s)
      d << num(v[s]) << ' ' << num(pr[s]) << ' ' << num(beats.beat[bl.beat_row]) << ' ' << num(t[s])
        << '\n';
  }
  job.data_files.emplace_back(file, d.str());

  std::ostringstream set;
  set << kCommonStyle << "set title "
      << gp_string("Left ventricular pressure-volume loops (" + rhythm_text(p.rhythm) + ", " +
                   std::to_string(blocks.size()) + (blocks.size() == 1 ? " beat)" : " beats)"))
      << "\nset xlabel 'V_{lv} [ml]'\nset ylabel 'P_{lv} [mmHg]'\n"
      << "set offsets graph 0.04, graph 0.04, graph 0.04, graph 0.02\n";
  std::ostringstream plot;
  if (discrete) {
    set << "set key outside right top vertical Left reverse\n";
    plot << "plot \\\n";
    for (std::size_t i = 0; i < blocks.size(); ++i) {
      const std::size_t r = blocks[i].beat_row;
      plot << (i ? ", \\\n" : "") << "  " << gp_string(file) << " index " << i
           << " using 1:2 with lines lc rgb " << gp_string(gnuplot::palette_colour(i))
           << " lw 2 title " << gp_string(pv_loop_title(beats, r, p));
    }
  } else {
    const double first = beats.beat[blocks.front().beat_row];
    const double last = beats.beat[blocks.back().beat_row];
    set << "unset key\nset cblabel 'beat'\nset cbrange [" << num(first) << ":" << num(last) << "]\n"
        << "set palette defined (0 '#440154', 1 '#3b528b', 2 '#21918c', 3 '#5ec962', "
           "4 '#fde725')\n";
    plot << "plot " << gp_string(file) << " using 1:2:3 with lines lc palette lw 1.5 notitle";
  }
  job.script =
      gnuplot::single_plot_script(job.name, what, {file}, {}, set.str(), plot.str(), kCredit);
  return job;
}

// ---------------------------------------------------------------------------------------
// rr_series

FigureJob make_rr_series(const Parameters& p, const Beats& beats) {
  FigureJob job;
  job.name = "rr_series";
  const std::string file = job.name + ".dat";
  const std::string label = "beats.csv";
  double sum = 0;
  for (double rr : beats.rr_s) {
    if (!std::isfinite(rr) || rr <= 0)
      throw std::runtime_error(label + ": RR_s value " + num(rr) + " is not a positive number");
    sum += rr;
  }
  const double mean = sum / static_cast<double>(beats.rr_s.size());
  std::ostringstream d;
  d << "# rr_series: RR interval of every collected beat (RR_s of beats.csv); mean " << num(mean)
    << " s\n# beat[-] RR[s]\n";
  for (std::size_t i = 0; i < beats.rr_s.size(); ++i)
    d << num(beats.beat[i]) << ' ' << num(beats.rr_s[i]) << '\n';
  job.data_files.emplace_back(file, d.str());

  const bool marked = beats.rr_s.size() <= kMaxMarkedBeats;
  std::ostringstream set;
  set << kCommonStyle << "set title "
      << gp_string("RR intervals (" + rhythm_text(p.rhythm) + ", " +
                   std::to_string(beats.rr_s.size()) + " beats)")
      << "\nset xlabel 'beat'\nset ylabel 'RR [s]'\n"
      << "set xrange [" << num(beats.beat.front()) << ":" << num(beats.beat.back()) << "]\n"
      << "set offsets graph 0.02, graph 0.02, graph 0.25, graph 0.08\n"
      << "set key inside top right horizontal Left reverse width 1\n"
      << "mean_rr = " << num(mean) << "  # sample mean of RR_s [s]\n";
  std::ostringstream plot;
  plot << "plot \\\n  " << gp_string(file) << " using 1:2 with "
       << (marked ? "linespoints pt 7 ps 0.8" : "lines") << " lc rgb " << gp_string(kRrColour)
       << " lw 1.5 title 'RR', \\\n"
       << "  mean_rr with lines dt 2 lc rgb '#555555' lw 1.5 title "
       << gp_string("mean " + short_num(mean) + " s");
  job.script = gnuplot::single_plot_script(job.name, "RR interval against beat number", {file}, {},
                                           set.str(), plot.str(), kCredit);
  return job;
}

// ---------------------------------------------------------------------------------------
// rr_histogram

FigureJob make_rr_histogram(const Parameters& p, const Beats& beats) {
  FigureJob job;
  job.name = "rr_histogram";
  const std::string hist_file = job.name + ".dat", pdf_file = job.name + "_pdf.dat";
  const RrHistogram h = rr_histogram(beats.rr_s, "beats.csv");
  // A rhythm law that does not exist at this rate has no curve (the run could not have used
  // it either; the script says why).
  RrDensity density;
  std::string no_density;
  try {
    density = rr_density(p.rhythm, p.rhythm.hr_bpm);
  } catch (const std::exception& e) {
    no_density = e.what();
  }
  const bool analytic = static_cast<bool>(density.pdf);
  double lo = h.min_s, hi = h.max_s;
  if (analytic) {
    lo = std::min(lo, density.mean_s - 4 * density.sd_s);
    hi = std::max(hi, density.mean_s + 6 * density.sd_s);
  }
  lo = std::max(0.0, std::floor(lo * 10 - 0.5) / 10);
  hi = std::ceil(hi * 10 + 0.5) / 10;

  std::ostringstream hs;
  hs << "# rr_histogram: RR intervals (RR_s of beats.csv), " << num(h.bin_s * 1000) << " ms bins, "
     << h.n << " beats\n"
     << "# density = count / (beats * bin width), so the histogram integrates to 1\n"
     << "# rr_left[s] rr_right[s] count[-] density[1/s]\n"
     << rr_histogram_rows(h);
  job.data_files.emplace_back(hist_file, hs.str());
  std::vector<std::string> files = {hist_file};
  const std::string law = density.key;
  if (analytic) {
    std::ostringstream ps;
    ps << "# rr_histogram: analytic RR probability density (" << density.detail;
    ps << ") at " << num(p.rhythm.hr_bpm) << " bpm, mean " << num(density.mean_s) << " s, SD "
       << num(density.sd_s) << " s\n# rr[s] pdf[1/s]\n";
    const int steps = 1000;
    for (int k = 0; k <= steps; ++k) {
      const double x = lo + (hi - lo) * k / steps;
      ps << num(x) << ' ' << num(density.pdf(x)) << '\n';
    }
    job.data_files.emplace_back(pdf_file, ps.str());
    files.push_back(pdf_file);
  }

  std::ostringstream set;
  set << kCommonStyle;
  if (!no_density.empty()) set << "# no analytic density: " << no_density << "\n";
  set << "set title "
      << gp_string("RR distribution (" + rhythm_text(p.rhythm) + ", " + std::to_string(h.n) +
                   " beats)")
      << "\nset xlabel 'RR [s]'\nset ylabel 'probability density [1/s]'\n"
      << "set xrange [" << num(lo) << ":" << num(hi) << "]\nset yrange [0:*]\n"
      << "set offsets 0, 0, graph 0.06, 0\n"
      << "set key top right Left reverse\n"
      << "set style fill transparent solid 0.22 noborder\n";
  std::ostringstream plot;
  const std::string c = gp_string(kRrColour);
  plot << "plot \\\n"
       << "  " << gp_string(hist_file) << " using 1:4 with fillsteps lc rgb " << c << " title "
       << gp_string(std::string(density.recorded ? "recorded" : "simulated") + " RR, " +
                    num(h.bin_s * 1000) + " ms bins")
       << ", \\\n"
       << "  " << gp_string(hist_file) << " using 1:4 with steps lc rgb " << c << " lw 0.6 notitle";
  if (analytic)
    plot << ", \\\n  " << gp_string(pdf_file) << " using 1:2 with lines lc rgb "
         << gp_string(kPdfColour) << " lw 2.5 title " << gp_string("analytic " + law + " pdf");
  job.script = gnuplot::single_plot_script(job.name, "histogram of the RR intervals", files, {},
                                           set.str(), plot.str(), kCredit);
  return job;
}

}  // namespace

void render_run_figures(const fs::path& run_dir, const Parameters& p) {
  require_gnuplot();
  if (!fs::exists(run_dir / "trace.csv"))
    throw std::runtime_error("figures: " + (run_dir / "trace.csv").string() +
                             " not found: the PV loops need --trace-beats > 0");
  Beats beats;
  std::vector<FigureJob> jobs;
  try {
    beats = read_beats(run_dir);
  } catch (const std::exception& e) {
    throw std::runtime_error(std::string("figures: ") + e.what());
  }
  add_figure(jobs, "pv_loops", [&] { return make_pv_loops(run_dir, p, beats); });
  add_figure(jobs, "rr_series", [&] { return make_rr_series(p, beats); });
  add_figure(jobs, "rr_histogram", [&] { return make_rr_histogram(p, beats); });
  render_figure_set(run_dir, "figures", std::move(jobs));
}

}  // namespace afsim
