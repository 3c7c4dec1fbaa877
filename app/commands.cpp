#include "commands.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <optional>

#include "afsim/io/atomic_file.hpp"
#include "afsim/io/config_loader.hpp"
#include "afsim/io/run_output.hpp"
#include "afsim/simulation/run.hpp"

int afsim_command_exit_code = 0;

namespace afsim::app {

std::atomic<bool>& cancel_flag() {
  static std::atomic<bool> flag{false};
  return flag;
}

namespace {

/// Options shared by every command that builds a parameter set.
struct ModelOptions {
  std::optional<std::string> preset;
  std::optional<std::string> config;
  std::vector<std::string> set;
  std::optional<std::string> rhythm;
  std::optional<double> hr_bpm;
  std::optional<std::int64_t> beats;
  std::optional<std::int64_t> transient;
  std::optional<std::uint64_t> seed;

  void add_to(CLI::App* cmd) {
    auto* p = cmd->add_option("--preset", preset, "Start from a shipped preset")
                  ->check(CLI::IsMember(preset_names()));
    cmd->add_option("--config", config,
                    "TOML config file (complete, or starting with base = \"<preset>\")")
        ->check(CLI::ExistingFile)
        ->excludes(p);
    cmd->add_option("--set", set,
                    "Override one key, e.g. --set heart.lv.E_active_mmHg_per_ml=2.5 (repeatable)");
    cmd->add_option("--rhythm", rhythm, "af (EMG RR), nsr (Gaussian RR) or fixed (RR = 60/HR)")
        ->check(CLI::IsMember({"af", "nsr", "fixed"}));
    cmd->add_option("--hr", hr_bpm, "Mean heart rate [bpm] (AF with cv 0.24: 49.4-160.8)")
        ->check(CLI::Range(20.0, 250.0));
    cmd->add_option("--beats", beats, "Beats collected into statistics")
        ->check(CLI::Range(std::int64_t{1}, std::int64_t{100000000}));
    cmd->add_option("--transient", transient, "Beats simulated and discarded first")
        ->check(CLI::Range(std::int64_t{0}, std::int64_t{1000000}));
    cmd->add_option("--seed", seed, "Seed of the random RR stream");
  }

  Parameters resolve() const {
    ConfigRequest req;
    req.preset = preset;
    if (config) req.file = *config;
    req.overrides = set;
    // Command-line shortcuts are --set overrides, so they go through the same validation.
    if (rhythm) req.overrides.push_back("rhythm.kind = \"" + *rhythm + "\"");
    if (hr_bpm) {
      std::ostringstream os;
      os.precision(17);
      os << "rhythm.hr_bpm = " << *hr_bpm;
      if (os.str().find_first_of(".eE", 15) == std::string::npos) os << ".0";
      req.overrides.push_back(os.str());
    }
    if (beats) req.overrides.push_back("simulation.beats = " + std::to_string(*beats));
    if (transient)
      req.overrides.push_back("simulation.transient_beats = " + std::to_string(*transient));
    if (seed) req.overrides.push_back("simulation.seed = " + std::to_string(*seed));
    return load_parameters(req);
  }
};

void fail_line(const std::string& msg) { std::cerr << "afsim: error: " << msg << '\n'; }

/// Runs `body`, mapping every failure class to its one-line message and exit code.
template <class F>
int guarded(F&& body) {
  try {
    return body();
  } catch (const ConfigError& e) {
    fail_line(e.what());
    return kInputError;
  } catch (const OutputError& e) {
    fail_line(e.what());
    return kInputError;
  } catch (const Interrupted&) {
    std::cerr << "afsim: interrupted; no output written\n";
    return kInterrupted;
  } catch (const SolverError& e) {
    fail_line(std::string("simulation failed: ") + e.what());
    return kSimulationFailure;
  } catch (const std::invalid_argument& e) {
    fail_line(e.what());
    return kInputError;
  } catch (const std::exception& e) {
    fail_line(e.what());
    return kSimulationFailure;
  }
}

void print_summary(const RunSummary& s, const Parameters& p) {
  std::cout << "afsim run: " << p.preset << ", " << to_string(p.rhythm.kind) << " at "
            << p.rhythm.hr_bpm << " bpm, " << s.beats << " beats after " << s.transient_beats
            << " transient, seed " << p.simulation.seed << ", " << std::fixed
            << std::setprecision(2) << s.wall_seconds << " s\n";
  for (std::size_t i = 0; i < kIndexCount; ++i) {
    const auto& info = index_catalog()[i];
    std::cout << "  " << std::left << std::setw(11) << info.key << std::right << std::setw(12)
              << std::setprecision(4) << s.indexes[i].mean << " +- " << std::setw(10)
              << s.indexes[i].sd << "  " << info.unit << '\n';
  }
  std::cout.unsetf(std::ios::fixed);
}

struct RunCommand {
  ModelOptions model;
  std::string out;
  std::int64_t trace_beats = 0;
  double trace_dt_s = 1e-3;
  bool quiet = false;

  int execute() {
    const Parameters p = model.resolve();
    const std::filesystem::path dir(out);
    const bool created = prepare_output_directory(dir);
    try {
      BeatsCsvWriter beats(dir / "beats.csv", p);
      std::unique_ptr<TraceCsvWriter> trace;
      if (trace_beats > 0) trace = std::make_unique<TraceCsvWriter>(dir / "trace.csv", p);
      RunOptions opt;
      opt.cancel = &cancel_flag();
      opt.trace = trace.get();
      opt.trace_beats = trace_beats;
      opt.trace_dt_s = trace_dt_s;
      opt.on_beat = [&beats](const BeatRecord& r) { beats.write(r); };
      const RunSummary s = run_simulation(p, opt);
      AtomicFile summary(dir / "summary.json");
      summary.stream() << summary_to_json(s, p).dump(2) << '\n';
      beats.commit();
      if (trace) trace->commit();
      summary.commit();
      if (!quiet) print_summary(s, p);
      if (s.incomplete_beats > 0)
        std::cerr << "afsim: warning: " << s.incomplete_beats
                  << " beats had no detected end-systole or end-diastole (see beats.csv)\n";
    } catch (...) {
      std::error_code ec;
      if (created && std::filesystem::is_empty(dir, ec)) std::filesystem::remove(dir, ec);
      throw;
    }
    return kOk;
  }
};

}  // namespace

void add_run_command(CLI::App& app) {
  auto cmd_state = std::make_shared<RunCommand>();
  CLI::App* cmd = app.add_subcommand(
      "run", "Simulate one rhythm at one heart rate; write beats.csv, summary.json [, trace.csv]");
  cmd_state->model.add_to(cmd);
  cmd->add_option("--out", cmd_state->out, "Output directory (created if missing)")->required();
  cmd->add_option("--trace-beats", cmd_state->trace_beats,
                  "Write trace.csv for the first K collected beats")
      ->check(CLI::Range(std::int64_t{0}, std::int64_t{100000}));
  cmd->add_option("--trace-dt", cmd_state->trace_dt_s, "Trace sampling interval [s]")
      ->check(CLI::Range(1e-6, 0.1));
  cmd->add_flag("--quiet", cmd_state->quiet, "Do not print the summary table");
  cmd->callback([cmd_state] { afsim_command_exit_code = guarded([&] { return cmd_state->execute(); }); });
}

void add_params_command(CLI::App& app) {
  auto model = std::make_shared<ModelOptions>();
  CLI::App* cmd =
      app.add_subcommand("params", "Print the fully resolved parameter set as TOML");
  model->add_to(cmd);
  cmd->callback([model] {
    afsim_command_exit_code = guarded([&] {
      std::cout << parameters_to_toml(model->resolve());
      return static_cast<int>(kOk);
    });
  });
}

void add_presets_command(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("presets", "List the shipped presets");
  cmd->callback([] {
    for (const auto& n : preset_names()) std::cout << n << '\n';
    afsim_command_exit_code = kOk;
  });
}

}  // namespace afsim::app
