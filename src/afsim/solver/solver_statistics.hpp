#pragma once
#include <cstdint>

namespace afsim {

/// CVODE work counters, summed over every (re)initialisation of a run.
struct SolverStatistics {
  std::int64_t steps = 0;
  std::int64_t rhs_evaluations = 0;  ///< f calls by the integrator and the DQ Jacobian
  std::int64_t jacobian_evaluations = 0;
  std::int64_t error_test_failures = 0;
  std::int64_t nonlinear_convergence_failures = 0;
  std::int64_t root_function_evaluations = 0;
  std::int64_t events = 0;             ///< root returns (valve stops, closures, extrema)
  std::int64_t reinitialisations = 0;  ///< hybrid-mode switches and beat boundaries

  SolverStatistics& operator+=(const SolverStatistics& o) {
    steps += o.steps;
    rhs_evaluations += o.rhs_evaluations;
    jacobian_evaluations += o.jacobian_evaluations;
    error_test_failures += o.error_test_failures;
    nonlinear_convergence_failures += o.nonlinear_convergence_failures;
    root_function_evaluations += o.root_function_evaluations;
    events += o.events;
    reinitialisations += o.reinitialisations;
    return *this;
  }
};

}  // namespace afsim
