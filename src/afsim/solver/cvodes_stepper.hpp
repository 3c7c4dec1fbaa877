#pragma once
// The reference stepper: SUNDIALS CVODES, variable-order BDF with Newton iterations and a
// dense linear solver, CVODE's root finding for the event functions and its quadratures (not
// error controlled) for the integrands.
//
// Debian 12 builds SUNDIALS without optimisation, so the N_Vector kernels are afsim's own
// (optimised_vector_ops.hpp), the linear solver is a fixed-size LU (fixed_size_linear_solver.hpp)
// and, with the analytic Jacobian, the Newton matrix I - gamma J is written directly
// (CVodeSetLinSysFn). A restart (reset) re-initialises CVODE at order 1: the cost of a
// multistep method in a hybrid system with many state jumps.
#include <memory>
#include <string>

#include "afsim/solver/stepper.hpp"

namespace afsim {

class CvodesStepper final : public Stepper {
 public:
  /// Starts at (t0, y0). Throws SolverError if CVODE cannot be set up.
  CvodesStepper(StepperProblem& problem, const StepperSettings& settings, double t0_s,
                const double* y0);
  ~CvodesStepper() override;
  CvodesStepper(const CvodesStepper&) = delete;
  CvodesStepper& operator=(const CvodesStepper&) = delete;

  std::string method_name() const override;
  void reset(double t_s, const double* y) override;
  void set_stop_time(double t_stop_s) override;
  AdvanceResult advance(double t_out_s, std::int64_t max_steps) override;
  double t() const override { return t_; }
  const double* y() const override;
  const int* root_directions() const override;
  void take_integrals(double* out) override;
  std::string failure_detail() const override { return failure_; }
  SolverStatistics statistics() const override;

 private:
  struct Cvode;
  friend struct CvodesCallbacks;

  StepperProblem& problem_;
  StepperSettings settings_;
  std::unique_ptr<Cvode> cv_;
  double t_ = 0;               ///< the time reported: CVODE's last return, or an output time
  double t_returned_s_ = 0;    ///< CVODE's last return (a root, a step's end, the stop time)
  bool observed_ = false;      ///< the last advance stopped at an output time: y() is interpolated
  bool pending_root_ = false;  ///< CVODE returned a root past the output time asked for
  double t_pending_root_s_ = 0;
  double t_stop_s_ = 0;
  bool has_stop_time_ = false;
  SolverStatistics harvested_;  ///< counters of CVODE's earlier initialisations
  std::string last_cvode_message_;
  std::string failure_;
};

}  // namespace afsim
