#include "afsim/solver/cvodes_stepper.hpp"

#include <cvodes/cvodes.h>  // CVODE with quadratures (CVODES)
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <algorithm>
#include <cstdlib>
#include <vector>

#include "afsim/solver/fixed_size_linear_solver.hpp"
#include "afsim/solver/optimised_vector_ops.hpp"

namespace afsim {

struct CvodesStepper::Cvode {
  SUNContext ctx = nullptr;
  void* mem = nullptr;
  N_Vector y = nullptr;
  N_Vector q = nullptr;
  N_Vector atol = nullptr;
  N_Vector y_observed = nullptr;  ///< the state at an output time inside the last step
  SUNMatrix A = nullptr;
  SUNLinearSolver LS = nullptr;
  std::vector<int> roots;
  std::vector<double> jacobian_rowmajor;
  std::vector<double> quad_base;   ///< quadrature values at the last take_integrals
  std::vector<double> quad_carry;  ///< integrals of earlier initialisations not yet taken

  ~Cvode() {
    if (mem) CVodeFree(&mem);
    if (LS) SUNLinSolFree(LS);
    if (A) SUNMatDestroy(A);
    if (y) N_VDestroy(y);
    if (q) N_VDestroy(q);
    if (atol) N_VDestroy(atol);
    if (y_observed) N_VDestroy(y_observed);
    if (ctx) SUNContext_Free(&ctx);
  }
};

struct CvodesCallbacks {
  static StepperProblem& problem(void* ud) { return static_cast<CvodesStepper*>(ud)->problem_; }

  static int rhs(sunrealtype t, N_Vector y, N_Vector ydot, void* ud) {
    problem(ud).rhs(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot));
    return 0;
  }
  static int quad(sunrealtype t, N_Vector y, N_Vector qdot, void* ud) {
    problem(ud).integrands(t, N_VGetArrayPointer(y), N_VGetArrayPointer(qdot));
    return 0;
  }
  static int roots(sunrealtype t, N_Vector y, sunrealtype* g, void* ud) {
    problem(ud).events(t, N_VGetArrayPointer(y), g);
    return 0;
  }

  /// The Newton matrix A = I - gamma J directly (CVODE would otherwise zero, fill, copy and
  /// scale a SUNDIALS dense matrix, with the unoptimised library kernels). J is kept between
  /// calls and re-evaluated when CVODE says it is out of date (jok false).
  static int linear_system(sunrealtype t, N_Vector y, N_Vector, SUNMatrix A, sunbooleantype jok,
                           sunbooleantype* jcur, sunrealtype gamma, void* ud, N_Vector, N_Vector,
                           N_Vector) {
    auto* self = static_cast<CvodesStepper*>(ud);
    auto& J = self->cv_->jacobian_rowmajor;
    const std::size_t n = self->problem_.state_count();
    if (!jok) {
      self->problem_.jacobian(t, N_VGetArrayPointer(y), J.data());
      *jcur = SUNTRUE;
    } else {
      *jcur = SUNFALSE;
    }
    double* a = SUNDenseMatrix_Data(A);  // column-major
    for (std::size_t j = 0; j < n; ++j)
      for (std::size_t i = 0; i < n; ++i)
        a[j * n + i] = (i == j ? 1.0 : 0.0) - gamma * J[i * n + j];
    return 0;
  }

  /// Keeps CVODE's last message for the error report instead of printing it.
  static void record_error(int, const char* module, const char* function, char* msg, void* ud) {
    static_cast<CvodesStepper*>(ud)->last_cvode_message_ =
        std::string(module) + "." + function + ": " + msg;
  }
};

namespace {
std::string flag_detail(int flag, const std::string& message) {
  char* name = CVodeGetReturnFlagName(flag);
  std::string s = std::string("CVODE ") + name;
  free(name);
  if (!message.empty()) s += ": " + message;
  return s;
}
}  // namespace

CvodesStepper::CvodesStepper(StepperProblem& problem, const StepperSettings& settings, double t0_s,
                             const double* y0)
    : problem_(problem),
      settings_(settings),
      cv_(std::make_unique<Cvode>()),
      t_(t0_s),
      t_returned_s_(t0_s) {
  const auto n = static_cast<sunindextype>(problem.state_count());
  const auto nq = static_cast<sunindextype>(problem.integrand_count());
  auto& c = *cv_;
  c.roots.assign(problem.event_count(), 0);
  c.jacobian_rowmajor.assign(problem.state_count() * problem.state_count(), 0.0);
  c.quad_base.assign(problem.integrand_count(), 0.0);
  c.quad_carry.assign(problem.integrand_count(), 0.0);
  if (settings.atol.size() != problem.state_count())
    throw SolverError("CVODES: one absolute tolerance per state is required");
  if (SUNContext_Create(nullptr, &c.ctx) != 0) throw SolverError("cannot create SUNDIALS context");
  c.y = N_VNew_Serial(n, c.ctx);
  c.q = N_VNew_Serial(nq, c.ctx);
  c.atol = N_VNew_Serial(n, c.ctx);
  c.y_observed = N_VNew_Serial(n, c.ctx);
  if (!c.y || !c.q || !c.atol || !c.y_observed) throw SolverError("cannot allocate solver vectors");
  // CVODE clones its work vectors from y and q, so they all get the compiled kernels.
  for (N_Vector v : {c.y, c.q, c.atol}) install_optimised_vector_ops(v);
  std::copy(y0, y0 + n, N_VGetArrayPointer(c.y));
  N_VConst(0.0, c.q);
  std::copy(settings.atol.begin(), settings.atol.end(), N_VGetArrayPointer(c.atol));

  c.mem = CVodeCreate(CV_BDF, c.ctx);
  if (!c.mem) throw SolverError("cannot create CVODE memory");
  CVodeSetErrHandlerFn(c.mem, &CvodesCallbacks::record_error, this);
  int flag = CVodeInit(c.mem, &CvodesCallbacks::rhs, t0_s, c.y);
  if (flag == CV_SUCCESS) flag = CVodeSVtolerances(c.mem, settings.rtol, c.atol);
  if (flag == CV_SUCCESS) flag = CVodeSetUserData(c.mem, this);
  c.A = SUNDenseMatrix(n, n, c.ctx);
  // DenseLu of the problem's size where one is compiled in, else SUNDIALS' dense solver.
  c.LS = make_fixed_size_linear_solver(c.ctx, problem.state_count());
  if (!c.LS) c.LS = SUNLinSol_Dense(c.y, c.A, c.ctx);
  if (!c.LS) throw SolverError("cannot create the linear solver");
  if (flag == CV_SUCCESS) flag = CVodeSetLinearSolver(c.mem, c.LS, c.A);
  if (flag == CV_SUCCESS && settings.analytic_jacobian)
    flag = CVodeSetLinSysFn(c.mem, &CvodesCallbacks::linear_system);
  if (flag == CV_SUCCESS) flag = CVodeQuadInit(c.mem, &CvodesCallbacks::quad, c.q);
  if (flag == CV_SUCCESS)
    flag = CVodeRootInit(c.mem, static_cast<int>(problem.event_count()), &CvodesCallbacks::roots);
  if (flag == CV_SUCCESS && settings.max_step_s > 0)
    flag = CVodeSetMaxStep(c.mem, settings.max_step_s);
  // A fresh Jacobian at every linear-solver setup: with a stale one the Newton iterate does
  // not conserve blood volume exactly (drift 2e-8 instead of 1e-13), at no measurable cost.
  if (flag == CV_SUCCESS) flag = CVodeSetJacEvalFrequency(c.mem, 1);
  if (flag != CV_SUCCESS)
    throw SolverError("CVODE setup failed (" + flag_detail(flag, last_cvode_message_) + ")");
}

CvodesStepper::~CvodesStepper() = default;

std::string CvodesStepper::method_name() const {
  return std::string("CVODES BDF, Newton, dense LU, ") +
         (settings_.analytic_jacobian ? "analytic" : "difference_quotient") + " Jacobian";
}

const double* CvodesStepper::y() const {
  return N_VGetArrayPointer(observed_ ? cv_->y_observed : cv_->y);
}

const int* CvodesStepper::root_directions() const { return cv_->roots.data(); }

SolverStatistics CvodesStepper::statistics() const {
  SolverStatistics s = harvested_;
  long v = 0;
  if (CVodeGetNumSteps(cv_->mem, &v) == CV_SUCCESS) s.steps += v;
  if (CVodeGetNumRhsEvals(cv_->mem, &v) == CV_SUCCESS) s.rhs_evaluations += v;
  if (CVodeGetNumLinRhsEvals(cv_->mem, &v) == CV_SUCCESS) s.rhs_evaluations += v;
  if (CVodeGetNumJacEvals(cv_->mem, &v) == CV_SUCCESS) s.jacobian_evaluations += v;
  if (CVodeGetNumErrTestFails(cv_->mem, &v) == CV_SUCCESS) s.error_test_failures += v;
  if (CVodeGetNumNonlinSolvConvFails(cv_->mem, &v) == CV_SUCCESS)
    s.nonlinear_convergence_failures += v;
  if (CVodeGetNumGEvals(cv_->mem, &v) == CV_SUCCESS) s.root_function_evaluations += v;
  return s;
}

void CvodesStepper::take_integrals(double* out) {
  auto& c = *cv_;
  double tq = 0;
  const int flag = CVodeGetQuad(c.mem, &tq, c.q);
  if (flag != CV_SUCCESS)
    throw SolverError("CVODE quadrature retrieval failed (" +
                      flag_detail(flag, last_cvode_message_) + ")");
  // CVODE's quadratures run from the last re-initialisation; quad_base holds their value at the
  // previous take, so each take returns exactly the new part.
  const double* q = N_VGetArrayPointer(c.q);
  for (std::size_t i = 0; i < c.quad_base.size(); ++i) {
    out[i] = c.quad_carry[i] + (q[i] - c.quad_base[i]);
    c.quad_carry[i] = 0.0;
  }
  std::copy(q, q + c.quad_base.size(), c.quad_base.begin());
}

void CvodesStepper::reset(double t_s, const double* y) {
  auto& c = *cv_;
  // CVODE's quadratures restart at 0: the part not yet taken is carried to the next take.
  std::vector<double>& base = c.quad_base;
  double tq = 0;
  if (CVodeGetQuad(c.mem, &tq, c.q) == CV_SUCCESS) {
    const double* q = N_VGetArrayPointer(c.q);
    for (std::size_t i = 0; i < base.size(); ++i) c.quad_carry[i] += q[i] - base[i];
  }
  SolverStatistics s = statistics();
  s.reinitialisations = harvested_.reinitialisations + 1;
  s.events = harvested_.events;
  harvested_ = s;
  t_ = t_returned_s_ = t_s;
  observed_ = pending_root_ = false;
  std::copy(y, y + problem_.state_count(), N_VGetArrayPointer(c.y));
  N_VConst(0.0, c.q);
  std::fill(base.begin(), base.end(), 0.0);
  int flag = CVodeReInit(c.mem, t_s, c.y);
  if (flag == CV_SUCCESS) flag = CVodeQuadReInit(c.mem, c.q);
  if (flag == CV_SUCCESS && has_stop_time_) flag = CVodeSetStopTime(c.mem, t_stop_s_);
  if (flag != CV_SUCCESS)
    throw SolverError("CVODE re-initialisation failed (" + flag_detail(flag, last_cvode_message_) +
                      ")");
}

void CvodesStepper::set_stop_time(double t_stop_s) {
  t_stop_s_ = t_stop_s;
  has_stop_time_ = true;
  CVodeSetStopTime(cv_->mem, t_stop_s);
}

// CVODE runs in its one-step mode: each call takes at most one step (or returns a root or the
// stop time), so the step sequence is that of a single call to the stop time. An output time
// inside the last step is interpolated (CVodeGetDky) and is an observation only: CVODE is not
// asked to return there, so its root search and steps are those of a run without output times
// (a trace). A root found past the output time is kept and returned when it is reached.
AdvanceResult CvodesStepper::advance(double t_out_s, std::int64_t max_steps) {
  auto& c = *cv_;
  observed_ = false;
  const auto observe = [&]() {
    const int flag = CVodeGetDky(c.mem, t_out_s, 0, c.y_observed);
    if (flag != CV_SUCCESS) {
      failure_ = "CVODE interpolation at an output time failed (" +
                 flag_detail(flag, last_cvode_message_) + ")";
      return AdvanceResult::failure;
    }
    t_ = t_out_s;
    observed_ = true;
    return AdvanceResult::reached;
  };
  long steps_at_start = 0;
  CVodeGetNumSteps(c.mem, &steps_at_start);
  while (true) {
    if (pending_root_) {
      if (t_pending_root_s_ > t_out_s) return observe();
      pending_root_ = false;
      t_ = t_pending_root_s_;
      return AdvanceResult::root;
    }
    // Each return of CVODE certifies that no root lies before it, so an output time up to the
    // last return is inside the last step and root-free: interpolate.
    if (t_out_s <= t_returned_s_) return observe();
    long steps = 0;
    CVodeGetNumSteps(c.mem, &steps);
    if (steps - steps_at_start >= max_steps) {
      failure_ = max_steps <= 0
                     ? "no step budget left"
                     : "CVODE: " + std::to_string(max_steps) +
                           " steps taken before reaching t = " + std::to_string(t_out_s) + " s";
      return AdvanceResult::step_limit;
    }
    double tret = t_;
    const int flag = CVode(c.mem, has_stop_time_ ? t_stop_s_ : t_out_s, c.y, &tret, CV_ONE_STEP);
    // On failure too: CVODE returns its last successful time and state, which a report shows.
    t_ = t_returned_s_ = tret;
    if (flag < 0) {
      failure_ = flag_detail(flag, last_cvode_message_);
      return AdvanceResult::failure;
    }
    if (flag == CV_ROOT_RETURN) {
      if (CVodeGetRootInfo(c.mem, c.roots.data()) != CV_SUCCESS) {
        failure_ = "CVODE root info failed";
        return AdvanceResult::failure;
      }
      if (tret <= t_out_s) return AdvanceResult::root;
      pending_root_ = true;
      t_pending_root_s_ = tret;
      continue;  // observe t_out first
    }
    if (tret >= t_out_s) {
      if (tret == t_out_s) return AdvanceResult::reached;
      return observe();
    }
    if (has_stop_time_ && tret >= t_stop_s_) return AdvanceResult::reached;
  }
}

}  // namespace afsim
