#include "afsim/output/run_output.hpp"

#include <cmath>
#include <sstream>

#include "afsim/model/parameter_schema.hpp"
#include "afsim/rhythm/rr_series.hpp"
#include "afsim/version.hpp"

namespace afsim {

namespace {
struct JsonWriter {
  nlohmann::json& root;
  nlohmann::json& at(std::string_view section) {
    nlohmann::json* node = &root;
    std::string s(section);
    std::size_t start = 0;
    while (true) {
      const std::size_t dot = s.find('.', start);
      node = &(*node)[s.substr(start, dot - start)];
      if (dot == std::string::npos) break;
      start = dot + 1;
    }
    return *node;
  }
  void number(std::string_view s, std::string_view n, const double& f, std::string_view,
              const Range&) {
    at(s)[std::string(n)] = f;
  }
  void integer(std::string_view s, std::string_view n, const std::int64_t& f, std::string_view,
               const Range&) {
    at(s)[std::string(n)] = f;
  }
  void seed(std::string_view s, std::string_view n, const std::uint64_t& f) {
    at(s)[std::string(n)] = f;
  }
  void flag(std::string_view s, std::string_view n, const bool& f) { at(s)[std::string(n)] = f; }
  template <class E, class T>
  void choice(std::string_view s, std::string_view n, const E& f, const T& table) {
    for (const auto& [name, e] : table)
      if (e == f) at(s)[std::string(n)] = std::string(name);
  }
  void text(std::string_view s, std::string_view n, const std::string& f, TextKind) {
    at(s)[std::string(n)] = f;
  }
};

nlohmann::json finite_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nullptr; }

void write_number(std::ostream& os, double v) {
  if (std::isfinite(v))
    os << v;
  else
    os << "nan";
}
}  // namespace

nlohmann::json parameters_to_json(const Parameters& p) {
  nlohmann::json j = nlohmann::json::object();
  j["name"] = p.name;
  JsonWriter w{j};
  visit_parameters(p, w);
  return j;
}

nlohmann::json recorded_rr_to_json(const RrSeries& r) {
  const RrSeriesStatistics& st = r.statistics;
  return {{"file", r.source},
          {"sha256", r.sha256},
          {"size_bytes", r.size_bytes},
          {"count", st.count},
          {"mean_s", finite_or_null(st.mean_s)},
          {"sd_s", finite_or_null(st.sd_s)},
          {"cv", finite_or_null(st.cv)},
          {"min_s", finite_or_null(st.min_s)},
          {"max_s", finite_or_null(st.max_s)}};
}

std::string csv_provenance(const Parameters& p) {
  std::ostringstream os;
  os << "# afsim " << version_text() << " preset=" << p.name << " seed=" << p.simulation.seed
     << " rhythm=" << to_string(p.rhythm.kind) << " hr_bpm=" << p.rhythm.hr_bpm << "\n";
  if (p.rhythm.recorded)
    os << "# recorded_rr=" << recorded_rr_to_json(*p.rhythm.recorded).dump() << "\n";
  os << "# parameters=" << parameters_to_json(p).dump() << "\n";
  return os.str();
}

nlohmann::json summary_to_json(const RunSummary& s, const Parameters& p) {
  nlohmann::json j;
  j["version"] = kVersion;
  j["commit"] = build_commit();
  j["preset"] = p.name;
  j["seed"] = p.simulation.seed;
  j["random_stream"] = s.stream_id;
  j["rhythm"] = to_string(p.rhythm.kind);
  j["hr_bpm"] = p.rhythm.hr_bpm;
  j["beats"] = s.beats;
  j["transient_beats"] = s.transient_beats;
  j["incomplete_beats"] = s.incomplete_beats;
  j["steady_state_beat"] = s.steady_state_beat >= 0 ? nlohmann::json(s.steady_state_beat) : nullptr;
  j["rr_mean_s"] = finite_or_null(s.rr_mean_s);
  j["rr_sd_s"] = finite_or_null(s.rr_sd_s);
  j["collected_time_s"] = s.collected_time_s;
  j["wall_seconds"] = s.wall_seconds;
  j["blood_volume"] = {{"initial_ml", s.volume_initial_ml},
                       {"final_ml", s.volume_final_ml},
                       {"max_drift_ml", s.volume_max_drift_ml}};
  j["solver"] = {{"method", s.solver_method},
                 {"steps", s.solver.steps},
                 {"rhs_evaluations", s.solver.rhs_evaluations},
                 {"jacobian_evaluations", s.solver.jacobian_evaluations},
                 {"error_test_failures", s.solver.error_test_failures},
                 {"nonlinear_convergence_failures", s.solver.nonlinear_convergence_failures},
                 {"root_function_evaluations", s.solver.root_function_evaluations},
                 {"events", s.solver.events},
                 {"reinitialisations", s.solver.reinitialisations}};
  nlohmann::json idx = nlohmann::json::object();
  for (std::size_t i = 0; i < kIndexCount; ++i) {
    const IndexInfo& info = index_catalog()[i];
    idx[std::string(info.key)] = {{"mean", finite_or_null(s.indexes[i].mean)},
                                  {"sd", finite_or_null(s.indexes[i].sd)},
                                  {"unit", info.unit},
                                  {"kind", to_string(info.kind)}};
  }
  j["indexes"] = idx;
  if (p.rhythm.recorded) j["recorded_rr"] = recorded_rr_to_json(*p.rhythm.recorded);
  j["parameters"] = parameters_to_json(p);
  return j;
}

BeatsCsvWriter::BeatsCsvWriter(const std::filesystem::path& path, const Parameters& p)
    : file_(path) {
  auto& os = file_.stream();
  os.precision(10);
  // The unit of every column, comma-separated in the header's order, in a comment line that
  // readers skip with the provenance (the column names stay the catalogue's keys).
  os << csv_provenance(p) << "# units: 1,s,s,bpm";
  for (const auto& info : index_catalog()) os << ',' << info.unit;
  os << "\nbeat,onset_s,RR_s,HR_bpm";
  for (const auto& info : index_catalog()) os << ',' << info.key;
  os << '\n';
}

void BeatsCsvWriter::write(const BeatRecord& r) {
  auto& os = file_.stream();
  os << r.beat << ',' << r.onset_s << ',' << r.rr_s << ',' << r.hr_bpm;
  for (double v : r.values) {
    os << ',';
    write_number(os, v);
  }
  os << '\n';
  file_.check();  // stop at the first failed write, not after the whole run
}

TraceCsvWriter::TraceCsvWriter(const std::filesystem::path& path, const Parameters& p)
    : file_(path) {
  auto& os = file_.stream();
  os.precision(10);
  os << csv_provenance(p) << "t_s";
  for (const auto& n : state_names()) os << ',' << n;
  os << ",P_la_mmHg,P_lv_mmHg,P_ra_mmHg,P_rv_mmHg,Q_mi_mlps,Q_ao_mlps,Q_ti_mlps,Q_po_mlps,"
        "Q_svn_mlps,Q_pvn_mlps\n";
}

void TraceCsvWriter::sample(double t_s, const State& y, const AlgebraicQuantities& d) {
  auto& os = file_.stream();
  os << t_s;
  for (double v : y) os << ',' << v;
  for (double v :
       {d.P_la, d.P_lv, d.P_ra, d.P_rv, d.Q_mi, d.Q_ao, d.Q_ti, d.Q_po, d.Q_svn, d.Q_pvn})
    os << ',' << v;
  os << '\n';
  file_.check();
}

}  // namespace afsim
