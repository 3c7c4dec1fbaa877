#pragma once
// Integrates the circulation beat by beat with SUNDIALS CVODE (BDF, Newton, dense
// linear solver) and measures each beat while it integrates (no waveform is stored).
//
// The model is hybrid: each valve leaflet is free, or held at theta_min / theta_max.
// Root functions (13):
//   0..7   per valve: free -> theta - theta_min, theta_max - theta (stop reached);
//          held -> net force at the stop (release when it points away from the stop)
//   8      dP_ao = P_lv - P_sas: rising = aortic opening, falling = end of forward flow
//   9      dP_mi = P_la - P_lv: falling = end of mitral forward flow
//   10-12  dP_lv/dt, dP_sas/dt ~ Q_ao - Q_sas, dP_pas/dt ~ Q_po - Q_pas: extrema
// A leaflet hitting a stop makes omega jump to 0, so the solver is re-initialised there;
// releases and beat onsets keep the right-hand side continuous and need no restart (a
// beat onset does when the previous beat was cut short before it had relaxed). Quadratures (CVODE,
// not error controlled) accumulate int x dt and int x^2 dt of the Table-1 temporal signals and int
// P_lv dV_lv (stroke work) over each beat.
//
// End-systole = aortic closure, end-diastole = mitral closure (SPEC 7.1). "flow": the last
// zero crossing of the forward flow (dP) of the closure; "angle": theta reaches theta_min.
// End-systole of beat n is the last aortic closure before the next aortic opening (it may
// fall after the next onset when RR is very short). End-diastole pairs with it in one of
// two ways (simulation.end_diastole):
//   following: the mitral closure that ends the filling of beat n, i.e. the last one before
//              the next aortic opening (SV_n = volume filled during RR_n; Anselmino 2015's
//              pairing, see docs/model-choices.md);
//   preceding: the last mitral closure before beat n's own aortic opening (the filling of
//              RR_{n-1} that beat n ejects).
// Either way a beat is reported once the next ejection has begun.
#include <array>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "afsim/analysis/beat_indexes.hpp"
#include "afsim/model/circulation.hpp"
#include "afsim/model/parameters.hpp"
#include "afsim/rhythm/beat_schedule.hpp"
#include "afsim/solver/solver_statistics.hpp"

namespace afsim {

/// CVODE failure or a non-finite state, with where it happened.
class SolverError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Receives samples of the solution at a fixed interval (trace.csv).
class TraceSink {
 public:
  virtual ~TraceSink() = default;
  virtual void sample(double t_s, const State& y, const Derived& d) = 0;
};

class HeartIntegrator {
 public:
  explicit HeartIntegrator(const Parameters& p);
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
  const Circulation& circulation() const { return circ_; }
  SolverStatistics statistics() const;
  const std::array<LeafletState, kValveCount>& leaflets() const { return leaflets_; }

 private:
  struct Cvode;
  enum class Ejecting { none, pending, current };

  void reinitialise();
  void release_pushed_leaflets();
  void record_aortic_closure(const Derived& d);
  void record_mitral_closure(const Derived& d);
  void harvest_statistics();
  long steps_taken() const;  ///< all solver steps so far (across re-initialisations)
  void harvest_quadratures();
  void handle_roots();
  void update_extrema(BeatMeasurements& m, const Derived& d) const;
  LeftHeartSnapshot snapshot(const Derived& d) const;
  [[noreturn]] void fail(const std::string& what, int flag) const;

  Parameters params_;
  Circulation circ_;
  std::unique_ptr<Cvode> cv_;
  State y_{};
  double t_ = 0;
  BeatDrive drive_{};
  std::int64_t beat_index_ = 0;
  std::array<LeafletState, kValveCount> leaflets_{};
  SolverStatistics stats_;
  std::string last_cvode_message_;
  std::array<double, 15> quad_base_{};  ///< quadrature values at the last harvest
  bool activation_finished_ = true;     ///< previous beat relaxed fully before its end

  BeatMeasurements current_{};
  BeatMeasurements pending_{};
  bool has_pending_ = false;
  bool pending_done_ = false;  ///< the pending beat's ejection is over (next one began)
  Ejecting ejecting_ = Ejecting::none;
  LeftHeartSnapshot last_mitral_closure_{};
  bool has_mitral_closure_ = false;

  friend struct CvodeCallbacks;
};

}  // namespace afsim
