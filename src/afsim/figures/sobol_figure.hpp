#pragma once
// The figure of `afsim sensitivity` (docs/sweeps.md, "Sensitivity"): bars of the first-order
// (S1) and total (ST) Sobol indices of each parameter, with their bootstrap confidence intervals
// as error bars, one panel per output (an index of the catalog), rendered with gnuplot
// all-or-nothing like the other figures (figure_set.hpp) into <out>/figures/: sobol.png,
// sobol.svg, the script sobol.gp and one data file sobol_<output>.dat per panel.
//
// The house style of the study and comparison figures (gnuplot_script.hpp: fonts, terminals,
// kCommonStyle, the Okabe-Ito colours): S1 blue, ST vermillion; the y axis "Sobol index" spans
// every value and interval (at least [-0.05, 1.05], so values above 1 and intervals below 0 are
// drawn, never cut off), with a line at 0; one key for the whole figure, above the panels; the
// title says the bars carry `confidence` intervals. The tick labels are the parameters'
// `labels` (the caller's unambiguous short names; sobol_parameter_labels gives them).
//
// The sweep layer fills the inputs from its Sobol table, so this layer needs no sweep type.
#include <filesystem>
#include <string>
#include <vector>

namespace afsim {

struct SobolFigureBar {
  double s1 = 0, s1_lo = 0, s1_hi = 0;  ///< first-order index and its interval
  double st = 0, st_lo = 0, st_hi = 0;  ///< total index and its interval
};

struct SobolFigurePanel {
  std::string output;  ///< index key, e.g. "SV"
  std::string unit;
  std::vector<SobolFigureBar> bars;  ///< one per parameter, in the order of the labels
};

struct SobolFigureInputs {
  std::vector<std::string> keys;    ///< the parameters' full configuration keys
  std::vector<std::string> labels;  ///< their tick labels (sobol_parameter_labels(keys))
  std::vector<SobolFigurePanel> panels;
  double confidence = 0.95;  ///< of the intervals
  std::string design;        ///< one line under the title, e.g. "N = 64 base samples, ..."
};

/// Short tick labels that stay unambiguous: each key without its unit suffix
/// ("systemic.artery.C_ml_per_mmHg" -> "systemic.artery.C", "initial.V_rv_ml" ->
/// "initial.V_rv"); every section is kept (so "systemic.artery.C" and "pulmonary.artery.C"
/// differ), and a key whose short name would repeat another's keeps its full name.
std::vector<std::string> sobol_parameter_labels(const std::vector<std::string>& keys);

/// The y range [lo, hi] of the figure: every finite value and interval bound, with a margin,
/// and at least [-0.05, 1.05].
std::pair<double, double> sobol_y_range(const std::vector<SobolFigurePanel>& panels);

/// Renders sobol.{png,svg} (and sobol.gp, sobol_<output>.dat) into out/figures (replacing an
/// older one). Throws std::runtime_error: "gnuplot not found: ...", or "figure sobol: ..."; on
/// failure no figures/ directory is created and an existing one is left as it was.
void render_sobol_figure(const std::filesystem::path& out, const SobolFigureInputs& in);

}  // namespace afsim
