#pragma once
// Figures of an `afsim compare` directory (AF beside sinus rhythm with the same heart; README.md
// "AF beside sinus rhythm"), rendered with gnuplot (Debian package gnuplot-nox) all-or-nothing
// like the study's (figure_set.hpp): each figure is written as <name>.png and <name>.svg next
// to its data file <name>.dat and its script <name>.gp, in compare_dir/figures/.
//
//   compare_indexes_vs_hr   six panels (3 rows x 2 columns), each an index against heart rate
//                           for both rhythms, mean with SD error bars, AF vermillion (filled
//                           circles) and NSR blue (filled squares), drawn 0.8 bpm left and right
//                           of the heart rate so that the error bars stay apart:
//                             (a) SV stroke volume            (b) EF ejection fraction
//                             (c) CO cardiac output           (d) P_sas mean systemic arterial
//                                                                 pressure (beat mean)
//                             (e) SW stroke work              (f) PVA_min pressure volume area
//                                                                 per minute (the catalogue has
//                                                                 no per-beat PVA)
//                           keys of analysis/index_catalog.cpp, values and units from the
//                           ComparisonTable (compare.csv). compare_indexes_vs_hr.dat: hr[bpm],
//                           then <key>_af_mean <key>_af_sd <key>_nsr_mean <key>_nsr_sd per panel.
//   compare_sv, compare_ef, compare_co, compare_p_sas, compare_sw, compare_pva_min
//                           each panel alone with its key; <name>.dat: hr[bpm] af_mean af_sd
//                           nsr_mean nsr_sd diff_pct (the table's five numbers per heart rate).
//   compare_lv_pressure_series   P_lv(t) of AF (top) and NSR (bottom) at trace_hr_bpm over the
//                           first 5 s of their traces (time from the start of each trace), on
//                           the same pressure axis. Reads compare_dir/af/hr_<hr>/trace.csv and
//                           compare_dir/nsr/hr_<hr>/trace.csv (columns t_s, P_lv_mmHg; directory
//                           names of heart_rate_dir_name). compare_lv_pressure_series.dat: two
//                           blocks (gnuplot `index` 0 = AF, 1 = NSR) of t[s] P_lv[mmHg].
//                           Not drawn when trace_hr_bpm <= 0 (a comparison without traces).
#include <filesystem>
#include <vector>

#include "afsim/output/comparison_table.hpp"

namespace afsim {

struct ComparisonFigureInputs {
  std::vector<double> hr_bpm;              ///< heart rates drawn (columns of the table)
  const ComparisonTable* table = nullptr;  ///< the comparison's table (compare.csv)
  double trace_hr_bpm = 0;                 ///< heart rate of the P_lv series; <= 0: none
};

/// Renders every figure above into compare_dir/figures (with one heart rate only the P_lv
/// series: no index-versus-rate panels; nothing, and no figures/, without a trace either). Throws
/// std::runtime_error: "gnuplot not found: ...", "figures: ..." for missing inputs (no heart rates,
/// no table), or "figure <name>: <reason>" (a heart rate or an index missing from the table, a
/// trace.csv not found or malformed, a gnuplot failure); on failure no figures/ directory is
/// created and an existing one is left as it was.
void render_comparison_figures(const std::filesystem::path& compare_dir,
                               const ComparisonFigureInputs& in);

}  // namespace afsim
