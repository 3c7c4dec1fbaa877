// AF beside sinus rhythm (study/rhythm_comparison.hpp): the two counterparts of a parameter
// set, the equality of each half with the runs it stands for, thread-count independence, the
// table's differences, and the refusals (recorded rhythm, a heart rate outside the AF law).
#include <gtest/gtest.h>

#include <cmath>

#include "afsim/input/config_loader.hpp"
#include "afsim/study/rhythm_comparison.hpp"

namespace afsim {
namespace {

Parameters preset(const char* name, std::vector<std::string> overrides = {}) {
  ConfigRequest req;
  req.preset = name;
  req.overrides.assign(overrides.begin(), overrides.end());
  return load_parameters(req);
}

TEST(RhythmCounterparts, SinusRhythmTakesTheNsrPresetsAtriaAndKeepsTheHeart) {
  const Parameters af = preset("anselmino2015-af", {"heart.lv.E_active_mmHg_per_ml = 3.1"});
  const Parameters nsr_preset = preset("nsr");
  const Parameters nsr = with_sinus_rhythm(af);
  EXPECT_EQ(nsr.rhythm.kind, RhythmKind::nsr);
  EXPECT_TRUE(nsr.activation.atria_active);
  EXPECT_EQ(nsr.activation.atrial_onset_fraction, nsr_preset.activation.atrial_onset_fraction);
  EXPECT_EQ(nsr.activation.atrial_duration_fraction,
            nsr_preset.activation.atrial_duration_fraction);
  EXPECT_EQ(nsr.heart.lv.E_active_mmHg_per_ml, 3.1);
  // Apart from the rhythm and the atria, the nsr preset is its base: so is the counterpart.
  const Parameters back = with_sinus_rhythm(preset("anselmino2015-af"));
  EXPECT_EQ(parameters_to_toml(back).substr(parameters_to_toml(back).find("[heart")),
            parameters_to_toml(nsr_preset).substr(parameters_to_toml(nsr_preset).find("[heart")));
}

TEST(RhythmCounterparts, AtrialFibrillationMakesTheAtriaPassive) {
  const Parameters af = with_atrial_fibrillation(preset("nsr"));
  EXPECT_EQ(af.rhythm.kind, RhythmKind::af);
  EXPECT_FALSE(af.activation.atria_active);
  EXPECT_EQ(af.heart.lv.E_active_mmHg_per_ml, preset("nsr").heart.lv.E_active_mmHg_per_ml);
}

Parameters recorded_sample() {
  const std::string file = std::string(AFSIM_SOURCE_DIR) + "/examples/rr-af-sample.txt";
  return preset("anselmino2015-af",
                {"rhythm.kind = \"recorded\"", "rhythm.rr_file = \"" + file + "\"",
                 "simulation.transient_beats = 8"});
}

TEST(RhythmCounterparts, RecordedSeriesIsTheAfRunAndSinusRhythmRunsAtItsMeanRate) {
  const Parameters rec = recorded_sample();
  const Parameters af = with_atrial_fibrillation(rec);
  EXPECT_EQ(af.rhythm.kind, RhythmKind::recorded);
  EXPECT_FALSE(af.activation.atria_active);
  const Parameters nsr = with_sinus_rhythm(rec);
  EXPECT_EQ(nsr.rhythm.kind, RhythmKind::nsr);
  EXPECT_EQ(nsr.rhythm.hr_bpm, rec.rhythm.hr_bpm);  // 60 / mean RR of the file
  EXPECT_EQ(nsr.simulation.beats, 300);             // its intervals
  EXPECT_TRUE(nsr.rhythm.rr_file.empty());
  EXPECT_EQ(nsr.rhythm.recorded, nullptr);
  EXPECT_NO_THROW(validate_parameters(nsr));
}

TEST(RhythmComparison, RecordedSeriesBesideSinusRhythmAtItsMeanRate) {
  ComparisonRequest req;
  req.base = recorded_sample();
  req.threads = 2;
  const ComparisonResult r = run_rhythm_comparison(req);
  ASSERT_EQ(r.table.heart_rates_bpm, std::vector<double>{req.base.rhythm.hr_bpm});
  // The AF half is the file played back: the same numbers as run_simulation of it.
  const RunSummary played = run_simulation(with_atrial_fibrillation(req.base));
  for (std::size_t i = 0; i < kIndexCount; ++i)
    EXPECT_EQ(r.af.runs[0].summary.indexes[i].mean, played.indexes[i].mean) << i;
  EXPECT_EQ(r.nsr.runs[0].summary.beats, 300);
  EXPECT_NEAR(r.nsr.runs[0].summary.rr_mean_s, 60 / req.base.rhythm.hr_bpm, 0.01);
  // The recorded series has its own rate: a list of heart rates is refused.
  req.hr_bpm = {70};
  EXPECT_THROW(run_rhythm_comparison(req), ConfigError);
}

ComparisonRequest small_request(int threads) {
  ComparisonRequest req;
  req.base =
      preset("anselmino2015-af", {"simulation.beats = 12", "simulation.transient_beats = 8"});
  req.hr_bpm = {60, 100};
  req.threads = threads;
  return req;
}

TEST(RhythmComparison, EachHalfIsTheStudyOfItsRhythmAndTheTableTheirDifference) {
  const ComparisonRequest req = small_request(2);
  const ComparisonResult r = run_rhythm_comparison(req);
  ASSERT_EQ(r.af.runs.size(), 2u);
  ASSERT_EQ(r.nsr.runs.size(), 2u);
  for (const auto& [rhythm, half] : {std::pair{with_atrial_fibrillation(req.base), &r.af},
                                     std::pair{with_sinus_rhythm(req.base), &r.nsr}}) {
    StudyRequest s;
    s.base = rhythm;
    s.hr_bpm = req.hr_bpm;
    const StudyResult study = run_rate_study(s);
    for (std::size_t k = 0; k < s.hr_bpm.size(); ++k)
      for (std::size_t i = 0; i < kIndexCount; ++i) {
        EXPECT_EQ(half->runs[k].summary.indexes[i].mean, study.runs[k].summary.indexes[i].mean);
        EXPECT_EQ(half->runs[k].summary.indexes[i].sd, study.runs[k].summary.indexes[i].sd);
      }
  }
  ASSERT_EQ(r.table.rows.size(), kIndexCount);
  const ComparisonRow* sv = r.table.find("SV");
  ASSERT_NE(sv, nullptr);
  const std::size_t sv_index = static_cast<std::size_t>(sv - r.table.rows.data());
  for (std::size_t k = 0; k < 2; ++k) {
    const double a = r.af.runs[k].summary.indexes[sv_index].mean;
    const double n = r.nsr.runs[k].summary.indexes[sv_index].mean;
    EXPECT_EQ(sv->cells[k].af_mean, a);
    EXPECT_EQ(sv->cells[k].nsr_mean, n);
    EXPECT_DOUBLE_EQ(sv->cells[k].diff_pct, (a - n) / n * 100);
  }
  // Sinus rhythm with active atria fills the ventricle more: a larger stroke volume (the
  // atrial kick; README "AF beside sinus rhythm").
  EXPECT_GT(sv->cells[0].nsr_mean, sv->cells[0].af_mean);
}

TEST(RhythmComparison, SameNumbersWhateverTheThreadCount) {
  const ComparisonResult one = run_rhythm_comparison(small_request(1));
  const ComparisonResult four = run_rhythm_comparison(small_request(4));
  for (std::size_t r = 0; r < one.table.rows.size(); ++r)
    for (std::size_t k = 0; k < 2; ++k) {
      EXPECT_EQ(one.table.rows[r].cells[k].af_mean, four.table.rows[r].cells[k].af_mean);
      EXPECT_EQ(one.table.rows[r].cells[k].nsr_sd, four.table.rows[r].cells[k].nsr_sd);
    }
}

TEST(RhythmComparison, HeartRateOutsideTheAfLawIsRefusedBeforeAnythingRuns) {
  ComparisonRequest req = small_request(1);
  req.hr_bpm = {60, 40};
  try {
    run_rhythm_comparison(req);
    FAIL() << "no ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("AF --hr 40: ", 0), 0u) << e.what();
  }
}

TEST(RhythmCounterparts, AreBuiltByTheLoaderWithItsRelations) {
  // The switch is a set of overrides through with_overrides: AF at a rate its law refuses is
  // refused with the loader's message.
  const Parameters fast_nsr = preset("nsr", {"rhythm.hr_bpm = 170"});
  try {
    with_atrial_fibrillation(fast_nsr);
    FAIL() << "no ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("AF: ", 0), 0u) << e.what();
    EXPECT_NE(std::string(e.what()).find("49.4"), std::string::npos) << e.what();
  }
  for (const auto& o : sinus_rhythm_overrides()) EXPECT_TRUE(o.typed()) << o.key;
  // The comparison applies the switch and each rate in one pass: a base at a rate only one
  // rhythm admits compares at rates both admit.
  ComparisonRequest req;
  req.base = fast_nsr;
  req.hr_bpm = {70};
  const std::vector<StudyRun> runs = rhythm_comparison_runs(req);
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(runs[0].params.rhythm.kind, RhythmKind::af);
  EXPECT_EQ(runs[0].params.rhythm.hr_bpm, 70);
  EXPECT_EQ(runs[1].params.rhythm.kind, RhythmKind::nsr);
  EXPECT_EQ(runs[1].label, "NSR heart rate 70 bpm");
}

TEST(RateStudy, AHeartRateOutsideTheSchemaRangeGetsTheLoadersMessage) {
  // The study sets each rate through the loader: the range is the schema's (not the CLI's).
  StudyRequest s;
  s.base = preset("anselmino2015-af", {"rhythm.af_law = \"exponential_share\""});
  s.hr_bpm = {70, 260};
  try {
    run_rate_study(s);
    FAIL() << "no ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(),
                 "--hr 260: key 'rhythm.hr_bpm' = 260 is out of range: must be [20, 250] bpm");
  }
}

}  // namespace
}  // namespace afsim
