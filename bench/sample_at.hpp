#pragma once
// A TraceSink that keeps the trace sample nearest to a requested instant (the benchmarks take
// their mid-systole state from a run this way).
#include <cmath>
#include <limits>

#include "afsim/simulation/heart_integrator.hpp"

namespace afsim::bench {

class SampleAt final : public TraceSink {
 public:
  explicit SampleAt(double t_s) : t_s_(t_s) {}
  void sample(double t_s, const State& y, const Derived&) override {
    const double dist = std::fabs(t_s - t_s_);
    if (dist < best_dist_) {
      best_dist_ = dist;
      y_ = y;
    }
  }
  const State& state() const { return y_; }

 private:
  double t_s_;
  double best_dist_ = std::numeric_limits<double>::infinity();
  State y_{};
};

}  // namespace afsim::bench
