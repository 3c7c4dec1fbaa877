// Google Benchmark microbenchmarks of the linear algebra of one Rosenbrock (Rodas4) step
// attempt at N = kStateCount = 22: form the Newton matrix I / (gamma h) - J, factor it, and
// solve with it once per stage (Rodas4 has 6 stages, so 6 solves), with the two Newton-matrix
// solvers of solver/rosenbrock_method.hpp:
//
//   BM_NewtonStep<StaticSparseSolver>  StaticSparseNewtonMatrix<22, CirculationJacobianPattern>
//                                (the circulation's default): the pattern known when compiling,
//                                straight-line elimination and solves, partial-pivoting fallback
//   BM_NewtonStep<SparseSolver>  SparseNewtonMatrix<22>: the pattern analysed at run time, static
//                                pivots in a short-chain order, partial-pivoting fallback
//   BM_NewtonStep<DenseLuSolver> DenseLuNewtonMatrix<22>: the project's DenseLu<N> (skips zeros)
//   BM_NewtonStep<EigenSolver>   EigenNewtonMatrix<22>: Eigen::PartialPivLU, fixed size
//   BM_Factor<...>           form + factor only
//   BM_Solve<...>            one solve only
//
// J is the circulation's analytic Jacobian (Circulation::jacobian) at a mid-systole state of
// the anselmino2015-af preset (as in bench_model.cpp), so the matrix has the real sparsity;
// gamma h = 0.25 * 1e-3 s.
//
// Run: build/bench/bench_linear_algebra [--benchmark_filter=...] (see BENCHMARKS.md).
#include <benchmark/benchmark.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "afsim/input/config_loader.hpp"
#include "afsim/model/circulation.hpp"
#include "afsim/model/jacobian_pattern.hpp"
#include "afsim/rhythm/beat_schedule.hpp"
#include "afsim/rhythm/rr_generator.hpp"
#include "afsim/simulation/heart_integrator.hpp"
#include "afsim/solver/rosenbrock_method.hpp"
#include "afsim/solver/sparse_newton_matrix.hpp"
#include "afsim/solver/static_sparse_newton_matrix.hpp"
#include "sample_at.hpp"

namespace {

using afsim::kStateCount;
using afsim::kValveCount;
using afsim::LeafletState;
using afsim::State;

constexpr double kGammaH_s = 0.25 * 1e-3;
constexpr int kSolvesPerStep = 6;  // Rodas4 stages

using afsim::bench::SampleAt;

/// The circulation's Jacobian (row-major) in the middle of ventricular contraction of the
/// first beat after the preset transient (the state of bench_model.cpp's MidSystole).
struct MidSystoleJacobian {
  std::array<double, kStateCount * kStateCount> J{};
  int nonzeros = 0;

  MidSystoleJacobian() {
    afsim::ConfigRequest req;
    req.preset = "anselmino2015-af";
    req.overrides = {"rhythm.hr_bpm = 75"};
    const afsim::Parameters params = afsim::load_parameters(req);
    const afsim::Circulation circ(params);
    afsim::BeatSchedule schedule(
        params, afsim::make_rr_generator(params.rhythm, params.simulation.seed, 0));
    afsim::HeartIntegrator integ(params);
    std::vector<afsim::BeatMeasurements> done;
    for (std::int64_t i = 0; i < params.simulation.transient_beats; ++i) {
      done.clear();
      integ.run_beat(schedule.next(), done);
    }
    const afsim::Beat beat = schedule.next();
    const double t_s = beat.onset_s + 0.5 * beat.drive.ventricle.T_vcp_s;
    SampleAt sink(t_s);
    done.clear();
    integ.run_beat(beat, done, &sink, 1e-4);
    const State& y = sink.state();
    const auto leaflets = afsim::bench::leaflet_modes_of(circ, y);
    circ.jacobian(t_s, y.data(), J.data(), beat.drive, leaflets);
    for (double v : J) nonzeros += (v != 0.0);
  }
};

const MidSystoleJacobian& jacobian() {
  static const MidSystoleJacobian j;
  return j;
}

/// A right-hand side of the size of the model's stage vectors.
std::array<double, kStateCount> stage_rhs() {
  std::array<double, kStateCount> b{};
  for (std::size_t i = 0; i < kStateCount; ++i) b[i] = std::sin(1.0 + static_cast<double>(i));
  return b;
}

template <class NewtonMatrix>
void BM_NewtonStep(benchmark::State& st) {
  const MidSystoleJacobian& jac = jacobian();
  NewtonMatrix m;
  const std::array<double, kStateCount> b0 = stage_rhs();
  std::array<double, kStateCount> b{};
  for (auto _ : st) {
    benchmark::DoNotOptimize(m.factor(jac.J.data(), 1.0 / kGammaH_s));
    for (int s = 0; s < kSolvesPerStep; ++s) {
      b = b0;
      m.solve(b.data());
      benchmark::DoNotOptimize(b.data());
    }
    benchmark::ClobberMemory();
  }
  st.SetItemsProcessed(st.iterations());
  st.SetLabel("factor+6 solves, J nonzeros=" + std::to_string(jac.nonzeros) + "/" +
              std::to_string(kStateCount * kStateCount));
}

template <class NewtonMatrix>
void BM_Factor(benchmark::State& st) {
  const MidSystoleJacobian& jac = jacobian();
  NewtonMatrix m;
  for (auto _ : st) {
    benchmark::DoNotOptimize(m.factor(jac.J.data(), 1.0 / kGammaH_s));
    benchmark::ClobberMemory();
  }
  st.SetItemsProcessed(st.iterations());
}

template <class NewtonMatrix>
void BM_Solve(benchmark::State& st) {
  const MidSystoleJacobian& jac = jacobian();
  NewtonMatrix m;
  if (!m.factor(jac.J.data(), 1.0 / kGammaH_s)) st.SkipWithError("singular Newton matrix");
  const std::array<double, kStateCount> b0 = stage_rhs();
  std::array<double, kStateCount> b{};
  for (auto _ : st) {
    b = b0;
    m.solve(b.data());
    benchmark::DoNotOptimize(b.data());
    benchmark::ClobberMemory();
  }
  st.SetItemsProcessed(st.iterations());
}

using StaticSparseSolver =
    afsim::StaticSparseNewtonMatrix<kStateCount, afsim::CirculationJacobianPattern>;
using SparseSolver = afsim::SparseNewtonMatrix<kStateCount>;
using DenseLuSolver = afsim::DenseLuNewtonMatrix<kStateCount>;
using EigenSolver = afsim::EigenNewtonMatrix<kStateCount>;
BENCHMARK_TEMPLATE(BM_NewtonStep, StaticSparseSolver);
BENCHMARK_TEMPLATE(BM_NewtonStep, SparseSolver);
BENCHMARK_TEMPLATE(BM_NewtonStep, DenseLuSolver);
BENCHMARK_TEMPLATE(BM_NewtonStep, EigenSolver);
BENCHMARK_TEMPLATE(BM_Factor, StaticSparseSolver);
BENCHMARK_TEMPLATE(BM_Factor, SparseSolver);
BENCHMARK_TEMPLATE(BM_Factor, DenseLuSolver);
BENCHMARK_TEMPLATE(BM_Factor, EigenSolver);
BENCHMARK_TEMPLATE(BM_Solve, StaticSparseSolver);
BENCHMARK_TEMPLATE(BM_Solve, SparseSolver);
BENCHMARK_TEMPLATE(BM_Solve, DenseLuSolver);
BENCHMARK_TEMPLATE(BM_Solve, EigenSolver);

}  // namespace

BENCHMARK_MAIN();
