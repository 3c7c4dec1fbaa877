// afsim calibrate: fits parameters of the model to a patient's measurements (docs/calibration.md).
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "afsim/calibration/calibration_file.hpp"
#include "afsim/calibration/calibration_outputs.hpp"
#include "afsim/calibration/fit.hpp"
#include "afsim/calibration/uncertainty.hpp"
#include "afsim/output/atomic_file.hpp"
#include "afsim/output/output_directory.hpp"
#include "command_guard.hpp"
#include "commands.hpp"
#include "option_checks.hpp"

namespace afsim::app {

namespace {

void print_fit(const CalibrationFile& f, const FitResult& r, const std::filesystem::path& dir) {
  std::cout << "afsim calibrate: " << f.parameters.size() << " parameters, " << f.targets.size()
            << " targets, " << r.iterations << " iterations, " << r.history.size()
            << " evaluations (" << r.failed_evaluations << " failed), cost " << std::setprecision(4)
            << r.at_start.cost << " -> " << r.at_estimate.cost << " (" << r.termination << ") -> "
            << dir.string() << "\n";
  std::vector<double> sd(f.parameters.size(), std::nan(""));
  if (!r.jacobian.empty()) sd = gauss_newton_uncertainty(f, r).sd;
  for (std::size_t j = 0; j < f.parameters.size(); ++j)
    std::cout << "  " << std::left << std::setw(40) << f.parameters[j].key << std::right
              << std::setw(12) << r.start[j] << " -> " << std::setw(12) << r.estimate[j] << " +- "
              << std::setw(10) << sd[j]
              << (near_bound(f.parameters[j], r.estimate[j]) ? "  at a bound" : "") << '\n';
}

struct CalibrateCommand {
  std::string file;
  std::string out = "calibration";
  bool quiet = false;
  bool force = false;
  int threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));

  int execute() {
    // Inputs are checked before the output directory exists (no directory for a bad input).
    const CalibrationFile f = load_calibration_file(file);
    const std::filesystem::path dir(out);
    const auto created = prepare_output_directory(dir);
    // One writer at a time (the kernel releases the lock however this process ends), then
    // whose outputs the directory holds (claimed before anything in it changes).
    const OutputDirectoryLock lock(dir);
    claim_output_directory(dir, OutputCommand::calibrate, force);
    try {
      FitOptions options;
      options.cancel = &cancel_flag();
      options.threads = threads;
      const bool progress = !quiet && ::isatty(2);
      if (progress)
        options.on_evaluation = [](std::size_t count, const FitEvaluation& e) {
          std::cerr << "\r[afsim calibrate] evaluation " << count << ": "
                    << (e.evaluation.ok ? "cost " + std::to_string(e.evaluation.cost)
                                        : std::string("failed"))
                    << "        " << std::flush;
        };
      const FitResult r = fit_calibration(f, options);
      if (progress) std::cerr << '\n';
      remove_stale_outputs(dir, OutputCommand::calibrate, force, calibration_output_names());
      write_calibration_outputs(dir, f, r);
      if (!r.converged)
        std::cerr << "afsim: warning: the fit did not converge (" << r.termination
                  << "): the estimate is the best point found\n";
      if (!r.jacobian.empty()) {
        const ParameterUncertainty u = gauss_newton_uncertainty(f, r);
        if (!u.identifiable)
          std::cerr << "afsim: warning: the targets do not identify the parameters (condition "
                    << std::setprecision(3) << u.condition << " > " << kIdentifiableCondition
                    << "): " << weakest_direction_words(f, u) << '\n';
      }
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
      "by bound-constrained Levenberg-Marquardt, with Gauss-Newton SDs: fit.csv, parameters.csv, "
      "correlation.csv, history.csv, calibrated.toml");
  cmd->add_option("FILE", st->file, "The calibration file (TOML)")->required();
  cmd->add_option("--out", st->out, "Output directory (created if missing)")->capture_default_str();
  cmd->add_option("--threads", st->threads,
                  "Jacobian columns simulated in parallel (default: all cores); the results do "
                  "not depend on it")
      ->check(whole_number_in(1, kMaxThreads));
  cmd->add_flag("--quiet", st->quiet, "Print only errors and warnings (no progress, no summary)");
  cmd->add_flag("--force", st->force,
                "Replace the outputs of another afsim command (run, study, ...) in --out");
  return {cmd, [st] { return guarded([&] { return st->execute(); }); }};
}

}  // namespace afsim::app
