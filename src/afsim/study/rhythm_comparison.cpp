#include "afsim/study/rhythm_comparison.hpp"

#include <chrono>
#include <stdexcept>

#include "afsim/input/config_loader.hpp"

namespace afsim {

namespace {
// What gave the switch's overrides, for the loader's messages.
constexpr const char* kAfOrigin = "the comparison's AF";
constexpr const char* kNsrOrigin = "the comparison's sinus rhythm";
}  // namespace

std::vector<ConfigOverride> atrial_fibrillation_overrides(const Parameters& p) {
  std::vector<ConfigOverride> o;
  if (p.rhythm.kind != RhythmKind::recorded)
    o.emplace_back("rhythm.kind", std::string(to_string(RhythmKind::af)), kAfOrigin);
  o.emplace_back("activation.atria_active", false, kAfOrigin);
  return o;
}

std::vector<ConfigOverride> sinus_rhythm_overrides() {
  // The atrial activation of sinus rhythm is the shipped preset's, so that the two stay one.
  static const Parameters preset = [] {
    ConfigRequest req;
    req.preset = "nsr";
    return load_parameters(req);
  }();
  // A recorded series' sinus-rhythm counterpart runs at its mean rate (rhythm.hr_bpm, set by the
  // loader to 60 / mean RR) for as many beats as it has intervals (simulation.beats): the file
  // goes, the rate and the beats stay.
  return {
      {"rhythm.kind", std::string(to_string(RhythmKind::nsr)), kNsrOrigin},
      {"rhythm.rr_file", std::string(), kNsrOrigin},
      {"rhythm.rr_column", std::string(), kNsrOrigin},
      {"rhythm.rr_unit", std::string(to_string(RhythmParameters{}.rr_unit)), kNsrOrigin},
      {"activation.atria_active", preset.activation.atria_active, kNsrOrigin},
      {"activation.atrial_onset_fraction", preset.activation.atrial_onset_fraction, kNsrOrigin},
      {"activation.atrial_duration_fraction", preset.activation.atrial_duration_fraction,
       kNsrOrigin},
  };
}

Parameters with_atrial_fibrillation(const Parameters& p) {
  return with_overrides(p, atrial_fibrillation_overrides(p), "AF");
}

Parameters with_sinus_rhythm(const Parameters& p) {
  return with_overrides(p, sinus_rhythm_overrides(), "NSR");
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

namespace {
/// The heart rates of a comparison: the request's, or a recorded series' mean rate alone.
std::vector<double> comparison_heart_rates(const ComparisonRequest& req) {
  const Parameters& base = req.base;
  if (base.rhythm.kind != RhythmKind::recorded) return req.hr_bpm;
  if (!req.hr_bpm.empty())
    throw ConfigError("a recorded RR series (" + base.rhythm.rr_file +
                      ") has its own heart rate: compare it without --hr");
  return {base.rhythm.hr_bpm};
}
}  // namespace

std::vector<StudyRun> rhythm_comparison_runs(const ComparisonRequest& req) {
  const Parameters& base = req.base;
  const auto sub = [&](const char* name) {
    return req.out.empty() ? std::filesystem::path{} : req.out / name;
  };
  const std::vector<double> hrs = comparison_heart_rates(req);
  std::vector<StudyRun> runs;
  if (base.rhythm.kind == RhythmKind::recorded) {
    // A recorded series is one "heart rate": its mean rate, played back as the AF run, through
    // the loader's checks as every other run (the series plays on).
    runs.push_back({with_overrides(base, atrial_fibrillation_overrides(base)),
                    heart_rate_stream_id(base.rhythm.hr_bpm),
                    sub("af").empty() ? sub("af") : sub("af") / heart_rate_dir_name(hrs[0]),
                    "AF (" + base.rhythm.rr_file + ")"});
  } else {
    runs = rate_study_runs(base, atrial_fibrillation_overrides(base), hrs, sub("af"), "AF ");
  }
  const std::vector<StudyRun> nsr_runs =
      rate_study_runs(base, sinus_rhythm_overrides(), hrs, sub("nsr"), "NSR ");
  runs.insert(runs.end(), nsr_runs.begin(), nsr_runs.end());
  return runs;
}

ComparisonResult run_rhythm_comparison(const ComparisonRequest& req,
                                       const ComparisonProgress& progress) {
  const auto wall0 = std::chrono::steady_clock::now();
  const std::vector<double> hrs = comparison_heart_rates(req);
  // Both rhythms' runs are validated, then share one pool (2 x |hr| runs).
  const std::vector<StudyRun> runs = rhythm_comparison_runs(req);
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
