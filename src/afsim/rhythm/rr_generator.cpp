#include "afsim/rhythm/rr_generator.hpp"

#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>
#include <utility>

#include "afsim/rhythm/af_rr_law.hpp"

namespace afsim {
namespace {

constexpr double kSecondsPerMinute = 60.0;

void require(bool condition, const char* message) {
  if (!condition) throw std::invalid_argument(message);
}

[[noreturn]] void throw_too_many_redraws(const char* who, double rr_min_s) {
  char buffer[200];
  std::snprintf(buffer, sizeof buffer,
                "%s: %lld consecutive draws below rr_min_s = %.4g s; the floor is too high", who,
                static_cast<long long>(kMaxConsecutiveRrRedraws), rr_min_s);
  throw std::runtime_error(buffer);
}

}  // namespace

EmgRrGenerator::EmgRrGenerator(const EmgDistribution& distribution, RandomStream stream,
                               double rr_min_s, std::string law_detail)
    : distribution_(distribution),
      stream_(std::move(stream)),
      rr_min_s_(rr_min_s),
      law_detail_(std::move(law_detail)) {
  require(std::isfinite(distribution.gamma_per_s) && distribution.gamma_per_s > 0.0,
          "EmgRrGenerator: gamma must be positive and finite");
  require(std::isfinite(distribution.sigma_gauss_s) && distribution.sigma_gauss_s >= 0.0,
          "EmgRrGenerator: sigma_G must be non-negative and finite");
  require(std::isfinite(distribution.mu_gauss_s), "EmgRrGenerator: mu_G must be finite");
  require(std::isfinite(rr_min_s), "EmgRrGenerator: rr_min_s must be finite");
}

double EmgRrGenerator::next_rr_s() {
  for (std::int64_t attempt = 0; attempt < kMaxConsecutiveRrRedraws; ++attempt) {
    const double gauss_s =
        distribution_.mu_gauss_s + distribution_.sigma_gauss_s * stream_.standard_normal();
    const double rr_s = gauss_s + stream_.exponential(distribution_.gamma_per_s);
    if (rr_s >= rr_min_s_) return rr_s;
    ++redraws_;
  }
  throw_too_many_redraws("EmgRrGenerator", rr_min_s_);
}

std::optional<RrLaw> EmgRrGenerator::law() const {
  const EmgDistribution e = distribution_;
  return RrLaw{"EMG rate law", "EMG", law_detail_, e.sd_s(), [e](double x) { return e.pdf(x); }};
}

std::string EmgRrGenerator::description() const {
  char buffer[320];
  std::snprintf(buffer, sizeof buffer,
                "AF EMG RR: mean %.4f s (%.1f bpm), cv %.3f, gamma %.4g 1/s, mu_G %.4f s, "
                "sigma_G %.4f s, rr_min %.3f s, seed %llu, stream %llu",
                distribution_.mean_s, kSecondsPerMinute / distribution_.mean_s, distribution_.cv,
                distribution_.gamma_per_s, distribution_.mu_gauss_s, distribution_.sigma_gauss_s,
                rr_min_s_, static_cast<unsigned long long>(stream_.seed()),
                static_cast<unsigned long long>(stream_.stream_id()));
  return buffer;
}

GaussianRrGenerator::GaussianRrGenerator(double mean_s, double sd_s, RandomStream stream,
                                         double rr_min_s)
    : mean_s_(mean_s), sd_s_(sd_s), stream_(std::move(stream)), rr_min_s_(rr_min_s) {
  require(std::isfinite(mean_s) && mean_s > 0.0,
          "GaussianRrGenerator: mean must be positive and finite");
  require(std::isfinite(sd_s) && sd_s >= 0.0,
          "GaussianRrGenerator: sd must be non-negative and finite");
  require(std::isfinite(rr_min_s), "GaussianRrGenerator: rr_min_s must be finite");
  require(sd_s > 0.0 || mean_s >= rr_min_s,
          "GaussianRrGenerator: sd is 0 and mean < rr_min_s; every draw would be rejected");
}

double GaussianRrGenerator::next_rr_s() {
  for (std::int64_t attempt = 0; attempt < kMaxConsecutiveRrRedraws; ++attempt) {
    const double rr_s = mean_s_ + sd_s_ * stream_.standard_normal();
    if (rr_s >= rr_min_s_) return rr_s;
    ++redraws_;
  }
  throw_too_many_redraws("GaussianRrGenerator", rr_min_s_);
}

std::optional<RrLaw> GaussianRrGenerator::law() const {
  if (!(sd_s_ > 0)) return std::nullopt;
  const double mu = mean_s_, sigma = sd_s_;
  return RrLaw{"Gaussian", "Gaussian", "Gaussian", sigma, [mu, sigma](double x) {
                 const double z = (x - mu) / sigma;
                 return std::exp(-0.5 * z * z) / (sigma * std::sqrt(2.0 * std::numbers::pi));
               }};
}

std::string GaussianRrGenerator::description() const {
  char buffer[256];
  std::snprintf(buffer, sizeof buffer,
                "Gaussian RR: mean %.4f s (%.1f bpm), sd %.4f s, rr_min %.3f s, seed %llu, "
                "stream %llu",
                mean_s_, kSecondsPerMinute / mean_s_, sd_s_, rr_min_s_,
                static_cast<unsigned long long>(stream_.seed()),
                static_cast<unsigned long long>(stream_.stream_id()));
  return buffer;
}

FixedRrGenerator::FixedRrGenerator(double rr_s) : rr_s_(rr_s) {
  require(std::isfinite(rr_s) && rr_s > 0.0, "FixedRrGenerator: RR must be positive and finite");
}

std::string FixedRrGenerator::description() const {
  char buffer[96];
  std::snprintf(buffer, sizeof buffer, "Fixed RR: %.4f s (%.1f bpm)", rr_s_,
                kSecondsPerMinute / rr_s_);
  return buffer;
}

RecordedRrGenerator::RecordedRrGenerator(std::shared_ptr<const RrSeries> series)
    : series_(std::move(series)) {
  require(series_ != nullptr && !series_->intervals_s.empty(),
          "RecordedRrGenerator: the series has no intervals");
}

double RecordedRrGenerator::next_rr_s() {
  const auto& rr = series_->intervals_s;
  return next_ < rr.size() ? rr[next_++] : mean_rr_s();
}

std::string RecordedRrGenerator::description() const {
  const RrSeriesStatistics& st = series_->statistics;
  char buffer[160];
  std::snprintf(buffer, sizeof buffer,
                "Recorded RR: %lld intervals, mean %.4f s (%.1f bpm), sd %.4f s, cv %.3f, from ",
                static_cast<long long>(st.count), st.mean_s, kSecondsPerMinute / st.mean_s, st.sd_s,
                st.cv);
  return buffer + series_->source;
}

const char* rhythm_kind_description(RhythmKind kind) {
  switch (kind) {
    case RhythmKind::af:
      return "EMG RR";
    case RhythmKind::nsr:
      return "Gaussian RR";
    case RhythmKind::fixed:
      return "RR = 60/HR";
    case RhythmKind::recorded:
      return "the RR intervals of --rr-file";
  }
  return "?";
}

std::unique_ptr<RrGenerator> make_rr_generator(const RhythmParameters& rhythm, std::uint64_t seed,
                                               std::uint64_t stream_id) {
  require(std::isfinite(rhythm.hr_bpm) && rhythm.hr_bpm > 0.0,
          "make_rr_generator: hr_bpm must be positive and finite");
  const double mean_rr_s = kSecondsPerMinute / rhythm.hr_bpm;
  switch (rhythm.kind) {
    case RhythmKind::af:
      return std::make_unique<EmgRrGenerator>(
          af_rr_distribution(rhythm, mean_rr_s), RandomStream(seed, stream_id), rhythm.rr_min_s,
          std::string("EMG, rhythm.af_law = ") + to_string(rhythm.af_law));
    case RhythmKind::nsr:
      require(std::isfinite(rhythm.nsr_cv) && rhythm.nsr_cv >= 0.0,
              "make_rr_generator: nsr_cv must be non-negative and finite");
      return std::make_unique<GaussianRrGenerator>(mean_rr_s, rhythm.nsr_cv * mean_rr_s,
                                                   RandomStream(seed, stream_id), rhythm.rr_min_s);
    case RhythmKind::fixed:
      return std::make_unique<FixedRrGenerator>(mean_rr_s);
    case RhythmKind::recorded:
      require(rhythm.recorded != nullptr,
              "make_rr_generator: a recorded rhythm needs its series (rhythm.recorded)");
      return std::make_unique<RecordedRrGenerator>(rhythm.recorded);
  }
  throw std::invalid_argument("make_rr_generator: unknown rhythm kind");
}

}  // namespace afsim
