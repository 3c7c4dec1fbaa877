#include "afsim/simulation/heart_integrator.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "afsim/model/jacobian_pattern.hpp"
#if AFSIM_WITH_CVODES
#include "afsim/solver/cvodes_stepper.hpp"
#endif
#include "afsim/solver/explicit_rk_method.hpp"
#include "afsim/solver/one_step_stepper.hpp"
#include "afsim/solver/rosenbrock_method.hpp"
#include "afsim/solver/static_sparse_newton_matrix.hpp"

namespace afsim {

HeartProblem::HeartProblem(const Parameters& p)
    : circulation(p),
      modes(LeafletStops::initial_modes(circulation)),
      impact_tolerance_rad(p.solver.atol * p.solver.state_scale.angle_rad) {}

void HeartProblem::events(double t_s, const double* y, double* g) {
  const AlgebraicQuantities d = circulation.derived(t_s, y, drive);
  LeafletStops::event_functions(circulation, modes, y, d, impact_tolerance_rad, g);
  BeatRecorder::event_functions(y, d, g + LeafletStops::kEventCount);
}

void HeartProblem::integrands(double t_s, const double* y, double* q) {
  BeatRecorder::integrands(y, circulation.derived(t_s, y, drive), q);
}

StepperSettings stepper_settings(const Parameters& p) {
  StepperSettings s;
  s.rtol = p.solver.rtol;
  s.atol.resize(kStateCount);
  for (std::size_t i = 0; i < kStateCount; ++i)
    s.atol[i] = p.solver.atol * typical_magnitude(p.solver.state_scale, i);
  s.max_step_s = p.solver.max_step_s;
  s.analytic_jacobian = p.solver.jacobian == JacobianMethod::analytic;
  return s;
}

namespace {
template <class Method>
using HeartOneStepStepper =
    OneStepStepper<Method, HeartProblem, kStateCount, HeartProblem::kEventCount,
                   BeatRecorder::kIntegrandCount>;
// The circulation's Newton matrix, analysed when compiling on its Jacobian's pattern.
using HeartNewtonMatrix = StaticSparseNewtonMatrix<kStateCount, CirculationJacobianPattern>;

}  // namespace

std::unique_ptr<Stepper> make_stepper(const Parameters& p, const StepperSettings& s,
                                      HeartProblem& problem, const State& y0) {
  switch (p.solver.method) {
    case SolverMethod::cvodes:
      break;
    case SolverMethod::rodas4:
      return std::make_unique<
          HeartOneStepStepper<RosenbrockMethod<kStateCount, Rodas4, HeartNewtonMatrix>>>(
          problem, s, 0.0, y0.data(), "Rodas4 (Hairer & Wanner), analytic Jacobian, sparse LU");
    case SolverMethod::rodas5p:
      return std::make_unique<
          HeartOneStepStepper<RosenbrockMethod<kStateCount, Rodas5P, HeartNewtonMatrix>>>(
          problem, s, 0.0, y0.data(), "Rodas5P (Steinebach 2023), analytic Jacobian, sparse LU");
    case SolverMethod::dopri5:
      return std::make_unique<HeartOneStepStepper<ExplicitRkMethod<kStateCount>>>(
          problem, s, 0.0, y0.data(), "Dormand-Prince 5(4), FSAL, PI control");
  }
#if AFSIM_WITH_CVODES
  return std::make_unique<CvodesStepper>(problem, s, 0.0, y0.data());
#else
  // A build without SUNDIALS (the WebAssembly one, docs/web.md) has the one-step methods only.
  throw SolverError(
      "solver.method = \"cvodes\" is not available in this build (no SUNDIALS; the WebAssembly "
      "build has rodas4, rodas5p and dopri5)");
#endif
}

HeartIntegrator::HeartIntegrator(const Parameters& p) : HeartIntegrator(p, StepperFactory{}) {}

HeartIntegrator::HeartIntegrator(const Parameters& p, const StepperFactory& factory)
    : params_(p),
      problem_(p),
      recorder_(p.simulation.closure, p.simulation.end_diastole),
      y_(problem_.circulation.initial_state()) {
  stepper_ = factory ? factory(problem_, y_) : make_stepper(p, stepper_settings(p), problem_, y_);
  if (!stepper_) throw SolverError("HeartIntegrator: the stepper factory made no stepper");
}

HeartIntegrator::~HeartIntegrator() = default;

void HeartIntegrator::fail(const std::string& what, const std::string& detail) const {
  std::ostringstream os;
  os.precision(6);
  // beat_index_ counts from 0 over every simulated beat; messages count from 1.
  os << what << " at simulated beat " << beat_index_ + 1
     << " (transient beats included), t = " << t_ << " s";
  if (!detail.empty()) os << " (" << detail << ")";
  os << "; state:";
  const auto& names = state_names();
  for (std::size_t i = 0; i < kStateCount; ++i) os << ' ' << names[i] << '=' << y_[i];
  throw SolverError(os.str());
}

SolverStatistics HeartIntegrator::statistics() const {
  SolverStatistics s = stepper_->statistics();
  s.events += events_;
  return s;
}

void HeartIntegrator::take_integrals() {
  stepper_->take_integrals(integrals_.data());
  recorder_.add_integrals(integrals_.data());
}

void HeartIntegrator::handle_roots(std::vector<BeatMeasurements>& completed) {
  ++events_;
  const int* r = stepper_->root_directions();
  const AlgebraicQuantities d = problem_.circulation.derived(t_, y_.data(), problem_.drive);
  const LeafletTransitions moved =
      LeafletStops::apply(problem_.circulation, problem_.modes, r, y_.data(), d);
  // Pressures and volumes do not depend on the leaflet angles, so d still describes the state
  // after an impact reset theta and omega.
  for (const ValveId v : {ValveId::mitral, ValveId::aortic})
    if (moved.closed[static_cast<std::size_t>(v)]) recorder_.leaflet_closed(v, t_, y_.data(), d);
  recorder_.events(r + LeafletStops::kEventCount, t_, y_.data(), d, completed);
  if (moved.any) {
    // Restart at every switch. An impact makes omega jump; a release keeps the right-hand side
    // continuous in principle, but a multistep history past the root was computed with the
    // leaflet held (continuing on it made CVODE's error test fail down to h ~ 1e-9 s).
    take_integrals();
    stepper_->reset(t_, y_.data());
  }
}

void HeartIntegrator::run_beat(const Beat& beat, std::vector<BeatMeasurements>& completed,
                               TraceSink* trace, double trace_dt_s) {
  beat_index_ = beat.index;
  problem_.drive = beat.drive;
  t_ = beat.onset_s;
  const double t_end = beat.onset_s + beat.rr_s;
  {
    const AlgebraicQuantities d = problem_.circulation.derived(t_, y_.data(), problem_.drive);
    recorder_.begin_beat(beat.onset_s, beat.rr_s, y_.data(), d);
    if (t_ == 0.0) LeafletStops::release_pushed(problem_.circulation, problem_.modes, d);
  }
  // The right-hand side is continuous across the onset unless the previous beat was shorter
  // than its own contraction and relaxation.
  if (!activation_finished_ || t_ == 0.0) stepper_->reset(t_, y_.data());
  activation_finished_ = beat.drive.ventricle.T_vcp_s + beat.drive.ventricle.T_vrp_s <= beat.rr_s;
  stepper_->set_stop_time(t_end);

  const std::int64_t steps_at_onset = stepper_->statistics().steps;
  // Sample k of the beat is at onset + k dt (no accumulated rounding), for onset + k dt
  // < t_end - dt/2, so a beat boundary never gets two samples.
  std::int64_t k_sample = 0;
  double next_sample = beat.onset_s;
  const double last_sample = t_end - 0.5 * trace_dt_s;
  while (true) {
    // Samples due now are taken from the current state: a stepper cannot be asked for an
    // output time that is not ahead of its current time.
    while (trace && next_sample <= t_ + 1e-12 && next_sample < last_sample) {
      AlgebraicQuantities d;
      State dy{};
      problem_.circulation.derivatives(t_, y_.data(), dy.data(), problem_.drive, problem_.modes,
                                       &d);
      trace->sample(next_sample, y_, d);
      next_sample = beat.onset_s + static_cast<double>(++k_sample) * trace_dt_s;
    }
    if (trace && next_sample >= last_sample) next_sample = t_end;
    const double tout = trace ? std::min(next_sample, t_end) : t_end;
    // The beat's calls (one per root and trace sample) share solver.max_steps_per_beat.
    const std::int64_t used = stepper_->statistics().steps - steps_at_onset;
    const AdvanceResult result = stepper_->advance(tout, params_.solver.max_steps_per_beat - used);
    t_ = stepper_->t();
    std::copy(stepper_->y(), stepper_->y() + kStateCount, y_.begin());
    if (result == AdvanceResult::step_limit) {
      // The stepper's own detail counts the steps of its last call only (the beat's calls share
      // the budget), so the message gives the beat's count and where the beat was to end.
      std::ostringstream os, detail;
      os << "more than solver.max_steps_per_beat = " << params_.solver.max_steps_per_beat
         << " solver steps in one beat";
      detail << method_name() << ": " << stepper_->statistics().steps - steps_at_onset
             << " steps since the beat's onset at t = " << beat.onset_s
             << " s, which was to end at t = " << t_end << " s";
      fail(os.str(), detail.str());
    }
    if (result == AdvanceResult::failure) fail("solver failed", stepper_->failure_detail());
    if (result == AdvanceResult::root) {
      handle_roots(completed);
      continue;
    }
    if (t_ >= t_end) break;
  }
  t_ = t_end;
  take_integrals();
  for (double v : y_)
    if (!std::isfinite(v)) fail("non-finite state after beat", "");
  recorder_.end_beat(y_.data(), problem_.circulation.derived(t_, y_.data(), problem_.drive),
                     completed);
}

void HeartIntegrator::finish(std::vector<BeatMeasurements>& completed) {
  recorder_.finish(completed);
}

}  // namespace afsim
