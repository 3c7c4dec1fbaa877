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

/// The AF counterpart of `p`: rhythm.kind = af (a recorded rhythm stays recorded), atria
/// passive.
Parameters with_atrial_fibrillation(const Parameters& p);
/// The sinus-rhythm counterpart of `p`: rhythm.kind = nsr, atria_active and the atrial
/// timing of the shipped `nsr` preset (data, not constants here); of a recorded rhythm, at its
/// mean rate and beat count, without the file.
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

/// Runs both rhythms at every heart rate (all 2 x |hr| runs share one pool of `threads`).
/// Validates both parameter sets at every rate before anything runs (ConfigError naming the
/// rhythm and the rate). Nothing is committed unless every run succeeded.
ComparisonResult run_rhythm_comparison(const ComparisonRequest& request,
                                       const ComparisonProgress& progress = {});

/// The comparison table of two studies over the same heart rates.
ComparisonTable make_comparison_table(const Table1& af, const Table1& nsr);

}  // namespace afsim
