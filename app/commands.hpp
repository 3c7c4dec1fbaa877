#pragma once
// Sub-commands of the afsim command-line program. Each returns a process exit code.
#include <CLI/CLI.hpp>
#include <atomic>

namespace afsim::app {

/// Exit codes (README.md, "Exit codes").
enum ExitCode : int { kOk = 0, kSimulationFailure = 1, kInputError = 2, kInterrupted = 130 };

/// Set by SIGINT/SIGTERM; long commands poll it between beats.
std::atomic<bool>& cancel_flag();

void add_run_command(CLI::App& app);
void add_study_command(CLI::App& app);
void add_params_command(CLI::App& app);
void add_presets_command(CLI::App& app);

}  // namespace afsim::app
