#pragma once
// AF beside sinus rhythm with the same heart (`afsim compare`, README.md "AF beside sinus
// rhythm"): the rate study (rate_study.hpp) run twice over the same heart rates,
//   AF : the given parameter set with rhythm.kind = "af" and passive atria,
//   NSR: the same set with rhythm.kind = "nsr" and the atrial activation of the `nsr` preset
//        (active atria contracting over the last eighth of the beat, docs/model.md 11.2),
// everything else (heart, circulation, solver, beats, seed) shared. Each rhythm's heart rate h
// draws from random stream round(1000 h) of the seed, as in the study, so the AF half of a
// comparison equals `afsim study` with the same options.
// A recorded RR series (rhythm.kind = recorded) is played back as the AF run (passive atria)
// beside sinus rhythm at its mean rate for as many beats as it has intervals: one column, the
// series' mean heart rate (request.hr_bpm must be empty).
#include <atomic>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <vector>

#include "afsim/model/parameters.hpp"
#include "afsim/output/comparison_table.hpp"
#include "afsim/study/rate_study.hpp"

namespace afsim {

/// The rhythm switch of a comparison as overrides of a parameter set, so that both halves are
/// built by the loader (with_overrides: the schema's types and ranges, the relations) as every
/// other set. AF: rhythm.kind = af (a recorded rhythm stays recorded, so the key is left out),
/// activation.atria_active = false.
std::vector<ConfigOverride> atrial_fibrillation_overrides(const Parameters& p);
/// NSR: rhythm.kind = nsr without a file (rr_file and rr_column "", rr_unit its default), and
/// atria_active and the atrial timing of the shipped `nsr` preset (data, not constants here).
/// Of a recorded rhythm, sinus rhythm at its mean rate and beat count (the keys it leaves).
std::vector<ConfigOverride> sinus_rhythm_overrides();
/// The AF counterpart of `p`: with_overrides(p, atrial_fibrillation_overrides(p)).
Parameters with_atrial_fibrillation(const Parameters& p);
/// The sinus-rhythm counterpart of `p`: with_overrides(p, sinus_rhythm_overrides()).
Parameters with_sinus_rhythm(const Parameters& p);

struct ComparisonRequest {
  Parameters base;             ///< the heart; its rhythm is replaced by each of the two
  std::vector<double> hr_bpm;  ///< empty with a recorded rhythm (its mean rate is used)
  int threads = 1;
  std::filesystem::path out;      ///< per-run files under af/hr_<hr>/ and nsr/hr_<hr>/; empty: none
  std::int64_t trace_beats = 10;  ///< trace.csv beats per run (P_lv(t) figure)
  const std::atomic<bool>* cancel = nullptr;
};

struct ComparisonResult {
  StudyResult af;
  StudyResult nsr;
  ComparisonTable table;
  double wall_seconds = 0;
};

/// Progress of run i of rhythm r (0 = AF, 1 = NSR): beats collected so far out of total.
using ComparisonProgress =
    std::function<void(int rhythm, std::size_t i, std::int64_t done, std::int64_t total)>;

/// Every run of the comparison: AF at every heart rate, then NSR at every heart rate (a recorded
/// rhythm: its AF playback, then NSR at its mean rate), each set built by the loader from the
/// request's base with its rhythm switch and its rate (ConfigError naming the rhythm and the
/// rate; a recorded rhythm with request.hr_bpm not empty). What run_rhythm_comparison runs; a
/// command checks its input with it before it writes anything.
std::vector<StudyRun> rhythm_comparison_runs(const ComparisonRequest& request);

/// Runs both rhythms at every heart rate (all 2 x |hr| runs share one pool of `threads`).
/// Validates both parameter sets at every rate before anything runs (ConfigError naming the
/// rhythm and the rate). Nothing is committed unless every run succeeded.
ComparisonResult run_rhythm_comparison(const ComparisonRequest& request,
                                       const ComparisonProgress& progress = {});

/// The comparison table of two studies over the same heart rates.
ComparisonTable make_comparison_table(const Table1& af, const Table1& nsr);

}  // namespace afsim
