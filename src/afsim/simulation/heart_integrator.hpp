#pragma once
// Integrates the circulation beat by beat and measures each beat while it integrates (no
// waveform is stored). It wires three pieces that know nothing of each other:
//   model:    Circulation (the 22 ODEs) and LeafletStops (the valves' hard stops as a hybrid
//             system: event functions and switching rules);
//   solver:   a Stepper (solver.method) that integrates, locates roots and integrates the
//             recorder's integrands;
//   analysis: a BeatRecorder that turns events, snapshots and integrals into BeatMeasurements.
// At a root the leaflet rules are applied first (an impact resets theta and omega), then the
// recorder sees the instant; the stepper restarts when a leaflet changed mode. At a beat onset
// the right-hand side is continuous (e = 0 and de/dt = 0 on both sides) unless the previous beat
// was shorter than its own contraction and relaxation, in which case the stepper restarts too.
#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "afsim/analysis/beat_indexes.hpp"
#include "afsim/analysis/beat_recorder.hpp"
#include "afsim/model/circulation.hpp"
#include "afsim/model/leaflet_stops.hpp"
#include "afsim/model/parameters.hpp"
#include "afsim/rhythm/beat_schedule.hpp"
#include "afsim/solver/solver_statistics.hpp"
#include "afsim/solver/stepper.hpp"

namespace afsim {

/// Receives samples of the solution at a fixed interval (trace.csv).
class TraceSink {
 public:
  virtual ~TraceSink() = default;
  virtual void sample(double t_s, const State& y, const AlgebraicQuantities& d) = 0;
};

/// The circulation in its current leaflet modes and beat drive, as a stepper sees it: the
/// 22 ODEs, the event functions of the leaflet stops then of the recorder, and the recorder's
/// integrands.
class HeartProblem final : public StepperProblem {
 public:
  static constexpr std::size_t kEventCount = LeafletStops::kEventCount + BeatRecorder::kEventCount;

  explicit HeartProblem(const Parameters& p);
  std::size_t state_count() const override { return kStateCount; }
  std::size_t event_count() const override { return kEventCount; }
  std::size_t integrand_count() const override { return BeatRecorder::kIntegrandCount; }
  void rhs(double t_s, const double* y, double* dydt) override {
    circulation.derivatives(t_s, y, dydt, drive, modes);
  }
  void jacobian(double t_s, const double* y, double* J) override {
    circulation.jacobian(t_s, y, J, drive, modes);
  }
  void time_derivative(double t_s, const double* y, double* dfdt) override {
    circulation.time_derivative(t_s, y, dfdt, drive, modes);
  }
  /// rhs, jacobian and time_derivative at one (t, y) in one call (Rosenbrock methods).
  void linearise(double t_s, const double* y, double* dydt, double* J, double* dfdt) {
    circulation.linearisation(t_s, y, dydt, J, dfdt, drive, modes);
  }
  void events(double t_s, const double* y, double* g) override;
  void integrands(double t_s, const double* y, double* q) override;

  Circulation circulation;
  LeafletModes modes{};
  BeatDrive drive{};
  double impact_tolerance_rad = 0;  ///< see LeafletStops
};

/// The tolerances and limits of p.solver as every stepper takes them: rtol, atol times each
/// state's typical magnitude (solver.state_scale), max_step_s, the Jacobian choice.
StepperSettings stepper_settings(const Parameters& p);

/// The stepper of p.solver.method with settings s (usually stepper_settings(p); a benchmark
/// may add a rejection observer) over `problem`, starting at (t = 0, y0).
std::unique_ptr<Stepper> make_stepper(const Parameters& p, const StepperSettings& s,
                                      HeartProblem& problem, const State& y0);

/// Makes the stepper of a HeartIntegrator over its problem, starting at (t = 0, y0). It lets a
/// caller (a benchmark, a test) integrate with a method that has no solver.method key.
using StepperFactory =
    std::function<std::unique_ptr<Stepper>(HeartProblem& problem, const State& y0)>;

class HeartIntegrator {
 public:
  /// The stepper of solver.method.
  explicit HeartIntegrator(const Parameters& p);
  /// The stepper `factory` makes (an empty factory: the stepper of solver.method).
  HeartIntegrator(const Parameters& p, const StepperFactory& factory);
  ~HeartIntegrator();
  HeartIntegrator(const HeartIntegrator&) = delete;
  HeartIntegrator& operator=(const HeartIntegrator&) = delete;

  /// Integrates one beat window [onset, onset + RR); appends the beats whose measurement
  /// finished (0, 1 or 2 of them) to `completed`.
  void run_beat(const Beat& beat, std::vector<BeatMeasurements>& completed,
                TraceSink* trace = nullptr, double trace_dt_s = 1e-3);
  /// Reports the beat still waiting for its end-systole.
  void finish(std::vector<BeatMeasurements>& completed);

  const State& state() const { return y_; }
  double time_s() const { return t_; }
  const Circulation& circulation() const { return problem_.circulation; }
  const LeafletModes& leaflets() const { return problem_.modes; }
  /// How far past a stop a free leaflet may go before its impact is counted (LeafletStops).
  double impact_tolerance_rad() const { return problem_.impact_tolerance_rad; }
  SolverStatistics statistics() const;
  std::string method_name() const { return stepper_->method_name(); }

 private:
  void handle_roots(std::vector<BeatMeasurements>& completed);
  void take_integrals();
  [[noreturn]] void fail(const std::string& what, const std::string& detail) const;

  Parameters params_;
  HeartProblem problem_;
  BeatRecorder recorder_;
  std::unique_ptr<Stepper> stepper_;
  State y_{};
  double t_ = 0;
  std::int64_t beat_index_ = 0;
  std::int64_t events_ = 0;
  bool activation_finished_ = true;  ///< previous beat relaxed fully before its end
  std::array<double, BeatRecorder::kIntegrandCount> integrals_{};
};

}  // namespace afsim
