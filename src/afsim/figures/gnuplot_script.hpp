#pragma once
// Text and script pieces shared by the gnuplot figures (study_figures, comparison_figures,
// run_figures): number and string formatting for gnuplot, the script header, the PNG and SVG
// terminal lines, a one-plot script, the common style and the colours.
//
// Every figure script is self-contained and re-runnable: it reads its data by relative file
// name, writes <name>.png with pngcairo and then <name>.svg with the svg terminal (for a
// multiplot the script loops over both formats, since `replot` cannot repeat a multiplot).
#include <array>
#include <string>
#include <string_view>
#include <vector>

namespace afsim::gnuplot {

/// A number as gnuplot reads it back exactly enough (%.9g); non-finite values give "NaN",
/// which gnuplot treats as a missing point.
std::string num(double v);

/// A gnuplot single-quoted string literal ('' is the only escape). A zero-width space is put
/// between an enhanced-text group and a following space ("P_{lv} afsim"): the SVG terminal
/// starts a <tspan> there, and some renderers (librsvg) drop a leading space of a <tspan>.
std::string gp_string(std::string_view s);

/// A gnuplot double-quoted string (its escapes: \\ and \"), for text with a line break (a
/// title over two lines): "\n" inside it is one.
std::string double_quoted(std::string_view text);

/// Text shown literally in enhanced-text mode (inside a single-quoted string): _ ^ { } @ & ~
/// are escaped with a backslash.
std::string literal(std::string_view s);

/// A unit inside a whitespace-separated column name: "mmHg s/min" -> "mmHg.s/min"; "" -> "-".
std::string unit_token(std::string_view unit);

/// A heart rate as the directory names spell it (heart_rate_dir_name without "hr_"): 75, 62.5.
std::string hr_text(double hr_bpm);

/// "P_lv_mmHg" -> "P_lv[mmHg]", the naming of the .dat column headers (text after the last
/// underscore is the unit).
std::string column_with_unit(const std::string& column);

/// Size of a figure in pixels.
struct Canvas {
  int width = 900;
  int height = 650;
};

/// The attribution line of script_header.
inline constexpr std::string_view kStudyCredit =
    "Written by afsim (Anselmino et al. 2015, PLoS ONE 10(3): e0119868).";

/// Comment lines (what the figure shows, how to re-run it, the data files it reads, the files
/// it writes, `credit`) and `set encoding utf8`.
std::string script_header(const std::string& name, std::string_view what,
                          const std::vector<std::string>& data_files,
                          std::string_view credit = kStudyCredit);

/// `set terminal pngcairo ...` and `set output '<name>.png'`. Font sizes: pngcairo takes
/// points (13 pt is about 17 px), svg takes pixels, hence svg_terminal's fontscale that makes
/// both outputs look alike.
std::string png_terminal(const std::string& name, Canvas c);
/// `set terminal svg ...` (white background) and `set output '<name>.svg'`.
std::string svg_terminal(const std::string& name, Canvas c);

/// A script for one plot: header, PNG terminal, `settings`, `plot`, then `replot` into the SVG.
std::string single_plot_script(const std::string& name, std::string_view what,
                               const std::vector<std::string>& data_files, Canvas c,
                               const std::string& settings, const std::string& plot,
                               std::string_view credit = kStudyCredit);

/// The start of a multiplot's script: script_header, then `definitions` (gnuplot functions the
/// panels use; may be empty) after a comment line, and the loop over the two output formats
/// (`replot` cannot repeat a multiplot) that opens with png_terminal or svg_terminal. The
/// script goes on with its settings and `set multiplot ...`, and ends with kMultiplotEnd.
std::string multiplot_start(const std::string& name, std::string_view what,
                            const std::vector<std::string>& data_files, Canvas c,
                            std::string_view credit = kStudyCredit,
                            std::string_view definitions = {});
/// The end of a script begun by multiplot_start.
inline constexpr const char* kMultiplotEnd = "unset multiplot\nset output\n}\n";

/// One panel of an index against heart rate (Fig 4 of a study, the comparison's figures): the
/// index key (analysis/index_catalog.cpp), the figure name of the panel alone, the axis label
/// (enhanced text) and the title.
struct IndexPanel {
  const char* key;
  const char* file;
  const char* label;
  const char* title;
};

/// "LABEL [UNIT]" of a panel's y axis, the unit shown literally.
std::string panel_ylabel(const IndexPanel& p, std::string_view unit);

/// The key inside an index-versus-heart-rate plot, in the top corner away from the trend of the
/// means (`falling`: the index decreases with heart rate), with head room above the data.
std::string key_away_from_trend(bool falling);

/// The x axis of an index-versus-heart-rate plot over the heart rates `h` (padded; a tic at each
/// when there are at most 12), and `dx = <dx>` with `dx_comment` (what is drawn dx bpm aside).
std::string hr_axis(const std::vector<double>& h, double dx, std::string_view dx_comment);

/// The lines that start panel `letter` (a, b, ...) of an index-versus-heart-rate multiplot: a
/// comment, its title "(letter) title", its y label, and the x label under the last panel of
/// each column only (`bottom`).
std::string multiplot_panel_start(char letter, const IndexPanel& p, std::string_view ylabel,
                                  bool bottom);

/// Look shared by every figure: L-shaped border, outward tics, light grid, boxed opaque key.
inline constexpr const char* kCommonStyle =
    "set border 3 lw 1.2\n"
    "set tics nomirror out scale 0.8\n"
    "set grid back lt 1 lc rgb '#dedede' lw 1\n"
    "set key box lc rgb '#bbbbbb' opaque samplen 2.5 spacing 1.15\n";

/// Okabe-Ito palette (distinguishable with the common colour-vision deficiencies), in the
/// order used for series i = 0, 1, ... (one per heart rate in the study, one per beat in the
/// PV loops).
inline constexpr std::array<const char*, 8> kPalette = {"#0072B2", "#009E73", "#E69F00", "#CC79A7",
                                                        "#D55E00", "#56B4E9", "#000000", "#999933"};
/// kPalette[i mod 8].
const char* palette_colour(std::size_t i);

inline constexpr const char* kAfsimColour = "#0072B2";  ///< afsim against the paper
inline constexpr const char* kPaperColour = "#D55E00";  ///< Anselmino et al. 2015
inline constexpr const char* kAfColour = "#D55E00";     ///< AF against sinus rhythm
inline constexpr const char* kNsrColour = "#0072B2";    ///< sinus rhythm against AF

}  // namespace afsim::gnuplot
