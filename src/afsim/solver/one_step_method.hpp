#pragma once
// What every one-step method of solver/ has in common (Rosenbrock, explicit Runge-Kutta):
// the system it integrates, its settings, its work counters, the error norm and the outcome
// of a step. A method knows nothing of valves, beats or observers: it advances y' = f(t, y)
// one accepted step at a time, offers a dense output on that step, and can be restarted from
// a new state (after an event changed the system) keeping its proposed step size. Naming: a
// *Method (RosenbrockMethod, ExplicitRkMethod) is one of these; a Stepper (stepper.hpp) is the
// seam the simulation drives, and OneStepStepper (one_step_stepper.hpp) makes a Stepper of a
// method by adding event location and integrals.
//
// Method shape (the concept OneStepMethod below; N is the state count, fixed at compile time):
//   explicit Method(const OneStepSettings<N>&);
//   void reset(double t, const double* y);        // start or restart here; no history is kept
//                                                 // (a one-step method needs none); keeps the
//                                                 // proposed step size if one exists
//   StepStatus step(System& sys, double t_limit); // one accepted step (rejections are retried
//                                                 // inside), never past t_limit, ending exactly
//                                                 // at t_limit when it reaches it
//   double t() const; double t_previous() const;  // end and start of the last accepted step
//   const double* y() const;                      // state at t()
//   void dense(double t, double* y_out) const;    // interpolant on [t_previous(), t()]
//   double proposed_step() const;                 // step size the controller proposes next
//   const OneStepCounters& counters() const;
#include <array>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <cstdint>

#include "afsim/solver/rejection_observer.hpp"

namespace afsim {

/// y' = f(t, y): `rhs` writes dy/dt for the N states.
template <class S>
concept OdeSystem = requires(S& s, double t, const double* y, double* out) {
  {s.rhs(t, y, out)};
};

/// What a linearly implicit (Rosenbrock) method needs besides f: the Jacobian df/dy, written
/// row-major (J[i * N + j] = d f_i / d y_j), and df/dt at fixed y.
template <class S>
concept OdeSystemWithJacobian = OdeSystem<S> &&
    requires(S& s, double t, const double* y, double* out) {
  {s.jacobian(t, y, out)};
  {s.time_derivative(t, y, out)};
};

/// A system that gives f, J and df/dt at one (t, y) in one call (the start of a Rosenbrock
/// step), sharing what the three have in common; the method uses it when it exists.
template <class S>
concept OdeSystemWithLinearisation = OdeSystemWithJacobian<S> &&
    requires(S& s, double t, const double* y, double* f, double* J, double* dfdt) {
  {s.linearise(t, y, f, J, dfdt)};
};

template <std::size_t N>
struct OneStepSettings {
  double rtol = 1e-6;
  std::array<double, N> atol{};  ///< absolute tolerance per state
  double h_initial_s = 0;        ///< first step; 0: the method's own estimate
  double h_max_s = 0;            ///< 0: unlimited
  double h_min_s = 1e-14;        ///< below this a step is a failure (StepStatus::step_too_small)
  std::int64_t max_rejections_per_step = 50;
  RejectionObserver* rejection_observer = nullptr;  ///< diagnostics only (may be null)
};

struct OneStepCounters {
  std::int64_t accepted_steps = 0;
  std::int64_t rejected_steps = 0;
  std::int64_t rhs_evaluations = 0;
  std::int64_t jacobian_evaluations = 0;
  std::int64_t lu_decompositions = 0;
  std::int64_t stiffness_detections = 0;  ///< explicit methods: steps flagged as stability-limited
};

enum class StepStatus : std::uint8_t {
  accepted,
  step_too_small,  ///< the controller asked for h < h_min_s
  too_many_rejections,
  non_finite,       ///< f, the Jacobian or the new state was not finite
  singular_matrix,  ///< Rosenbrock: I / (gamma h) - J could not be factored
};

/// A one-step method of N states over the system Sys (the shape at the top of the file).
template <class M, class Sys, std::size_t N>
concept OneStepMethod = std::constructible_from < M,
        const OneStepSettings<N>
& > &&requires(M& m, const M& cm, Sys& sys, double t, const double* y, double* out) {
  {m.reset(t, y)};
  { m.step(sys, t) } -> std::same_as<StepStatus>;
  { cm.t() } -> std::convertible_to<double>;
  { cm.t_previous() } -> std::convertible_to<double>;
  { cm.y() } -> std::convertible_to<const double*>;
  {cm.dense(t, out)};
  { cm.proposed_step() } -> std::convertible_to<double>;
  { cm.counters() } -> std::convertible_to<const OneStepCounters&>;
};

/// Weighted RMS norm of an error estimate, Hairer's sk_i = atol_i + rtol max(|y0_i|, |y1_i|).
/// A step is acceptable when the norm is <= 1.
template <std::size_t N>
double error_norm(const double* err, const double* y0, const double* y1, double rtol,
                  const std::array<double, N>& atol) {
  double sum = 0;
  for (std::size_t i = 0; i < N; ++i) {
    const double sk = atol[i] + rtol * std::fmax(std::fabs(y0[i]), std::fabs(y1[i]));
    const double r = err[i] / sk;
    sum += r * r;
  }
  return std::sqrt(sum / static_cast<double>(N));
}

}  // namespace afsim
