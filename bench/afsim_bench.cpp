// afsim_bench: whole-run benchmark of the speed goal, every integration method in one run
// (see BENCHMARKS.md).
//
// For each heart rate (default 50, 75, 130 bpm) of the preset (default anselmino2015-af, AF):
//   1. one reference run: CVODES at its validated setting (rtol 1e-5, atol 3e-6) divided by
//      --tighten (100),
//      same seed; its per-beat records are kept for the RK4 comparison (step 3);
//   2. --reps rounds of timed runs of run_simulation (transient + N beats), one run of every
//      method of --methods per round (interleaved, so that the machine's drift hits every method
//      alike), each method at its --method-tol tolerances: ms per simulated beat =
//      wall_seconds / (transient + N), median of the rounds; solver work per beat from
//      RunSummary::solver, divided by the same beat count; accuracy = max over the 29 indexes of
//      |mean - mean_ref| / |mean_ref|, PASS if below --accuracy (0.1 %); speed relative to the
//      cvodes row of the same run;
//   3. the speed baseline: fixed-step classical RK4 (rk4_method.hpp) through OneStepStepper,
//      HeartIntegrator and run_simulation (RunOptions::stepper_factory), so that it measures the
//      same 29 indexes with the same events, on the first --rk4-beats collected beats, for each
//      dt of --rk4-dt in turn until its worst mean index is within --accuracy of the reference's
//      means over the same beats.
// Then a Markdown summary table (one row per HR and method) under the exact command line, the
// hardware, version, date, load, and the peak RSS of the process.
#include <sys/resource.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "afsim/analysis/index_catalog.hpp"
#include "afsim/input/config_loader.hpp"
#include "afsim/simulation/run.hpp"
#include "afsim/solver/one_step_stepper.hpp"
#include "afsim/version.hpp"
#include "rejection_causes.hpp"
#include "rk4_method.hpp"
#include "run_environment.hpp"

namespace {

using namespace afsim::bench;  // NOLINT: the run_environment helpers

using afsim::kIndexCount;
using afsim::Parameters;
using afsim::RunSummary;
using afsim::SolverMethod;

std::optional<SolverMethod> method_from_name(const std::string& name) {
  for (const auto& [n, m] : afsim::kSolverMethods)  // every solver.method of the schema
    if (name == n) return m;
  return std::nullopt;
}

/// One method of --methods with the tolerances it runs at (0: the preset's).
struct MethodSetting {
  std::string name;
  SolverMethod method = SolverMethod::cvodes;
  double rtol = 0, atol = 0;
};

struct Options {
  std::string preset = "anselmino2015-af";
  std::vector<std::string> sets;
  std::vector<double> hrs = {50, 75, 130};
  std::int64_t beats = 500;
  int reps = 3;
  double tighten = 100;
  double accuracy = 1e-3;
  std::vector<std::string> methods = {"cvodes", "rodas4", "rodas5p", "dopri5"};
  std::vector<std::string> method_tols;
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
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::string join(const std::vector<double>& v, const char* format) {
  std::string s;
  for (double x : v) s += (s.empty() ? "" : " ") + fmt(format, x);
  return s;
}

Parameters load(const Options& o, double hr) {
  afsim::ConfigRequest req;
  req.preset = o.preset;
  req.overrides.push_back("rhythm.hr_bpm = " + fmt("%.17g", hr));
  req.overrides.push_back("simulation.beats = " + std::to_string(o.beats));
  for (const auto& s : o.sets) req.overrides.push_back(s);
  return afsim::load_parameters(req);
}

/// CVODES's validated setting (docs/model-choices.md item 10): the reference runs at these
/// divided by --tighten, and cvodes and dopri5 run at them unless --method-tol says otherwise.
/// The preset's tolerances (rtol = atol = 1e-4) are Rodas4's.
constexpr double kCvodesRtol = 1e-5;
constexpr double kCvodesAtol = 3e-6;

/// --methods and --method-tol into settings; the preset's tolerances fill the zeros.
std::vector<MethodSetting> method_settings(const Options& o, const Parameters& p0) {
  std::vector<MethodSetting> out;
  for (const auto& name : o.methods) {
    const auto m = method_from_name(name);
    if (!m) throw std::invalid_argument("--methods: unknown method '" + name + "'");
    MethodSetting s{name, *m, 0, 0};
    // Rosenbrock methods: rtol = atol = 1e-4; CVODES and DOPRI5: CVODES's validated setting;
    // unless --method-tol says otherwise.
    if (*m == SolverMethod::rodas4 || *m == SolverMethod::rodas5p) s.rtol = s.atol = 1e-4;
    if (*m == SolverMethod::cvodes || *m == SolverMethod::dopri5) {
      s.rtol = kCvodesRtol;
      s.atol = kCvodesAtol;
    }
    out.push_back(s);
  }
  for (const auto& spec : o.method_tols) {
    const auto eq = spec.find('=');
    if (eq == std::string::npos)
      throw std::invalid_argument("--method-tol: expected METHOD=RTOL[:ATOL], got '" + spec + "'");
    const std::string name = spec.substr(0, eq);
    const std::string tols = spec.substr(eq + 1);
    const auto colon = tols.find(':');
    double rtol = 0, atol = 0;
    try {
      rtol = std::stod(tols.substr(0, colon));
      atol = colon == std::string::npos ? rtol : std::stod(tols.substr(colon + 1));
    } catch (const std::exception&) {
      throw std::invalid_argument("--method-tol: cannot read the tolerances of '" + spec + "'");
    }
    if (!(rtol > 0) || !(atol > 0))
      throw std::invalid_argument("--method-tol: tolerances must be positive in '" + spec + "'");
    bool found = false;
    for (auto& s : out) {
      if (s.name != name) continue;
      s.rtol = rtol;
      s.atol = atol;
      found = true;
    }
    if (!found) throw std::invalid_argument("--method-tol: '" + name + "' is not one of --methods");
  }
  for (auto& s : out) {
    if (s.rtol == 0) s.rtol = p0.solver.rtol;
    if (s.atol == 0) s.atol = p0.solver.atol;
  }
  return out;
}

Parameters with_method(Parameters p, const MethodSetting& m) {
  p.solver.method = m.method;
  p.solver.rtol = m.rtol;
  p.solver.atol = m.atol;
  return p;
}

double rel(double a, double ref) { return std::fabs(a - ref) / std::fabs(ref); }

/// Worst relative error of the 29 means against the reference's (a non-finite error is the
/// worst of all).
struct Accuracy {
  double max_rel = 0;
  std::size_t worst = 0;
  bool pass = false;
};

Accuracy accuracy(const std::array<double, kIndexCount>& means,
                  const std::array<double, kIndexCount>& ref, double tolerance) {
  Accuracy a;
  for (std::size_t i = 0; i < kIndexCount; ++i) {
    const double e = rel(means[i], ref[i]);
    if (!std::isfinite(e)) {
      a.max_rel = e;
      a.worst = i;
      return a;
    }
    if (e > a.max_rel) {
      a.max_rel = e;
      a.worst = i;
    }
  }
  a.pass = a.max_rel < tolerance;
  return a;
}

std::array<double, kIndexCount> means_of(const RunSummary& s) {
  std::array<double, kIndexCount> m{};
  for (std::size_t i = 0; i < kIndexCount; ++i) m[i] = s.indexes[i].mean;
  return m;
}

/// Means of the 29 indexes over the k first collected beats, as run_simulation forms them:
/// per-beat indexes over the beats where they are finite, temporal ones weighted by RR.
std::array<double, kIndexCount> prefix_means(const std::vector<afsim::BeatRecord>& recs,
                                             std::int64_t k) {
  std::array<double, kIndexCount> sum{}, weight{};
  for (std::size_t b = 0; b < recs.size() && static_cast<std::int64_t>(b) < k; ++b) {
    const auto& r = recs[b];
    for (std::size_t i = 0; i < kIndexCount; ++i) {
      if (afsim::index_catalog()[i].kind == afsim::IndexKind::temporal) {
        sum[i] += r.values[i] * r.rr_s;
        weight[i] += r.rr_s;
      } else if (std::isfinite(r.values[i])) {
        sum[i] += r.values[i];
        weight[i] += 1;
      }
    }
  }
  std::array<double, kIndexCount> m{};
  for (std::size_t i = 0; i < kIndexCount; ++i) m[i] = sum[i] / weight[i];
  return m;
}

std::string index_key(std::size_t i) { return std::string(afsim::index_catalog()[i].key); }

/// One row of the comparison: a method at its tolerances (or RK4 at one dt) at one HR.
struct MethodResult {
  std::string label;  ///< "cvodes", …, "rk4"
  std::string tolerances;
  std::int64_t simulated = 0;  ///< denominator of every per-beat figure
  std::int64_t collected = 0;
  std::vector<double> ms_per_beat;
  RunSummary run;  ///< the first timed run (the counters do not depend on the repetition)
  Accuracy acc;
  std::string error;  ///< non-empty: the method failed (what it said)
  /// Rejected attempts of the first round by cause (rejection_causes.hpp); one-step methods only.
  std::optional<std::array<std::int64_t, kRejectionCauseCount>> rejections_by_cause;
  /// ms/beat relative to cvodes: the median over the rounds of this method's run divided by
  /// the cvodes run of the same round (RK4, outside the rounds: by the cvodes median).
  double vs_cvodes = NAN;
  double ms() const { return median(ms_per_beat); }
  bool ok() const { return error.empty(); }
};

struct HrResult {
  double hr = 0;
  RunSummary ref;
  double ref_ms_per_beat = 0;
  std::vector<MethodResult> methods;
  std::optional<MethodResult> rk4;  ///< the last dt tried (the first that passed, if any)
  const MethodResult* cvodes() const {
    for (const auto& m : methods)
      if (m.label == "cvodes" && m.ok()) return &m;
    return nullptr;
  }
  double cvodes_ms() const { return cvodes() ? cvodes()->ms() : NAN; }
};

/// Fills vs_cvodes of every method from the rounds of the same HR (paired by round, so that a
/// drift of the machine between rounds cancels).
void pair_with_cvodes(HrResult& r) {
  const MethodResult* cv = r.cvodes();
  for (auto& m : r.methods) {
    if (!cv || !m.ok() || m.ms_per_beat.size() != cv->ms_per_beat.size()) continue;
    std::vector<double> ratios;
    for (std::size_t k = 0; k < m.ms_per_beat.size(); ++k)
      ratios.push_back(m.ms_per_beat[k] / cv->ms_per_beat[k]);
    m.vs_cvodes = median(ratios);
  }
}

std::string rk4_tolerances(double dt) { return "dt " + fmt("%g", dt) + " s"; }

std::unique_ptr<afsim::Stepper> make_rk4_stepper(const Parameters& p, double dt_s,
                                                 afsim::HeartProblem& problem,
                                                 const afsim::State& y0) {
  using Rk4Stepper =
      afsim::OneStepStepper<ClassicalRk4Method<afsim::kStateCount>, afsim::HeartProblem,
                            afsim::kStateCount, afsim::HeartProblem::kEventCount,
                            afsim::BeatRecorder::kIntegrandCount>;
  afsim::StepperSettings s = afsim::stepper_settings(p);
  s.max_step_s = dt_s;  // the fixed step of ClassicalRk4Method
  return std::make_unique<Rk4Stepper>(problem, s, 0.0, y0.data(),
                                      "classical RK4, fixed step " + fmt("%g", dt_s) + " s");
}

void print_header(const Options& o, const Parameters& p0, const std::vector<MethodSetting>& ms,
                  int argc, char** argv) {
  std::cout << "afsim_bench: whole-run benchmark, every method in one run (BENCHMARKS.md)\n"
            << "  version   afsim " << afsim::version_text() << "\n"
            << "  date      " << utc_now() << "\n"
            << "  command   " << command_line(argc, argv) << "\n"
            << "  hardware  " << hardware_line() << ", load average " << load_average()
            << " at start\n"
            << "  preset    " << o.preset << ", rhythm " << afsim::to_string(p0.rhythm.kind)
            << ", seed " << p0.simulation.seed << ", " << p0.simulation.transient_beats
            << " transient + " << p0.simulation.beats << " collected beats, " << o.reps
            << " round(s) of every method, single thread\n";
  for (const auto& m : ms)
    std::cout << "  method    " << m.name << ": rtol " << fmt("%g", m.rtol) << ", atol "
              << fmt("%g", m.atol) << "\n";
  std::cout << "  reference cvodes: rtol " << fmt("%g", kCvodesRtol / o.tighten) << ", atol "
            << fmt("%g", kCvodesAtol / o.tighten) << " (CVODES's validated setting, "
            << fmt("%g", o.tighten) << "x tighter), same seed, one per HR\n";
  for (const auto& s : o.sets) std::cout << "  --set     " << s << "\n";
  std::cout << "  atol is x solver.state_scale; ms/beat = wall of run_simulation / (transient + "
               "collected beats); work counters per the same beat count\n\n";
}

void print_method_row(const MethodResult& m) {
  if (!m.ok()) {
    std::printf("  %-8s %-24s FAILED: %s\n", m.label.c_str(), m.tolerances.c_str(),
                m.error.c_str());
    return;
  }
  const double nb = static_cast<double>(m.simulated);
  const auto& s = m.run.solver;
  auto per = [nb](std::int64_t v) { return static_cast<double>(v) / nb; };
  std::printf(
      "  %-8s %-24s %8.3f %6.2f %8.1f %7.2f %8.1f %6.1f %6.2f %7.1f %6.1f %6.1f %9.4f %-9s %s  "
      "[%s]\n",
      m.label.c_str(), m.tolerances.c_str(), m.ms(), m.vs_cvodes, per(s.steps),
      per(s.error_test_failures), per(s.rhs_evaluations), per(s.jacobian_evaluations),
      per(s.nonlinear_convergence_failures), per(s.root_function_evaluations), per(s.events),
      per(s.reinitialisations), 100 * m.acc.max_rel, index_key(m.acc.worst).c_str(),
      m.acc.pass ? "PASS" : "FAIL", join(m.ms_per_beat, "%.3f").c_str());
}

void print_row_legend() {
  std::printf("  %-8s %-24s %8s %6s %8s %7s %8s %6s %6s %7s %6s %6s %9s %-9s %s  %s\n", "method",
              "tolerances", "ms/beat", "/cv", "steps", "rej", "rhs", "jac", "ncf", "g", "events",
              "reinit", "max_err%", "(index)", "acc", "[ms/beat of each run]");
}

/// Rejected attempts per simulated beat by cause, one line per one-step method.
void print_rejection_causes(const std::vector<MethodResult>& methods) {
  std::printf("  rejected attempts per beat by cause (bench/rejection_causes.hpp):");
  for (std::string_view name : kRejectionCauseNames) std::printf(" %s", std::string(name).c_str());
  std::printf("\n");
  for (const auto& m : methods) {
    if (!m.ok() || !m.rejections_by_cause) continue;
    std::printf("    %-8s", m.label.c_str());
    for (std::int64_t c : *m.rejections_by_cause)
      std::printf(" %7.2f", static_cast<double>(c) / static_cast<double>(m.simulated));
    std::printf("\n");
  }
}

void run_hr(const Options& o, const std::vector<MethodSetting>& settings, HrResult& r) {
  const Parameters p = load(o, r.hr);
  const std::int64_t simulated = p.simulation.transient_beats + p.simulation.beats;

  // The reference: CVODES at its validated setting / tighten, whatever solver.method says.
  Parameters pref = p;
  pref.solver.method = SolverMethod::cvodes;
  pref.solver.rtol = kCvodesRtol / o.tighten;
  pref.solver.atol = kCvodesAtol / o.tighten;
  std::vector<afsim::BeatRecord> recs;
  recs.reserve(static_cast<std::size_t>(p.simulation.beats));
  afsim::RunOptions ropt;
  ropt.on_beat = [&recs](const afsim::BeatRecord& b) { recs.push_back(b); };
  r.ref = afsim::run_simulation(pref, ropt);
  r.ref_ms_per_beat = 1e3 * r.ref.wall_seconds / static_cast<double>(simulated);
  const auto ref_means = means_of(r.ref);

  for (const auto& m : settings) {
    MethodResult res;
    res.label = m.name;
    res.tolerances = "rtol " + fmt("%g", m.rtol) + ", atol " + fmt("%g", m.atol);
    res.simulated = simulated;
    res.collected = p.simulation.beats;
    r.methods.push_back(res);
  }
  for (int rep = 0; rep < o.reps; ++rep) {
    for (std::size_t k = 0; k < settings.size(); ++k) {
      MethodResult& res = r.methods[k];
      if (!res.ok()) continue;
      try {
        const Parameters pm = with_method(p, settings[k]);
        RejectionCauses causes;
        afsim::RunOptions opt;
        if (pm.solver.method != SolverMethod::cvodes)
          opt.stepper_factory = [&pm, &causes](afsim::HeartProblem& problem,
                                               const afsim::State& y0) {
            afsim::StepperSettings ss = afsim::stepper_settings(pm);
            ss.rejection_observer = &causes;
            causes.watch(&problem);
            return afsim::make_stepper(pm, ss, problem, y0);
          };
        const RunSummary s = afsim::run_simulation(pm, opt);
        res.ms_per_beat.push_back(1e3 * s.wall_seconds / static_cast<double>(simulated));
        if (rep == 0) {
          res.run = s;
          res.acc = accuracy(means_of(s), ref_means, o.accuracy);
          if (pm.solver.method != SolverMethod::cvodes) res.rejections_by_cause = causes.counts();
        }
      } catch (const std::exception& e) {
        res.error = e.what();
      }
    }
  }

  pair_with_cvodes(r);
  std::printf("HR %g bpm: reference (cvodes, %gx tighter) ms/beat %.3f, %.1f steps/beat\n", r.hr,
              o.tighten, r.ref_ms_per_beat,
              static_cast<double>(r.ref.solver.steps) / static_cast<double>(simulated));
  print_row_legend();
  for (const auto& m : r.methods) print_method_row(m);
  print_rejection_causes(r.methods);
  std::fflush(stdout);

  if (!o.rk4) return;
  const std::int64_t k = std::min(o.rk4_beats, p.simulation.beats);
  const auto ref_k = prefix_means(recs, k);
  std::printf(
      "  RK4 baseline (rk4_method.hpp through OneStepStepper), first %lld collected beats, "
      "against the reference over the same beats:\n",
      static_cast<long long>(k));
  Parameters p4 = p;
  p4.simulation.beats = k;
  for (double dt : o.rk4_dts) {
    // A fixed step needs RR / dt steps per beat (one more per restart at an event).
    p4.solver.max_steps_per_beat =
        std::max(p.solver.max_steps_per_beat, static_cast<std::int64_t>(std::ceil(10.0 / dt)));
    MethodResult res;
    res.label = "rk4";
    res.tolerances = rk4_tolerances(dt);
    res.simulated = p4.simulation.transient_beats + k;
    res.collected = k;
    afsim::RunOptions opt;
    opt.stepper_factory = [&p4, dt](afsim::HeartProblem& problem, const afsim::State& y0) {
      return make_rk4_stepper(p4, dt, problem, y0);
    };
    try {
      res.run = afsim::run_simulation(p4, opt);
      res.ms_per_beat.push_back(1e3 * res.run.wall_seconds / static_cast<double>(res.simulated));
      res.acc = accuracy(means_of(res.run), ref_k, o.accuracy);
      res.vs_cvodes = res.ms() / r.cvodes_ms();
    } catch (const std::exception& e) {
      res.error = e.what();
    }
    print_method_row(res);
    std::fflush(stdout);
    r.rk4 = res;
    if (res.ok() && res.acc.pass) {
      if (dt == o.rk4_dts.front())
        std::printf(
            "    (the first dt tried passed: a coarser step may pass too, e.g. --rk4-dt "
            "2e-4,1e-4,5e-5)\n");
      break;
    }
  }
}

void print_markdown_row(double hr, const MethodResult& m, std::int64_t beats) {
  if (!m.ok()) {
    std::printf("| %g | %s | %s | failed: %s | | | | | | | |\n", hr, m.label.c_str(),
                m.tolerances.c_str(), m.error.c_str());
    return;
  }
  const double nb = static_cast<double>(m.simulated);
  const auto& s = m.run.solver;
  auto per = [nb](std::int64_t v) { return static_cast<double>(v) / nb; };
  const std::string label =
      m.collected == beats ? m.label : m.label + " (" + std::to_string(m.collected) + " beats)";
  std::printf(
      "| %g | %s | %s | %s | **%.3f** | %.2f | %.1f | %.2f | %.1f | %.1f | %.4f %% (%s) %s |\n", hr,
      label.c_str(), m.tolerances.c_str(), join(m.ms_per_beat, "%.3f").c_str(), m.ms(), m.vs_cvodes,
      per(s.steps), per(s.error_test_failures), per(s.rhs_evaluations), per(s.jacobian_evaluations),
      100 * m.acc.max_rel, index_key(m.acc.worst).c_str(), m.acc.pass ? "PASS" : "FAIL");
}

void print_summary(const Options& o, const std::vector<HrResult>& rs, int argc, char** argv) {
  std::printf(
      "\nSummary (Markdown; per simulated beat; goal: <= 0.4 ms/beat at 75 bpm, indexes within "
      "%g %%; vs cvodes = median over the rounds of ms/beat / the cvodes run of the same round; "
      "rk4: / the cvodes median)\n\n",
      100 * o.accuracy);
  std::printf("`%s`\n\n", command_line(argc, argv).c_str());
  std::printf(
      "| HR [bpm] | method | tolerances | ms/beat (each round) | median ms/beat | vs cvodes | "
      "steps/beat | rejected/beat | RHS/beat | Jac/beat | max index error vs ref |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const auto& r : rs) {
    for (const auto& m : r.methods) print_markdown_row(r.hr, m, o.beats);
    if (r.rk4) print_markdown_row(r.hr, *r.rk4, o.beats);
  }
  if (rs.empty()) return;
  std::printf(
      "\nExtrapolated default study (5 HRs x 5050 beats, 2 threads) at the mean ms/beat of these "
      "HRs (goal <= 5 s):");
  for (std::size_t k = 0; k < rs.front().methods.size(); ++k) {
    double sum = 0;
    for (const auto& r : rs) sum += r.methods[k].ok() ? r.methods[k].ms() : NAN;
    const double mean_ms = sum / static_cast<double>(rs.size());
    std::printf(" %s %.1f s;", rs.front().methods[k].label.c_str(), mean_ms * 5 * 5050 / 2 / 1e3);
  }
  std::printf("\n");
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  CLI::App app{
      "afsim_bench: whole-run benchmark of afsim, every integration method in one run (ms/beat, "
      "solver work, accuracy against one CVODES reference, RK4 baseline); see BENCHMARKS.md"};
  app.add_option("--preset", o.preset, "Preset")->capture_default_str();
  app.add_option("--set", o.sets, "Parameter override KEY=VALUE (repeatable), as afsim --set");
  app.add_option("--hr", o.hrs, "Heart rates [bpm], comma-separated")
      ->delimiter(',')
      ->capture_default_str();
  app.add_option("--beats", o.beats, "Collected beats per run (after the preset transient)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--reps", o.reps, "Timed rounds of every method per HR (median reported)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--methods", o.methods, "Methods to compare, comma-separated")
      ->delimiter(',')
      ->check(CLI::IsMember({"cvodes", "rodas4", "rodas5p", "dopri5"}))
      ->capture_default_str();
  app.add_option("--method-tol", o.method_tols,
                 "METHOD=RTOL[:ATOL] (repeatable; ATOL defaults to RTOL; atol is x "
                 "solver.state_scale). Defaults: rodas4, rodas5p 1e-4; cvodes, dopri5 1e-5:3e-6 "
                 "(CVODES's validated setting)");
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
    const std::vector<MethodSetting> settings = method_settings(o, p0);
    print_header(o, p0, settings, argc, argv);
    std::vector<HrResult> results;
    for (double hr : o.hrs) {
      HrResult r;
      r.hr = hr;
      run_hr(o, settings, r);
      results.push_back(std::move(r));
    }
    print_summary(o, results, argc, argv);
    std::printf("Load average at end: %s\n", load_average().c_str());
    std::printf("Peak memory (max RSS of this process, getrusage): %.1f MB (goal <= 64 MB)\n",
                peak_rss_mb());
  } catch (const std::exception& e) {
    std::cerr << "afsim_bench: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
