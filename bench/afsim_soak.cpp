// afsim_soak: one long run through run_simulation, reported in blocks of beats, to show that
// speed, memory and blood volume stay flat over 10^6 beats (BENCHMARKS.md "Soak").
//
// Defaults: preset anselmino2015-af at 75 bpm, 1 000 000 beats, no transient, blocks of
// 10 000 beats, single thread. The run is ONE run_simulation call; RunOptions::
// on_simulated_beat reports every simulated beat with the total blood volume, and a block ends
// at every multiple of --block beats (the last one may be shorter). Per block: beats done, wall
// ms/beat of the block, total blood volume, its drift relative to the initial volume, and the
// process's VmRSS and VmHWM (peak RSS) from /proc/self/status.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <ctime>
#include <exception>
#include <fstream>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "afsim/input/config_loader.hpp"
#include "afsim/simulation/run.hpp"
#include "afsim/version.hpp"
#include "run_environment.hpp"

namespace {

using namespace afsim::bench;  // NOLINT: the run_environment helpers

using Clock = std::chrono::steady_clock;

struct Options {
  std::string preset = "anselmino2015-af";
  std::vector<std::string> sets;
  double hr = 75;
  std::int64_t beats = 1000000;
  std::int64_t transient = 0;
  std::int64_t block = 10000;
  std::string csv;
};

double cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return 1e3 * static_cast<double>(ts.tv_sec) + 1e-6 * static_cast<double>(ts.tv_nsec);
}

struct Block {
  std::int64_t beats = 0;  ///< simulated beats at the end of the block
  double ms_per_beat = 0;
  double cpu_ms_per_beat = 0;  ///< process CPU time: what the load of other jobs does not change
  double volume_ml = 0;
  double rel_drift = 0;  ///< (volume - initial) / initial
  long rss_kb = 0, hwm_kb = 0;
};

double mb(long kb) { return static_cast<double>(kb) / 1024.0; }

afsim::Parameters load(const Options& o) {
  afsim::ConfigRequest req;
  req.preset = o.preset;
  req.overrides.push_back("rhythm.hr_bpm = " + fmt("%.17g", o.hr));
  req.overrides.push_back("simulation.beats = " + std::to_string(o.beats));
  req.overrides.push_back("simulation.transient_beats = " + std::to_string(o.transient));
  for (const auto& s : o.sets) req.overrides.push_back(s);
  return afsim::load_parameters(req);
}

int soak(const Options& o, int argc, char** argv) {
  const afsim::Parameters p = load(o);
  const std::int64_t total = p.simulation.transient_beats + p.simulation.beats;
  const std::string command = command_line(argc, argv);
  const std::string hardware = hardware_line();

  std::unique_ptr<std::ofstream> csv;
  if (!o.csv.empty()) {
    csv = std::make_unique<std::ofstream>(o.csv, std::ios::trunc);
    if (!*csv) {
      std::fprintf(stderr, "afsim_soak: cannot write %s\n", o.csv.c_str());
      return 2;
    }
    *csv << "# afsim_soak, afsim " << afsim::kVersion << ", " << utc_now() << "\n# command "
         << command << "\n# hardware " << hardware << "\n"
         << "beats,ms_per_beat,cpu_ms_per_beat,volume_ml,rel_drift,vmrss_kb,vmhwm_kb\n";
  }

  std::printf(
      "afsim_soak: long-run soak (BENCHMARKS.md \"Soak\")\n"
      "  version   afsim %s\n  date      %s\n  command   %s\n"
      "  hardware  %s, load average %s at start\n"
      "  preset    %s, rhythm %s, HR %g bpm, seed %llu, %lld beats (%lld transient + %lld "
      "collected) in blocks of %lld, single thread\n",
      afsim::kVersion, utc_now().c_str(), command.c_str(), hardware.c_str(), load_average().c_str(),
      o.preset.c_str(), afsim::to_string(p.rhythm.kind), p.rhythm.hr_bpm,
      static_cast<unsigned long long>(p.simulation.seed), static_cast<long long>(total),
      static_cast<long long>(p.simulation.transient_beats),
      static_cast<long long>(p.simulation.beats), static_cast<long long>(o.block));
  for (const auto& s : o.sets) std::printf("  --set     %s\n", s.c_str());
  std::printf(
      "  beats = simulated beats so far; ms/beat = wall ms of the block / its beats; cpu = the "
      "same in process CPU time;\n  rel_drift = (volume - initial) / initial; VmRSS, VmHWM (peak "
      "RSS) of this process from "
      "/proc/self/status at the end of the block\n\n");
  std::printf("%10s %9s %9s %12s %11s %9s %9s\n", "beats", "ms/beat", "cpu", "volume_ml",
              "rel_drift", "VmRSS_MB", "VmHWM_MB");
  std::fflush(stdout);

  std::vector<Block> blocks;
  double v0 = 0, max_drift = 0;
  std::int64_t max_drift_beat = 0, block_start_beat = 0;
  Clock::time_point block_start;
  double block_start_cpu_ms = 0;

  afsim::RunOptions opt;
  opt.on_simulated_beat = [&](std::int64_t n, double volume) {
    if (n == 0) {
      v0 = volume;
      block_start = Clock::now();
      block_start_cpu_ms = cpu_ms();
      return;
    }
    const double drift = (volume - v0) / v0;
    if (std::fabs(drift) > max_drift) max_drift = std::fabs(drift), max_drift_beat = n;
    // The one or two beats simulated after `total` only complete the last collected beat.
    if (n > total || (n % o.block != 0 && n != total)) return;
    const Clock::time_point now = Clock::now();
    Block b;
    b.beats = n;
    b.ms_per_beat = std::chrono::duration<double, std::milli>(now - block_start).count() /
                    static_cast<double>(n - block_start_beat);
    b.cpu_ms_per_beat = (cpu_ms() - block_start_cpu_ms) / static_cast<double>(n - block_start_beat);
    b.volume_ml = volume;
    b.rel_drift = drift;
    read_rss_kb(b.rss_kb, b.hwm_kb);
    std::printf("%10lld %9.3f %9.3f %12.6f %+11.3e %9.1f %9.1f\n", static_cast<long long>(b.beats),
                b.ms_per_beat, b.cpu_ms_per_beat, b.volume_ml, b.rel_drift, mb(b.rss_kb),
                mb(b.hwm_kb));
    std::fflush(stdout);
    if (csv) {
      *csv << b.beats << ',' << fmt("%.6f", b.ms_per_beat) << ',' << fmt("%.6f", b.cpu_ms_per_beat)
           << ',' << fmt("%.9f", b.volume_ml) << ',' << fmt("%.6e", b.rel_drift) << ',' << b.rss_kb
           << ',' << b.hwm_kb << '\n';
      csv->flush();
    }
    blocks.push_back(b);
    block_start_beat = n;
    block_start = Clock::now();  // the printing above is not part of the next block
    block_start_cpu_ms = cpu_ms();
  };
  const afsim::RunSummary s = afsim::run_simulation(p, opt);

  const Block& first = blocks.front();
  const Block& last = blocks.back();
  double cpu_min = first.cpu_ms_per_beat, cpu_max = first.cpu_ms_per_beat;
  for (const Block& b : blocks)
    cpu_min = std::min(cpu_min, b.cpu_ms_per_beat), cpu_max = std::max(cpu_max, b.cpu_ms_per_beat);
  const double nb = static_cast<double>(total);
  std::printf(
      "\nSummary (%zu blocks)\n"
      "  initial blood volume    %.6f ml, final %.6f ml\n"
      "  max |relative drift|    %.3e (at beat %lld; run_simulation's volume_max_drift_ml / "
      "initial = %.3e)\n"
      "  VmRSS                   first block %.1f MB, last block %.1f MB (last/first %.3f); "
      "VmHWM at end %.1f MB\n"
      "  ms/beat                 first block %.3f, last block %.3f (last/first %.3f); whole "
      "run %.3f (wall %.1f s)\n"
      "  CPU ms/beat             first block %.3f, last block %.3f (last/first %.3f); "
      "min %.3f, max %.3f over blocks\n"
      "  solver per beat         %.1f steps, %.1f RHS, %.1f Jacobians, %.1f events\n"
      "  incomplete beats        %lld\n"
      "  load average at end     %s\n",
      blocks.size(), s.volume_initial_ml, s.volume_final_ml, max_drift,
      static_cast<long long>(max_drift_beat), s.volume_max_drift_ml / s.volume_initial_ml,
      mb(first.rss_kb), mb(last.rss_kb),
      static_cast<double>(last.rss_kb) / static_cast<double>(std::max(first.rss_kb, 1L)),
      mb(last.hwm_kb), first.ms_per_beat, last.ms_per_beat, last.ms_per_beat / first.ms_per_beat,
      1e3 * s.wall_seconds / nb, s.wall_seconds, first.cpu_ms_per_beat, last.cpu_ms_per_beat,
      last.cpu_ms_per_beat / first.cpu_ms_per_beat, cpu_min, cpu_max,
      static_cast<double>(s.solver.steps) / nb, static_cast<double>(s.solver.rhs_evaluations) / nb,
      static_cast<double>(s.solver.jacobian_evaluations) / nb,
      static_cast<double>(s.solver.events) / nb, static_cast<long long>(s.incomplete_beats),
      load_average().c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"afsim_soak: one long run reported in blocks (ms/beat, blood volume drift, RSS)"};
  Options o;
  app.add_option("--preset", o.preset, "parameter set")->capture_default_str();
  app.add_option("--set", o.sets, "KEY=VALUE override, as afsim --set (repeatable)");
  app.add_option("--hr", o.hr, "mean heart rate [bpm]")->capture_default_str();
  // The loader checks the simulation ranges again ([1, 1e8] and [0, 1e6]).
  app.add_option("--beats", o.beats, "collected beats")
      ->capture_default_str()
      ->check(CLI::Range(std::int64_t{1}, std::int64_t{100000000}));
  app.add_option("--transient", o.transient, "transient beats before them (counted in blocks)")
      ->capture_default_str()
      ->check(CLI::Range(std::int64_t{0}, std::int64_t{1000000}));
  app.add_option("--block", o.block, "beats per reported block")
      ->capture_default_str()
      ->check(CLI::Range(std::int64_t{1}, std::int64_t{100000000}));
  app.add_option("--csv", o.csv, "also write the blocks to this CSV file");
  CLI11_PARSE(app, argc, argv);
  try {
    return soak(o, argc, argv);
  } catch (const afsim::ConfigError& e) {
    std::fprintf(stderr, "afsim_soak: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "afsim_soak: %s\n", e.what());
    return 1;
  }
}
