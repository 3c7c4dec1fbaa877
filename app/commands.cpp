#include "commands.hpp"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>

#include "afsim/figures/study_figures.hpp"
#include "afsim/io/atomic_file.hpp"
#include "afsim/io/config_loader.hpp"
#include "afsim/io/parameter_schema.hpp"
#include "afsim/io/run_output.hpp"
#include "afsim/rhythm/rr_generator.hpp"
#include "afsim/rhythm/rr_series.hpp"
#include "afsim/simulation/run.hpp"
#include "afsim/study/fidelity.hpp"
#include "afsim/study/rate_study.hpp"
#include "afsim/version.hpp"

int afsim_command_exit_code = 0;

namespace afsim::app {

std::atomic<bool>& cancel_flag() {
  static std::atomic<bool> flag{false};
  return flag;
}

namespace {

/// The names of a choice table of the schema (the values CLI11 accepts for its option).
template <class T>
std::vector<std::string> choice_names(const T& table) {
  std::vector<std::string> names;
  for (const auto& [name, value] : table) names.emplace_back(name);
  return names;
}

/// "af (EMG RR), nsr (Gaussian RR), ..." from the library's list of rhythms.
std::string rhythm_help() {
  std::string s;
  for (const auto& [name, kind] : kRhythmKinds)
    s += (s.empty() ? "" : ", ") + std::string(name) + " (" + rhythm_kind_description(kind) + ")";
  return s;
}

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
  std::optional<std::string> rr_file;
  std::optional<std::string> rr_column;
  std::optional<std::string> rr_unit;

  void add_to(CLI::App* cmd, bool with_hr = true) {
    auto* p = cmd->add_option("--preset", preset, "Start from a shipped preset")
                  ->check(CLI::IsMember(preset_names()));
    cmd->add_option("--config", config,
                    "TOML config file (complete, or starting with base = \"<preset>\")")
        ->check(CLI::ExistingFile)
        ->excludes(p);
    cmd->add_option("--set", set,
                    "Override one key, e.g. --set heart.lv.E_active_mmHg_per_ml=2.5 (repeatable)");
    auto* rhythm_opt = cmd->add_option("--rhythm", rhythm, rhythm_help())
                           ->check(CLI::IsMember(choice_names(kRhythmKinds)));
    CLI::Option* hr_opt = nullptr;
    if (with_hr)
      hr_opt =
          cmd->add_option("--hr", hr_bpm, "Mean heart rate [bpm] (AF with cv 0.24: 49.4-160.8)")
              ->check(CLI::Number)
              ->check(CLI::Range(20.0, 250.0));
    auto* beats_opt = cmd->add_option("--beats", beats, "Beats collected into statistics")
                          ->check(CLI::Number)
                          ->check(CLI::Range(std::int64_t{1}, std::int64_t{100000000}));
    cmd->add_option("--transient", transient, "Beats simulated and discarded first")
        ->check(CLI::Number)
        ->check(CLI::Range(std::int64_t{0}, std::int64_t{1000000}));
    cmd->add_option("--seed", seed, "Seed of the random RR stream")->check(CLI::NonNegativeNumber);
    // A recorded rhythm fixes the rhythm, its rate and the beat count (README.md, "Recorded RR
    // series"), so --rhythm, --hr and --beats cannot go with it.
    auto* rr = cmd->add_option("--rr-file", rr_file,
                               "Play back a recorded RR series: one interval a line, ann2rr -V "
                               "output, or CSV with --rr-column (README: Recorded RR series)")
                   ->check(CLI::ExistingFile)
                   ->excludes(rhythm_opt)
                   ->excludes(beats_opt);
    if (hr_opt) rr->excludes(hr_opt);
    cmd->add_option("--rr-column", rr_column, "CSV column of the RR intervals in --rr-file")
        ->needs(rr);
    cmd->add_option("--rr-unit", rr_unit, "Unit of the values in --rr-file (default: s)")
        ->check(CLI::IsMember(choice_names(kRrUnits)))
        ->needs(rr);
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
    if (rr_file) {
      // Relative to the working directory (the loader resolves override paths against it).
      req.overrides.push_back("rhythm.kind = \"recorded\"");
      req.overrides.push_back("rhythm.rr_file = " + toml_basic_string(*rr_file));
      req.overrides.push_back("rhythm.rr_column = " + toml_basic_string(rr_column.value_or("")));
      req.overrides.push_back("rhythm.rr_unit = " + toml_basic_string(rr_unit.value_or("s")));
    }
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

struct RunCommand {
  ModelOptions model;
  std::string out;
  std::int64_t trace_beats = 0;
  double trace_dt_s = 1e-3;
  bool quiet = false;

  int execute() {
    const Parameters p = model.resolve();
    const std::filesystem::path dir(out);
    const auto created = prepare_output_directory(dir);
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
      remove_empty_directories(created);
      throw;
    }
    return kOk;
  }
};

/// One-line progress on stderr (beats per heart rate, elapsed, ETA), only on a terminal.
class StudyProgressDisplay {
 public:
  StudyProgressDisplay(std::vector<double> hrs, std::int64_t beats, bool enabled)
      : hrs_(std::move(hrs)),
        done_(hrs_.size(), 0),
        beats_(beats),
        enabled_(enabled),
        t0_(std::chrono::steady_clock::now()) {}
  void update(std::size_t i, std::int64_t done) {
    if (!enabled_) return;
    std::lock_guard lock(m_);
    done_[i] = done;
    const auto now = std::chrono::steady_clock::now();
    if (now - last_ < std::chrono::milliseconds(250) && done != beats_) return;
    last_ = now;
    std::int64_t total_done = 0;
    std::ostringstream os;
    os << "\r[afsim study]";
    for (std::size_t k = 0; k < hrs_.size(); ++k) {
      os << ' ' << hrs_[k] << ":" << (done_[k] * 100 / beats_) << '%';
      total_done += done_[k];
    }
    const double elapsed = std::chrono::duration<double>(now - t0_).count();
    const double frac = static_cast<double>(total_done) /
                        static_cast<double>(beats_ * static_cast<std::int64_t>(hrs_.size()));
    os << std::fixed << std::setprecision(0) << "  elapsed " << elapsed << " s";
    if (frac > 0.01) os << "  ETA " << elapsed * (1 - frac) / frac << " s";
    os << "   ";
    std::cerr << os.str() << std::flush;
  }
  void finish() {
    if (enabled_) std::cerr << '\n';
  }

 private:
  std::vector<double> hrs_;
  std::vector<std::int64_t> done_;
  std::int64_t beats_;
  bool enabled_;
  std::chrono::steady_clock::time_point t0_, last_{};
  std::mutex m_;
};

struct StudyCommand {
  ModelOptions model;
  std::vector<double> hrs{50, 70, 90, 110, 130};
  int threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  std::string out = "results";
  std::int64_t trace_beats = 10;
  bool quiet = false;
  bool no_figures = false;

  int execute() {
    // The study is AF unless the user asks otherwise.
    if (!model.rhythm && !model.config && !model.rr_file) model.rhythm = "af";
    const Parameters base = model.resolve();
    if (!no_figures && trace_beats == 0)
      throw ConfigError("--trace-beats 0 leaves figures 2b and 3b without data: add --no-figures");
    const std::filesystem::path dir(out);
    const auto created = prepare_output_directory(dir);
    try {
      StudyRequest req;
      req.base = base;
      req.hr_bpm = hrs;
      req.threads = threads;
      req.out = dir;
      req.trace_beats = trace_beats;
      req.cancel = &cancel_flag();
      StudyProgressDisplay display(hrs, base.simulation.beats, !quiet && ::isatty(2));
      const StudyResult r = run_rate_study(
          req, [&](std::size_t i, std::int64_t done, std::int64_t) { display.update(i, done); });
      display.finish();
      // Figures first (they read the per-heart-rate files): if they fail, no table is written.
      if (!no_figures) render_study_figures(dir, {hrs, base, &r.table, &reference_table1()});
      write_outputs(dir, base, r);
      if (!quiet) {
        const FidelityReport f = compare_with_reference(r.table, reference_table1());
        std::cout << "afsim study: " << hrs.size() << " heart rates x " << base.simulation.beats
                  << " beats in " << std::fixed << std::setprecision(1) << r.wall_seconds << " s ("
                  << threads << " threads) -> " << dir.string() << "\n"
                  << "fidelity vs Anselmino et al. 2015: " << f.summary_line() << '\n';
      }
    } catch (...) {
      std::error_code ec;
      for (double hr : hrs) {
        const auto sub = dir / heart_rate_dir_name(hr);
        if (std::filesystem::is_directory(sub, ec) && std::filesystem::is_empty(sub, ec))
          std::filesystem::remove(sub, ec);
      }
      remove_empty_directories(created);
      throw;
    }
    return kOk;
  }

  void write_outputs(const std::filesystem::path& dir, const Parameters& base,
                     const StudyResult& r) const {
    std::ostringstream prov;
    prov << "afsim " << kVersion << " study: preset=" << base.preset
         << " rhythm=" << to_string(base.rhythm.kind) << " beats=" << base.simulation.beats
         << " transient=" << base.simulation.transient_beats << " seed=" << base.simulation.seed;
    const std::vector<std::string> comments = {
        prov.str(), "mean and SD per heart rate; temporal indexes over time, per-beat over beats",
        "max_var_pct = maximum % variation of the mean vs the first heart rate (SPEC 7.1)",
        "parameters: summary.json"};
    const FidelityReport f = compare_with_reference(r.table, reference_table1());
    nlohmann::json j;
    j["version"] = kVersion;
    j["preset"] = base.preset;
    j["seed"] = base.simulation.seed;
    j["beats"] = base.simulation.beats;
    j["transient_beats"] = base.simulation.transient_beats;
    j["heart_rates_bpm"] = hrs;
    j["threads"] = threads;
    j["wall_seconds"] = r.wall_seconds;
    j["fidelity"] = {{"summary", f.summary_line()},    {"means_ok", f.means_ok},
                     {"means_total", f.means_total},   {"sds_ok", f.sds_ok},
                     {"sds_total", f.sds_total},       {"trends_ok", f.trends_ok},
                     {"trends_total", f.trends_total}, {"bold_ok", f.bold_ok},
                     {"bold_total", f.bold_total}};
    nlohmann::json table = nlohmann::json::object();
    for (const auto& row : r.table.rows) {
      nlohmann::json e;
      e["unit"] = row.unit;
      e["mean"] = row.mean;
      e["sd"] = row.sd;
      e["max_var_pct"] = row.max_var_pct;
      e["bold"] = is_bold(row.max_var_pct);
      table[row.key] = e;
    }
    j["table1"] = table;
    nlohmann::json runs = nlohmann::json::array();
    for (const auto& run : r.runs) {
      nlohmann::json e = summary_to_json(run.summary, run.params);
      e.erase("parameters");
      e["directory"] = heart_rate_dir_name(run.hr_bpm);
      runs.push_back(e);
    }
    j["runs"] = runs;
    j["parameters"] = parameters_to_json(base);

    // Everything is prepared in memory and renamed into place together at the end.
    AtomicFile t_csv(dir / "table1.csv"), t_md(dir / "table1.md"), f_csv(dir / "fidelity.csv"),
        f_md(dir / "fidelity.md"), summary(dir / "summary.json");
    t_csv.stream() << format_table1_csv(r.table, comments);
    t_md.stream() << format_table1_md(r.table, {prov.str()});
    f_csv.stream() << format_fidelity_csv(f, {prov.str()});
    f_md.stream() << format_fidelity_md(f, {prov.str()});
    summary.stream() << j.dump(2) << '\n';
    for (AtomicFile* a : {&t_csv, &t_md, &f_csv, &f_md, &summary}) a->commit();
  }
};

}  // namespace

void add_study_command(CLI::App& app) {
  auto st = std::make_shared<StudyCommand>();
  CLI::App* cmd = app.add_subcommand(
      "study",
      "Reproduce the rate-control study of Anselmino et al. 2015: AF at several heart rates, "
      "Table 1, fidelity against the paper, figures");
  st->model.add_to(cmd, false);
  cmd->add_option("--hr", st->hrs, "Mean heart rates [bpm], comma-separated")
      ->delimiter(',')
      ->check(CLI::Range(20.0, 250.0))
      ->capture_default_str();
  cmd->add_option("--threads", st->threads, "Heart rates run in parallel (default: all cores)")
      ->check(CLI::Range(1, 256));
  cmd->add_option("--out", st->out, "Output directory")->capture_default_str();
  cmd->add_option("--trace-beats", st->trace_beats, "trace.csv beats per heart rate")
      ->check(CLI::Range(std::int64_t{0}, std::int64_t{10000}));
  cmd->add_flag("--quiet", st->quiet, "No progress display and no summary");
  cmd->add_flag("--no-figures", st->no_figures, "Do not render the figures (gnuplot)");
  cmd->callback([st] { afsim_command_exit_code = guarded([&] { return st->execute(); }); });
}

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
  cmd->callback(
      [cmd_state] { afsim_command_exit_code = guarded([&] { return cmd_state->execute(); }); });
}

void add_params_command(CLI::App& app) {
  auto model = std::make_shared<ModelOptions>();
  CLI::App* cmd = app.add_subcommand("params", "Print the fully resolved parameter set as TOML");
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
