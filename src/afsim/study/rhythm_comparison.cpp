#include "afsim/study/rhythm_comparison.hpp"

#include <chrono>
#include <stdexcept>

#include "afsim/input/config_loader.hpp"

namespace afsim {

Parameters with_atrial_fibrillation(const Parameters& p) {
  Parameters af = p;
  if (af.rhythm.kind != RhythmKind::recorded) af.rhythm.kind = RhythmKind::af;
  af.activation.atria_active = false;
  return af;
}

Parameters with_sinus_rhythm(const Parameters& p) {
  Parameters nsr = with_atrial_fibrillation(p);
  // A recorded series' sinus-rhythm counterpart runs at its mean rate (rhythm.hr_bpm, set by the
  // loader to 60 / mean RR) for as many beats as it has intervals (simulation.beats).
  nsr.rhythm.rr_file.clear();
  nsr.rhythm.rr_column.clear();
  nsr.rhythm.rr_unit = RhythmParameters{}.rr_unit;
  nsr.rhythm.recorded.reset();
  // The atrial activation of sinus rhythm is the shipped preset's, so that the two stay one.
  static const Parameters preset = [] {
    ConfigRequest req;
    req.preset = "nsr";
    return load_parameters(req);
  }();
  nsr.rhythm.kind = RhythmKind::nsr;
  nsr.activation.atria_active = preset.activation.atria_active;
  nsr.activation.atrial_onset_fraction = preset.activation.atrial_onset_fraction;
  nsr.activation.atrial_duration_fraction = preset.activation.atrial_duration_fraction;
  return nsr;
}

ComparisonTable make_comparison_table(const Table1& af, const Table1& nsr) {
  ComparisonTable t;
  t.heart_rates_bpm = af.heart_rates_bpm;
  for (const Table1Row& a : af.rows) {
    const Table1Row* n = nsr.find(a.key);
    if (!n || n->mean.size() != a.mean.size() || nsr.heart_rates_bpm != af.heart_rates_bpm)
      throw std::invalid_argument("comparison: the AF and NSR tables differ in index " + a.key +
                                  " or in their heart rates");
    ComparisonRow row{a.key, a.unit, {}};
    for (std::size_t h = 0; h < a.mean.size(); ++h)
      row.cells.push_back({a.mean[h], a.sd[h], n->mean[h], n->sd[h],
                           relative_difference_pct(a.mean[h], n->mean[h])});
    t.rows.push_back(std::move(row));
  }
  return t;
}

ComparisonResult run_rhythm_comparison(const ComparisonRequest& req,
                                       const ComparisonProgress& progress) {
  const auto wall0 = std::chrono::steady_clock::now();
  const Parameters af = with_atrial_fibrillation(req.base);
  const Parameters nsr = with_sinus_rhythm(req.base);
  const auto sub = [&](const char* name) {
    return req.out.empty() ? std::filesystem::path{} : req.out / name;
  };
  // Both rhythms' runs are validated, then share one pool (2 x |hr| runs).
  const bool recorded = af.rhythm.kind == RhythmKind::recorded;
  if (recorded && !req.hr_bpm.empty())
    throw ConfigError("a recorded RR series (" + af.rhythm.rr_file +
                      ") has its own heart rate: compare it without --hr");
  // A recorded series is one "heart rate": its mean rate, played back as the AF run.
  const std::vector<double> hrs = recorded ? std::vector<double>{af.rhythm.hr_bpm} : req.hr_bpm;
  std::vector<StudyRun> runs;
  if (recorded) {
    // Through the loader's checks as every other run (the series plays on).
    runs.push_back({with_overrides(af, {}), heart_rate_stream_id(af.rhythm.hr_bpm),
                    sub("af").empty() ? sub("af") : sub("af") / heart_rate_dir_name(hrs[0]),
                    "AF (" + af.rhythm.rr_file + ")"});
  } else {
    runs = rate_study_runs(af, hrs, sub("af"), "AF ");
  }
  const std::vector<StudyRun> nsr_runs = rate_study_runs(nsr, hrs, sub("nsr"), "NSR ");
  runs.insert(runs.end(), nsr_runs.begin(), nsr_runs.end());
  const std::size_t n = hrs.size();
  const std::vector<RunSummary> summaries =
      run_study_runs(runs, req.threads, req.trace_beats, req.cancel,
                     [&](std::size_t i, std::int64_t done, std::int64_t total) {
                       if (progress) progress(i < n ? 0 : 1, i % n, done, total);
                     });
  ComparisonResult result;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    StudyResult& study = i < n ? result.af : result.nsr;
    study.runs.push_back({hrs[i % n], runs[i].params, summaries[i]});
  }
  result.af.table = make_table1(result.af.runs);
  result.nsr.table = make_table1(result.nsr.runs);
  result.table = make_comparison_table(result.af.table, result.nsr.table);
  result.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  result.af.wall_seconds = result.nsr.wall_seconds = result.wall_seconds;
  return result;
}

}  // namespace afsim
