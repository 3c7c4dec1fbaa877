// afsim_bench: whole-run benchmark of the speed goal (see BENCHMARKS.md).
//
// For each heart rate (default 50, 75, 130 bpm) of the preset (default anselmino2015-af, AF):
//   1. R timed runs of run_simulation at the preset's tolerances (transient + N beats):
//      ms per simulated beat = wall_seconds / (transient + N), median of R (min, max shown);
//      solver work per beat from RunSummary::solver, divided by the same beat count.
//   2. one reference run with rtol and atol divided by --tighten (100), same seed; the
//      accuracy check is max over the 29 indexes of |mean - mean_ref| / |mean_ref|, PASS if
//      below --accuracy (0.1 %).
//   3. the speed baseline: fixed-step classical RK4 of the same Circulation (rk4_baseline.hpp)
//      on the first --rk4-beats collected beats (after the same transient), for each dt of
//      --rk4-dt in turn until its means of SV, EF, P_lv, P_sas and V_lv are all within
//      --accuracy of the reference's means over the same beats.
// Then the hardware, command line, version, date, and the peak RSS of the process.
#include <sys/resource.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <ctime>
#include <exception>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "afsim/analysis/index_catalog.hpp"
#include "afsim/io/config_loader.hpp"
#include "afsim/simulation/run.hpp"
#include "afsim/version.hpp"
#include "rk4_baseline.hpp"
#include "run_environment.hpp"

namespace {

using namespace afsim::bench;  // NOLINT: the run_environment helpers

using afsim::Index;
using afsim::kIndexCount;
using afsim::Parameters;
using afsim::RunSummary;

struct Options {
  std::string preset = "anselmino2015-af";
  std::vector<std::string> sets;
  std::vector<double> hrs = {50, 75, 130};
  std::int64_t beats = 500;
  int reps = 3;
  double tighten = 100;
  double accuracy = 1e-3;
  bool rk4 = true;
  std::int64_t rk4_beats = 100;
  std::vector<double> rk4_dts = {2e-5, 1e-5, 5e-6, 2.5e-6};
};

double peak_rss_mb() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return static_cast<double>(ru.ru_maxrss) / 1024.0;  // ru_maxrss is in KiB on Linux
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

Parameters load(const Options& o, double hr) {
  afsim::ConfigRequest req;
  req.preset = o.preset;
  req.overrides.push_back("rhythm.hr_bpm = " + fmt("%.17g", hr));
  req.overrides.push_back("simulation.beats = " + std::to_string(o.beats));
  for (const auto& s : o.sets) req.overrides.push_back(s);
  return afsim::load_parameters(req);
}

/// Means of the k first collected beats of a run, from its per-beat records: per-beat
/// indexes over the beats where they are finite, temporal ones weighted by RR.
struct PrefixMeans {
  std::int64_t beats = 0;
  double SV = 0, EF = 0, P_lv = 0, P_sas = 0, V_lv = 0;
};

struct HrResult {
  double hr = 0;
  std::int64_t simulated = 0;
  std::vector<double> ms_per_beat;
  RunSummary run, ref;
  double ref_ms_per_beat = 0;
  double max_rel = 0;
  std::size_t worst = 0;
  bool pass = false;
  bool has_rk4 = false;
  afsim::bench::Rk4Result rk4;  ///< the last dt tried (the first that passed, if any)
  double rk4_ms_per_beat = 0;
  bool rk4_pass = false;
};

PrefixMeans prefix_means(const std::vector<afsim::BeatRecord>& recs, std::int64_t k) {
  auto at = [](const afsim::BeatRecord& r, Index i) {
    return r.values[static_cast<std::size_t>(i)];
  };
  PrefixMeans m;
  double T = 0;
  std::int64_t nsv = 0;
  for (std::size_t i = 0; i < recs.size() && static_cast<std::int64_t>(i) < k; ++i) {
    const auto& r = recs[i];
    ++m.beats;
    T += r.rr_s;
    m.P_lv += at(r, Index::P_lv) * r.rr_s;
    m.P_sas += at(r, Index::P_sas) * r.rr_s;
    m.V_lv += at(r, Index::V_lv) * r.rr_s;
    if (std::isfinite(at(r, Index::SV)) && std::isfinite(at(r, Index::EF))) {
      ++nsv;
      m.SV += at(r, Index::SV);
      m.EF += at(r, Index::EF);
    }
  }
  m.P_lv /= T;
  m.P_sas /= T;
  m.V_lv /= T;
  m.SV /= static_cast<double>(nsv);
  m.EF /= static_cast<double>(nsv);
  return m;
}

double rel(double a, double ref) { return std::fabs(a - ref) / std::fabs(ref); }

void print_header(const Options& o, const Parameters& p0, int argc, char** argv) {
  std::cout << "afsim_bench: whole-run benchmark (BENCHMARKS.md)\n"
            << "  version   afsim " << afsim::kVersion << "\n"
            << "  date      " << utc_now() << "\n"
            << "  command   " << command_line(argc, argv) << "\n"
            << "  hardware  " << hardware_line() << ", load average " << load_average()
            << " at start\n"
            << "  preset    " << o.preset << ", rhythm " << afsim::to_string(p0.rhythm.kind)
            << ", seed " << p0.simulation.seed << ", " << p0.simulation.transient_beats
            << " transient + " << p0.simulation.beats << " collected beats, " << o.reps
            << " repetition(s), single thread\n"
            << "  solver    CVODES BDF, " << afsim::to_string(p0.solver.jacobian)
            << " Jacobian, rtol " << fmt("%g", p0.solver.rtol) << ", atol "
            << fmt("%g", p0.solver.atol) << "; reference: rtol "
            << fmt("%g", p0.solver.rtol / o.tighten) << ", atol "
            << fmt("%g", p0.solver.atol / o.tighten) << " (" << fmt("%g", o.tighten)
            << "x tighter), same seed\n";
  for (const auto& s : o.sets) std::cout << "  --set     " << s << "\n";
  std::cout << "  ms/beat = wall of run_simulation / (transient + collected beats); work "
               "counters per the same beat count\n\n";
}

void run_hr(const Options& o, HrResult& r) {
  const Parameters p = load(o, r.hr);
  r.simulated = p.simulation.transient_beats + p.simulation.beats;
  const double nb = static_cast<double>(r.simulated);
  for (int i = 0; i < o.reps; ++i) {
    RunSummary s = afsim::run_simulation(p);
    r.ms_per_beat.push_back(1e3 * s.wall_seconds / nb);
    if (i == 0) r.run = s;
  }

  Parameters pref = p;
  pref.solver.rtol /= o.tighten;
  pref.solver.atol /= o.tighten;
  std::vector<afsim::BeatRecord> recs;
  recs.reserve(static_cast<std::size_t>(p.simulation.beats));
  afsim::RunOptions ropt;
  ropt.on_beat = [&recs](const afsim::BeatRecord& b) { recs.push_back(b); };
  r.ref = afsim::run_simulation(pref, ropt);
  r.ref_ms_per_beat = 1e3 * r.ref.wall_seconds / nb;

  r.max_rel = 0;
  r.pass = true;
  for (std::size_t i = 0; i < kIndexCount; ++i) {
    const double e = rel(r.run.indexes[i].mean, r.ref.indexes[i].mean);
    if (!std::isfinite(e)) {
      r.pass = false;
      r.worst = i;
      r.max_rel = e;
      break;
    }
    if (e > r.max_rel) {
      r.max_rel = e;
      r.worst = i;
    }
  }
  r.pass = r.pass && r.max_rel < o.accuracy;

  std::printf(
      "HR %g bpm: CVODES ms/beat %.3f (median of %d: %s), reference ms/beat %.3f\n", r.hr,
      median(r.ms_per_beat), o.reps,
      [&] {
        std::string s;
        for (double v : r.ms_per_beat) s += (s.empty() ? "" : " ") + fmt("%.3f", v);
        return s;
      }()
          .c_str(),
      r.ref_ms_per_beat);
  std::printf("  accuracy: max |mean - ref| / |ref| over %zu indexes = %.3g %% (%s) -> %s\n",
              kIndexCount, 100 * r.max_rel,
              std::string(afsim::index_catalog()[r.worst].key).c_str(), r.pass ? "PASS" : "FAIL");
  std::fflush(stdout);

  if (!o.rk4) return;
  const std::int64_t k = std::min(o.rk4_beats, p.simulation.beats);
  const PrefixMeans ref = prefix_means(recs, k);
  std::printf(
      "  RK4 baseline, first %lld collected beats (ref SV %.4f ml, EF %.4f %%, P_lv %.4f, "
      "P_sas %.4f mmHg, V_lv %.4f ml):\n",
      static_cast<long long>(k), ref.SV, ref.EF, ref.P_lv, ref.P_sas, ref.V_lv);
  std::printf("    %-9s %9s %11s  %9s %9s %9s %9s %9s  %s\n", "dt [s]", "ms/beat", "steps/beat",
              "SV", "EF", "P_lv", "P_sas", "V_lv", "(relative error vs reference)");
  for (double dt : o.rk4_dts) {
    const auto b = afsim::bench::run_rk4_baseline(p, k, dt);
    const double nbk = static_cast<double>(p.simulation.transient_beats + k);
    const std::array<double, 5> e = {
        rel(b.mean_SV_ml, ref.SV), rel(b.mean_EF_pct, ref.EF), rel(b.mean_P_lv_mmHg, ref.P_lv),
        rel(b.mean_P_sas_mmHg, ref.P_sas), rel(b.mean_V_lv_ml, ref.V_lv)};
    const double emax = *std::max_element(e.begin(), e.end());
    const bool ok = std::isfinite(emax) && emax < o.accuracy && b.collected_beats == ref.beats;
    std::printf("    %-9.3g %9.3f %11.0f  %8.4f%% %8.4f%% %8.4f%% %8.4f%% %8.4f%%  %s\n", dt,
                1e3 * b.wall_seconds / nbk, static_cast<double>(b.steps) / nbk, 100 * e[0],
                100 * e[1], 100 * e[2], 100 * e[3], 100 * e[4], ok ? "PASS" : "fail");
    std::fflush(stdout);
    r.has_rk4 = true;
    r.rk4 = b;
    r.rk4_ms_per_beat = 1e3 * b.wall_seconds / nbk;
    r.rk4_pass = ok;
    if (ok) {
      if (dt == o.rk4_dts.front())
        std::printf(
            "    (the first dt tried passed: a coarser step may pass too, e.g. --rk4-dt "
            "1e-4,5e-5,2e-5)\n");
      break;
    }
  }
}

void print_summary(const std::vector<HrResult>& rs) {
  std::printf(
      "\nSummary (per simulated beat; goal: <= 0.4 ms/beat at 75 bpm, indexes within 0.1 %%)\n"
      "  steps; rhs = RHS evaluations; jac = Jacobian evaluations; etf = error-test failures;\n"
      "  ncf = nonlinear convergence failures; g = root-function evaluations; events = root\n"
      "  returns; reinit = CVODE re-initialisations; max_err = accuracy check (worst of 29);\n"
      "  RK4 dt / ms/b = the RK4 step that passed and its ms/beat; RK4/CV = RK4 ms/b / ms/beat\n");
  std::printf("%5s %8s %7s %7s %6s %6s %6s %7s %6s %6s %8s %4s | %7s %8s %6s\n", "HR", "ms/beat",
              "steps", "rhs", "jac", "etf", "ncf", "g", "events", "reinit", "max_err%", "acc",
              "RK4 dt", "RK4 ms/b", "RK4/CV");
  double ms_sum = 0;
  for (const auto& r : rs) {
    const double nb = static_cast<double>(r.simulated);
    const auto& s = r.run.solver;
    auto per = [nb](std::int64_t v) { return static_cast<double>(v) / nb; };
    const double ms = median(r.ms_per_beat);
    ms_sum += ms;
    std::printf("%5g %8.3f %7.1f %7.1f %6.1f %6.2f %6.2f %7.1f %6.1f %6.1f %8.4f %4s |", r.hr, ms,
                per(s.steps), per(s.rhs_evaluations), per(s.jacobian_evaluations),
                per(s.error_test_failures), per(s.nonlinear_convergence_failures),
                per(s.root_function_evaluations), per(s.events), per(s.reinitialisations),
                100 * r.max_rel, r.pass ? "PASS" : "FAIL");
    if (r.has_rk4)
      std::printf(" %7.3g %8.3f %6.2f%s\n", r.rk4.dt_s, r.rk4_ms_per_beat, r.rk4_ms_per_beat / ms,
                  r.rk4_pass ? "" : " (no dt passed)");
    else
      std::printf(" %7s %8s %6s\n", "-", "-", "-");
  }
  if (!rs.empty()) {
    const double mean_ms = ms_sum / static_cast<double>(rs.size());
    std::printf(
        "Extrapolated default study (5 HRs x 5050 beats, 2 threads) at the mean %.3f ms/beat of "
        "these HRs: %.1f s (goal <= 5 s)\n",
        mean_ms, mean_ms * 5 * 5050 / 2 / 1e3);
  }
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  CLI::App app{
      "afsim_bench: whole-run benchmark of afsim (ms/beat, solver work, accuracy, RK4 "
      "baseline); see BENCHMARKS.md"};
  app.add_option("--preset", o.preset, "Preset")->capture_default_str();
  app.add_option("--set", o.sets, "Parameter override KEY=VALUE (repeatable), as afsim --set");
  app.add_option("--hr", o.hrs, "Heart rates [bpm], comma-separated")
      ->delimiter(',')
      ->capture_default_str();
  app.add_option("--beats", o.beats, "Collected beats per run (after the preset transient)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--reps", o.reps, "Timed repetitions per HR (median reported)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--tighten", o.tighten, "Reference run: rtol and atol divided by this")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--accuracy", o.accuracy, "Relative tolerance of the accuracy checks")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_flag("!--no-rk4", o.rk4, "Skip the RK4 baseline");
  app.add_option("--rk4-beats", o.rk4_beats, "Collected beats of the RK4 baseline runs")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--rk4-dt", o.rk4_dts, "RK4 step sizes [s] to try in order, comma-separated")
      ->delimiter(',')
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  try {
    const Parameters p0 = load(o, o.hrs.empty() ? 75.0 : o.hrs.front());
    print_header(o, p0, argc, argv);
    std::vector<HrResult> results;
    for (double hr : o.hrs) {
      HrResult r;
      r.hr = hr;
      run_hr(o, r);
      results.push_back(std::move(r));
    }
    print_summary(results);
    std::printf("Load average at end: %s\n", load_average().c_str());
    std::printf("Peak memory (max RSS of this process, getrusage): %.1f MB (goal <= 64 MB)\n",
                peak_rss_mb());
  } catch (const std::exception& e) {
    std::cerr << "afsim_bench: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
