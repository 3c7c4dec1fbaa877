#include "afsim/rhythm/random_stream.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace afsim {
namespace {

/// splitmix64 finalizer (Steele, Lea, Flood 2014): a bijection on 64-bit integers.
constexpr std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

/// Engine seed. For fixed seed the map stream_id -> result is a bijection (xor with a constant,
/// then bijections), and likewise for fixed stream_id, so no two streams of one seed coincide.
constexpr std::uint64_t mix_seed(std::uint64_t seed, std::uint64_t stream_id) {
  return splitmix64(splitmix64(seed) ^ splitmix64(stream_id + 0x632BE59BD9B4E019ULL));
}

}  // namespace

RandomStream::RandomStream(std::uint64_t seed, std::uint64_t stream_id)
    : seed_(seed), stream_id_(stream_id), engine_(mix_seed(seed, stream_id)) {}

double RandomStream::uniform_open01() {
  constexpr double kTwoPowMinus53 = 0x1.0p-53;
  for (;;) {
    const std::uint64_t k = engine_() >> 11;  // 53 random bits
    if (k != 0) {
      return static_cast<double>(k) * kTwoPowMinus53;  // exact: k < 2^53
    }
  }
}

double RandomStream::standard_normal() {
  if (has_cached_normal_) {
    has_cached_normal_ = false;
    return cached_normal_;
  }
  for (;;) {
    const double v1 = 2.0 * uniform_open01() - 1.0;
    const double v2 = 2.0 * uniform_open01() - 1.0;
    const double s = v1 * v1 + v2 * v2;
    if (s > 0.0 && s < 1.0) {
      const double factor = std::sqrt(-2.0 * std::log(s) / s);
      cached_normal_ = v2 * factor;
      has_cached_normal_ = true;
      return v1 * factor;
    }
  }
}

double RandomStream::exponential(double rate_per_s) {
  if (!(rate_per_s > 0.0) || !std::isfinite(rate_per_s)) {
    throw std::invalid_argument(
        "RandomStream::exponential: rate must be positive and finite, got " +
        std::to_string(rate_per_s) + " 1/s");
  }
  return -std::log(uniform_open01()) / rate_per_s;
}

}  // namespace afsim
