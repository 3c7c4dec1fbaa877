#include "afsim/study/study_outputs.hpp"

#include <sstream>

#include "afsim/output/atomic_file.hpp"
#include "afsim/output/run_output.hpp"
#include "afsim/version.hpp"

namespace afsim {

std::string study_provenance(const std::string& command, const Parameters& base) {
  std::ostringstream prov;
  prov << "afsim " << version_text() << ' ' << command << ": preset=" << base.name
       << " rhythm=" << to_string(base.rhythm.kind) << " beats=" << base.simulation.beats
       << " transient=" << base.simulation.transient_beats << " seed=" << base.simulation.seed
       << " stream=round(1000 hr_bpm) (afsim run --study-stream)";
  return prov.str();
}

namespace {
nlohmann::json runs_json(const StudyResult& r, const std::string& dir_prefix) {
  nlohmann::json runs = nlohmann::json::array();
  for (const auto& run : r.runs) {
    nlohmann::json e = summary_to_json(run.summary, run.params);
    e.erase("parameters");
    e["directory"] = dir_prefix + heart_rate_dir_name(run.hr_bpm);
    runs.push_back(e);
  }
  return runs;
}

nlohmann::json common_json(const Parameters& base, const std::vector<double>& hrs, int threads,
                           double wall_seconds) {
  nlohmann::json j;
  j["version"] = kVersion;
  j["commit"] = build_commit();
  j["preset"] = base.name;
  j["seed"] = base.simulation.seed;
  j["beats"] = base.simulation.beats;
  j["transient_beats"] = base.simulation.transient_beats;
  j["heart_rates_bpm"] = hrs;
  j["threads"] = threads;
  j["wall_seconds"] = wall_seconds;
  return j;
}
}  // namespace

nlohmann::json study_summary_json(const Parameters& base, const StudyResult& r, int threads,
                                  const FidelityReport& f) {
  nlohmann::json j = common_json(base, r.table.heart_rates_bpm, threads, r.wall_seconds);
  j["fidelity"] = {{"summary", f.summary_line()},    {"means_ok", f.means_ok},
                   {"means_total", f.means_total},   {"sds_ok", f.sds_ok},
                   {"sds_total", f.sds_total},       {"trends_ok", f.trends_ok},
                   {"trends_total", f.trends_total}, {"bold_ok", f.bold_ok},
                   {"bold_total", f.bold_total}};
  nlohmann::json table = nlohmann::json::object();
  for (const auto& row : r.table.rows) {
    nlohmann::json e;
    e["unit"] = row.unit;
    e["mean"] = row.mean;
    e["sd"] = row.sd;
    e["max_var_pct"] = row.max_var_pct;
    e["bold"] = is_bold(row.max_var_pct);
    table[row.key] = e;
  }
  j["table1"] = table;
  j["runs"] = runs_json(r, "");
  j["parameters"] = parameters_to_json(base);
  return j;
}

void write_study_outputs(const std::filesystem::path& dir, const Parameters& base,
                         const StudyResult& r, int threads, const FidelityReport& f) {
  const std::string prov = study_provenance("study", base);
  const std::vector<std::string> comments = {
      prov, "mean and SD per heart rate; temporal indexes over time, per-beat over beats",
      "max_var_pct = maximum % variation of the mean vs the first heart rate (docs/model.md "
      "section 10.4)",
      "parameters: summary.json"};
  AtomicFile t_csv(dir / "table1.csv"), t_md(dir / "table1.md"), f_csv(dir / "fidelity.csv"),
      f_md(dir / "fidelity.md"), summary(dir / "summary.json");
  t_csv.stream() << format_table1_csv(r.table, comments);
  t_md.stream() << format_table1_md(r.table, {prov});
  f_csv.stream() << format_fidelity_csv(f, {prov});
  f_md.stream() << format_fidelity_md(f, {prov});
  summary.stream() << study_summary_json(base, r, threads, f).dump(2) << '\n';
  for (AtomicFile* a : {&t_csv, &t_md, &f_csv, &f_md, &summary}) a->prepare();
  for (AtomicFile* a : {&t_csv, &t_md, &f_csv, &f_md, &summary}) a->commit();
}

nlohmann::json comparison_summary_json(const ComparisonResult& r, int threads) {
  const Parameters& af = r.af.runs.front().params;
  nlohmann::json j = common_json(af, r.table.heart_rates_bpm, threads, r.wall_seconds);
  nlohmann::json table = nlohmann::json::object();
  for (const auto& row : r.table.rows) {
    nlohmann::json e;
    e["unit"] = row.unit;
    for (const auto& c : row.cells) {
      e["af_mean"].push_back(c.af_mean);
      e["af_sd"].push_back(c.af_sd);
      e["nsr_mean"].push_back(c.nsr_mean);
      e["nsr_sd"].push_back(c.nsr_sd);
      e["diff_pct"].push_back(c.diff_pct);
    }
    table[row.key] = e;
  }
  j["comparison"] = table;
  j["runs"] = {{"af", runs_json(r.af, "af/")}, {"nsr", runs_json(r.nsr, "nsr/")}};
  j["parameters"] = {{"af", parameters_to_json(af)},
                     {"nsr", parameters_to_json(r.nsr.runs.front().params)}};
  return j;
}

void write_comparison_outputs(const std::filesystem::path& dir, const ComparisonResult& r,
                              int threads) {
  const std::string prov = study_provenance("compare", r.af.runs.front().params);
  const std::vector<std::string> comments = {
      prov,
      "AF (passive atria, EMG RR) beside sinus rhythm (active atria, Gaussian RR) with the same "
      "heart; diff_pct = 100 (af_mean - nsr_mean) / |nsr_mean|",
      "mean and SD per heart rate; temporal indexes over time, per-beat over beats",
      "parameters: summary.json"};
  AtomicFile c_csv(dir / "compare.csv"), c_md(dir / "compare.md"), summary(dir / "summary.json");
  c_csv.stream() << format_comparison_csv(r.table, comments);
  c_md.stream() << format_comparison_md(r.table, {prov});
  summary.stream() << comparison_summary_json(r, threads).dump(2) << '\n';
  for (AtomicFile* a : {&c_csv, &c_md, &summary}) a->prepare();
  for (AtomicFile* a : {&c_csv, &c_md, &summary}) a->commit();
}

}  // namespace afsim
