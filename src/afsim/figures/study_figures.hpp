#pragma once
// Figures 1-4 of Anselmino et al. 2015 from a finished study directory, rendered with
// gnuplot (Debian package gnuplot-nox). Each figure is written as <name>.png and
// <name>.svg next to its data file(s) <name>*.dat and its script <name>.gp, so a user can
// edit the script and re-run `gnuplot <name>.gp` to restyle it.
//
// Inputs read from the study directory: table1.csv, hr_<hr>/beats.csv (RR_s column),
// hr_<hr>/trace.csv (t_s, P_lv_mmHg, P_sas_mmHg). The figures go to <study_dir>/figures/,
// built in a temporary directory and renamed into place only when all of them rendered.
#include <filesystem>
#include <vector>

#include "afsim/model/parameters.hpp"
#include "afsim/output/table1_csv.hpp"

namespace afsim {

struct StudyFigureInputs {
  std::vector<double> hr_bpm;     ///< heart rates of the study, ascending as run
  Parameters base;                ///< rhythm parameters for the analytic EMG pdf of Fig 1
  const Table1* afsim = nullptr;  ///< the study's Table 1
  const Table1* paper = nullptr;  ///< reference Table 1 (values overlaid in Fig 4)
};

/// Renders every figure; throws std::runtime_error naming the figure (or "gnuplot not
/// found") on failure, leaving no partial figures/ directory.
void render_study_figures(const std::filesystem::path& study_dir, const StudyFigureInputs& in);

}  // namespace afsim
