#pragma once
// Sub-commands of the afsim command-line program. Each add_*_command registers its options on
// the CLI11 app and returns the command; after parsing, main runs the one that was given and
// returns its exit code (no global state between a command and main).
#include <CLI/CLI.hpp>
#include <atomic>
#include <functional>

namespace afsim::app {

/// Exit codes (README.md, "Exit codes").
enum ExitCode : int { kOk = 0, kSimulationFailure = 1, kInputError = 2, kInterrupted = 130 };

/// Set by SIGINT/SIGTERM; long commands poll it between beats.
std::atomic<bool>& cancel_flag();

struct Command {
  CLI::App* cli = nullptr;   ///< the sub-command's parser (cli->parsed() after parsing)
  std::function<int()> run;  ///< runs the command; returns its exit code, never throws
};

Command add_run_command(CLI::App& app);
Command add_study_command(CLI::App& app);
Command add_compare_command(CLI::App& app);
Command add_params_command(CLI::App& app);
Command add_presets_command(CLI::App& app);
Command add_sweep_command(CLI::App& app);
Command add_sensitivity_command(CLI::App& app);
Command add_calibrate_command(CLI::App& app);

}  // namespace afsim::app
