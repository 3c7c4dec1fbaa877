// The Sobol-index figure of afsim sensitivity (see sobol_figure.hpp).
#include "afsim/figures/sobol_figure.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>
#include <sstream>
#include <stdexcept>

#include "afsim/analysis/index_catalog.hpp"
#include "afsim/figures/figure_set.hpp"
#include "afsim/figures/gnuplot_script.hpp"

namespace afsim {

namespace {

using gnuplot::double_quoted;
using gnuplot::gp_string;
using gnuplot::literal;
using gnuplot::num;

constexpr std::string_view kCredit = "Written by afsim (afsim sensitivity).";
constexpr const char* kFirstColour = "#0072B2";  // S1: Okabe-Ito blue
constexpr const char* kTotalColour = "#D55E00";  // ST: Okabe-Ito vermillion

/// Words a configuration key ends with when they spell its unit ("E_active_mmHg_per_ml").
bool unit_word(const std::string& w) {
  static const char* const kWords[] = {"mmHg", "ml", "mlps", "s", "ms",  "per", "bpm", "rad",
                                       "Hz",   "cm", "mm",   "l", "min", "pct", "J"};
  return std::any_of(std::begin(kWords), std::end(kWords), [&](const char* u) { return w == u; });
}

std::string without_unit(const std::string& key) {
  const auto dot = key.rfind('.');
  const std::size_t name_start = dot == std::string::npos ? 0 : dot + 1;
  std::size_t cut = key.size();
  // Drop trailing "_<unit word>" pieces, but never the first word of the last section.
  while (true) {
    const auto u = key.rfind('_', cut - 1);
    if (u == std::string::npos || u <= name_start) break;
    if (!unit_word(key.substr(u + 1, cut - u - 1))) break;
    cut = u;
  }
  return key.substr(0, cut);
}

/// The name part of an index's description, without its formula ("stroke volume V_lved -
/// V_lves" -> "stroke volume"): the words before the first one holding a capital, a digit,
/// an underscore or a parenthesised formula.
std::string description_of(const std::string& output) {
  for (const auto& info : index_catalog()) {
    if (info.key != output) continue;
    std::istringstream words{std::string(info.description)};
    std::string name, w;
    while (words >> w) {
      const bool formula = std::any_of(w.begin(), w.end(), [](char c) {
        return std::isupper(static_cast<unsigned char>(c)) ||
               std::isdigit(static_cast<unsigned char>(c)) || c == '_';
      });
      if (formula && !name.empty()) break;
      name += (name.empty() ? "" : " ") + w;
    }
    while (!name.empty() && (name.back() == ',' || name.back() == ' ')) name.pop_back();
    return name;
  }
  return {};
}

}  // namespace

std::vector<std::string> sobol_parameter_labels(const std::vector<std::string>& keys) {
  std::vector<std::string> labels;
  std::map<std::string, int> uses;
  for (const auto& k : keys) ++uses[without_unit(k)];
  for (const auto& k : keys) {
    const std::string s = without_unit(k);
    labels.push_back(uses[s] > 1 ? k : s);
  }
  return labels;
}

std::pair<double, double> sobol_y_range(const std::vector<SobolFigurePanel>& panels) {
  double lo = -0.05, hi = 1.05;
  for (const auto& p : panels)
    for (const auto& b : p.bars)
      for (double v : {b.s1, b.s1_lo, b.s1_hi, b.st, b.st_lo, b.st_hi}) {
        if (!std::isfinite(v)) continue;
        lo = std::min(lo, v - 0.05);
        hi = std::max(hi, v + 0.05);
      }
  // Round outwards to 0.1 so that the tics fall on the ends.
  return {std::floor(lo * 10 - 1e-9) / 10, std::ceil(hi * 10 + 1e-9) / 10};
}

void render_sobol_figure(const std::filesystem::path& out, const SobolFigureInputs& in) {
  if (in.panels.empty()) throw std::runtime_error("figure sobol: no outputs to draw");
  if (in.labels.size() != in.keys.size())
    throw std::runtime_error("figure sobol: one label per parameter is required");
  FigureJob job;
  job.name = "sobol";
  const int pct = static_cast<int>(std::lround(in.confidence * 100));
  std::vector<std::string> files;
  for (const auto& panel : in.panels) {
    if (panel.bars.size() != in.keys.size())
      throw std::runtime_error("figure sobol: " + panel.output + " has " +
                               std::to_string(panel.bars.size()) + " bars for " +
                               std::to_string(in.keys.size()) + " parameters");
    const std::string file = "sobol_" + panel.output + ".dat";
    std::ostringstream d;
    d << "# " << file << ": Sobol indices of the mean of " << panel.output << " [" << panel.unit
      << "], " << pct << " % bootstrap intervals (afsim sensitivity, sobol.csv)\n"
      << "# label S1 S1_lo S1_hi ST ST_lo ST_hi key (NaN: no estimate)\n";
    for (std::size_t i = 0; i < in.keys.size(); ++i) {
      const auto& b = panel.bars[i];
      d << in.labels[i];
      for (double v : {b.s1, b.s1_lo, b.s1_hi, b.st, b.st_lo, b.st_hi}) d << ' ' << num(v);
      d << ' ' << in.keys[i] << '\n';
    }
    job.data_files.emplace_back(file, d.str());
    files.push_back(file);
  }

  const std::size_t n = in.panels.size();
  const std::size_t cols = n == 1 ? 1 : 2;
  const std::size_t rows = (n + cols - 1) / cols;
  std::size_t longest = 0;
  for (const auto& l : in.labels) longest = std::max(longest, l.size());
  // Room under each panel for the rotated tick labels (about 8 px a character at 13 pt).
  const int label_px = static_cast<int>(std::min<std::size_t>(longest, 40) * 8 / 2);
  const int panel_px = 300 + label_px;  // plot, title and tick labels
  const gnuplot::Canvas canvas{cols == 1 ? 800 : 1100, 140 + static_cast<int>(rows) * panel_px};
  const double top = 1.0 - 132.0 / canvas.height;
  const double bottom = static_cast<double>(label_px + 40) / canvas.height;
  const double vspace = static_cast<double>(label_px + 75) / canvas.height;
  const auto [ylo, yhi] = sobol_y_range(in.panels);

  const std::string what = "first-order (S1) and total (ST) Sobol indices with their " +
                           std::to_string(pct) + " % bootstrap intervals, afsim sensitivity";
  std::ostringstream s;
  s << gnuplot::multiplot_start(job.name, what, files, canvas, kCredit) << gnuplot::kCommonStyle
    << "set grid noxtics ytics\n"
    << "set style data histogram\nset style histogram errorbars gap 1.5 lw 1.2\n"
    << "set style fill solid 0.85 border -1\nset boxwidth 0.9\nset bars front\n"
    << "set yrange [" << num(ylo) << ":" << num(yhi) << "]\nset ytics "
    << (yhi - ylo > 1.8 ? "0.5" : "0.2") << "\nset mytics 2\n"
    << "set ylabel 'Sobol index'\nset xtics rotate by 30 right noenhanced\n"
    << "set xzeroaxis lt 1 lc rgb '#555555' lw 1\n"
    << "set multiplot layout " << rows << "," << cols << " title "
    << double_quoted(literal("Sobol indices of the mean of each index; bars: " +
                             std::to_string(pct) + " % bootstrap intervals") +
                     (in.design.empty() ? "" : "\n" + literal(in.design)))
    << " font ',15' margins " << (cols == 1 ? "0.11" : "0.08") << ", 0.985, " << num(bottom) << ", "
    << num(top) << " spacing 0.09, " << num(vspace) << "\n";
  for (std::size_t k = 0; k < n; ++k) {
    const auto& panel = in.panels[k];
    const char letter = static_cast<char>('a' + k % 26);
    std::string title = "(" + std::string(1, letter) + ") " + panel.output;
    if (const std::string desc = description_of(panel.output); !desc.empty()) title += ": " + desc;
    s << "\n# (" << letter << ") " << panel.output << "\n"
      << "set title " << gp_string(literal(title)) << "\n";
    // One key for the figure, centred above the panels (the first panel draws it).
    if (k == 0)
      s << "set key at screen 0.5, screen " << num(1.0 - 74.0 / canvas.height)
        << " center center horizontal maxcols 2 maxrows 1 samplen 1.5 width -3 font ',12'\n";
    else
      s << "unset key\n";
    s << "plot " << gp_string(files[k]) << " using 2:3:4:xtic(1) title "
      << gp_string("S1 (first order)") << " lc rgb " << gp_string(kFirstColour)
      << ", '' using 5:6:7 title " << gp_string("ST (total)") << " lc rgb "
      << gp_string(kTotalColour) << "\n";
  }
  s << gnuplot::kMultiplotEnd;
  job.script = s.str();
  render_figure_set(out, "figures", {std::move(job)});
}

}  // namespace afsim
