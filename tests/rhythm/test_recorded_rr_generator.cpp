// RecordedRrGenerator (rr_generator.hpp): plays a recorded series back exactly, then its mean;
// the beat schedule runs the transient at the series' mean RR and the random rhythms' transient
// from their draws, as before.
#include <gtest/gtest.h>

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "afsim/input/config_loader.hpp"
#include "afsim/input/rr_file.hpp"
#include "afsim/model/parameter_schema.hpp"
#include "afsim/rhythm/beat_schedule.hpp"
#include "afsim/rhythm/rr_generator.hpp"
#include "afsim/rhythm/rr_series.hpp"

namespace afsim {
namespace {

std::shared_ptr<const RrSeries> series(std::vector<double> rr_s) {
  auto s = std::make_shared<RrSeries>();
  s->source = "rr.txt";
  s->intervals_s = std::move(rr_s);
  s->statistics = rr_series_statistics(s->intervals_s);
  return s;
}

TEST(RecordedRrGenerator, PlaysTheIntervalsBackExactlyThenTheMean) {
  // 0.61, 0.83, 1.07: mean 2.51 / 3.
  const std::vector<double> rr = {0.61, 0.83, 1.07};
  RecordedRrGenerator g(series(rr));
  const double mean = (0.61 + 0.83 + 1.07) / 3;
  EXPECT_NEAR(g.mean_rr_s(), mean, 1e-15);
  EXPECT_EQ(g.transient_rr_s(), g.mean_rr_s());
  for (const double want : rr) EXPECT_EQ(g.next_rr_s(), want);
  EXPECT_EQ(g.played(), 3u);
  // Beats simulated after the last collected one (to complete it) run at the mean.
  EXPECT_EQ(g.next_rr_s(), g.mean_rr_s());
  EXPECT_EQ(g.next_rr_s(), g.mean_rr_s());
  EXPECT_EQ(g.played(), 3u);
  const std::string d = g.description();
  EXPECT_NE(d.find("3 intervals"), std::string::npos) << d;
  EXPECT_NE(d.find("rr.txt"), std::string::npos) << d;
}

TEST(RecordedRrGenerator, NeedsASeries) {
  EXPECT_THROW(RecordedRrGenerator(nullptr), std::invalid_argument);
  EXPECT_THROW(RecordedRrGenerator(series({})), std::invalid_argument);
  RhythmParameters r;
  r.kind = RhythmKind::recorded;
  r.hr_bpm = 75;
  EXPECT_THROW(make_rr_generator(r, 1, 0), std::invalid_argument);
  r.recorded = series({0.8, 0.9});
  const auto g = make_rr_generator(r, 1, 0);
  ASSERT_NE(dynamic_cast<const RecordedRrGenerator*>(g.get()), nullptr);
  EXPECT_EQ(g->next_rr_s(), 0.8);
}

TEST(RecordedRrGenerator, TransientBeatsRunAtTheMeanThenEveryIntervalInOrder) {
  Parameters p = load_parameters({});
  p.rhythm.kind = RhythmKind::recorded;
  p.rhythm.recorded = series({0.6, 0.8, 1.3});
  p.simulation.transient_beats = 3;
  const double mean = p.rhythm.recorded->statistics.mean_s;  // 0.9
  BeatSchedule schedule(p, make_rr_generator(p.rhythm, p.simulation.seed, 0));
  const std::vector<double> want = {mean, mean, mean, 0.6, 0.8, 1.3, mean};
  double onset = 0;
  for (std::size_t n = 0; n < want.size(); ++n) {
    const Beat b = schedule.next();
    EXPECT_EQ(b.index, static_cast<std::int64_t>(n));
    EXPECT_EQ(b.rr_s, want[n]) << "beat " << n;
    EXPECT_DOUBLE_EQ(b.onset_s, onset) << "beat " << n;
    onset += want[n];
  }
}

TEST(RecordedRrGenerator, RandomRhythmsStillDrawTheirTransient) {
  // transient_rr_s() == 0: the AF transient beats are the generator's first draws.
  Parameters p = load_parameters({});
  ASSERT_EQ(p.rhythm.kind, RhythmKind::af);
  p.simulation.transient_beats = 5;
  BeatSchedule schedule(p, make_rr_generator(p.rhythm, p.simulation.seed, 7));
  const auto reference = make_rr_generator(p.rhythm, p.simulation.seed, 7);
  EXPECT_EQ(reference->transient_rr_s(), 0.0);
  for (int n = 0; n < 8; ++n) EXPECT_EQ(schedule.next().rr_s, reference->next_rr_s()) << n;
}

TEST(RecordedRrGenerator, EveryRhythmKindHasADescription) {
  for (const auto& [name, kind] : kRhythmKinds)
    EXPECT_GT(std::string(rhythm_kind_description(kind)).size(), 3u) << name;
  EXPECT_STREQ(to_string(RhythmKind::recorded), "recorded");
  EXPECT_STREQ(to_string(RrUnit::ms), "ms");
}

}  // namespace
}  // namespace afsim
