#pragma once
// Output formats of `afsim run` (documented in README.md, "Output formats"):
//   beats.csv   one row per collected beat: beat, onset_s, RR_s, HR_bpm, then the 29 index keys
//               (temporal keys hold the beat mean of the signal)
//   summary.json  {"indexes": {key: {mean, sd, unit, kind}}, seed, version, preset, parameters,
//               beats, transient_beats, wall_seconds, solver: {...}, ...; with a recorded
//               rhythm recorded_rr: {file, sha256, size_bytes, count, mean_s, sd_s, cv, min_s,
//               max_s}}
//   trace.csv   t_s, every state (V_lv_ml, P_sas_mmHg, Q_sas_mlps, theta_ao_rad, ...) and the
//               algebraic pressures and valve flows (P_lv_mmHg, Q_ao_mlps, ...)
// CSV files start with '#' comment lines carrying the version, seed, preset and parameters (and
// recorded_rr, as in summary.json, with a recorded rhythm).
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>

#include "afsim/output/atomic_file.hpp"
#include "afsim/simulation/run.hpp"

namespace afsim {

nlohmann::json parameters_to_json(const Parameters& p);
nlohmann::json summary_to_json(const RunSummary& s, const Parameters& p);
/// The file, checksum and RR statistics of a recorded series (summary.json "recorded_rr").
nlohmann::json recorded_rr_to_json(const RrSeries& r);
/// "# afsim <version> ..." provenance lines for CSV outputs.
std::string csv_provenance(const Parameters& p);

class BeatsCsvWriter {
 public:
  BeatsCsvWriter(const std::filesystem::path& path, const Parameters& p);
  void write(const BeatRecord& r);
  void prepare() { file_.prepare(); }
  void commit() { file_.commit(); }

 private:
  AtomicFile file_;
};

class TraceCsvWriter final : public TraceSink {
 public:
  TraceCsvWriter(const std::filesystem::path& path, const Parameters& p);
  void sample(double t_s, const State& y, const AlgebraicQuantities& d) override;
  void prepare() { file_.prepare(); }
  void commit() { file_.commit(); }

 private:
  AtomicFile file_;
};

}  // namespace afsim
