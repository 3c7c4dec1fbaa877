#pragma once
// A diagnostic seam of the one-step methods: each rejected step attempt can be reported to an
// observer (the benchmark counts rejections by cause and phase of the beat). Nothing in a run
// sets one; a method with none pays one pointer test per rejection.
#include <cstdint>

namespace afsim {

/// A step attempt the error test (or a non-finite stage) refused.
struct RejectedAttempt {
  double t_s = 0;         ///< start of the attempt
  double h_s = 0;         ///< its length
  double error_norm = 0;  ///< the weighted RMS error (infinite when a stage was not finite)
  /// Accepted steps since the method's last reset(): 0 for the first step after a restart
  /// (a leaflet impact or release, or a beat onset that restarts the stepper).
  std::int64_t accepted_since_reset = 0;
};

class RejectionObserver {
 public:
  virtual ~RejectionObserver() = default;
  virtual void rejected(const RejectedAttempt& attempt) = 0;
};

}  // namespace afsim
