// afsim study: the rate-control study of Anselmino et al. 2015 (README.md, "afsim study").
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <thread>

#include "afsim/figures/study_figures.hpp"
#include "afsim/output/atomic_file.hpp"
#include "afsim/output/output_directory.hpp"
#include "afsim/study/fidelity.hpp"
#include "afsim/study/rate_study.hpp"
#include "afsim/study/study_outputs.hpp"
#include "command_guard.hpp"
#include "commands.hpp"
#include "model_options.hpp"
#include "option_checks.hpp"
#include "progress_display.hpp"

namespace afsim::app {

namespace {

int all_cores() { return static_cast<int>(std::max(1u, std::thread::hardware_concurrency())); }

/// Removes the per-run directories of `hrs` under `dir` that a failed command left empty.
void remove_empty_run_directories(const std::filesystem::path& dir,
                                  const std::vector<double>& hrs) {
  std::error_code ec;
  for (double hr : hrs) {
    const auto sub = dir / heart_rate_dir_name(hr);
    if (std::filesystem::is_directory(sub, ec) && std::filesystem::is_empty(sub, ec))
      std::filesystem::remove(sub, ec);
  }
}

struct StudyCommand {
  ModelOptions model;
  std::vector<double> hrs{50, 70, 90, 110, 130};
  int threads = all_cores();
  std::string out = "results";
  std::int64_t trace_beats = 10;
  bool quiet = false;
  bool no_figures = false;
  bool force = false;
  std::optional<std::string> rr_file;  ///< not offered; named with the way out if given

  int execute() {
    if (rr_file)
      throw ConfigError(
          "--rr-file: the rate study sets the heart rate of each run, but a recorded RR series "
          "has its own: play it back with afsim run --rr-file, or beside sinus rhythm with afsim "
          "compare --rr-file");
    // The study is AF unless the user asks otherwise.
    if (!model.shortcuts.rhythm && !model.config && !model.shortcuts.rr_file)
      model.shortcuts.rhythm = "af";
    const Parameters base = model.resolve();
    warn_if_tolerance_unvalidated(base);
    if (!no_figures && trace_beats == 0)
      throw ConfigError("--trace-beats 0 leaves figures 2b and 3b without data: add --no-figures");
    if (!no_figures) require_gnuplot_before_simulating("add --no-figures");
    const std::filesystem::path dir(out);
    const auto created = prepare_output_directory(dir);
    // One writer at a time (the kernel releases the lock however this process ends), then
    // whose outputs the directory holds (claimed before anything in it changes).
    const OutputDirectoryLock lock(dir);
    claim_output_directory(dir, OutputCommand::study, force);
    try {
      StudyRequest req;
      req.base = base;
      req.hr_bpm = hrs;
      req.threads = threads;
      req.out = dir;
      req.trace_beats = trace_beats;
      req.cancel = &cancel_flag();
      ProgressDisplay display("study", heart_rate_labels(hrs), base.simulation.beats,
                              !quiet && ::isatty(2));
      const StudyResult r = run_rate_study(
          req, [&](std::size_t i, std::int64_t done, std::int64_t) { display.update(i, done); });
      display.finish();
      std::set<std::string> written = {"table1.csv", "table1.md", "fidelity.csv", "fidelity.md",
                                       "summary.json"};
      for (double hr : hrs) written.insert(heart_rate_dir_name(hr));
      remove_stale_outputs(dir, OutputCommand::study, force, written);
      // Figures first (they read the per-heart-rate files): if they fail, no table is written.
      if (!no_figures) render_study_figures(dir, {hrs, base, &r.table, &reference_table1()});
      const FidelityReport f = compare_with_reference(r.table, reference_table1());
      write_study_outputs(dir, base, r, threads, f);
      if (!quiet)
        std::cout << "afsim study: " << hrs.size()
                  << (hrs.size() == 1 ? " heart rate" : " heart rates") << " x "
                  << base.simulation.beats << " beats in " << std::fixed << std::setprecision(1)
                  << r.wall_seconds << " s (" << threads << " threads) -> " << dir.string() << "\n"
                  << "fidelity vs Anselmino et al. 2015: " << f.summary_line() << '\n';
    } catch (...) {
      remove_empty_run_directories(dir, hrs);
      remove_empty_directories(created);
      throw;
    }
    return kOk;
  }
};

}  // namespace

Command add_study_command(CLI::App& app) {
  auto st = std::make_shared<StudyCommand>();
  CLI::App* cmd = app.add_subcommand(
      "study",
      "Reproduce the rate-control study of Anselmino et al. 2015: AF at several heart rates, "
      "Table 1, fidelity against the paper, figures");
  // No --rr-file: the study sets the rate of each run, a recorded series has its own
  // (afsim compare --rr-file plays one beside sinus rhythm).
  st->model.add_to(cmd, false, true, false);
  cmd->add_option("--rr-file", st->rr_file)->group("");  // hidden: see execute()
  cmd->add_option("--hr", st->hrs, "Mean heart rates [bpm], comma-separated")
      ->delimiter(',')
      ->check(number_in_range_of("rhythm.hr_bpm"))
      ->capture_default_str();
  cmd->add_option("--threads", st->threads, "Heart rates run in parallel (default: all cores)")
      ->check(whole_number_in(1, kMaxThreads));
  cmd->add_option("--out", st->out, "Output directory (created if missing)")->capture_default_str();
  cmd->add_option("--trace-beats", st->trace_beats, "trace.csv beats per heart rate")
      ->check(whole_number_in(0, kMaxTraceBeats))
      ->capture_default_str();
  cmd->add_flag("--quiet", st->quiet, "Print only errors and warnings (no progress, no summary)");
  cmd->add_flag("--no-figures", st->no_figures, "Do not render the figures (gnuplot)");
  cmd->add_flag("--force", st->force,
                "Replace the outputs of another afsim command (run, compare, sweep) in --out");
  return {cmd, [st] { return guarded([&] { return st->execute(); }); }};
}

}  // namespace afsim::app
