#pragma once
// Beat schedule: turns the RR sequence into what drives the heart during each beat.
//
// At the onset of beat n (docs/model.md section 7.7) the RR interval RR_n is drawn (the
// first simulation.transient_beats beats take the generator's transient_rr_s instead, if it
// has one: a recorded series runs its transient at its mean RR) and
//   T_vcp,n = T_vcp(1 s) * s(RR_n),  T_vrp,n = T_vrp(1 s) * s(RR_n),
//   s = sqrt(RR_n / 1 s) (default), RR_n / 1 s (linear) or 1 (fixed);
//   atrial bump (sinus rhythm): start onset_n + f_on RR_n, width f_w RR_n;
//   LV contractility E_lv,A(n) (docs/model.md section 8), x = RR_{n-1} / RR_{n-2} (1 for n < 2):
//     none:             E_lv,A
//     mean_preserving:  E_lv,A (a x + b) / (a + b)
//     absolute:         (a x + b) - E_lv,B        (E_max(n) = a x + b)
#include <cstdint>
#include <memory>

#include "afsim/model/beat_drive.hpp"
#include "afsim/model/parameters.hpp"
#include "afsim/rhythm/rr_generator.hpp"

namespace afsim {

struct Beat {
  std::int64_t index = 0;  ///< 0-based, counting transient beats
  double onset_s = 0;
  double rr_s = 0;
  BeatDrive drive;
};

class BeatSchedule {
 public:
  BeatSchedule(const Parameters& p, std::unique_ptr<RrGenerator> rr);
  /// The next beat, starting where the previous one ended (the first starts at t = 0).
  Beat next();
  const RrGenerator& generator() const { return *rr_; }

 private:
  double systolic_scale(double rr_s) const;
  ActivationParameters act_;
  ContractilityParameters con_;
  double E_lv_active_ = 0;
  double E_lv_passive_ = 0;
  std::unique_ptr<RrGenerator> rr_;
  std::int64_t transient_beats_ = 0;
  std::int64_t n_ = 0;
  double t_next_s_ = 0;
  double rr_prev1_s_ = 0, rr_prev2_s_ = 0;
  AtrialBump last_bump_;
};

}  // namespace afsim
