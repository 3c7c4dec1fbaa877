#pragma once
// A Stepper over any one-step method of solver/ (one_step_method.hpp: Rosenbrock, explicit
// Runge-Kutta): the method takes accepted steps; this class locates the roots of the problem's
// event functions on each step's dense output and integrates the problem's integrands on it.
//
// - Events: after each accepted step [t0, t1] the event functions are evaluated at the end of
//   the stretch still to be reported, and RootSearch<M> (root_locator.hpp, Illinois on the
//   interpolant, to 1e-10 s) finds the earliest sign change. The stepper then reports that
//   instant with the interpolated state; the rest of the step stays available, so a root that
//   changes nothing (an extremum) costs no step. A reset() (the caller changed the state or the
//   problem) restarts the method there with its proposed step size: a one-step method needs
//   no history, so a restart costs nothing but the step that follows.
// - Output at t_out inside a step is interpolated, as CVODE's CV_NORMAL mode, and is an
//   observation only: roots and integrals are taken over the same stretches as without it.
// - Integrals: 3-point Gauss-Legendre on the dense output of each reported stretch (exact for
//   polynomials of degree 5; the interpolants are of degree 3-5 and the integrands smooth).
// - The stop time is never stepped past: it is the method's t_limit.
// Problem must be a final class with rhs, jacobian, time_derivative (Rosenbrock methods),
// events and integrands of StepperProblem, N states, M event functions and Q integrands.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>
#include <string>
#include <utility>

#include "afsim/solver/one_step_method.hpp"
#include "afsim/solver/root_locator.hpp"
#include "afsim/solver/stepper.hpp"

namespace afsim {

template <class Method, class Problem, std::size_t N, std::size_t M, std::size_t Q>
requires OneStepMethod<Method, Problem, N>
class OneStepStepper final : public Stepper {
 public:
  OneStepStepper(Problem& problem, const StepperSettings& settings, double t0_s, const double* y0,
                 std::string name)
      : problem_(problem), method_(one_step_settings(settings)), name_(std::move(name)) {
    if (settings.atol.size() != N)
      throw SolverError(name_ + ": one absolute tolerance per state is required");
    reset(t0_s, y0);
    statistics_.reinitialisations = 0;
  }

  std::string method_name() const override { return name_; }

  void reset(double t_s, const double* y) override {
    method_.reset(t_s, y);
    t_ = t_s;
    std::copy(y, y + N, y_.begin());
    in_step_ = false;
    observed_ = false;
    problem_.events(t_, y_.data(), g_.data());
    ++statistics_.root_function_evaluations;
    ++statistics_.reinitialisations;
  }

  void set_stop_time(double t_stop_s) override { t_stop_s_ = t_stop_s; }

  AdvanceResult advance(double t_out_s, std::int64_t max_steps) override {
    observed_ = false;
    std::int64_t steps = 0;
    while (true) {
      if (!in_step_) {
        if (steps >= max_steps) {
          std::ostringstream os;
          os << name_ << ": " << max_steps << " steps taken before reaching t = " << t_out_s
             << " s";
          failure_ = os.str();
          return AdvanceResult::step_limit;
        }
        const StepStatus status = method_.step(problem_, t_stop_s_);
        ++steps;
        if (status != StepStatus::accepted) {
          describe_failure(status);
          return AdvanceResult::failure;
        }
        in_step_ = true;
      }
      // The stretch still to report is (t_, t1]. Its roots are always searched over all of it
      // and its integrals taken only at a root or at the step's end, so an output time inside
      // the step is an observation only: it moves neither the roots nor the quadrature
      // segments, and a run with output times (a trace) has the numbers of a run without.
      const double t1 = method_.t();
      std::array<double, N> y_hi{};
      y_hi_exact_end(y_hi);
      std::array<double, M> g_hi{};
      problem_.events(t1, y_hi.data(), g_hi.data());
      ++statistics_.root_function_evaluations;
      if (changes_sign(g_hi)) {
        const auto r = search_.find(t_, g_, t1, g_hi, [this](double t, std::array<double, M>& g) {
          std::array<double, N> y{};
          method_.dense(t, y.data());
          problem_.events(t, y.data(), g.data());
        });
        statistics_.root_function_evaluations += r.evaluations;
        if (r.found && r.t_root_s <= t_out_s) {
          const double tr = r.t_root_s;
          if (tr < t1) method_.dense(tr, y_hi.data());
          integrate(t_, tr);
          t_ = tr;
          y_ = y_hi;
          g_ = r.g_root;
          for (std::size_t k = 0; k < M; ++k) directions_[k] = r.direction[k];
          if (tr >= t1) in_step_ = false;
          return AdvanceResult::root;
        }
      }
      if (t_out_s < t1) {  // an output time inside the step, before any root: observe it
        method_.dense(t_out_s, y_observed_.data());
        t_observed_ = t_out_s;
        observed_ = true;
        return AdvanceResult::reached;
      }
      integrate(t_, t1);
      t_ = t1;
      y_ = y_hi;
      g_ = g_hi;
      in_step_ = false;
      if (t_ >= t_out_s || t_ >= t_stop_s_) return AdvanceResult::reached;
    }
  }

  double t() const override { return observed_ ? t_observed_ : t_; }
  const double* y() const override { return observed_ ? y_observed_.data() : y_.data(); }
  const int* root_directions() const override { return directions_.data(); }

  void take_integrals(double* out) override {
    std::copy(integrals_.begin(), integrals_.end(), out);
    integrals_.fill(0.0);
  }

  std::string failure_detail() const override { return failure_; }

  SolverStatistics statistics() const override {
    SolverStatistics s = statistics_;
    const OneStepCounters& c = method_.counters();
    s.steps = c.accepted_steps;
    s.error_test_failures = c.rejected_steps;
    s.rhs_evaluations = c.rhs_evaluations;
    s.jacobian_evaluations = c.jacobian_evaluations;
    return s;
  }

  const Method& method() const { return method_; }

 private:
  static OneStepSettings<N> one_step_settings(const StepperSettings& s) {
    OneStepSettings<N> o;
    o.rtol = s.rtol;
    for (std::size_t i = 0; i < N && i < s.atol.size(); ++i) o.atol[i] = s.atol[i];
    o.h_max_s = s.max_step_s;
    o.rejection_observer = s.rejection_observer;
    return o;
  }

  void y_hi_exact_end(std::array<double, N>& y) const {
    std::copy(method_.y(), method_.y() + N, y.begin());
  }

  bool changes_sign(const std::array<double, M>& g_hi) const {
    for (std::size_t k = 0; k < M; ++k)
      if ((g_[k] > 0) != (g_hi[k] > 0) || g_[k] == 0 || g_hi[k] == 0) return true;
    return false;
  }

  /// Adds the integrals of the integrands over [a, b] (inside the last accepted step).
  void integrate(double a, double b) {
    if (!(b > a)) return;
    // Gauss-Legendre, 3 points on [a, b].
    constexpr double x = 0.38729833462074168852;  // sqrt(3/5) / 2
    constexpr std::array<double, 3> nodes = {0.5 - x, 0.5, 0.5 + x};
    constexpr std::array<double, 3> weights = {5.0 / 18.0, 8.0 / 18.0, 5.0 / 18.0};
    const double h = b - a;
    for (std::size_t p = 0; p < 3; ++p) {
      const double t = a + nodes[p] * h;
      std::array<double, N> y{};
      method_.dense(t, y.data());
      std::array<double, Q> q{};
      problem_.integrands(t, y.data(), q.data());
      for (std::size_t i = 0; i < Q; ++i) integrals_[i] += weights[p] * h * q[i];
    }
  }

  void describe_failure(StepStatus status) {
    std::ostringstream os;
    os.precision(6);
    os << name_ << ": ";
    switch (status) {
      case StepStatus::step_too_small:
        os << "step size below its minimum";
        break;
      case StepStatus::too_many_rejections:
        os << "too many rejected steps in a row";
        break;
      case StepStatus::non_finite:
        os << "non-finite right-hand side, Jacobian or state";
        break;
      case StepStatus::singular_matrix:
        os << "singular Newton matrix";
        break;
      case StepStatus::accepted:
        break;
    }
    os << " at t = " << method_.t() << " s (proposed step " << method_.proposed_step() << " s)";
    failure_ = os.str();
  }

  Problem& problem_;
  Method method_;
  std::string name_;
  RootSearch<M> search_{};
  double t_ = 0;
  std::array<double, N> y_{};
  bool in_step_ = false;  ///< (t_, y_) lies inside the method's last step, before its end
  /// The last advance() stopped at an output time inside the step: t() and y() report it,
  /// while (t_, y_, g_) stay where the roots and integrals were last taken.
  bool observed_ = false;
  double t_observed_ = 0;
  std::array<double, N> y_observed_{};
  std::array<double, M> g_{};
  std::array<int, M> directions_{};
  std::array<double, Q> integrals_{};
  double t_stop_s_ = std::numeric_limits<double>::infinity();
  SolverStatistics statistics_{};
  std::string failure_;
};

}  // namespace afsim
