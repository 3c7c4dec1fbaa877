#include "afsim/solver/heart_integrator.hpp"

#include <cvodes/cvodes.h>  // CVODE with quadratures (CVODES)
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "afsim/solver/fixed_size_linear_solver.hpp"
#include "afsim/solver/optimised_vector_ops.hpp"

namespace afsim {

namespace {
constexpr int kRootCount = 13;
constexpr int kRootAorticDp = 8;
constexpr int kRootMitralDp = 9;
constexpr int kRootLvExtremum = 10;
constexpr int kRootSasExtremum = 11;
constexpr int kRootPasExtremum = 12;
constexpr double kFlowRootOffset_mmHg = 1e-10;
constexpr double kStopRootOffset_rad = 1e-12;
constexpr double kExtremumRootOffset = 1e-10;
// Quadratures: int x dt and int x^2 dt per temporal signal, then int P_lv dV_lv.
constexpr int kQuadCount = 2 * static_cast<int>(kSignalCount) + 1;
constexpr int kQuadPdV = 2 * static_cast<int>(kSignalCount);
}  // namespace

struct HeartIntegrator::Cvode {
  SUNContext ctx = nullptr;
  void* mem = nullptr;
  N_Vector y = nullptr;
  N_Vector q = nullptr;
  N_Vector atol = nullptr;
  SUNMatrix A = nullptr;
  SUNLinearSolver LS = nullptr;
  std::array<int, kRootCount> roots{};
  std::array<double, kStateCount * kStateCount> jacobian_rowmajor{};

  ~Cvode() {
    if (mem) CVodeFree(&mem);
    if (LS) SUNLinSolFree(LS);
    if (A) SUNMatDestroy(A);
    if (y) N_VDestroy(y);
    if (q) N_VDestroy(q);
    if (atol) N_VDestroy(atol);
    if (ctx) SUNContext_Free(&ctx);
  }
};

struct CvodeCallbacks {
  static int rhs(sunrealtype t, N_Vector y, N_Vector ydot, void* ud) {
    auto* self = static_cast<HeartIntegrator*>(ud);
    self->circ_.derivatives(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot), self->drive_,
                            self->leaflets_);
    return 0;
  }

  static int quad(sunrealtype t, N_Vector y, N_Vector qdot, void* ud) {
    auto* self = static_cast<HeartIntegrator*>(ud);
    const double* x = N_VGetArrayPointer(y);
    double* q = N_VGetArrayPointer(qdot);
    const Derived d = self->circ_.derived(t, x, self->drive_);
    const std::array<double, kSignalCount> v = {d.P_la,         x[state::V_la],  d.P_lv,
                                                x[state::V_lv], x[state::P_sas], x[state::P_pas],
                                                x[state::P_pvn]};
    for (std::size_t s = 0; s < kSignalCount; ++s) {
      q[2 * s] = v[s];
      q[2 * s + 1] = v[s] * v[s];
    }
    q[kQuadPdV] = d.P_lv * (d.Q_mi - d.Q_ao);
    return 0;
  }

  static int roots(sunrealtype t, N_Vector y, sunrealtype* g, void* ud) {
    auto* self = static_cast<HeartIntegrator*>(ud);
    const double* x = N_VGetArrayPointer(y);
    const Derived d = self->circ_.derived(t, x, self->drive_);
    for (std::size_t k = 0; k < kValveCount; ++k) {
      const Valve& v = self->circ_.valve(static_cast<ValveId>(k));
      double& lo = g[2 * k];
      double& hi = g[2 * k + 1];
      if (v.ideal) {
        lo = hi = 1.0;
        continue;
      }
      switch (self->leaflets_[k]) {
        case LeafletState::free:
          // Offset so that a leaflet resting exactly on a stop is not an exact zero of g.
          lo = x[state::theta_mi + k] - v.theta_min_rad + kStopRootOffset_rad;
          hi = v.theta_max_rad - x[state::theta_mi + k] + kStopRootOffset_rad;
          break;
        case LeafletState::at_min:  // held while the force closes it
          lo = d.accel[k];          // omega is 0 while held
          hi = 1.0;
          break;
        case LeafletState::at_max:  // held while the force opens it
          lo = 1.0;
          hi = -d.accel[k];
          break;
      }
    }
    // Through an open valve dP ~ Q|Q| touches zero quadratically, so the computed difference
    // P_up - P_down is exactly 0.0 over a band of ~1e-9 s and CVODE would see a zero "at and
    // very near" the root. A tiny offset that is not a multiple of the pressures' ulp moves
    // the crossing off that band; the time shift is below a microsecond.
    g[kRootAorticDp] = d.dP[static_cast<std::size_t>(ValveId::aortic)] + kFlowRootOffset_mmHg;
    g[kRootMitralDp] = d.dP[static_cast<std::size_t>(ValveId::mitral)] + kFlowRootOffset_mmHg;
    // Offsets as above: dP_lv/dt is exactly 0 while both ideal valves are shut and the
    // ventricle is relaxed.
    g[kRootLvExtremum] = d.dP_lv_dt + kExtremumRootOffset;
    g[kRootSasExtremum] = d.Q_ao - x[state::Q_sas] + kExtremumRootOffset;
    g[kRootPasExtremum] = d.Q_po - x[state::Q_pas] + kExtremumRootOffset;
    return 0;
  }

  /// The Newton matrix A = I - gamma J directly (CVODE would otherwise zero, fill, copy and
  /// scale a SUNDIALS dense matrix, with the unoptimised library kernels). J is kept between
  /// calls and re-evaluated when CVODE says it is out of date (jok false).
  static int linear_system(sunrealtype t, N_Vector y, N_Vector, SUNMatrix A, sunbooleantype jok,
                           sunbooleantype* jcur, sunrealtype gamma, void* ud, N_Vector, N_Vector,
                           N_Vector) {
    auto* self = static_cast<HeartIntegrator*>(ud);
    auto& J = self->cv_->jacobian_rowmajor;
    if (!jok) {
      self->circ_.jacobian(t, N_VGetArrayPointer(y), J.data(), self->drive_, self->leaflets_);
      *jcur = SUNTRUE;
    } else {
      *jcur = SUNFALSE;
    }
    double* a = SUNDenseMatrix_Data(A);  // column-major
    for (std::size_t j = 0; j < kStateCount; ++j)
      for (std::size_t i = 0; i < kStateCount; ++i)
        a[j * kStateCount + i] = (i == j ? 1.0 : 0.0) - gamma * J[i * kStateCount + j];
    return 0;
  }

  /// Keeps CVODE's last message for the error report instead of printing it.
  static void record_error(int, const char* module, const char* function, char* msg, void* ud) {
    static_cast<HeartIntegrator*>(ud)->last_cvode_message_ =
        std::string(module) + "." + function + ": " + msg;
  }
};

HeartIntegrator::HeartIntegrator(const Parameters& p)
    : params_(p), circ_(p), cv_(std::make_unique<Cvode>()) {
  y_ = circ_.initial_state();
  leaflets_.fill(LeafletState::at_min);
  if (circ_.ideal_valves()) leaflets_.fill(LeafletState::free);

  auto& c = *cv_;
  if (SUNContext_Create(nullptr, &c.ctx) != 0) throw SolverError("cannot create SUNDIALS context");
  c.y = N_VNew_Serial(static_cast<sunindextype>(kStateCount), c.ctx);
  c.q = N_VNew_Serial(kQuadCount, c.ctx);
  c.atol = N_VNew_Serial(static_cast<sunindextype>(kStateCount), c.ctx);
  if (!c.y || !c.q || !c.atol) throw SolverError("cannot allocate solver vectors");
  // CVODE clones its work vectors from y and q, so they all get the compiled kernels.
  for (N_Vector v : {c.y, c.q, c.atol}) install_optimised_vector_ops(v);
  std::copy(y_.begin(), y_.end(), N_VGetArrayPointer(c.y));
  N_VConst(0.0, c.q);
  {
    double* a = N_VGetArrayPointer(c.atol);
    for (std::size_t i = 0; i < kStateCount; ++i)
      a[i] = p.solver.atol * typical_magnitude(p.solver.state_scale, i);
  }

  c.mem = CVodeCreate(CV_BDF, c.ctx);
  if (!c.mem) throw SolverError("cannot create CVODE memory");
  CVodeSetErrHandlerFn(c.mem, &CvodeCallbacks::record_error, this);
  int flag = CVodeInit(c.mem, &CvodeCallbacks::rhs, 0.0, c.y);
  if (flag == CV_SUCCESS) flag = CVodeSVtolerances(c.mem, p.solver.rtol, c.atol);
  if (flag == CV_SUCCESS) flag = CVodeSetUserData(c.mem, this);
  c.A = SUNDenseMatrix(static_cast<sunindextype>(kStateCount),
                       static_cast<sunindextype>(kStateCount), c.ctx);
  c.LS = make_fixed_size_linear_solver(c.ctx);
  if (!c.LS) throw SolverError("cannot create the linear solver");
  if (flag == CV_SUCCESS) flag = CVodeSetLinearSolver(c.mem, c.LS, c.A);
  if (flag == CV_SUCCESS && p.solver.jacobian == JacobianMethod::analytic)
    flag = CVodeSetLinSysFn(c.mem, &CvodeCallbacks::linear_system);
  if (flag == CV_SUCCESS) flag = CVodeQuadInit(c.mem, &CvodeCallbacks::quad, c.q);
  if (flag == CV_SUCCESS) flag = CVodeRootInit(c.mem, kRootCount, &CvodeCallbacks::roots);
  if (flag == CV_SUCCESS && p.solver.max_step_s > 0)
    flag = CVodeSetMaxStep(c.mem, p.solver.max_step_s);
  // A fresh Jacobian at every linear-solver setup: with a stale one the Newton iterate does
  // not conserve blood volume exactly (drift 2e-8 instead of 1e-13), at no measurable cost.
  if (flag == CV_SUCCESS) flag = CVodeSetJacEvalFrequency(c.mem, 1);
  if (flag != CV_SUCCESS) fail("CVODE setup failed", flag);
}

HeartIntegrator::~HeartIntegrator() = default;

void HeartIntegrator::fail(const std::string& what, int flag) const {
  std::ostringstream os;
  os.precision(6);
  os << what << " at beat " << beat_index_ << ", t = " << t_ << " s";
  if (flag != 0) {
    char* name = CVodeGetReturnFlagName(flag);
    os << " (CVODE " << name;
    if (!last_cvode_message_.empty()) os << ": " << last_cvode_message_;
    os << ")";
    free(name);
  }
  os << "; state:";
  const auto& names = state_names();
  for (std::size_t i = 0; i < kStateCount; ++i) os << ' ' << names[i] << '=' << y_[i];
  throw SolverError(os.str());
}

SolverStatistics HeartIntegrator::statistics() const {
  SolverStatistics s = stats_;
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

long HeartIntegrator::steps_taken() const {
  long n = 0;
  CVodeGetNumSteps(cv_->mem, &n);
  return static_cast<long>(stats_.steps) + n;
}

void HeartIntegrator::harvest_statistics() {
  SolverStatistics s = statistics();
  s.events = stats_.events;
  s.reinitialisations = stats_.reinitialisations + 1;
  stats_ = s;
}

void HeartIntegrator::harvest_quadratures() {
  double tq = 0;
  const int flag = CVodeGetQuad(cv_->mem, &tq, cv_->q);
  if (flag != CV_SUCCESS) fail("CVODE quadrature retrieval failed", flag);
  // CVODE's quadratures run from the last re-initialisation; quad_base_ holds their value
  // at the previous harvest, so each harvest adds exactly the new part.
  const double* q = N_VGetArrayPointer(cv_->q);
  for (std::size_t s = 0; s < kSignalCount; ++s) {
    current_.integral_x[s] += q[2 * s] - quad_base_[2 * s];
    current_.integral_x2[s] += q[2 * s + 1] - quad_base_[2 * s + 1];
  }
  current_.integral_P_lv_dV_mmHg_ml += q[kQuadPdV] - quad_base_[kQuadPdV];
  std::copy(q, q + kQuadCount, quad_base_.begin());
}

void HeartIntegrator::reinitialise() {
  auto& c = *cv_;
  harvest_statistics();
  std::copy(y_.begin(), y_.end(), N_VGetArrayPointer(c.y));
  N_VConst(0.0, c.q);
  quad_base_.fill(0.0);
  int flag = CVodeReInit(c.mem, t_, c.y);
  if (flag == CV_SUCCESS) flag = CVodeQuadReInit(c.mem, c.q);
  if (flag != CV_SUCCESS) fail("CVODE re-initialisation failed", flag);
}

void HeartIntegrator::record_aortic_closure(const Derived& d) {
  // The closure ends the ejection in progress, which may belong to the pending beat.
  BeatMeasurements* m = ejecting_ == Ejecting::current   ? &current_
                        : ejecting_ == Ejecting::pending ? &pending_
                                                         : nullptr;
  if (!m) return;
  m->end_systole = snapshot(d);
  m->has_end_systole = true;
}

void HeartIntegrator::record_mitral_closure(const Derived& d) {
  last_mitral_closure_ = snapshot(d);
  has_mitral_closure_ = true;
}

void HeartIntegrator::release_pushed_leaflets() {
  // Leaflets start held at theta_min; one whose net force already opens it must not wait
  // for a sign change of that force (it would never come under a steady forward gradient).
  const Derived d = circ_.derived(t_, y_.data(), drive_);
  for (std::size_t k = 0; k < kValveCount; ++k)
    if (leaflets_[k] == LeafletState::at_min && d.accel[k] > 0) leaflets_[k] = LeafletState::free;
}

LeftHeartSnapshot HeartIntegrator::snapshot(const Derived& d) const {
  return {t_, d.P_la, y_[state::V_la], d.P_lv, y_[state::V_lv]};
}

void HeartIntegrator::update_extrema(BeatMeasurements& m, const Derived& d) const {
  m.P_lv_max_mmHg = std::max(m.P_lv_max_mmHg, d.P_lv);
  m.P_lv_min_mmHg = std::min(m.P_lv_min_mmHg, d.P_lv);
  m.P_sas_max_mmHg = std::max(m.P_sas_max_mmHg, y_[state::P_sas]);
  m.P_sas_min_mmHg = std::min(m.P_sas_min_mmHg, y_[state::P_sas]);
  m.P_pas_max_mmHg = std::max(m.P_pas_max_mmHg, y_[state::P_pas]);
  m.P_pas_min_mmHg = std::min(m.P_pas_min_mmHg, y_[state::P_pas]);
}

void HeartIntegrator::handle_roots() {
  auto& c = *cv_;
  ++stats_.events;
  if (CVodeGetRootInfo(c.mem, c.roots.data()) != CV_SUCCESS) fail("CVODE root info failed", 0);
  const auto& r = c.roots;
  Derived d = circ_.derived(t_, y_.data(), drive_);
  const bool by_angle = params_.simulation.closure == ClosureDefinition::angle;

  bool restart = false;
  for (std::size_t k = 0; k < kValveCount; ++k) {
    const Valve& v = circ_.valve(static_cast<ValveId>(k));
    if (v.ideal) continue;
    const int lo = r[2 * k], hi = r[2 * k + 1];
    LeafletState& s = leaflets_[k];
    const LeafletState before = s;
    if (s == LeafletState::free && lo < 0) {
      y_[state::theta_mi + k] = v.theta_min_rad;
      y_[state::omega_mi + k] = 0.0;
      s = LeafletState::at_min;
    } else if (s == LeafletState::free && hi < 0) {
      y_[state::theta_mi + k] = v.theta_max_rad;
      y_[state::omega_mi + k] = 0.0;
      s = LeafletState::at_max;
    } else if (s == LeafletState::at_min && lo > 0) {
      s = LeafletState::free;
    } else if (s == LeafletState::at_max && hi > 0) {
      s = LeafletState::free;
    }
    if (s == before) continue;
    // Restart at every switch. An impact makes omega jump; a release keeps the right-hand
    // side continuous in principle, but CVODE's history past the root was computed with the
    // leaflet held, and continuing on it made the error test fail down to h ~ 1e-9 s.
    restart = true;
    if (s != LeafletState::free) {
      // Arrived at a stop: stay only if the net force presses the leaflet against it.
      const double a = v.acceleration(y_[state::theta_mi + k], 0.0, d.dP[k],
                                      v.flow_ml_per_s(y_[state::theta_mi + k], d.dP[k]));
      const bool held = (s == LeafletState::at_min) ? a <= 0 : a >= 0;
      if (by_angle && s == LeafletState::at_min) {
        if (k == static_cast<std::size_t>(ValveId::aortic))
          record_aortic_closure(circ_.derived(t_, y_.data(), drive_));
        else if (k == static_cast<std::size_t>(ValveId::mitral))
          record_mitral_closure(circ_.derived(t_, y_.data(), drive_));
      }
      if (!held) s = LeafletState::free;
    }
  }

  const int ao = r[kRootAorticDp];
  if (ao > 0 && ejecting_ != Ejecting::current) {
    // The last mitral closure before this ejection ends the previous beat's filling.
    if (params_.simulation.end_diastole == EndDiastolePairing::following) {
      if (ejecting_ == Ejecting::pending) {
        pending_.end_diastole = last_mitral_closure_;
        pending_.has_end_diastole = has_mitral_closure_;
      }
    } else {
      current_.end_diastole = last_mitral_closure_;
      current_.has_end_diastole = has_mitral_closure_;
    }
    if (ejecting_ == Ejecting::pending) pending_done_ = true;
    ejecting_ = Ejecting::current;
  } else if (ao < 0 && !by_angle) {
    record_aortic_closure(d);
  }
  if (r[kRootMitralDp] < 0 && !by_angle) record_mitral_closure(d);
  if (r[kRootLvExtremum] != 0 || r[kRootSasExtremum] != 0 || r[kRootPasExtremum] != 0)
    update_extrema(current_, d);

  if (restart) {
    harvest_quadratures();
    reinitialise();
    CVodeSetStopTime(c.mem, current_.onset_s + current_.rr_s);
  }
}

void HeartIntegrator::run_beat(const Beat& beat, std::vector<BeatMeasurements>& completed,
                               TraceSink* trace, double trace_dt_s) {
  auto& c = *cv_;
  beat_index_ = beat.index;
  drive_ = beat.drive;
  t_ = beat.onset_s;
  const double t_end = beat.onset_s + beat.rr_s;

  current_ = BeatMeasurements{};
  current_.onset_s = beat.onset_s;
  current_.rr_s = beat.rr_s;
  {
    const Derived d = circ_.derived(t_, y_.data(), drive_);
    current_.P_lv_max_mmHg = current_.P_lv_min_mmHg = d.P_lv;
    current_.P_sas_max_mmHg = current_.P_sas_min_mmHg = y_[state::P_sas];
    current_.P_pas_max_mmHg = current_.P_pas_min_mmHg = y_[state::P_pas];
  }
  pending_done_ = false;
  // The right-hand side is continuous across the onset (e = 0 and de/dt = 0 on both sides)
  // unless the previous beat was shorter than its own contraction and relaxation.
  if (t_ == 0.0) release_pushed_leaflets();
  if (!activation_finished_ || t_ == 0.0) reinitialise();
  activation_finished_ = beat.drive.ventricle.T_vcp_s + beat.drive.ventricle.T_vrp_s <= beat.rr_s;
  CVodeSetStopTime(c.mem, t_end);

  const long steps_at_onset = steps_taken();
  // Sample k of the beat is at onset + k dt (no accumulated rounding), for onset + k dt
  // < t_end - dt/2, so a beat boundary never gets two samples.
  std::int64_t k_sample = 0;
  double next_sample = beat.onset_s;
  const double last_sample = t_end - 0.5 * trace_dt_s;
  while (true) {
    // Samples due now are taken from the current state: CVODE cannot be asked for an
    // output time that is not ahead of its current time.
    while (trace && next_sample <= t_ + 1e-12 && next_sample < last_sample) {
      Derived d;
      State dy{};
      circ_.derivatives(t_, y_.data(), dy.data(), drive_, leaflets_, &d);
      trace->sample(next_sample, y_, d);
      next_sample = beat.onset_s + static_cast<double>(++k_sample) * trace_dt_s;
    }
    if (trace && next_sample >= last_sample) next_sample = t_end;
    const double tout = trace ? std::min(next_sample, t_end) : t_end;
    double tret = t_;
    // CVODE's step limit applies to one CVode call; the beat's calls (one per root and trace
    // sample) share solver.max_steps_per_beat.
    const long used = steps_taken() - steps_at_onset;
    const long budget = static_cast<long>(params_.solver.max_steps_per_beat) - used;
    int flag = CV_TOO_MUCH_WORK;
    if (budget > 0) {
      CVodeSetMaxNumSteps(c.mem, budget);
      flag = CVode(c.mem, tout, c.y, &tret, CV_NORMAL);
    }
    // On failure too: CVODE returns its last successful time and state, which the report shows.
    t_ = tret;
    const double* yv = N_VGetArrayPointer(c.y);
    std::copy(yv, yv + kStateCount, y_.begin());
    if (flag == CV_TOO_MUCH_WORK) {
      std::ostringstream os;
      os << "more than solver.max_steps_per_beat = " << params_.solver.max_steps_per_beat
         << " solver steps in one beat";
      fail(os.str(), flag);
    }
    if (flag < 0) fail("CVODE failed", flag);
    if (flag == CV_ROOT_RETURN) {
      handle_roots();
      if (pending_done_ && has_pending_) {
        completed.push_back(pending_);
        has_pending_ = false;
      }
      pending_done_ = false;
      continue;
    }
    if (t_ >= t_end) break;
  }
  t_ = t_end;
  harvest_quadratures();
  update_extrema(current_, circ_.derived(t_, y_.data(), drive_));
  for (double v : y_)
    if (!std::isfinite(v)) fail("non-finite state after beat", 0);

  if (has_pending_) {
    completed.push_back(pending_);
    has_pending_ = false;
    if (ejecting_ == Ejecting::pending) ejecting_ = Ejecting::none;
  }
  if (ejecting_ == Ejecting::current) {
    pending_ = current_;
    has_pending_ = true;
    ejecting_ = Ejecting::pending;
  } else {
    completed.push_back(current_);
  }
}

void HeartIntegrator::finish(std::vector<BeatMeasurements>& completed) {
  if (has_pending_) completed.push_back(pending_);
  has_pending_ = false;
  ejecting_ = Ejecting::none;
}

}  // namespace afsim
