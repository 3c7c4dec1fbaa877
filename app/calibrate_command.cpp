// afsim calibrate: fits parameters of the model to a patient's measurements (docs/calibration.md).
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "afsim/calibration/calibration_file.hpp"
#include "afsim/calibration/calibration_outputs.hpp"
#include "afsim/calibration/calibration_warnings.hpp"
#include "afsim/calibration/fit.hpp"
#include "afsim/calibration/multistart.hpp"
#include "afsim/calibration/uncertainty.hpp"
#include "afsim/figures/calibration_figure.hpp"
#include "afsim/output/atomic_file.hpp"
#include "afsim/output/output_directory.hpp"
#include "command_guard.hpp"
#include "commands.hpp"
#include "option_checks.hpp"

namespace afsim::app {

namespace {

void print_fit(const CalibrationFile& f, const MultistartResult& m,
               const std::filesystem::path& dir) {
  const FitResult& r = m.best_fit();
  std::cout << "afsim calibrate: " << f.parameters.size() << " parameters, " << f.targets.size()
            << " targets";
  if (m.starts.size() > 1)
    std::cout << ", best of " << m.starts.size() << " starts (start " << m.best + 1 << ")";
  std::cout << ", " << r.iterations << " iterations, " << r.history.size() << " evaluations ("
            << r.failed_evaluations << " failed), cost " << std::setprecision(4) << r.at_start.cost
            << " -> " << r.at_estimate.cost << " (" << r.termination << "), "
            << std::setprecision(3) << m.wall_seconds << " s -> " << dir.string() << "\n"
            << std::setprecision(4);
  for (std::size_t j = 0; j < f.parameters.size(); ++j)
    std::cout << "  " << std::left << std::setw(40) << f.parameters[j].key << std::right
              << std::setw(12) << r.start[j] << " -> " << std::setw(12) << r.estimate[j] << " +- "
              << std::setw(10) << m.uncertainty.sd[j]
              << (m.uncertainty.at_bound[j] ? "  at a bound" : "") << '\n';
}

/// "[afsim calibrate] start 2/5  evaluation 14  cost 0.2100  elapsed 12 s" on stderr, redrawn
/// at most every 250 ms.
class CalibrationProgress {
 public:
  CalibrationProgress(std::size_t starts, bool enabled) : starts_(starts), enabled_(enabled) {}
  void update(std::size_t start, std::size_t count, const FitEvaluation& e) {
    if (!enabled_) return;
    const auto now = std::chrono::steady_clock::now();
    if (e.evaluation.ok && (!best_ || e.evaluation.cost < *best_)) best_ = e.evaluation.cost;
    if (drawn_ && now - last_ < std::chrono::milliseconds(250)) return;
    last_ = now, drawn_ = true;
    std::ostringstream os;
    os << "\r[afsim calibrate] ";
    if (starts_ > 1) os << "start " << start + 1 << '/' << starts_ << "  ";
    os << "evaluation " << count << "  "
       << (e.evaluation.ok ? "cost " + std::to_string(e.evaluation.cost) : std::string("failed"));
    if (best_) os << "  best " << std::to_string(*best_);
    os << "  elapsed " << std::chrono::duration_cast<std::chrono::seconds>(now - t0_).count()
       << " s    ";
    std::cerr << os.str() << std::flush;
  }
  void finish() {
    if (drawn_) std::cerr << '\n';
  }

 private:
  std::size_t starts_;
  bool enabled_;
  bool drawn_ = false;
  std::optional<double> best_;
  std::chrono::steady_clock::time_point t0_ = std::chrono::steady_clock::now(), last_{};
};

struct CalibrateCommand {
  std::string file;
  std::string out = "calibration";
  bool quiet = false;
  bool force = false;
  int threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  int starts = 1;
  int posterior_samples = 0;
  bool no_figures = false;

  int execute() {
    // Inputs are checked before the output directory exists (no directory for a bad input).
    const CalibrationFile f = load_calibration_file(file);
    if (!no_figures) require_gnuplot_before_simulating("add --no-figures");
    if (const auto w = calibration_tolerance_warning(f))
      std::cerr << "afsim: warning: " << *w << '\n';
    const std::filesystem::path dir(out);
    const auto created = prepare_output_directory(dir);
    // One writer at a time (the kernel releases the lock however this process ends), then
    // whose outputs the directory holds (claimed before anything in it changes).
    const OutputDirectoryLock lock(dir);
    claim_output_directory(dir, OutputCommand::calibrate, force);
    try {
      MultistartOptions options;
      options.cancel = &cancel_flag();
      options.threads = threads;
      options.starts = static_cast<std::size_t>(starts);
      CalibrationProgress progress(options.starts, !quiet && ::isatty(2));
      options.on_evaluation = [&](std::size_t s, std::size_t count, const FitEvaluation& e) {
        progress.update(s, count, e);
      };
      MultistartResult r;
      try {
        r = fit_from_starts(f, options);
      } catch (...) {
        progress.finish();
        throw;
      }
      progress.finish();
      CalibrationRunInfo info;
      info.threads = threads;
      info.posterior_samples = static_cast<std::size_t>(posterior_samples);
      remove_stale_outputs(dir, OutputCommand::calibrate, force, calibration_output_names());
      write_calibration_outputs(dir, f, r, info);
      if (!no_figures) render_calibration_figure(dir, calibration_figure_inputs(f, r));
      for (const std::string& w : calibration_warnings(f, r))
        std::cerr << "afsim: warning: " << w << '\n';
      if (!quiet) print_fit(f, r, dir);
    } catch (...) {
      remove_empty_directories(created);
      throw;
    }
    return kOk;
  }
};

}  // namespace

Command add_calibrate_command(CLI::App& app) {
  auto st = std::make_shared<CalibrateCommand>();
  CLI::App* cmd = app.add_subcommand(
      "calibrate",
      "Fit parameters of the model to measured targets (a calibration file, docs/calibration.md) "
      "by bound-constrained Levenberg-Marquardt, with Gauss-Newton SDs: fit.csv, fit.md, "
      "parameters.csv, correlation.csv, starts.csv, history.csv, summary.json, calibrated.toml");
  cmd->add_option("FILE", st->file, "The calibration file (TOML)")->required();
  cmd->add_option("--out", st->out, "Output directory (created if missing)")->capture_default_str();
  cmd->add_option("--threads", st->threads,
                  "Jacobian columns simulated in parallel (default: all cores); the results do "
                  "not depend on it")
      ->check(whole_number_in(1, kMaxThreads));
  cmd->add_option("--starts", st->starts,
                  "Fits from the file's start and K - 1 Latin-hypercube points inside the "
                  "bounds; the best is kept, every start reported (starts.csv)")
      ->check(whole_number_in(1, 1000))
      ->capture_default_str();
  cmd->add_option("--posterior-samples", st->posterior_samples,
                  "Also write samples.csv: N parameter sets drawn from the fit's Laplace "
                  "approximation, a design for afsim sweep --design")
      ->check(whole_number_in(1, 1000000));
  cmd->add_flag("--no-figures", st->no_figures,
                "Do not render figures/calibration.png (targets and fit, correlations; gnuplot)");
  cmd->add_flag("--quiet", st->quiet, "Print only errors and warnings (no progress, no summary)");
  cmd->add_flag("--force", st->force,
                "Replace the outputs of another afsim command (run, study, ...) in --out");
  return {cmd, [st] { return guarded([&] { return st->execute(); }); }};
}

}  // namespace afsim::app
