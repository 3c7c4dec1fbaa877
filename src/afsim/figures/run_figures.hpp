#pragma once
// Figures of one `afsim run` output directory, rendered with gnuplot (Debian package
// gnuplot-nox) all-or-nothing like the study's (figure_set.hpp): each figure is written as
// <name>.png and <name>.svg next to its data file(s) <name>*.dat and its script <name>.gp.
//
// Reads run_dir/beats.csv (columns beat, onset_s, RR_s) and run_dir/trace.csv (t_s, V_lv_ml,
// P_lv_mmHg), the formats of output/run_output.hpp; writes run_dir/figures/:
//   pv_loops      left ventricular pressure-volume loops (P_lv against V_lv) of every complete
//                 beat of the trace (at most the first kMaxPvLoopBeats), one colour per beat;
//                 beat n spans [onset_s, onset_s + RR_s] of its beats.csv row, both ends
//                 included (the end is the next beat's onset sample), so consecutive loops
//                 join; in AF a loop does not close, each beat ending at another volume. A beat
//                 is complete when the trace reaches its end to within 1.5 sampling intervals.
//                 trace.csv covers the first K collected beats (`afsim run --trace-beats K`).
//                 Up to 8 beats: one Okabe-Ito colour each and a key giving the beat and its
//                 RR; more: a colour scale over beat number.
//                 pv_loops.dat: one block per beat (gnuplot `index i`): V_lv[ml] P_lv[mmHg]
//                 beat[-] t[s].
//   rr_series     RR interval against beat number (every row of beats.csv) with the sample mean.
//                 rr_series.dat: beat[-] RR[s].
//   rr_histogram  histogram of the RR intervals (10 ms bins, as a probability density) with the
//                 analytic density of the rhythm law at p.rhythm.hr_bpm overlaid where there is
//                 one (AF: the EMG of rhythm.af_law; NSR: the Gaussian; none for fixed or
//                 recorded rhythms; rr_histogram.hpp). rr_histogram.dat: rr_left[s]
//                 rr_right[s] count[-] density[1/s]; rr_histogram_pdf.dat: rr[s] pdf[1/s].
//
// trace.csv is required: without it render_run_figures throws std::runtime_error("figures:
// <run_dir>/trace.csv not found: the PV loops need --trace-beats > 0") before writing anything
// (a run directory gets either all three figures or none).
#include <cstddef>
#include <filesystem>

#include "afsim/model/parameters.hpp"

namespace afsim {

inline constexpr std::size_t kMaxPvLoopBeats = 50;  ///< PV loops drawn at most

/// Renders the three figures for the run of `p` (its rhythm gives the titles and the analytic
/// RR density). Throws std::runtime_error: missing trace (above), "gnuplot not found: ...",
/// "figure <name>: <reason>" for bad inputs (naming the file and line) or a gnuplot failure;
/// on failure no figures/ directory is created and an existing one is left as it was.
void render_run_figures(const std::filesystem::path& run_dir, const Parameters& p);

}  // namespace afsim
