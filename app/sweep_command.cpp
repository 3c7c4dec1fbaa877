// afsim sweep: many cases of `afsim run` from a design, on threads or MPI ranks (docs/sweeps.md).
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <mutex>
#include <sstream>
#include <thread>

#include "afsim/sweep/case_parameters.hpp"
#include "afsim/sweep/design.hpp"
#include "afsim/sweep/mpi_pool.hpp"
#include "afsim/sweep/sweep_runner.hpp"
#include "command_guard.hpp"
#include "commands.hpp"
#include "model_options.hpp"
#include "option_checks.hpp"
#include "sweep_command_options.hpp"

namespace afsim::app {

namespace {

int all_cores() { return static_cast<int>(std::max(1u, std::thread::hardware_concurrency())); }

/// "[afsim sweep] [######....] 37/200 done, 2 failed, 12 s, ETA 52 s" on stderr, redrawn at
/// most every 250 ms.
class SweepBar {
 public:
  SweepBar(std::string command, bool enabled) : command_(std::move(command)), enabled_(enabled) {}
  void update(const SweepProgress& p) {
    if (!enabled_) return;
    const auto now = std::chrono::steady_clock::now();
    if (p.done < p.total && now - last_ < std::chrono::milliseconds(250)) return;
    last_ = now;
    constexpr std::size_t kWidth = 24;
    const std::size_t filled = p.total ? p.done * kWidth / p.total : kWidth;
    std::ostringstream os;
    os << "\r[afsim " << command_ << "] [" << std::string(filled, '#')
       << std::string(kWidth - filled, '.') << "] " << p.done << "/" << p.total << " done, "
       << p.failed << " failed";
    if (p.resumed) os << " (" << p.resumed << " resumed)";
    os << ", " << std::llround(p.elapsed_s) << " s";
    if (p.done > 0 && p.done < p.total)
      os << ", ETA "
         << std::llround(p.elapsed_s / static_cast<double>(p.done) *
                         static_cast<double>(p.total - p.done))
         << " s";
    os << "   ";
    std::cerr << os.str() << std::flush;
    drawn_ = true;
  }
  void finish() {
    if (drawn_) std::cerr << '\n';
  }

 private:
  std::string command_;
  bool enabled_;
  bool drawn_ = false;
  std::chrono::steady_clock::time_point last_{};
};

/// The options' request, with an absolute config path (cases may run in other processes).
ConfigRequest base_request(const ModelOptions& m) {
  ConfigRequest req = m.request();
  if (req.file) req.file = std::filesystem::absolute(*req.file);
  return req;
}

struct SweepCommand {
  ModelOptions model;
  std::optional<std::string> design_file;
  std::vector<std::string> grid;
  std::optional<std::int64_t> lhs;
  std::vector<std::string> ranges;
  std::uint64_t design_seed = 1;
  std::string out;
  std::optional<std::string> resume;
  int threads = all_cores();
  bool threads_given = false;
  bool keep_beats = false;
  bool quiet = false;

  SweepPlan plan() const {
    if (resume) return read_sweep_plan(*resume);
    SweepPlan p;
    p.base = base_request(model);
    load_parameters(p.base);  // the options themselves, as afsim run checks them
    p.out = out;
    p.keep_beats = keep_beats;
    if (design_file && !grid.empty()) {
      std::vector<DesignRange> axes;
      for (const auto& g : grid) axes.push_back(parse_design_range(g, true, "--grid"));
      p.design = cross_designs(read_design_csv(*design_file), grid_design(axes));
      p.origin = {{"generator", "file x grid"},
                  {"source", std::filesystem::absolute(*design_file)},
                  {"axes", grid}};
    } else if (design_file) {
      p.design = read_design_csv(*design_file);
      p.origin = {{"generator", "file"}, {"source", std::filesystem::absolute(*design_file)}};
    } else if (!grid.empty()) {
      std::vector<DesignRange> axes;
      for (const auto& g : grid) axes.push_back(parse_design_range(g, true, "--grid"));
      p.design = grid_design(axes);
      p.origin = {{"generator", "grid"}, {"axes", grid}};
    } else {
      std::vector<DesignRange> rs;
      for (const auto& r : ranges) rs.push_back(parse_design_range(r, false, "--range"));
      p.design = lhs_design(rs, *lhs, design_seed);
      p.origin = {
          {"generator", "lhs"},
          {"cases", *lhs},
          {"ranges", ranges},
          {"design_seed", design_seed},
          {"method", "Latin hypercube, RandomStream(design_seed, 0x4c4853), docs/sweeps.md"}};
    }
    return p;
  }

  int report(const SweepResult& r, const SweepPlan& p, int ranks, int per_rank_threads) const {
    if (!quiet) {
      std::cout << "afsim sweep: " << r.records.size() << " cases (" << r.ran << " run";
      if (r.resumed) std::cout << ", " << r.resumed << " resumed";
      std::cout << "), " << (r.records.size() - r.failed) << " ok, " << r.failed << " failed, in "
                << std::fixed << std::setprecision(1) << r.wall_seconds << " s (";
      if (ranks > 1) std::cout << ranks << " MPI ranks x ";
      std::cout << per_rank_threads << " threads) -> " << p.out.string() << "/cases.csv\n";
      std::cout.unsetf(std::ios::fixed);
    }
    if (r.failed > 0) {
      for (const auto& rec : r.records)
        if (!rec.ok) {
          std::cerr << "afsim: " << r.failed << (r.failed == 1 ? " case" : " cases")
                    << " failed (status and message in cases.csv); the first, case "
                    << rec.index + 1 << ": " << rec.message << '\n';
          break;
        }
      return kSimulationFailure;
    }
    return kOk;
  }

  int execute() {
    if (resume && (!out.empty() || design_file || !grid.empty() || lhs || model.preset ||
                   model.config || !model.set.empty() || model.shortcuts.rhythm ||
                   model.shortcuts.hr_bpm || model.shortcuts.beats || model.shortcuts.transient ||
                   model.shortcuts.seed || model.shortcuts.rr_file || keep_beats))
      throw ConfigError(
          "--resume DIR takes the design and the options from DIR/manifest.json: "
          "give only --threads and --quiet with it");
    if (!resume) {
      if (out.empty()) throw ConfigError("--out is required (or --resume DIR)");
      // A design file may be crossed with a grid (each row at every grid point).
      const int sources = (design_file || !grid.empty() ? 1 : 0) + (lhs ? 1 : 0);
      if (sources != 1)
        throw ConfigError(
            "give exactly one design: --design FILE, --grid KEY=LO:HI:N ..., both (each row of "
            "the file at every grid point), or --lhs N --range KEY=LO:HI ...");
      if (lhs && ranges.empty()) throw ConfigError("--lhs needs at least one --range KEY=LO:HI");
      if (!lhs && !ranges.empty()) throw ConfigError("--range goes with --lhs N");
    }
    SweepBar bar("sweep", !quiet && ::isatty(2));
    SweepSettings settings;
    settings.resume = resume.has_value();
    settings.cancel = &cancel_flag();
    settings.progress = [&bar](const SweepProgress& p) { bar.update(p); };
    if (mpi::compiled_in() && mpi::launched_under_mpirun()) {
      mpi::Session session;
      // One rank per core is the MPI convention: one thread per rank unless --threads.
      settings.threads = threads_given ? threads : 1;
      if (session.rank() != 0) settings.progress = {};
      SweepPlan p;
      const auto r = mpi::run_sweep_on_ranks(
          session,
          [&] {
            p = plan();
            return p;
          },
          settings);
      if (!r) return kOk;  // ranks > 0: rank 0 reports
      bar.finish();
      return report(*r, p, session.size(), settings.threads);
    }
    settings.threads = threads;
    const SweepPlan p = plan();
    try {
      const SweepResult r = run_sweep(p, settings);
      bar.finish();
      return report(r, p, 1, threads);
    } catch (...) {
      bar.finish();
      throw;
    }
  }
};

}  // namespace

Command add_sweep_command(CLI::App& app) {
  auto st = std::make_shared<SweepCommand>();
  CLI::App* cmd = app.add_subcommand(
      "sweep",
      "Run many cases of afsim run from a design (CSV file, grid or Latin hypercube) on all "
      "cores or MPI ranks; write cases.csv, manifest.json (docs/sweeps.md)");
  st->model.add_to(cmd);
  auto* design = cmd->add_option("--design", st->design_file,
                                 "Design CSV: a header of config keys (or hr, rhythm, seed, "
                                 "beats, preset), one row of TOML values per case")
                     ->check(CLI::ExistingFile);
  auto* grid = cmd->add_option("--grid", st->grid,
                               "Full-factorial axis KEY=LO:HI:N (repeatable; the last varies "
                               "fastest); with --design, every row of the file at every point");
  auto* lhs = cmd->add_option("--lhs", st->lhs, "Latin hypercube of N cases over the --range")
                  ->check(CLI::Range(std::int64_t{1}, std::int64_t{10000000}))
                  ->excludes(design)
                  ->excludes(grid);
  cmd->add_option("--range", st->ranges, "Range KEY=LO:HI of a --lhs column (repeatable)")
      ->needs(lhs);
  cmd->add_option("--design-seed", st->design_seed, "Seed of the --lhs design")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  auto* threads = add_sweep_run_options(
      cmd, *st, "Finish the sweep in DIR: run only the cases without a record",
      "Cases run in parallel");
  cmd->add_flag("--keep-beats", st->keep_beats, "Also write cases/<case>.beats.csv per case");
  cmd->add_flag("--quiet", st->quiet, "No progress bar and no summary line");
  return sweep_run_command(cmd, st, threads, "sweep");
}

}  // namespace afsim::app
