// afsim run: one rhythm at one heart rate (README.md, "afsim run").
#include <unistd.h>

#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <optional>
#include <set>
#include <string>

#include "afsim/analysis/index_catalog.hpp"
#include "afsim/figures/run_figures.hpp"
#include "afsim/output/atomic_file.hpp"
#include "afsim/output/output_directory.hpp"
#include "afsim/output/run_output.hpp"
#include "afsim/simulation/run.hpp"
#include "afsim/study/rate_study.hpp"
#include "command_guard.hpp"
#include "commands.hpp"
#include "model_options.hpp"
#include "option_checks.hpp"
#include "progress_display.hpp"

namespace afsim::app {

namespace {

void print_summary(const RunSummary& s, const Parameters& p) {
  std::cout << "afsim run: " << p.name << ", " << to_string(p.rhythm.kind) << " at "
            << p.rhythm.hr_bpm << " bpm, " << s.beats << " beats after " << s.transient_beats
            << " transient, seed " << p.simulation.seed << " (stream " << s.stream_id
            << (s.stream_id != 0 ? ", as afsim study at this rate" : "") << "), " << std::fixed
            << std::setprecision(2) << s.wall_seconds << " s\n";
  if (p.rhythm.recorded) {
    const RrSeriesStatistics& st = p.rhythm.recorded->statistics;
    std::cout << "  RR file " << p.rhythm.recorded->source << ": " << st.count
              << " intervals, mean " << std::setprecision(4) << st.mean_s << " s, SD " << st.sd_s
              << " s, cv " << std::setprecision(3) << st.cv << ", min " << std::setprecision(4)
              << st.min_s << " s, max " << st.max_s << " s\n";
  }
  for (std::size_t i = 0; i < kIndexCount; ++i) {
    const auto& info = index_catalog()[i];
    std::cout << "  " << std::left << std::setw(11) << info.key << std::right << std::setw(12)
              << std::setprecision(4) << s.indexes[i].mean << " +- " << std::setw(10)
              << s.indexes[i].sd << "  " << info.unit << '\n';
  }
  std::cout.unsetf(std::ios::fixed);
}

/// Beats traced for `--figures` when --trace-beats is not given.
constexpr std::int64_t kFigureTraceBeats = 5;

struct RunCommand {
  ModelOptions model;
  std::string out = "run";
  std::optional<std::int64_t> trace_beats;
  double trace_dt_s = 1e-3;
  bool quiet = false;
  bool figures = false;
  bool force = false;
  bool study_stream = false;

  int execute() {
    const Parameters p = model.resolve();
    warn_if_tolerance_unvalidated(p);
    // The PV loops need traced beats: --figures traces the first kFigureTraceBeats unless
    // --trace-beats says how many.
    if (figures && trace_beats && *trace_beats == 0)
      throw ConfigError(
          "--figures draws the PV loops of the traced beats: --trace-beats 0 "
          "leaves none (give --trace-beats K > 0 or leave it out)");
    const std::int64_t traced = trace_beats.value_or(figures ? kFigureTraceBeats : 0);
    if (figures) require_gnuplot_before_simulating("leave out --figures");
    const std::filesystem::path dir(out);
    const auto created = prepare_output_directory(dir);
    // One writer at a time (the kernel releases the lock however this process ends), then
    // whose outputs the directory holds (claimed before anything in it changes).
    const OutputDirectoryLock lock(dir);
    claim_output_directory(dir, OutputCommand::run, force);
    try {
      BeatsCsvWriter beats(dir / "beats.csv", p);
      std::unique_ptr<TraceCsvWriter> trace;
      if (traced > 0) trace = std::make_unique<TraceCsvWriter>(dir / "trace.csv", p);
      RunOptions opt;
      opt.cancel = &cancel_flag();
      opt.trace = trace.get();
      opt.trace_beats = traced;
      opt.trace_dt_s = trace_dt_s;
      opt.on_beat = [&beats](const BeatRecord& r) { beats.write(r); };
      if (study_stream) opt.stream_id = heart_rate_stream_id(p.rhythm.hr_bpm);
      ProgressDisplay display("run", heart_rate_labels({p.rhythm.hr_bpm}), p.simulation.beats,
                              !quiet && ::isatty(2));
      opt.on_progress = [&display](std::int64_t done, std::int64_t) { display.update(0, done); };
      const RunSummary s = run_simulation(p, opt);
      display.finish();
      std::set<std::string> written = {"beats.csv", "summary.json"};
      if (trace) written.insert("trace.csv");
      AtomicFile summary(dir / "summary.json");
      summary.stream() << summary_to_json(s, p).dump(2) << '\n';
      // Every file written out (a full disk fails here) before an earlier output is removed or
      // replaced (AtomicFile::prepare).
      beats.prepare();
      if (trace) trace->prepare();
      summary.prepare();
      remove_stale_outputs(dir, OutputCommand::run, force, written);
      beats.commit();
      if (trace) trace->commit();
      summary.commit();
      // The figures read the committed files; if gnuplot fails, the run's data stay (they are
      // complete) and the command fails without a figures/ directory.
      if (figures) render_run_figures(dir, p);
      if (!quiet) print_summary(s, p);
      if (s.incomplete_beats > 0)
        std::cerr << "afsim: warning: " << s.incomplete_beats
                  << " beats had no detected end-systole or end-diastole (see beats.csv)\n";
    } catch (...) {
      remove_empty_directories(created);
      throw;
    }
    return kOk;
  }
};

}  // namespace

Command add_run_command(CLI::App& app) {
  auto state = std::make_shared<RunCommand>();
  CLI::App* cmd = app.add_subcommand(
      "run", "Simulate one rhythm at one heart rate; write beats.csv, summary.json [, trace.csv]");
  state->model.add_to(cmd);
  cmd->add_option("--out", state->out, "Output directory (created if missing)")
      ->capture_default_str();
  cmd->add_option("--trace-beats", state->trace_beats,
                  "Write trace.csv for the first K collected beats")
      ->check(whole_number_in(0, kMaxTraceBeats));
  cmd->add_option("--trace-dt", state->trace_dt_s, "Trace sampling interval [s]")
      ->check(number_in(1e-6, 0.1, "s"));
  cmd->add_flag("--quiet", state->quiet,
                "Print only errors and warnings (no progress, no summary)");
  cmd->add_flag("--study-stream", state->study_stream,
                "Draw the RR intervals from the stream afsim study uses at this rate (round(1000 "
                "hr) of the seed), so the run reproduces the study's hr_<rate>/beats.csv");
  cmd->add_flag("--force", state->force,
                "Replace the outputs of another afsim command (study, compare, sweep) in --out");
  cmd->add_flag("--figures", state->figures,
                "Draw figures/ with gnuplot: PV loops of the traced beats (default 5), RR series "
                "and RR histogram");
  return {cmd, [state] { return guarded([&] { return state->execute(); }); }};
}

}  // namespace afsim::app
