// Text and script pieces of the gnuplot figures (see gnuplot_script.hpp).
#include "afsim/figures/gnuplot_script.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "afsim/output/rate_directory.hpp"

namespace afsim::gnuplot {

std::string num(double v) {
  if (!std::isfinite(v)) return "NaN";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

std::string double_quoted(std::string_view text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '\n') {
      out += "\\n";
      continue;
    }
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

std::string gp_string(std::string_view s) {
  std::string out = "'";
  for (std::size_t i = 0; i < s.size(); ++i) {
    const char c = s[i];
    if (c == ' ' && i > 0 && s[i - 1] == '}') out += "\xE2\x80\x8B";  // U+200B
    out += c;
    if (c == '\'') out += '\'';
  }
  return out + "'";
}

std::string literal(std::string_view s) {
  std::string out;
  for (char c : s) {
    if (c == '_' || c == '^' || c == '{' || c == '}' || c == '@' || c == '&' || c == '~')
      out += '\\';
    out += c;
  }
  return out;
}

std::string unit_token(std::string_view unit) {
  std::string out;
  for (char c : unit) out += (c == ' ' || c == '\t') ? '.' : c;
  return out.empty() ? "-" : out;
}

std::string hr_text(double hr_bpm) { return heart_rate_dir_name(hr_bpm).substr(3); }

std::string column_with_unit(const std::string& column) {
  const auto cut = column.rfind('_');
  if (cut == std::string::npos || cut == 0) return column;
  return column.substr(0, cut) + "[" + column.substr(cut + 1) + "]";
}

std::string script_header(const std::string& name, std::string_view what,
                          const std::vector<std::string>& data_files, std::string_view credit) {
  std::ostringstream s;
  s << "# " << name << ".gp: " << what << "\n"
    << "# To restyle, edit this script and re-run `gnuplot " << name
    << ".gp` inside this directory.\n# It reads its data by relative file name:";
  for (std::size_t i = 0; i < data_files.size(); ++i) s << (i ? ", " : " ") << data_files[i];
  s << "\n# and writes " << name << ".png and " << name << ".svg.\n"
    << "# " << credit << "\n\n"
    << "set encoding utf8\n";
  return s.str();
}

namespace {
std::string size_of(Canvas c) { return std::to_string(c.width) + "," + std::to_string(c.height); }
}  // namespace

std::string png_terminal(const std::string& name, Canvas c) {
  return "set terminal pngcairo size " + size_of(c) +
         " enhanced font 'Sans,13' linewidth 1.5\n"
         "set output " +
         gp_string(name + ".png") + "\n";
}

std::string svg_terminal(const std::string& name, Canvas c) {
  return "set terminal svg size " + size_of(c) +
         " enhanced font 'Arial,13' fontscale 1.3 linewidth 1.5 background rgb 'white'\n"
         "set output " +
         gp_string(name + ".svg") + "\n";
}

std::string single_plot_script(const std::string& name, std::string_view what,
                               const std::vector<std::string>& data_files, Canvas c,
                               const std::string& settings, const std::string& plot,
                               std::string_view credit) {
  return script_header(name, what, data_files, credit) + "\n" + png_terminal(name, c) + "\n" +
         settings + "\n" + plot + "\n\n" + svg_terminal(name, c) + "replot\nset output\n";
}

std::string multiplot_start(const std::string& name, std::string_view what,
                            const std::vector<std::string>& data_files, Canvas c,
                            std::string_view credit, std::string_view definitions) {
  std::ostringstream s;
  s << script_header(name, what, data_files, credit) << "\n"
    << "# `replot` cannot repeat a multiplot, so the figure is drawn once per output format.\n"
    << definitions << "do for [fmt in 'png svg'] {\n"
    << "if (fmt eq 'png') {\n"
    << png_terminal(name, c) << "} else {\n"
    << svg_terminal(name, c) << "}\n";
  return s.str();
}

std::string panel_ylabel(const IndexPanel& p, std::string_view unit) {
  return std::string(p.label) + " [" + literal(unit) + "]";
}

std::string key_away_from_trend(bool falling) {
  return std::string("set key inside ") + (falling ? "top right" : "top left") +
         " Left reverse\nset offsets 0, 0, graph 0.30, graph 0.05\n";
}

std::string hr_axis(const std::vector<double>& h, double dx, std::string_view dx_comment) {
  std::ostringstream s;
  const auto [mn, mx] = std::minmax_element(h.begin(), h.end());
  const double pad = std::max(6.0, 0.08 * (*mx - *mn));
  s << "set xlabel 'heart rate [bpm]'\nset xrange [" << num(*mn - pad) << ":" << num(*mx + pad)
    << "]\n";
  if (h.size() <= 12) {
    s << "set xtics (";
    for (std::size_t i = 0; i < h.size(); ++i) s << (i ? ", " : "") << num(h[i]);
    s << ")\n";
  }
  s << "dx = " << num(dx) << "  # " << dx_comment << "\n";
  return s.str();
}

std::string multiplot_panel_start(char letter, const IndexPanel& p, std::string_view ylabel,
                                  bool bottom) {
  std::ostringstream s;
  s << "\n# (" << letter << ") " << p.key << "\n"
    << "set title " << gp_string("(" + std::string(1, letter) + ") " + p.title) << "\n"
    << "set ylabel " << gp_string(ylabel) << "\n"
    << (bottom ? "set xlabel 'heart rate [bpm]'\n" : "unset xlabel\n");
  return s.str();
}

const char* palette_colour(std::size_t i) { return kPalette[i % kPalette.size()]; }

}  // namespace afsim::gnuplot
