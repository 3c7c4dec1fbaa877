// Google Benchmark microbenchmarks of the model and of one beat through the integrator.
//
//   BM_Derivatives   Circulation::derivatives (the RHS) at a mid-systole state
//   BM_Jacobian      Circulation::jacobian at the same state
//   BM_Derived       Circulation::derived (what the root and quadrature functions call)
//   BM_Beat/<bpm>    one full beat of the anselmino2015-af preset (AF rhythm) through
//                    HeartIntegrator at <bpm>, state carried over from beat to beat; items =
//                    beats, counters = solver work per beat from HeartIntegrator::statistics()
//
// Run: build/bench/bench_model [--benchmark_filter=...] (see BENCHMARKS.md).
#include <benchmark/benchmark.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "afsim/input/config_loader.hpp"
#include "afsim/model/circulation.hpp"
#include "afsim/rhythm/beat_schedule.hpp"
#include "afsim/rhythm/rr_generator.hpp"
#include "afsim/simulation/heart_integrator.hpp"
#include "sample_at.hpp"

namespace {

using afsim::Beat;
using afsim::BeatMeasurements;
using afsim::BeatSchedule;
using afsim::Circulation;
using afsim::HeartIntegrator;
using afsim::kStateCount;
using afsim::kValveCount;
using afsim::LeafletState;
using afsim::Parameters;
using afsim::State;

Parameters preset_parameters(double hr_bpm) {
  afsim::ConfigRequest req;
  req.preset = "anselmino2015-af";
  req.overrides = {"rhythm.hr_bpm = " + std::to_string(hr_bpm)};
  return afsim::load_parameters(req);
}

using afsim::bench::SampleAt;

/// A state in the middle of ventricular contraction (tau = T_vcp / 2, aortic valve open) of
/// the first beat after the preset transient, with the leaflet states and beat drive there.
struct MidSystole {
  Parameters params;
  Circulation circ;
  State y{};
  afsim::BeatDrive drive{};
  double t_s = 0;
  std::array<LeafletState, kValveCount> leaflets{};

  MidSystole() : params(preset_parameters(75.0)), circ(params) {
    BeatSchedule schedule(params,
                          afsim::make_rr_generator(params.rhythm, params.simulation.seed, 0));
    HeartIntegrator integ(params);
    std::vector<BeatMeasurements> done;
    for (std::int64_t i = 0; i < params.simulation.transient_beats; ++i) {
      done.clear();
      integ.run_beat(schedule.next(), done);
    }
    const Beat beat = schedule.next();
    drive = beat.drive;
    t_s = beat.onset_s + 0.5 * beat.drive.ventricle.T_vcp_s;
    SampleAt sink(t_s);
    done.clear();
    integ.run_beat(beat, done, &sink, 1e-4);
    y = sink.state();
    leaflets = afsim::bench::leaflet_modes_of(circ, y);
  }
};

const MidSystole& mid_systole() {
  static const MidSystole m;
  return m;
}

std::string leaflet_label(const MidSystole& m) {
  std::string s = "leaflets(mi,ao,ti,po)=";
  for (std::size_t k = 0; k < kValveCount; ++k) {
    if (k) s += ',';
    switch (m.leaflets[k]) {
      case LeafletState::free:
        s += "free";
        break;
      case LeafletState::at_min:
        s += "min";
        break;
      case LeafletState::at_max:
        s += "max";
        break;
    }
  }
  return s;
}

void BM_Derivatives(benchmark::State& st) {
  const MidSystole& m = mid_systole();
  State dy{};
  for (auto _ : st) {
    m.circ.derivatives(m.t_s, m.y.data(), dy.data(), m.drive, m.leaflets);
    benchmark::DoNotOptimize(dy.data());
    benchmark::ClobberMemory();
  }
  st.SetItemsProcessed(st.iterations());
  st.SetLabel(leaflet_label(m));
}
BENCHMARK(BM_Derivatives);

void BM_Jacobian(benchmark::State& st) {
  const MidSystole& m = mid_systole();
  std::array<double, kStateCount * kStateCount> J{};
  for (auto _ : st) {
    m.circ.jacobian(m.t_s, m.y.data(), J.data(), m.drive, m.leaflets);
    benchmark::DoNotOptimize(J.data());
    benchmark::ClobberMemory();
  }
  st.SetItemsProcessed(st.iterations());
  st.SetLabel(leaflet_label(m));
}
BENCHMARK(BM_Jacobian);

void BM_Derived(benchmark::State& st) {
  const MidSystole& m = mid_systole();
  for (auto _ : st) {
    afsim::AlgebraicQuantities d = m.circ.derived(m.t_s, m.y.data(), m.drive);
    benchmark::DoNotOptimize(d);
  }
  st.SetItemsProcessed(st.iterations());
}
BENCHMARK(BM_Derived);

/// One integrator per heart rate, kept for the whole program so that successive benchmark
/// runs continue the same AF sequence (the state is carried over from beat to beat).
struct BeatRunner {
  Parameters params;
  BeatSchedule schedule;
  HeartIntegrator integ;
  std::vector<BeatMeasurements> done;

  explicit BeatRunner(double hr_bpm)
      : params(preset_parameters(hr_bpm)),
        schedule(params, afsim::make_rr_generator(params.rhythm, params.simulation.seed, 0)),
        integ(params) {
    for (std::int64_t i = 0; i < params.simulation.transient_beats; ++i) run();
  }
  void run() {
    done.clear();
    integ.run_beat(schedule.next(), done);
  }
};

BeatRunner& runner(int hr_bpm) {
  static std::map<int, std::unique_ptr<BeatRunner>> runners;
  auto& r = runners[hr_bpm];
  if (!r) r = std::make_unique<BeatRunner>(static_cast<double>(hr_bpm));
  return *r;
}

void BM_Beat(benchmark::State& st) {
  BeatRunner& r = runner(static_cast<int>(st.range(0)));
  const afsim::SolverStatistics before = r.integ.statistics();
  const double t0 = r.integ.time_s();
  for (auto _ : st) r.run();
  const afsim::SolverStatistics after = r.integ.statistics();
  using benchmark::Counter;
  auto per_beat = [](std::int64_t v) {
    return Counter(static_cast<double>(v), Counter::kAvgIterations);
  };
  st.SetItemsProcessed(st.iterations());
  st.counters["steps/beat"] = per_beat(after.steps - before.steps);
  st.counters["rhs/beat"] = per_beat(after.rhs_evaluations - before.rhs_evaluations);
  st.counters["jac/beat"] = per_beat(after.jacobian_evaluations - before.jacobian_evaluations);
  st.counters["etf/beat"] = per_beat(after.error_test_failures - before.error_test_failures);
  st.counters["events/beat"] = per_beat(after.events - before.events);
  st.counters["RR_s"] = Counter(r.integ.time_s() - t0, Counter::kAvgIterations);
}
BENCHMARK(BM_Beat)->ArgName("bpm")->Arg(50)->Arg(75)->Arg(130)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
