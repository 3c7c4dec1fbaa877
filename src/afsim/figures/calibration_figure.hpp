#pragma once
// The figure of `afsim calibrate` (docs/calibration.md): the model fitted to a patient's
// measurements, rendered with gnuplot all-or-nothing like the other figures (figure_set.hpp)
// into <out>/figures/: calibration.png, calibration.svg, the script calibration.gp and its data
// files calibration_targets.dat and calibration_correlation.dat. Two panels:
//
// (a) the targets, one column each (tick label = its label, rotated when the labels do not fit
//     under their columns): the measurement with an error bar of +-1 SD (black), the model at
//     the start point (open blue circle, a little to the left) and at the estimate (filled
//     vermillion circle, a little to the right). Targets of different units share the axis
//     because each is drawn as a percentage of its measured value, 100 * x / value: the
//     measurement sits at 100 % with a bar of 100 * sd / |value|, and a line marks 100 %.
//     A measurement of 0 has no percentages: if any target's value is 0 the whole panel is
//     drawn in SDs instead, (x - value) / sd, measurement at 0 with a bar of +-1 and a line at
//     0 (the residuals of fit.csv), and the y label and panel title say so. Refused, with the
//     target's label in the message: a value or SD that is not finite, an SD below 0, and on
//     the SD scale an SD of 0 (a target measured as 0 with an SD of 0 has neither scale). A
//     start or fitted value that is not finite (a failed evaluation) is left out of the plot
//     (NaN in the data file).
// (b) the parameters' correlation matrix as a heat map: first parameter at the top left, a
//     diverging palette from -1 (Okabe-Ito blue) through white to +1 (vermillion) over a fixed
//     cbrange [-1, 1], each cell's number printed with 2 decimals; a nan cell (singular
//     matrix) is grey and reads "n/a". One parameter gives a 1 x 1 matrix.
//
// The house style of the other figures (gnuplot_script.hpp: fonts, terminals, kCommonStyle,
// the Okabe-Ito colours); one key above panel (a). The canvas grows with the number of targets
// and the length of the labels, so that 1 to about 30 targets and 1 to about 8 parameters stay
// legible.
//
// The calibration layer fills the inputs from its fit, so this layer needs no calibration type.
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace afsim {

struct CalibrationFigureTarget {
  std::string label;             ///< e.g. "SV (mean) 75 bpm"
  std::string unit;              ///< e.g. "ml"
  double value = 0, sd = 0;      ///< the measurement and its SD, in `unit`
  double start = 0, fitted = 0;  ///< the model at the start point and at the estimate, in `unit`
};

struct CalibrationFigureInputs {
  std::vector<CalibrationFigureTarget> targets;
  std::vector<std::string> parameter_labels;  ///< short names of the fitted parameters
  std::vector<double> correlation;            ///< n x n row-major, may hold nan (singular)
  std::string subtitle;  ///< one line under the title, e.g. "cost 3.58 -> 0.21, 12 evaluations"
};

/// One target on the y axis of panel (a), in percent of its measurement or in its SDs.
struct CalibrationFigurePoint {
  double measured = 100;  ///< 100 (%) or 0 (SDs)
  double error = 0;       ///< half the error bar: 1 SD on that scale
  double start = 0, fitted = 0;
};

struct CalibrationFigureAxis {
  bool in_sds = false;  ///< true when some measurement is 0: y = (x - value) / sd
  std::vector<CalibrationFigurePoint> points;  ///< one per target, in order
};

/// The targets as panel (a) draws them (see the top of this file). Throws std::runtime_error
/// ("target '<label>': ...") for a target that cannot be drawn.
CalibrationFigureAxis calibration_figure_axis(const std::vector<CalibrationFigureTarget>& targets);

/// The y range [lo, hi] of panel (a): every finite marker and error-bar end, and the reference
/// line, with a margin of at least 8 % of their span on each side, rounded outwards to the tic
/// step (1, 2 or 5 times a power of 10, about 6 steps). In percent it spans at least 95..105 so
/// that a close fit is not magnified.
std::pair<double, double> calibration_y_range(const CalibrationFigureAxis& axis);

/// Renders calibration.{png,svg} (and calibration.gp and its data files) into out/figures
/// (replacing an older one). Throws std::runtime_error: "gnuplot not found: ...", or "figure
/// calibration: ..." (no targets, no parameters, a correlation that is not n x n, a target that
/// cannot be drawn, gnuplot failing); on failure no figures/ directory is created and an existing
/// one is left as it was.
void render_calibration_figure(const std::filesystem::path& out, const CalibrationFigureInputs& in);

}  // namespace afsim
