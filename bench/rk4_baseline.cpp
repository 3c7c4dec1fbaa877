#include "rk4_baseline.hpp"

#include <array>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>

#include "afsim/analysis/running_stats.hpp"
#include "afsim/model/circulation.hpp"
#include "afsim/rhythm/beat_schedule.hpp"
#include "afsim/rhythm/rr_generator.hpp"

namespace afsim::bench {

namespace {

namespace s = state;
constexpr std::size_t kMitral = static_cast<std::size_t>(ValveId::mitral);
constexpr std::size_t kAortic = static_cast<std::size_t>(ValveId::aortic);
// Same offset as the integrator's aortic-opening root function (heart_integrator.cpp).
constexpr double kFlowRootOffset_mmHg = 1e-10;

/// What is accumulated for one beat window until the beat is complete.
struct BeatAcc {
  double rr_s = 0;
  bool has_es = false, has_ed = false;
  double V_es_ml = 0, V_ed_ml = 0;
  double int_P_lv = 0, int_P_sas = 0, int_V_lv = 0;
};

enum class Ejecting { none, pending, current };

class Rk4Runner {
 public:
  Rk4Runner(const Parameters& p, std::int64_t collected, double dt_s)
      : p_(p),
        circ_(p),
        schedule_(p, make_rr_generator(p.rhythm, p.simulation.seed, 0)),
        collected_target_(collected),
        dt_s_(dt_s) {
    y_ = circ_.initial_state();
  }

  Rk4Result run() {
    const auto wall0 = std::chrono::steady_clock::now();
    const std::int64_t total = p_.simulation.transient_beats + collected_target_;
    // As run_simulation: a beat is complete once the next ejection began, so up to two more
    // beats are simulated (not collected); then the beat still waiting is reported.
    while (completed_ < total) {
      if (started_ < total + 2) {
        run_beat(schedule_.next());
        ++started_;
      } else {
        if (has_pending_) complete(pending_);
        has_pending_ = false;
        break;
      }
    }
    Rk4Result r;
    r.dt_s = dt_s_;
    r.simulated_beats = started_;
    r.collected_beats = collected_;
    r.steps = steps_;
    r.rhs_evaluations = 4 * steps_;
    r.wall_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    r.mean_SV_ml = sv_.mean();
    r.mean_EF_pct = ef_.mean();
    r.sv_beats = sv_.count();
    r.mean_P_lv_mmHg = int_P_lv_ / collected_time_s_;
    r.mean_P_sas_mmHg = int_P_sas_ / collected_time_s_;
    r.mean_V_lv_ml = int_V_lv_ / collected_time_s_;
    return r;
  }

 private:
  /// Held/free for every leaflet from the force at the start of the step (see header).
  void decide_leaflets(const Derived& d) {
    for (std::size_t k = 0; k < kValveCount; ++k) {
      const Valve& v = circ_.valve(static_cast<ValveId>(k));
      if (v.ideal) {
        leaflets_[k] = LeafletState::free;
        continue;
      }
      double& theta = y_[s::theta_mi + k];
      double& omega = y_[s::omega_mi + k];
      // Acceleration with the leaflet at rest, as the integrator's release test.
      const double a0 = d.accel[k] + v.Kf * omega;
      if (theta <= v.theta_min_rad && omega <= 0 && a0 <= 0) {
        leaflets_[k] = LeafletState::at_min;
        omega = 0;
      } else if (theta >= v.theta_max_rad && omega >= 0 && a0 >= 0) {
        leaflets_[k] = LeafletState::at_max;
        omega = 0;
      } else {
        leaflets_[k] = LeafletState::free;
      }
    }
  }

  /// dy/dt with every leaflet free, then the rows of held leaflets zeroed: the same as
  /// Circulation::derivatives with the decided states, without a second model evaluation.
  void rhs(double t, const double* y, double* dy, Derived* d) const {
    circ_.derivatives(t, y, dy, drive_, kAllFree, d);
    for (std::size_t k = 0; k < kValveCount; ++k) {
      if (leaflets_[k] == LeafletState::free) continue;
      dy[s::theta_mi + k] = 0.0;
      dy[s::omega_mi + k] = 0.0;
    }
  }

  void aortic_opening() {
    if (ejecting_ == Ejecting::current) return;
    if (ejecting_ == Ejecting::pending) {
      pending_.has_ed = has_mitral_closure_;
      pending_.V_ed_ml = last_mitral_closure_V_ml_;
      if (has_pending_) complete(pending_);
      has_pending_ = false;
    }
    ejecting_ = Ejecting::current;
  }

  void aortic_closure(double V_lv_ml) {
    if (ejecting_ == Ejecting::current) {
      current_.has_es = true;
      current_.V_es_ml = V_lv_ml;
    } else if (ejecting_ == Ejecting::pending) {
      pending_.has_es = true;
      pending_.V_es_ml = V_lv_ml;
    }
  }

  void complete(const BeatAcc& b) {
    ++completed_;
    if (completed_ <= p_.simulation.transient_beats) return;
    if (collected_ >= collected_target_) return;
    ++collected_;
    collected_time_s_ += b.rr_s;
    int_P_lv_ += b.int_P_lv;
    int_P_sas_ += b.int_P_sas;
    int_V_lv_ += b.int_V_lv;
    if (b.has_es && b.has_ed) {
      const double sv = b.V_ed_ml - b.V_es_ml;
      sv_.add(sv);
      ef_.add(sv / b.V_ed_ml * 100.0);
    }
  }

  void run_beat(const Beat& beat) {
    drive_ = beat.drive;
    current_ = BeatAcc{};
    current_.rr_s = beat.rr_s;
    const auto n = static_cast<std::int64_t>(std::ceil(beat.rr_s / dt_s_ - 1e-9));
    const double h = beat.rr_s / static_cast<double>(n);
    State k1, k2, k3, k4, yt;
    Derived d;
    double dP_ao_prev = 0;  // dP_ao + offset at the end of the previous step (i > 0)
    for (std::int64_t i = 0; i < n; ++i) {
      const double t = beat.onset_s + static_cast<double>(i) * h;
      // Stage 1 (its Derived also gives the leaflet forces and the opening test).
      circ_.derivatives(t, y_.data(), k1.data(), drive_, kAllFree, &d);
      const double dP_ao = d.dP[kAortic] + kFlowRootOffset_mmHg;
      if (i > 0 && dP_ao_prev <= 0 && dP_ao > 0) aortic_opening();  // during the last step
      dP_ao_prev = dP_ao;
      decide_leaflets(d);
      for (std::size_t k = 0; k < kValveCount; ++k) {
        if (leaflets_[k] == LeafletState::free) continue;
        k1[s::theta_mi + k] = 0.0;
        k1[s::omega_mi + k] = 0.0;
      }
      const double x1[3] = {d.P_lv, y_[s::P_sas], y_[s::V_lv]};
      for (std::size_t j = 0; j < kStateCount; ++j) yt[j] = y_[j] + 0.5 * h * k1[j];
      rhs(t + 0.5 * h, yt.data(), k2.data(), &d);
      const double x2[3] = {d.P_lv, yt[s::P_sas], yt[s::V_lv]};
      for (std::size_t j = 0; j < kStateCount; ++j) yt[j] = y_[j] + 0.5 * h * k2[j];
      rhs(t + 0.5 * h, yt.data(), k3.data(), &d);
      const double x3[3] = {d.P_lv, yt[s::P_sas], yt[s::V_lv]};
      for (std::size_t j = 0; j < kStateCount; ++j) yt[j] = y_[j] + h * k3[j];
      rhs(t + h, yt.data(), k4.data(), &d);
      const double x4[3] = {d.P_lv, yt[s::P_sas], yt[s::V_lv]};
      const double w = h / 6.0;
      current_.int_P_lv += w * (x1[0] + 2.0 * x2[0] + 2.0 * x3[0] + x4[0]);
      current_.int_P_sas += w * (x1[1] + 2.0 * x2[1] + 2.0 * x3[1] + x4[1]);
      current_.int_V_lv += w * (x1[2] + 2.0 * x2[2] + 2.0 * x3[2] + x4[2]);

      const State y0 = y_;
      for (std::size_t j = 0; j < kStateCount; ++j)
        y_[j] += w * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]);
      ++steps_;

      // Hard stops: clamp; an arrival at theta_min is a closure (angle definition).
      for (std::size_t k = 0; k < kValveCount; ++k) {
        const Valve& v = circ_.valve(static_cast<ValveId>(k));
        if (v.ideal || leaflets_[k] != LeafletState::free) continue;
        double& theta = y_[s::theta_mi + k];
        double& omega = y_[s::omega_mi + k];
        if (theta < v.theta_min_rad) {
          const double th0 = y0[s::theta_mi + k];
          const double f =
              th0 > theta ? std::fmin(1.0, std::fmax(0.0, (th0 - v.theta_min_rad) / (th0 - theta)))
                          : 1.0;
          const double V_lv = y0[s::V_lv] + f * (y_[s::V_lv] - y0[s::V_lv]);
          theta = v.theta_min_rad;
          omega = std::fmax(omega, 0.0);
          if (k == kAortic) aortic_closure(V_lv);
          if (k == kMitral) {
            last_mitral_closure_V_ml_ = V_lv;
            has_mitral_closure_ = true;
          }
        } else if (theta > v.theta_max_rad) {
          theta = v.theta_max_rad;
          omega = std::fmin(omega, 0.0);
        }
      }
    }
    // Opening during the last step of the window.
    const double dP_end = circ_.derived(beat.onset_s + beat.rr_s, y_.data(), drive_).dP[kAortic] +
                          kFlowRootOffset_mmHg;
    if (dP_ao_prev <= 0 && dP_end > 0) aortic_opening();
    for (double v : y_)
      if (!std::isfinite(v))
        throw std::runtime_error("RK4 baseline: non-finite state at beat " +
                                 std::to_string(beat.index) + " (dt = " + std::to_string(dt_s_) +
                                 " s)");

    // End of the window, as HeartIntegrator::run_beat.
    if (has_pending_) {
      complete(pending_);
      has_pending_ = false;
      if (ejecting_ == Ejecting::pending) ejecting_ = Ejecting::none;
    }
    if (ejecting_ == Ejecting::current) {
      pending_ = current_;
      has_pending_ = true;
      ejecting_ = Ejecting::pending;
    } else {
      complete(current_);
    }
  }

  static constexpr std::array<LeafletState, kValveCount> kAllFree = {
      LeafletState::free, LeafletState::free, LeafletState::free, LeafletState::free};

  Parameters p_;
  Circulation circ_;
  BeatSchedule schedule_;
  std::int64_t collected_target_;
  double dt_s_;
  State y_{};
  BeatDrive drive_{};
  std::array<LeafletState, kValveCount> leaflets_{};
  std::int64_t started_ = 0, completed_ = 0, collected_ = 0, steps_ = 0;
  BeatAcc current_{}, pending_{};
  bool has_pending_ = false;
  Ejecting ejecting_ = Ejecting::none;
  double last_mitral_closure_V_ml_ = 0;
  bool has_mitral_closure_ = false;
  RunningStats sv_, ef_;
  double collected_time_s_ = 0, int_P_lv_ = 0, int_P_sas_ = 0, int_V_lv_ = 0;
};

}  // namespace

Rk4Result run_rk4_baseline(const Parameters& p, std::int64_t collected_beats, double dt_s) {
  if (p.simulation.closure != ClosureDefinition::angle ||
      p.simulation.end_diastole != EndDiastolePairing::following)
    throw std::invalid_argument(
        "RK4 baseline implements closure = \"angle\" and end_diastole = \"following\" only");
  if (!(dt_s > 0)) throw std::invalid_argument("RK4 baseline: dt must be positive");
  Rk4Runner runner(p, collected_beats, dt_s);
  return runner.run();
}

}  // namespace afsim::bench
