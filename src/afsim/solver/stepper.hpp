#pragma once
// The seam between the simulation and an integration method (the stepper/observer split of
// Boost.Odeint): a Stepper integrates y' = f(t, y) of a StepperProblem, locates the roots of the
// problem's event functions, integrates its integrands, and knows nothing of what the states,
// roots or integrals mean. The caller observes the solution at the times it asks for and at
// every root, changes the state or the problem there if it wants to (and then restarts the
// stepper), and reads the integrals whenever it needs them.
//
// Implementations: CvodesStepper (SUNDIALS CVODES, BDF: the reference method) and
// OneStepStepper<Method> (Rosenbrock and explicit Runge-Kutta methods, events on dense output).
#include <array>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "afsim/solver/rejection_observer.hpp"
#include "afsim/solver/solver_statistics.hpp"

namespace afsim {

/// A failure of the solution method, or a non-finite state, with where it happened.
class SolverError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// What a stepper integrates. Sizes are fixed for the life of the stepper.
class StepperProblem {
 public:
  virtual ~StepperProblem() = default;
  virtual std::size_t state_count() const = 0;
  virtual std::size_t event_count() const = 0;
  virtual std::size_t integrand_count() const = 0;
  /// dy/dt at (t, y).
  virtual void rhs(double t_s, const double* y, double* dydt) = 0;
  /// df/dy at (t, y), row-major: J[i * n + j] = d f_i / d y_j.
  virtual void jacobian(double t_s, const double* y, double* J) = 0;
  /// df/dt at fixed y.
  virtual void time_derivative(double t_s, const double* y, double* dfdt) = 0;
  /// Event functions g(t, y); a root is a sign change of one of them.
  virtual void events(double t_s, const double* y, double* g) = 0;
  /// Integrands q(t, y) whose time integrals the stepper accumulates.
  virtual void integrands(double t_s, const double* y, double* q) = 0;
};

/// Tolerances and limits every stepper accepts (solver.* of the configuration).
struct StepperSettings {
  double rtol = 1e-6;
  std::vector<double> atol;  ///< per state
  double max_step_s = 0;     ///< 0: unlimited
  bool analytic_jacobian = true;
  /// Told of every rejected step attempt (one-step methods; CVODES does not report them).
  RejectionObserver* rejection_observer = nullptr;
};

enum class AdvanceResult : std::uint8_t {
  reached,     ///< at t_out (or at t_stop, which was not passed)
  root,        ///< at a root of the event functions, before t_out
  step_limit,  ///< max_steps steps taken without reaching t_out
  failure,     ///< the method failed (failure_detail() says how)
};

class Stepper {
 public:
  virtual ~Stepper() = default;
  /// Human-readable method, e.g. "CVODES BDF, Newton, dense LU, analytic Jacobian".
  virtual std::string method_name() const = 0;
  /// (Re)starts at (t, y): the state jumped or the problem changed there. Integrals accumulated
  /// so far are kept until taken.
  virtual void reset(double t_s, const double* y) = 0;
  /// The method never steps past t_stop (the problem may change there).
  virtual void set_stop_time(double t_stop_s) = 0;
  /// Integrates towards t_out (<= the stop time), taking at most max_steps steps.
  virtual AdvanceResult advance(double t_out_s, std::int64_t max_steps) = 0;
  virtual double t() const = 0;
  virtual const double* y() const = 0;
  /// After AdvanceResult::root: per event function +1 (rising), -1 (falling) or 0.
  virtual const int* root_directions() const = 0;
  /// Writes the integrals since the last call (or the start) into `out` and restarts them.
  virtual void take_integrals(double* out) = 0;
  /// After AdvanceResult::failure or step_limit: the method's own account.
  virtual std::string failure_detail() const = 0;
  virtual SolverStatistics statistics() const = 0;
};

}  // namespace afsim
