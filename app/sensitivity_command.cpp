// afsim sensitivity: Sobol indices of every index over parameter ranges, by a Saltelli design
// run as a sweep (docs/sweeps.md, "Sensitivity").
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "afsim/figures/sobol_figure.hpp"
#include "afsim/output/atomic_file.hpp"
#include "afsim/sweep/case_parameters.hpp"
#include "afsim/sweep/mpi_pool.hpp"
#include "afsim/sweep/sensitivity.hpp"
#include "afsim/sweep/sweep_runner.hpp"
#include "command_guard.hpp"
#include "commands.hpp"
#include "model_options.hpp"
#include "option_checks.hpp"
#include "sweep_command_options.hpp"

namespace afsim::app {

namespace {

/// figures/sobol.{png,svg,gp} and sobol_<output>.dat for the chosen outputs; returns a warning
/// (empty if none) when gnuplot is missing or fails (the tables are written all the same).
std::string write_sobol_figure(const std::filesystem::path& out, const SensitivitySpec& spec,
                               const std::vector<SensitivityRow>& rows,
                               const std::vector<std::string>& figure_outputs,
                               const SensitivityDrops& drops) {
  if (figure_outputs.empty()) return {};
  SobolFigureInputs fig;
  for (const auto& r : spec.ranges) fig.keys.push_back(r.key);
  fig.labels = sobol_parameter_labels(fig.keys);
  fig.confidence = spec.confidence;
  std::ostringstream design;
  design << "N = " << spec.n << " base samples (" << spec.n * (spec.ranges.size() + 2)
         << " runs), seed " << spec.seed;
  if (drops.failed_runs > 0)
    design << "; " << drops.failed_runs << " runs failed, " << drops.base_samples_used()
           << " base samples used";
  fig.design = design.str();
  for (const auto& name : figure_outputs) {
    const auto row = std::find_if(rows.begin(), rows.end(),
                                  [&](const SensitivityRow& r) { return r.output == name; });
    if (row == rows.end()) throw ConfigError("--figure: no index '" + name + "'");
    SobolFigurePanel panel;
    panel.output = row->output;
    panel.unit = row->unit;
    for (std::size_t i = 0; i < spec.ranges.size(); ++i) {
      const auto& f = row->indices.first[i];
      const auto& t = row->indices.total[i];
      panel.bars.push_back({f.value, f.lo, f.hi, t.value, t.lo, t.hi});
    }
    fig.panels.push_back(std::move(panel));
  }
  try {
    render_sobol_figure(out, fig);
  } catch (const std::runtime_error& e) {
    return std::string(e.what()) +
           " (figures/sobol.png not drawn; sobol.csv and sobol.md are written)";
  }
  return {};
}

struct SensitivityCommand {
  ModelOptions model;
  std::vector<std::string> ranges;
  std::size_t n = 64;
  std::uint64_t seed = 1;
  std::size_t resamples = 1000;
  std::vector<std::string> figure{"SV", "EF", "CO", "P_sas", "P_lved", "SW_PVA"};
  bool no_figures = false;
  std::string out;
  std::optional<std::string> resume;
  int threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  bool threads_given = false;
  bool quiet = false;

  SensitivitySpec spec_from_options() const {
    SensitivitySpec spec;
    for (const auto& r : ranges) {
      const DesignRange dr = parse_design_range(r, false, "--range");
      if (!(dr.lo < dr.hi))
        throw ConfigError("--range '" + r + "': LO must be below HI for a sensitivity");
      spec.ranges.push_back({dr.key, dr.lo, dr.hi});
    }
    if (spec.ranges.size() < 2) throw ConfigError("give at least two --range KEY=LO:HI");
    spec.n = n;
    spec.seed = seed;
    spec.resamples = resamples;
    return spec;
  }

  SweepPlan plan(SensitivitySpec& spec) const {
    if (resume) {
      SweepPlan p = read_sweep_plan(*resume);
      try {
        spec = sensitivity_spec_from_origin(p.origin);
      } catch (const nlohmann::json::exception&) {
        throw ConfigError("--resume " + *resume + ": not the output of afsim sensitivity");
      }
      return p;
    }
    spec = spec_from_options();
    SweepPlan p;
    p.base = model.request();
    if (p.base.file) p.base.file = std::filesystem::absolute(*p.base.file);
    load_parameters(p.base);
    p.out = out;
    p.design = sensitivity_design(spec);
    p.origin = sensitivity_origin(spec);
    return p;
  }

  int finish(const SweepResult& r, const SweepPlan& p, const SensitivitySpec& spec) const {
    const SensitivityDrops drops = sensitivity_drops(spec, r.records);
    if (drops.no_estimate()) {
      // No Sobol table of NaN: the cases (cases.csv, cases/) stay for a look and --resume.
      std::cerr << "afsim: no Sobol indices: " << drops.summary()
                << " (at least 2 are needed); the cases are in " << p.out.string()
                << "/cases.csv\n";
      return kSimulationFailure;
    }
    const auto rows = sensitivity_table(spec, r.records);
    if (!no_figures) check_sensitivity_figure_outputs(figure);
    write_sensitivity_outputs(p.out, spec, rows, drops);
    const std::string warning = write_sobol_figure(
        p.out, spec, rows, no_figures ? std::vector<std::string>{} : figure, drops);
    if (!warning.empty()) std::cerr << "afsim: warning: " << warning << '\n';
    if (!quiet) {
      std::cout << "afsim sensitivity: " << spec.ranges.size() << " parameters, N = " << spec.n
                << ", " << r.records.size() << " runs (" << r.failed << " failed";
      if (drops.base_samples_dropped > 0)
        std::cout << ", " << drops.base_samples_dropped << " of " << drops.base_samples
                  << " base samples left out";
      std::cout << ") in " << std::fixed << std::setprecision(1) << r.wall_seconds << " s -> "
                << p.out.string() << "/sobol.csv\n";
      std::vector<std::string> keys;
      for (const auto& range : spec.ranges) keys.push_back(range.key);
      const auto labels = sobol_parameter_labels(keys);  // the figure's: systemic.artery.C
      for (const auto& row : rows) {
        if (std::find(figure.begin(), figure.end(), row.output) == figure.end()) continue;
        std::cout << "  " << row.output << ":";
        for (std::size_t i = 0; i < spec.ranges.size(); ++i)
          std::cout << "  " << labels[i] << " S1 " << std::setprecision(2)
                    << row.indices.first[i].value << " ST " << row.indices.total[i].value;
        std::cout << '\n';
      }
      std::cout.unsetf(std::ios::fixed);
    }
    if (r.failed > 0)
      std::cerr << "afsim: warning: " << drops.summary() << " (n_used in sobol.csv)\n";
    return kOk;
  }

  int execute() {
    if (resume && (!out.empty() || !ranges.empty() || model.preset || model.config ||
                   !model.set.empty() || model.shortcuts.rhythm || model.shortcuts.hr_bpm ||
                   model.shortcuts.beats || model.shortcuts.transient || model.shortcuts.seed))
      throw ConfigError("--resume DIR takes the ranges and the options from DIR/manifest.json");
    if (!resume && out.empty()) throw ConfigError("--out is required (or --resume DIR)");
    if (!no_figures) check_sensitivity_figure_outputs(figure);  // before anything runs
    SweepSettings settings;
    settings.resume = resume.has_value();
    settings.cancel = &cancel_flag();
    SensitivitySpec spec;
    if (mpi::compiled_in() && mpi::launched_under_mpirun()) {
      mpi::Session session;
      settings.threads = threads_given ? threads : 1;
      SweepPlan p;
      const auto r = mpi::run_sweep_on_ranks(
          session,
          [&] {
            p = plan(spec);
            return p;
          },
          settings);
      if (!r) return kOk;
      return finish(*r, p, spec);
    }
    settings.threads = threads;
    const SweepPlan p = plan(spec);
    return finish(run_sweep(p, settings), p, spec);
  }
};

}  // namespace

Command add_sensitivity_command(CLI::App& app) {
  auto st = std::make_shared<SensitivityCommand>();
  CLI::App* cmd = app.add_subcommand(
      "sensitivity",
      "Global sensitivity: first-order and total Sobol indices (Saltelli sampling, bootstrap "
      "intervals) of every index over parameter ranges (docs/sweeps.md)");
  st->model.add_to(cmd, true, true);
  cmd->add_option("--range", st->ranges, "Uniform range KEY=LO:HI of a parameter (repeatable)");
  cmd->add_option("--n", st->n, "Base samples N (N (d + 2) runs)")
      ->check(CLI::Range(std::size_t{2}, std::size_t{1000000}))
      ->capture_default_str();
  cmd->add_option("--sobol-seed", st->seed, "Seed of the sampling and of the bootstrap")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--bootstrap", st->resamples, "Bootstrap resamples for the intervals")
      ->check(CLI::Range(std::size_t{10}, std::size_t{100000}))
      ->capture_default_str();
  cmd->add_option("--figure", st->figure, "Indexes drawn in figures/sobol.png")
      ->delimiter(',')
      ->capture_default_str();
  cmd->add_flag("--no-figures", st->no_figures, "Do not render figures/sobol.png (gnuplot)");
  auto* threads =
      add_sweep_run_options(cmd, *st, "Finish the sensitivity run in DIR", "Runs in parallel");
  cmd->add_flag("--quiet", st->quiet, "No summary");
  return sweep_run_command(cmd, st, threads, "sensitivity");
}

}  // namespace afsim::app
