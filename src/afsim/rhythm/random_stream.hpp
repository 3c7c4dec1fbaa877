#pragma once
// Reproducible random variates for the RR process.
//
//   engine    std::mt19937_64, seeded with splitmix64(splitmix64(seed) ^ splitmix64(stream_id + c))
//   uniform   u = k * 2^-53, k = the top 53 bits of one engine output, k = 0 redrawn: u in (0, 1)
//   normal    Marsaglia polar method: v1, v2 = 2u - 1, s = v1^2 + v2^2 in (0, 1),
//             z = v * sqrt(-2 ln(s) / s); two variates per accepted pair, the second is cached
//   exp(rate) -ln(u) / rate   [rate in 1/s, result in s]
//
// Why not <random>'s distributions: the output sequence of std::mt19937_64 is fixed by the C++
// standard, but std::uniform_real_distribution, std::normal_distribution and
// std::exponential_distribution are implementation-defined (libstdc++, libc++ and MSVC give
// different numbers for the same engine state). A seed must mean the same RR sequence on every
// platform, so the transforms are written here. The integer stream and uniform_open01() are
// bit-exact everywhere (integer arithmetic and an exact scaling); standard_normal() and
// exponential() additionally rely on std::log and std::sqrt (sqrt is correctly rounded by IEEE
// 754; log is in practice correctly rounded or within 1 ulp in the common libms) and on the
// compiler not contracting a*b + c into an FMA.
#include <cstdint>
#include <random>

namespace afsim {

class RandomStream {
 public:
  /// Independent streams for the same seed are told apart by stream_id (e.g. one per run of
  /// an ensemble). For a fixed seed, distinct stream ids give distinct engine seeds, and vice
  /// versa.
  explicit RandomStream(std::uint64_t seed, std::uint64_t stream_id = 0);

  /// Uniform on the open interval (0, 1), resolution 2^-53.
  double uniform_open01();
  /// Standard normal N(0, 1).
  double standard_normal();
  /// Exponential with rate rate_per_s (> 0, finite); mean 1 / rate_per_s, in s.
  double exponential(double rate_per_s);

  std::uint64_t seed() const { return seed_; }
  std::uint64_t stream_id() const { return stream_id_; }

 private:
  std::uint64_t seed_;
  std::uint64_t stream_id_;
  std::mt19937_64 engine_;
  double cached_normal_ = 0.0;
  bool has_cached_normal_ = false;
};

}  // namespace afsim
