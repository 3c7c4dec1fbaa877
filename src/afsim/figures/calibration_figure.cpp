// The figure of afsim calibrate: targets and fit, parameter correlations (see
// calibration_figure.hpp).
#include "afsim/figures/calibration_figure.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "afsim/figures/figure_set.hpp"
#include "afsim/figures/gnuplot_script.hpp"

namespace afsim {

namespace {

using gnuplot::double_quoted;
using gnuplot::gp_string;
using gnuplot::literal;
using gnuplot::num;

constexpr std::string_view kCredit = "Written by afsim (afsim calibrate).";
constexpr const char* kMeasuredColour = "#000000";
constexpr const char* kStartColour = "#0072B2";   // Okabe-Ito blue
constexpr const char* kFittedColour = "#D55E00";  // Okabe-Ito vermillion
constexpr const char* kNanCellColour = "#C8C8C8";
constexpr const char* kTargetsFile = "calibration_targets.dat";
constexpr const char* kCorrelationFile = "calibration_correlation.dat";

// Layout, in pixels of the PNG (13 pt Sans: a character is up to 10 px wide, a line 17 px).
constexpr int kCharPx = 10;
constexpr std::size_t kLongestLabel = 40;  // longer labels overflow rather than grow the canvas
constexpr int kTopPx = 155;                // title, subtitle, key and panel title
constexpr int kPlotHeightPx = 400;         // of panel (a)
constexpr double kSin45 = 0.71;            // rotated tick labels: 45 degrees

/// Text for a comment line of a data file or script: no line breaks.
std::string one_line(std::string text) {
  std::replace(text.begin(), text.end(), '\n', ' ');
  std::replace(text.begin(), text.end(), '\r', ' ');
  return text;
}

std::size_t longest(const std::vector<std::string>& labels) {
  std::size_t n = 0;
  for (const auto& l : labels) n = std::max(n, l.size());
  return std::min(n, kLongestLabel);
}

/// `set xtics (...)` / `set ytics (...)`: each label at its 0-based position.
std::string tic_list(const std::vector<std::string>& labels) {
  std::string s = "(";
  for (std::size_t i = 0; i < labels.size(); ++i)
    s += (i ? ", " : "") + gp_string(labels[i]) + " " + std::to_string(i);
  return s + ")";
}

/// The tic step for a range of `span`: 1, 2 or 5 times a power of 10, about span / 6, as
/// (mantissa, exponent) so that multiples of it are computed from integers.
std::pair<double, int> tic_step(double span) {
  const double raw = span / 6;
  const int e = static_cast<int>(std::floor(std::log10(raw)));
  const double m = raw / std::pow(10.0, e);
  if (m <= 1 + 1e-9) return {1, e};
  if (m <= 2 + 1e-9) return {2, e};
  if (m <= 5 + 1e-9) return {5, e};
  return {1, e + 1};
}

/// k * mantissa * 10^e, exact for the decimal values of the tics (0.1 * 3 is not 0.3).
double tic_value(double k, std::pair<double, int> step) {
  const auto [m, e] = step;
  return e >= 0 ? k * m * std::pow(10.0, e) : k * m / std::pow(10.0, -e);
}

}  // namespace

CalibrationFigureAxis calibration_figure_axis(const std::vector<CalibrationFigureTarget>& targets) {
  CalibrationFigureAxis axis;
  for (const auto& t : targets) {
    const std::string what = "target '" + one_line(t.label) + "': ";
    if (!std::isfinite(t.value)) throw std::runtime_error(what + "the measurement is not finite");
    if (!std::isfinite(t.sd) || t.sd < 0)
      throw std::runtime_error(what + "the SD must be finite and at least 0");
    if (t.value == 0) axis.in_sds = true;
  }
  // NaN start or fitted values stay NaN (the marker is left out).
  for (const auto& t : targets) {
    CalibrationFigurePoint p;
    if (axis.in_sds) {
      if (t.sd == 0)
        throw std::runtime_error(
            "target '" + one_line(t.label) + "': " +
            (t.value == 0 ? "measured as 0 with an SD of 0, so neither a percentage of the "
                            "measurement nor SDs from it exist"
                          : "an SD of 0 cannot be drawn in SDs (the panel is in SDs because a "
                            "measurement is 0)"));
      p = {0, 1, (t.start - t.value) / t.sd, (t.fitted - t.value) / t.sd};
    } else {
      // 100 * x first: exact for the integer and decimal values of hand-made tests.
      p = {100, 100 * t.sd / std::abs(t.value), 100 * t.start / t.value, 100 * t.fitted / t.value};
    }
    axis.points.push_back(p);
  }
  return axis;
}

std::pair<double, double> calibration_y_range(const CalibrationFigureAxis& axis) {
  const double ref = axis.in_sds ? 0 : 100;
  // The reference line, and in percent 95..105, so that a close fit is not blown up.
  double lo = axis.in_sds ? ref : ref - 5, hi = axis.in_sds ? ref : ref + 5;
  for (const auto& p : axis.points)
    for (double v : {p.measured - p.error, p.measured + p.error, p.start, p.fitted}) {
      if (!std::isfinite(v)) continue;
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  if (hi - lo <= 0) {  // an axis in SDs without points: one SD either side
    lo = ref - 1;
    hi = ref + 1;
  }
  const double margin = 0.08 * (hi - lo);
  const auto step = tic_step(hi - lo + 2 * margin);
  const double unit = tic_value(1, step);
  return {tic_value(std::floor((lo - margin) / unit + 1e-9), step),
          tic_value(std::ceil((hi + margin) / unit - 1e-9), step)};
}

void render_calibration_figure(const std::filesystem::path& out,
                               const CalibrationFigureInputs& in) {
  const auto fail = [](const std::string& why) { return figure_error("calibration", why); };
  if (in.targets.empty()) throw fail("no targets to draw");
  if (in.parameter_labels.empty()) throw fail("no parameters to draw");
  const std::size_t n_par = in.parameter_labels.size();
  if (in.correlation.size() != n_par * n_par)
    throw fail("the correlation matrix has " + std::to_string(in.correlation.size()) +
               " values for " + std::to_string(n_par) + " parameters (" +
               std::to_string(n_par * n_par) + " expected)");
  CalibrationFigureAxis axis;
  try {
    axis = calibration_figure_axis(in.targets);
  } catch (const std::exception& e) {
    throw fail(e.what());
  }
  const auto [ylo, yhi] = calibration_y_range(axis);
  const double ref = axis.in_sds ? 0 : 100;

  FigureJob job;
  job.name = "calibration";
  std::ostringstream d;
  d << "# " << kTargetsFile
    << ": the targets of afsim calibrate (fit.csv) as panel (a) draws them,\n"
    << (axis.in_sds ? "# in SDs from the measurement, (x - value) / sd (a measurement is 0)\n"
                    : "# in percent of the measurement, 100 * x / value\n")
    << "# x y_measured y_sd y_start y_fitted value sd start fitted (x: the target's column; "
       "NaN: not drawn)\n";
  std::vector<std::string> target_labels;
  for (std::size_t i = 0; i < in.targets.size(); ++i) {
    const auto& t = in.targets[i];
    d << "#   " << i << ": " << one_line(t.label) << " [" << one_line(t.unit) << "]\n";
    target_labels.push_back(one_line(t.label));
  }
  for (std::size_t i = 0; i < in.targets.size(); ++i) {
    const auto& t = in.targets[i];
    const auto& p = axis.points[i];
    d << i;
    for (double v : {p.measured, p.error, p.start, p.fitted, t.value, t.sd, t.start, t.fitted})
      d << ' ' << num(v);
    d << '\n';
  }
  job.data_files.emplace_back(kTargetsFile, d.str());

  std::ostringstream c;
  c << "# " << kCorrelationFile
    << ": the parameters' correlation matrix of afsim calibrate (correlation.csv), one cell a "
       "line\n# column row r (0-based parameter indices; NaN: singular)\n";
  std::vector<std::string> par_labels;
  for (std::size_t j = 0; j < n_par; ++j) {
    c << "#   " << j << ": " << one_line(in.parameter_labels[j]) << "\n";
    par_labels.push_back(one_line(in.parameter_labels[j]));
  }
  for (std::size_t i = 0; i < n_par; ++i)
    for (std::size_t j = 0; j < n_par; ++j)
      c << j << ' ' << i << ' ' << num(in.correlation[i * n_par + j]) << '\n';
  job.data_files.emplace_back(kCorrelationFile, c.str());

  // Panel (a): a column wide enough for its label written horizontally (at least 60 px), the
  // panel within 720..1050 px (gnuplot wraps the key to the panel's width, and the three
  // entries need about 700 px in a row). The tick labels are rotated when the longest still does
  // not fit under its column; the first one then reaches left of the axis, hence the wider left
  // margin for long labels.
  const std::size_t n_t = in.targets.size();
  const int la_px = static_cast<int>(longest(target_labels)) * kCharPx;
  const int width_a = std::clamp(static_cast<int>(n_t) * std::max(60, la_px + 40), 720, 1050);
  const double column_px = static_cast<double>(width_a) / static_cast<double>(n_t);
  const bool rotate_a = la_px + 30 > column_px;
  const int below_a = rotate_a ? static_cast<int>(la_px * kSin45) + 25 : 30;
  const int left_a =
      std::max(90, rotate_a ? static_cast<int>(la_px * kSin45 - 0.6 * column_px) + 15 : 0);
  // Panel (b): square cells of 48..140 px, the matrix at most 400 px; the y tick labels are
  // horizontal, left of the matrix; the colour box and its label to the right.
  const int lp_px = static_cast<int>(longest(par_labels)) * kCharPx;
  const int cell_px = std::clamp(400 / static_cast<int>(n_par), 48, 140);
  const int matrix_px = cell_px * static_cast<int>(n_par);
  const bool rotate_b = lp_px + 12 > cell_px;
  const int below_b = rotate_b ? static_cast<int>(lp_px * kSin45) + 25 : 30;
  const int left_b = lp_px + 25;
  const int gap_px = 70, right_px = 130;

  const int height = kTopPx + std::max(kPlotHeightPx + below_a, matrix_px + below_b) + 20;
  const int x_b = left_a + width_a + gap_px + left_b;  // left edge of the matrix
  const gnuplot::Canvas canvas{x_b + matrix_px + right_px, height};
  const auto sx = [&](double px) { return num(px / canvas.width); };
  const auto sy = [&](double px_from_top) { return num(1 - px_from_top / canvas.height); };
  const bool many = n_t > 15;
  // The start and fitted markers beside the measurement's bar: 0.18 of a narrow column, at
  // most 25 px from it in a wide one.
  const double offset = std::round(std::min(0.18, 25 / column_px) * 1000) / 1000;

  const std::string what =
      "afsim calibrate: each target against its measurement at the start point and at the "
      "estimate, and the parameters' correlation matrix";
  std::ostringstream s;
  s << gnuplot::multiplot_start(
           job.name, what, {kTargetsFile, kCorrelationFile}, canvas, kCredit,
           "# nan(c): the cell is NaN (a singular matrix); cell(r): the number printed in it.\n"
           "nan(c) = strcol(c) eq 'NaN'\n"
           "cell(r) = sprintf('%.2f', abs(r) < 0.005 ? 0 : r)\n"
           "dark(r) = abs(r) > 0.6\n")
    << gnuplot::kCommonStyle << "set multiplot title "
    << double_quoted("afsim calibrate: targets and fit" +
                     (in.subtitle.empty() ? "" : "\n" + literal(one_line(in.subtitle))))
    << " font ',15'\n";

  // (a) the targets
  s << "\n# (a) the targets\n"
    << "set lmargin at screen " << sx(left_a) << "\nset rmargin at screen " << sx(left_a + width_a)
    << "\nset tmargin at screen " << sy(kTopPx) << "\nset bmargin at screen "
    << sy(kTopPx + kPlotHeightPx) << "\n"
    << "set title "
    << gp_string(axis.in_sds ? "(a) each target in SDs from its measurement (a measurement is 0)"
                             : "(a) each target as a percentage of its measurement")
    << "\nset grid noxtics ytics\nset xrange [-0.6:" << num(static_cast<double>(n_t) - 0.4)
    << "]\nset yrange [" << num(ylo) << ":" << num(yhi) << "]\n"
    << "set xtics " << tic_list(target_labels) << " noenhanced"
    << (rotate_a ? " rotate by 45 right" : " norotate center")
    << "\nset ytics autofreq\nset mytics 2\n"
    << "set ylabel "
    << gp_string(axis.in_sds ? "(model - measurement) / SD" : "model / measurement (%)") << "\n"
    << "set arrow 1 from graph 0, first " << num(ref) << " to graph 1, first " << num(ref)
    << " nohead back lc rgb '#555555' lw 1 dt 2\n"
    << "set key at screen " << sx(left_a + width_a / 2.0) << ", screen " << sy(88)
    << " center center horizontal maxcols 3 maxrows 1 samplen 1.5 width 0 font ',12'\n"
    << "set bars 1.5\nunset colorbox\n"
    << "plot " << gp_string(kTargetsFile)
    << " using 1:2:3 with yerrorbars pt 13 ps 0.9 lw 1.3 lc rgb " << gp_string(kMeasuredColour)
    << " title " << gp_string("measurement ± 1 SD") << ", \\\n"
    << "  '' using ($1 - " << num(offset) << "):4 with points pt 6 ps " << (many ? "1.2" : "1.6")
    << " lw 1.5 lc rgb " << gp_string(kStartColour) << " title " << gp_string("start") << ", \\\n"
    << "  '' using ($1 + " << num(offset) << "):5 with points pt 7 ps " << (many ? "1.2" : "1.6")
    << " lc rgb " << gp_string(kFittedColour) << " title " << gp_string("fitted") << "\n";

  // (b) the correlation matrix: grey cells under all, the coloured ones over the finite cells
  // (a NaN colour value would draw a white box), then the numbers, white on the dark cells.
  const double top_b = kTopPx, bottom_b = kTopPx + matrix_px;
  const int colorbox_px = std::max(matrix_px, 240);  // room for its five tics and its label
  s << "\n# (b) the parameters' correlation matrix\n"
    << "unset arrow 1\nunset key\nunset grid\nset border 0\nset tics scale 0\nunset mytics\n"
    << "set lmargin at screen " << sx(x_b) << "\nset rmargin at screen " << sx(x_b + matrix_px)
    << "\nset tmargin at screen " << sy(top_b) << "\nset bmargin at screen " << sy(bottom_b) << "\n"
    << "set title '(b) parameter correlations'\nunset ylabel\n"
    << "set xrange [-0.5:" << num(static_cast<double>(n_par) - 0.5) << "]\n"
    << "set yrange [" << num(static_cast<double>(n_par) - 0.5)
    << ":-0.5]\n"  // the first parameter at the top
    << "set xtics " << tic_list(par_labels) << " noenhanced"
    << (rotate_b ? " rotate by 45 right" : " norotate center") << "\n"
    << "set ytics " << tic_list(par_labels) << " noenhanced norotate\n"
    << "set palette defined (-1 '#0072B2', 0 '#F7F7F7', 1 '#D55E00')\nset cbrange [-1:1]\n"
    << "set cbtics 0.5 scale 0.8\nset cblabel 'correlation'\n"
    << "set colorbox user origin screen " << sx(x_b + matrix_px + 18) << ", screen "
    << sy(top_b + colorbox_px) << " size screen " << sx(20) << ", screen "
    << num(static_cast<double>(colorbox_px) / canvas.height) << "\n"
    << "set style fill solid 1 border lc rgb 'white'\n"
    << "plot " << gp_string(kCorrelationFile) << " using 1:2:(0.5):(0.5) with boxxyerror fc rgb "
    << gp_string(kNanCellColour) << " notitle, \\\n"
    << "  '' using (nan(3) ? NaN : $1):2:(0.5):(0.5):3 with boxxyerror fc palette notitle, \\\n"
    << "  '' using 1:2:(nan(3) ? '' : dark($3) ? cell($3) : '') with labels tc rgb 'white' font "
    << (cell_px >= 70 ? "',13'" : "',10'") << " notitle, \\\n"
    << "  '' using 1:2:(nan(3) ? 'n/a' : dark($3) ? '' : cell($3)) with labels tc rgb 'black' font "
    << (cell_px >= 70 ? "',13'" : "',10'") << " notitle\n";
  s << gnuplot::kMultiplotEnd;
  job.script = s.str();
  render_figure_set(out, "figures", {std::move(job)});
}

}  // namespace afsim
