#pragma once
// Numerically stable running statistics.
//
// RunningStats: Welford's update for per-beat values,
//   n += 1; d = x - mean; mean += d / n; M2 += d (x - mean);  sd = sqrt(M2 / (n - 1)).
// TimeWeightedStats: mean and SD of a continuous signal x(t) over the union of
// intervals, built from per-interval integrals I1 = int x dt and I2 = int x^2 dt.
// Each interval is turned into (T, mean_i = I1/T, M2_i = I2 - T mean_i^2) and merged
// with Chan's pairwise formula, so no grand sum of x^2 is ever differenced:
//   M2 = M2_a + M2_b + (mean_b - mean_a)^2 T_a T_b / (T_a + T_b).
// The temporal SD is the population SD of the signal over time, sqrt(M2 / T).
#include <cmath>
#include <cstdint>
#include <limits>

namespace afsim {

class RunningStats {
 public:
  void add(double x) {
    ++n_;
    const double d = x - mean_;
    mean_ += d / static_cast<double>(n_);
    m2_ += d * (x - mean_);
  }
  std::int64_t count() const { return n_; }
  double mean() const { return n_ > 0 ? mean_ : std::numeric_limits<double>::quiet_NaN(); }
  /// Sample standard deviation (n - 1 denominator); NaN for fewer than two values.
  double sd() const {
    return n_ > 1 ? std::sqrt(m2_ / static_cast<double>(n_ - 1))
                  : std::numeric_limits<double>::quiet_NaN();
  }

 private:
  std::int64_t n_ = 0;
  double mean_ = 0;
  double m2_ = 0;
};

class TimeWeightedStats {
 public:
  /// Adds one interval of length duration_s with integrals int x dt and int x^2 dt.
  void add_interval(double duration_s, double integral_x, double integral_x2) {
    if (!(duration_s > 0)) return;
    const double mean_b = integral_x / duration_s;
    const double m2_b = std::fmax(0.0, integral_x2 - duration_s * mean_b * mean_b);
    merge(duration_s, mean_b, m2_b);
  }
  double duration_s() const { return t_; }
  double mean() const { return t_ > 0 ? mean_ : std::numeric_limits<double>::quiet_NaN(); }
  /// Population SD of the signal over time.
  double sd() const {
    return t_ > 0 ? std::sqrt(m2_ / t_) : std::numeric_limits<double>::quiet_NaN();
  }

 private:
  void merge(double t_b, double mean_b, double m2_b) {
    const double t = t_ + t_b;
    const double d = mean_b - mean_;
    mean_ += d * t_b / t;
    m2_ += m2_b + d * d * t_ * t_b / t;
    t_ = t;
  }
  double t_ = 0;
  double mean_ = 0;
  double m2_ = 0;
};

}  // namespace afsim
