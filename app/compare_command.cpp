// afsim compare: AF beside sinus rhythm with the same heart at several heart rates (README.md,
// "AF beside sinus rhythm").
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <thread>

#include "afsim/figures/comparison_figures.hpp"
#include "afsim/output/atomic_file.hpp"
#include "afsim/output/output_directory.hpp"
#include "afsim/study/rhythm_comparison.hpp"
#include "afsim/study/study_outputs.hpp"
#include "command_guard.hpp"
#include "commands.hpp"
#include "model_options.hpp"
#include "option_checks.hpp"
#include "progress_display.hpp"

namespace afsim::app {

namespace {

/// Indexes printed after a comparison (the whole table is in compare.csv / compare.md).
constexpr const char* kPrintedKeys[] = {"SV", "EF", "CO", "P_sas", "SW", "SW_PVA"};

void print_comparison(const ComparisonResult& r, int threads, const std::filesystem::path& dir) {
  const auto& t = r.table;
  const std::size_t rates = t.heart_rates_bpm.size();
  std::cout << "afsim compare: " << rates << (rates == 1 ? " heart rate" : " heart rates")
            << " x AF and NSR x " << r.af.runs.front().params.simulation.beats << " beats in "
            << std::fixed << std::setprecision(1) << r.wall_seconds << " s (" << threads
            << " threads) -> " << dir.string() << "\n";
  std::cout.unsetf(std::ios::fixed);
  std::cout << "  " << std::left << std::setw(8) << "index" << std::setw(9) << "unit" << std::right;
  for (double hr : t.heart_rates_bpm)
    std::cout << std::setw(24) << (heart_rate_dir_name(hr).substr(3) + " bpm AF / NSR");
  std::cout << '\n';
  for (const char* key : kPrintedKeys) {
    const ComparisonRow* row = t.find(key);
    if (!row) continue;
    std::cout << "  " << std::left << std::setw(8) << row->key << std::setw(9) << row->unit
              << std::right;
    for (const auto& c : row->cells) {
      std::ostringstream cell;
      cell << std::setprecision(4) << c.af_mean << " / " << c.nsr_mean;
      std::cout << std::setw(24) << cell.str();
    }
    std::cout << '\n';
  }
}

struct CompareCommand {
  ModelOptions model;
  std::vector<double> hrs{50, 70, 90, 110, 130};
  int threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  std::string out = "compare";
  std::int64_t trace_beats = 10;
  std::optional<double> trace_hr_bpm;
  bool quiet = false;
  bool no_figures = false;
  bool force = false;

  /// The heart rate of the P_lv(t) figure: --trace-hr, else the listed rate nearest 75 bpm.
  double figure_trace_hr() const {
    if (trace_hr_bpm) return *trace_hr_bpm;
    return *std::min_element(hrs.begin(), hrs.end(), [](double a, double b) {
      return std::fabs(a - 75) < std::fabs(b - 75);
    });
  }

  int execute() {
    if (!no_figures && trace_beats == 0)
      throw ConfigError("--trace-beats 0 leaves the P_lv(t) figure without data: add --no-figures");
    if (trace_hr_bpm && std::find(hrs.begin(), hrs.end(), *trace_hr_bpm) == hrs.end())
      throw ConfigError("--trace-hr " + heart_rate_dir_name(*trace_hr_bpm).substr(3) +
                        " is not one of the heart rates of --hr");
    ComparisonRequest req;
    req.base = model.resolve();
    warn_if_tolerance_unvalidated(req.base);
    // A recorded series is played back as the AF run beside sinus rhythm at its mean rate.
    if (req.base.rhythm.kind == RhythmKind::recorded)
      hrs = {req.base.rhythm.hr_bpm};
    else
      req.hr_bpm = hrs;
    req.threads = threads;
    req.trace_beats = trace_beats;
    req.cancel = &cancel_flag();
    const std::filesystem::path dir(out);
    // Inputs are checked before the output directory exists (no directory for a bad input):
    // both rhythms' parameter sets at every heart rate, through the loader.
    rhythm_comparison_runs(req);
    if (!no_figures) require_gnuplot_before_simulating("add --no-figures");
    const auto created = prepare_output_directory(dir);
    // One writer at a time (the kernel releases the lock however this process ends), then
    // whose outputs the directory holds (claimed before anything in it changes).
    const OutputDirectoryLock lock(dir);
    claim_output_directory(dir, OutputCommand::compare, force);
    req.out = dir;
    try {
      std::vector<std::string> labels = heart_rate_labels(hrs, "AF ");
      const std::vector<std::string> nsr = heart_rate_labels(hrs, "NSR ");
      labels.insert(labels.end(), nsr.begin(), nsr.end());
      ProgressDisplay display("compare", labels, req.base.simulation.beats, !quiet && ::isatty(2));
      const ComparisonResult r = run_rhythm_comparison(
          req, [&](int rhythm, std::size_t i, std::int64_t done, std::int64_t) {
            display.update(static_cast<std::size_t>(rhythm) * hrs.size() + i, done);
          });
      display.finish();
      std::set<std::string> rate_dirs;
      for (double hr : hrs) rate_dirs.insert(heart_rate_dir_name(hr));
      remove_stale_outputs(dir, OutputCommand::compare, force,
                           {"compare.csv", "compare.md", "summary.json", "af", "nsr"}, rate_dirs);
      // Figures first (they read the per-run traces): if they fail, no table is written.
      if (!no_figures) render_comparison_figures(dir, {hrs, &r.table, figure_trace_hr()});
      write_comparison_outputs(dir, r, threads);
      if (!quiet) print_comparison(r, threads, dir);
    } catch (...) {
      std::error_code ec;
      for (const char* rhythm : {"af", "nsr"}) {
        for (double hr : hrs) {
          const auto sub = dir / rhythm / heart_rate_dir_name(hr);
          if (std::filesystem::is_directory(sub, ec) && std::filesystem::is_empty(sub, ec))
            std::filesystem::remove(sub, ec);
        }
        const auto sub = dir / rhythm;
        if (std::filesystem::is_directory(sub, ec) && std::filesystem::is_empty(sub, ec))
          std::filesystem::remove(sub, ec);
      }
      remove_empty_directories(created);
      throw;
    }
    return kOk;
  }
};

}  // namespace

Command add_compare_command(CLI::App& app) {
  auto st = std::make_shared<CompareCommand>();
  CLI::App* cmd = app.add_subcommand(
      "compare",
      "AF beside sinus rhythm with the same heart at several heart rates, or a recorded RR "
      "series (--rr-file, played back as AF) beside sinus rhythm at its mean rate: "
      "compare.csv, compare.md, figures");
  st->model.add_to(cmd, false, false, true);
  cmd->add_option("--hr", st->hrs, "Mean heart rates [bpm], comma-separated")
      ->delimiter(',')
      ->check(number_in_range_of("rhythm.hr_bpm"))
      ->capture_default_str()
      ->excludes(st->model.rr_file_option);
  cmd->add_option("--threads", st->threads, "Runs in parallel (default: all cores)")
      ->check(whole_number_in(1, kMaxThreads));
  cmd->add_option("--out", st->out, "Output directory (created if missing)")->capture_default_str();
  cmd->add_option("--trace-beats", st->trace_beats, "trace.csv beats per run")
      ->check(whole_number_in(0, kMaxTraceBeats))
      ->capture_default_str();
  cmd->add_option("--trace-hr", st->trace_hr_bpm,
                  "Heart rate of the P_lv(t) figure (default: the listed rate nearest 75 bpm)")
      ->excludes(st->model.rr_file_option);
  cmd->add_flag("--quiet", st->quiet, "Print only errors and warnings (no progress, no summary)");
  cmd->add_flag("--no-figures", st->no_figures, "Do not render the figures (gnuplot)");
  cmd->add_flag("--force", st->force,
                "Replace the outputs of another afsim command (run, study, sweep) in --out");
  return {cmd, [st] { return guarded([&] { return st->execute(); }); }};
}

}  // namespace afsim::app
