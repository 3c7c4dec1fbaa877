#pragma once
// Counts the rejected step attempts of a one-step method by cause and phase of the beat
// (afsim_bench). A rejected attempt [t, t + h] is, in this order of precedence:
//   restart   the first step after a reset (a leaflet impact or release, or a beat onset that
//             restarts the stepper): the method tried the step size it had before the switch;
//   boundary  it spans an activation phase boundary (ventricular contraction -> relaxation,
//             end of relaxation; the start and end of an atrial bump), where e''(t) jumps;
//   ejection  the aortic leaflet is off its closed stop;
//   filling   the mitral leaflet is off its closed stop;
//   elsewhere none of these (isovolumic phases, diastasis).
#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "afsim/model/circulation.hpp"
#include "afsim/simulation/heart_integrator.hpp"
#include "afsim/solver/rejection_observer.hpp"

namespace afsim::bench {

enum class RejectionCause : std::uint8_t { restart, boundary, ejection, filling, elsewhere };
inline constexpr std::size_t kRejectionCauseCount = 5;
inline constexpr std::array<std::string_view, kRejectionCauseCount> kRejectionCauseNames = {
    "restart", "boundary", "ejection", "filling", "elsewhere"};

class RejectionCauses final : public RejectionObserver {
 public:
  /// The problem whose beat drive and leaflet modes classify each rejection.
  void watch(const HeartProblem* problem) { problem_ = problem; }

  void rejected(const RejectedAttempt& a) override {
    ++counts_[static_cast<std::size_t>(classify(a))];
  }

  const std::array<std::int64_t, kRejectionCauseCount>& counts() const { return counts_; }
  void clear() { counts_.fill(0); }

 private:
  RejectionCause classify(const RejectedAttempt& a) const {
    if (a.accepted_since_reset == 0) return RejectionCause::restart;
    if (!problem_) return RejectionCause::elsewhere;
    const double t0 = a.t_s, t1 = a.t_s + a.h_s;
    auto inside = [t0, t1](double b) { return b > t0 && b <= t1; };
    const BeatDrive& d = problem_->drive;
    const double contraction_end = d.ventricle.onset_s + d.ventricle.T_vcp_s;
    if (inside(contraction_end) || inside(contraction_end + d.ventricle.T_vrp_s))
      return RejectionCause::boundary;
    for (const AtrialBump& b : {d.atrial_previous, d.atrial_current})
      if (b.duration_s > 0 && (inside(b.start_s) || inside(b.start_s + b.duration_s)))
        return RejectionCause::boundary;
    const auto& modes = problem_->modes;
    if (modes[static_cast<std::size_t>(ValveId::aortic)] != LeafletState::at_min)
      return RejectionCause::ejection;
    if (modes[static_cast<std::size_t>(ValveId::mitral)] != LeafletState::at_min)
      return RejectionCause::filling;
    return RejectionCause::elsewhere;
  }

  const HeartProblem* problem_ = nullptr;
  std::array<std::int64_t, kRejectionCauseCount> counts_{};
};

}  // namespace afsim::bench
