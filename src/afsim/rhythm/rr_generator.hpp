#pragma once
// Beat-to-beat RR-interval generators (docs/model.md section 7). All intervals in s.
//
//   af    RR ~ EMG: RR = mu_G + sigma_G * N(0,1) + Exp(gamma), parameters from the AF RR law
//         rhythm.af_law (af_rr_law.hpp) with mean mu = 60 / hr_bpm and cv = af_cv
//   nsr   RR ~ N(mu, (nsr_cv * mu)^2), mu = 60 / hr_bpm
//   fixed RR = 60 / hr_bpm every beat
//   recorded  the intervals of an RR file (rhythm.recorded, rr_series.hpp) in file order; the
//         transient beats run at the series' mean RR (transient_rr_s), so that every interval
//         of the file is a collected beat
// Random draws below rr_min_s (refractory floor) are rejected and redrawn; the number of
// rejections is counted. Draws are independent across beats (no autocorrelation).
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "afsim/model/parameters.hpp"
#include "afsim/rhythm/emg_distribution.hpp"
#include "afsim/rhythm/random_stream.hpp"
#include "afsim/rhythm/rr_series.hpp"

namespace afsim {

/// The law of the intervals a generator draws, for the figures that draw it beside the
/// intervals (Fig 1 of a study, a run's RR histogram).
struct RrLaw {
  std::string name;    ///< "EMG rate law", "Gaussian"
  std::string key;     ///< the curve's name in a figure's key: "EMG", "Gaussian"
  std::string detail;  ///< for a data file's comment: "EMG, rhythm.af_law = scarsoglio2014"
  double sd_s = 0;     ///< the law's standard deviation [s]
  std::function<double(double)> pdf;  ///< the density [1/s] of an RR [s]
};

class RrGenerator {
 public:
  virtual ~RrGenerator() = default;
  /// The rhythm in words, for titles: "AF", "sinus rhythm", "fixed RR", "recorded RR".
  virtual std::string title() const = 0;
  /// Whether the intervals are a recording played back (figures say "recorded", not
  /// "simulated").
  virtual bool recorded() const { return false; }
  /// The law of its intervals; none for a rhythm that draws from no density (fixed, recorded).
  virtual std::optional<RrLaw> law() const { return std::nullopt; }
  /// Next RR interval [s].
  virtual double next_rr_s() = 0;
  /// Mean RR of the underlying (untruncated) distribution [s].
  virtual double mean_rr_s() const = 0;
  virtual std::string description() const = 0;
  /// RR of every transient beat [s] (BeatSchedule), without a draw; 0: transient beats are
  /// drawn with next_rr_s like the collected ones (the random and fixed rhythms).
  virtual double transient_rr_s() const { return 0; }
};

/// A run of this many consecutive rejected draws throws std::runtime_error (rr_min_s far in
/// the upper tail would otherwise loop practically forever).
inline constexpr std::int64_t kMaxConsecutiveRrRedraws = 1'000'000;

class EmgRrGenerator final : public RrGenerator {
 public:
  /// Throws std::invalid_argument if gamma <= 0, sigma_G < 0, or a value is not finite.
  /// `law_detail` names the law in law().detail (make_rr_generator: the AF law of the rhythm).
  EmgRrGenerator(const EmgDistribution& distribution, RandomStream stream, double rr_min_s,
                 std::string law_detail = "EMG");
  double next_rr_s() override;
  double mean_rr_s() const override { return distribution_.mean_s; }
  std::string description() const override;
  std::string title() const override { return "AF"; }
  std::optional<RrLaw> law() const override;

  const EmgDistribution& distribution() const { return distribution_; }
  double rr_min_s() const { return rr_min_s_; }
  /// Total number of draws rejected because they were below rr_min_s.
  std::int64_t redraws() const { return redraws_; }

 private:
  EmgDistribution distribution_;
  RandomStream stream_;
  double rr_min_s_;
  std::string law_detail_;
  std::int64_t redraws_ = 0;
};

class GaussianRrGenerator final : public RrGenerator {
 public:
  /// Throws std::invalid_argument if mean_s <= 0, sd_s < 0, a value is not finite, or
  /// sd_s == 0 with mean_s < rr_min_s (every draw would be rejected).
  GaussianRrGenerator(double mean_s, double sd_s, RandomStream stream, double rr_min_s);
  double next_rr_s() override;
  double mean_rr_s() const override { return mean_s_; }
  std::string description() const override;
  std::string title() const override { return "sinus rhythm"; }
  /// The Gaussian (untruncated at rr_min_s); none with sd_s = 0.
  std::optional<RrLaw> law() const override;

  double sd_s() const { return sd_s_; }
  double rr_min_s() const { return rr_min_s_; }
  std::int64_t redraws() const { return redraws_; }

 private:
  double mean_s_;
  double sd_s_;
  RandomStream stream_;
  double rr_min_s_;
  std::int64_t redraws_ = 0;
};

class FixedRrGenerator final : public RrGenerator {
 public:
  /// Throws std::invalid_argument unless rr_s is positive and finite.
  explicit FixedRrGenerator(double rr_s);
  double next_rr_s() override { return rr_s_; }
  double mean_rr_s() const override { return rr_s_; }
  std::string description() const override;
  std::string title() const override { return "fixed RR"; }

 private:
  double rr_s_;
};

/// Plays back a recorded series: next_rr_s returns its intervals in order, then its mean RR
/// (for the beats simulated after the last collected one to complete it); the transient beats
/// run at the mean RR.
class RecordedRrGenerator final : public RrGenerator {
 public:
  /// Throws std::invalid_argument for a null or empty series.
  explicit RecordedRrGenerator(std::shared_ptr<const RrSeries> series);
  double next_rr_s() override;
  double mean_rr_s() const override { return series_->statistics.mean_s; }
  double transient_rr_s() const override { return mean_rr_s(); }
  std::string description() const override;
  std::string title() const override { return "recorded RR"; }
  bool recorded() const override { return true; }

  /// Intervals returned so far (at most the series' count).
  std::size_t played() const { return next_; }

 private:
  std::shared_ptr<const RrSeries> series_;
  std::size_t next_ = 0;
};

/// One line for each rhythm kind (help texts): "EMG RR", "Gaussian RR", ...
const char* rhythm_kind_description(RhythmKind kind);

/// af -> EmgRrGenerator(af_rr_distribution(rhythm, 60/hr)) (the default law is
///       EmgDistribution::from_rate_law(60/hr, af_cv, slope, intercept)),
/// nsr -> GaussianRrGenerator(60/hr, nsr_cv * 60/hr), fixed -> FixedRrGenerator(60/hr);
/// recorded -> RecordedRrGenerator(rhythm.recorded);
/// random kinds use RandomStream(seed, stream_id) and rhythm.rr_min_s.
/// Throws std::invalid_argument for hr_bpm <= 0, a recorded kind without its series, or an
/// inadmissible parameter set.
std::unique_ptr<RrGenerator> make_rr_generator(const RhythmParameters& rhythm, std::uint64_t seed,
                                               std::uint64_t stream_id);

}  // namespace afsim
