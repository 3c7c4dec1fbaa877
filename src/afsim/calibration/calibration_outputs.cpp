#include "afsim/calibration/calibration_outputs.hpp"

#include <cmath>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <sstream>

#include "afsim/calibration/residuals.hpp"
#include "afsim/calibration/uncertainty.hpp"
#include "afsim/figures/sobol_figure.hpp"
#include "afsim/input/config_loader.hpp"
#include "afsim/output/atomic_file.hpp"
#include "afsim/output/csv_cells.hpp"
#include "afsim/output/run_output.hpp"
#include "afsim/sweep/design.hpp"
#include "afsim/version.hpp"

namespace afsim {

namespace {

std::string number(double v) { return csv::format_number(v); }

double target_rate(const CalibrationFile& file, const CalibrationTarget& t) {
  const auto rate = file.rates()[t.rate];
  return rate ? *rate : file.base_parameters.rhythm.hr_bpm;
}

/// A message as one CSV cell: no commas, quotes or line breaks.
std::string plain_cell(std::string s) {
  for (char& c : s)
    if (c == ',' || c == '"' || c == '\n' || c == '\r') c = c == ',' ? ';' : ' ';
  return s;
}

/// A JSON number, or null where JSON has none (nan, inf).
nlohmann::json json_number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nullptr; }

/// A number for a Markdown table: 4 significant digits, "–" for nan.
std::string md(double v) {
  if (std::isnan(v)) return "–";
  if (std::isinf(v)) return v > 0 ? "∞" : "−∞";
  std::ostringstream os;
  os << std::setprecision(4) << v;
  return os.str();
}

/// The best start's evaluation at the estimate must exist with its model values.
const Evaluation& at_estimate(const MultistartResult& r) { return r.best_fit().at_estimate; }

}  // namespace

const std::set<std::string>& calibration_output_names() {
  static const std::set<std::string> names = {
      "fit.csv",     "fit.md",       "parameters.csv",  "correlation.csv", "starts.csv",
      "history.csv", "summary.json", "calibrated.toml", "samples.csv",     "figures"};
  return names;
}

std::string fit_csv(const CalibrationFile& file, const MultistartResult& result) {
  const FitResult& r = result.best_fit();
  std::ostringstream os;
  os << "index,statistic,unit,hr_bpm,value,sd,start,fitted,start_residual_sd,residual_sd\n";
  for (std::size_t i = 0; i < file.targets.size(); ++i) {
    const auto& t = file.targets[i];
    os << index_info(t.index).key << ',' << to_string(t.statistic) << ','
       << index_info(t.index).unit << ',' << number(target_rate(file, t)) << ',' << number(t.value)
       << ',' << number(t.sd) << ',' << number(r.at_start.model.at(i)) << ','
       << number(r.at_estimate.model.at(i)) << ',' << number(r.at_start.residuals.at(i)) << ','
       << number(r.at_estimate.residuals.at(i)) << '\n';
  }
  return os.str();
}

std::string parameters_csv(const CalibrationFile& file, const MultistartResult& result) {
  const FitResult& r = result.best_fit();
  const ParameterUncertainty& u = result.uncertainty;
  std::ostringstream os;
  os << "key,scale,lower,upper,start,estimate,sd,ci95_lower,ci95_upper,at_bound\n";
  for (std::size_t j = 0; j < file.parameters.size(); ++j) {
    const auto& c = file.parameters[j];
    os << c.key << ',' << to_string(c.scale) << ',' << number(c.lower) << ',' << number(c.upper)
       << ',' << number(r.start[j]) << ',' << number(r.estimate[j]) << ',' << number(u.sd[j]) << ','
       << number(u.lower95[j]) << ',' << number(u.upper95[j]) << ','
       << (near_bound(c, r.estimate[j]) ? "yes" : "no") << '\n';
  }
  return os.str();
}

std::string correlation_csv(const CalibrationFile& file, const MultistartResult& result) {
  const ParameterUncertainty& u = result.uncertainty;
  const std::size_t n = file.parameters.size();
  std::ostringstream os;
  os << "key";
  for (const auto& c : file.parameters) os << ',' << c.key;
  os << '\n';
  for (std::size_t j = 0; j < n; ++j) {
    os << file.parameters[j].key;
    for (std::size_t k = 0; k < n; ++k) os << ',' << number(u.correlation[j * n + k]);
    os << '\n';
  }
  return os.str();
}

std::string starts_csv(const CalibrationFile& file, const MultistartResult& result) {
  std::ostringstream os;
  os << "start,origin,status";
  for (const auto& c : file.parameters) os << ",start:" << c.key;
  for (const auto& c : file.parameters) os << ",estimate:" << c.key;
  os << ",start_cost,cost,iterations,evaluations,failed_evaluations,best,termination\n";
  for (std::size_t s = 0; s < result.starts.size(); ++s) {
    const StartResult& st = result.starts[s];
    const FitResult& f = st.fit;
    os << s + 1 << ',' << st.origin << ','
       << (st.failed     ? "failed"
           : f.converged ? "converged"
                         : "not converged");
    for (const double x : f.start) os << ',' << number(x);
    for (const double x : f.estimate) os << ',' << (st.failed ? "nan" : number(x));
    os << ',' << (f.at_start.ok ? number(f.at_start.cost) : "nan") << ','
       << (st.failed ? "nan" : number(f.at_estimate.cost)) << ',' << f.iterations << ','
       << f.history.size() << ',' << f.failed_evaluations << ','
       << (s == result.best ? "yes" : "no") << ',' << plain_cell(f.termination) << '\n';
  }
  return os.str();
}

std::string history_csv(const CalibrationFile& file, const MultistartResult& result) {
  std::ostringstream os;
  os << "start,evaluation,kind,column";
  for (const auto& c : file.parameters) os << ',' << c.key;
  os << ",cost,status,error\n";
  for (std::size_t s = 0; s < result.starts.size(); ++s) {
    const FitResult& r = result.starts[s].fit;
    for (std::size_t k = 0; k < r.history.size(); ++k) {
      const auto& h = r.history[k];
      os << s + 1 << ',' << k + 1 << ',' << to_string(h.kind) << ',';
      if (h.kind == FitEvaluation::Kind::jacobian_column) os << file.parameters[h.column].key;
      for (const double x : h.evaluation.x) os << ',' << number(x);
      os << ',' << (h.evaluation.ok ? number(h.evaluation.cost) : "nan") << ','
         << (h.evaluation.ok ? "ok" : "failed") << ',' << plain_cell(h.evaluation.error) << '\n';
    }
  }
  return os.str();
}

std::string fit_markdown(const CalibrationFile& file, const MultistartResult& result) {
  const FitResult& r = result.best_fit();
  const ParameterUncertainty& u = result.uncertainty;
  std::ostringstream os;
  os << "# afsim calibrate " << file.source.string() << "\n\n"
     << "afsim " << version_text() << ", base " << file.base_name << ", seed "
     << file.base_parameters.simulation.seed << ", " << file.base_parameters.simulation.beats
     << " beats per evaluation. Best of " << result.starts.size() << " start"
     << (result.starts.size() == 1 ? "" : "s") << ": start " << result.best + 1 << " ("
     << result.starts[result.best].origin << "), cost " << md(r.at_start.cost) << " → "
     << md(r.at_estimate.cost) << " in " << r.iterations << " iterations and " << r.history.size()
     << " evaluations; " << (r.converged ? "converged" : "did not converge") << " ("
     << r.termination << ").\n\n";
  os << "## Targets\n\nResiduals in the measurement's SDs (|r| ≤ 2: within its 95 % range).\n\n"
     << "| index | statistic | hr [bpm] | value ± sd | start | fitted | residual [SD] |\n"
     << "|---|---|---|---|---|---|---|\n";
  for (std::size_t i = 0; i < file.targets.size(); ++i) {
    const auto& t = file.targets[i];
    const std::string unit = std::string(index_info(t.index).unit);
    os << "| " << index_info(t.index).key << " | " << to_string(t.statistic) << " | "
       << md(target_rate(file, t)) << " | " << md(t.value) << " ± " << md(t.sd)
       << (unit.empty() ? "" : " " + unit) << " | " << md(r.at_start.model.at(i)) << " | "
       << md(r.at_estimate.model.at(i)) << " | " << md(r.at_estimate.residuals.at(i))
       << (std::abs(r.at_estimate.residuals.at(i)) > 2 ? " (outside 2 SD)" : "") << " |\n";
  }
  os << "\n## Parameters\n\nGauss–Newton (Laplace) SDs and 95 % intervals (docs/calibration.md)."
     << "\n\n| key | scale | bounds | start | estimate ± sd | 95 % interval | note |\n"
     << "|---|---|---|---|---|---|---|\n";
  for (std::size_t j = 0; j < file.parameters.size(); ++j) {
    const auto& c = file.parameters[j];
    os << "| " << c.key << " | " << to_string(c.scale) << " | [" << md(c.lower) << ", "
       << md(c.upper) << "] | " << md(r.start[j]) << " | " << md(r.estimate[j]) << " ± "
       << md(u.sd[j]) << " | [" << md(u.lower95[j]) << ", " << md(u.upper95[j]) << "] | "
       << (u.at_bound[j] ? "at a bound: one-sided interval, widen the bounds or fix it" : "")
       << " |\n";
  }
  os << "\n## What the targets identify\n\n";
  if (std::isnan(u.condition))
    os << "Unknown: the fit made no Jacobian at its estimate.\n";
  else if (u.identifiable)
    os << "The targets identify the parameters (condition of the scaled JᵀJ " << md(u.condition)
       << " ≤ " << md(kIdentifiableCondition) << ").\n";
  else
    os << "**Not identifiable** (condition " << md(u.condition) << " > "
       << md(kIdentifiableCondition) << "): " << weakest_direction_words(file, u) << ".\n";
  if (result.starts.size() > 1) {
    os << "\n## Starts\n\n| start | origin | status | cost | iterations | evaluations |\n"
       << "|---|---|---|---|---|---|\n";
    for (std::size_t s = 0; s < result.starts.size(); ++s) {
      const StartResult& st = result.starts[s];
      os << "| " << s + 1 << (s == result.best ? " (best)" : "") << " | " << st.origin << " | "
         << (st.failed          ? "failed"
             : st.fit.converged ? "converged"
                                : "not converged")
         << " | " << (st.failed ? "–" : md(st.fit.at_estimate.cost)) << " | " << st.fit.iterations
         << " | " << st.fit.history.size() << " |\n";
    }
  }
  return os.str();
}

std::string calibration_summary_json(const CalibrationFile& file, const MultistartResult& result,
                                     const CalibrationRunInfo& info) {
  const FitResult& r = result.best_fit();
  const ParameterUncertainty& u = result.uncertainty;
  const Parameters& p = file.base_parameters;
  nlohmann::json j;
  j["version"] = kVersion;
  j["commit"] = build_commit();
  j["command"] = "calibrate";
  j["file"] = file.source.string();
  j["base"] = file.base_name;
  j["seed"] = p.simulation.seed;
  j["random_stream"] = 0;
  j["beats"] = p.simulation.beats;
  j["transient_beats"] = p.simulation.transient_beats;
  nlohmann::json rates = nlohmann::json::array();
  for (const auto& rate : file.rates()) rates.push_back(rate ? json_number(*rate) : nullptr);
  j["hr_bpm"] = rates;
  j["settings"] = {{"max_iterations", file.fit.max_iterations},
                   {"step", file.fit.step},
                   {"function_tolerance", file.fit.function_tolerance},
                   {"parameter_tolerance", file.fit.parameter_tolerance},
                   {"starts", result.starts.size()},
                   {"threads", info.threads},
                   {"posterior_samples", info.posterior_samples}};
  j["best_start"] = result.best + 1;
  j["cost"] = {{"start", json_number(r.at_start.cost)},
               {"estimate", json_number(r.at_estimate.cost)}};
  j["iterations"] = r.iterations;
  j["evaluations"] = r.history.size();
  std::size_t all = 0;
  for (const auto& s : result.starts) all += s.fit.history.size();
  j["evaluations_all_starts"] = all;
  j["converged"] = r.converged;
  j["termination"] = r.termination;
  j["wall_seconds"] = result.wall_seconds;
  nlohmann::json weakest = nlohmann::json::array();
  for (const double v : u.weakest_direction) weakest.push_back(json_number(v));
  j["identifiability"] = {{"condition", json_number(u.condition)},
                          {"threshold", kIdentifiableCondition},
                          {"identifiable", u.identifiable},
                          {"singular", u.singular},
                          {"weakest_direction", weakest},
                          {"weakest_direction_words", weakest_direction_words(file, u)}};
  nlohmann::json params = nlohmann::json::array();
  const std::size_t n = file.parameters.size();
  for (std::size_t k = 0; k < n; ++k) {
    const auto& c = file.parameters[k];
    nlohmann::json corr = nlohmann::json::array();
    for (std::size_t q = 0; q < n; ++q) corr.push_back(json_number(u.correlation[k * n + q]));
    params.push_back({{"key", c.key},
                      {"scale", to_string(c.scale)},
                      {"lower", c.lower},
                      {"upper", c.upper},
                      {"start", r.start[k]},
                      {"estimate", r.estimate[k]},
                      {"sd", json_number(u.sd[k])},
                      {"ci95", {json_number(u.lower95[k]), json_number(u.upper95[k])}},
                      {"at_bound", near_bound(c, r.estimate[k])},
                      {"correlation", corr}});
  }
  j["parameters"] = params;
  nlohmann::json targets = nlohmann::json::array();
  for (std::size_t i = 0; i < file.targets.size(); ++i) {
    const auto& t = file.targets[i];
    targets.push_back({{"index", index_info(t.index).key},
                       {"statistic", to_string(t.statistic)},
                       {"unit", index_info(t.index).unit},
                       {"hr_bpm", target_rate(file, t)},
                       {"value", t.value},
                       {"sd", t.sd},
                       {"start", json_number(r.at_start.model.at(i))},
                       {"fitted", json_number(at_estimate(result).model.at(i))},
                       {"residual_sd", json_number(at_estimate(result).residuals.at(i))}});
  }
  j["targets"] = targets;
  return j.dump(2) + "\n";
}

std::string calibrated_toml(const CalibrationFile& file, const MultistartResult& result) {
  const FitResult& r = result.best_fit();
  const Parameters p = TargetResiduals(file).parameters_at(r.estimate, 0);
  std::ostringstream os;
  os << "# afsim " << version_text() << " calibrate " << file.source.string() << ": the estimate";
  for (std::size_t j = 0; j < file.parameters.size(); ++j)
    os << (j ? ", " : " ") << file.parameters[j].key << " = " << number(r.estimate[j]);
  os << ".\n# A complete config: afsim run --config THIS_FILE";
  if (file.hr_bpm.size() > 1)
    os << " (at " << number(file.hr_bpm[0]) << " bpm; --hr for the others)";
  os << "\n" << parameters_to_toml(p);
  return os.str();
}

std::string samples_csv(const CalibrationFile& file,
                        const std::vector<std::vector<double>>& samples) {
  Design d;
  for (const auto& c : file.parameters) d.columns.push_back(c.key);
  for (const auto& s : samples) {
    std::vector<std::string> row;
    for (std::size_t j = 0; j < s.size(); ++j)
      row.push_back(design_value_text(file.parameters[j].key, s[j]));
    d.rows.push_back(std::move(row));
  }
  // The design reader wants its header first; the provenance follows as a comment line.
  const std::string csv = design_to_csv(d);
  const auto header_end = csv.find('\n') + 1;
  std::ostringstream os;
  os << csv.substr(0, header_end) << "# afsim " << version_text() << " calibrate "
     << file.source.string() << ": " << samples.size()
     << " parameter sets from the Laplace approximation at the estimate (seed "
     << file.base_parameters.simulation.seed << "); afsim sweep --design THIS_FILE\n"
     << csv.substr(header_end);
  return os.str();
}

CalibrationFigureInputs calibration_figure_inputs(const CalibrationFile& file,
                                                  const MultistartResult& result) {
  const FitResult& r = result.best_fit();
  CalibrationFigureInputs in;
  for (std::size_t i = 0; i < file.targets.size(); ++i) {
    const auto& t = file.targets[i];
    CalibrationFigureTarget ft;
    ft.label = std::string(index_info(t.index).key);
    if (t.statistic == TargetStatistic::sd) ft.label += ", sd";
    if (file.rates().size() > 1) ft.label += " at " + md(target_rate(file, t)) + " bpm";
    ft.unit = std::string(index_info(t.index).unit);
    ft.value = t.value, ft.sd = t.sd;
    ft.start = r.at_start.model.at(i), ft.fitted = r.at_estimate.model.at(i);
    in.targets.push_back(std::move(ft));
  }
  std::vector<std::string> keys;
  for (const auto& c : file.parameters) keys.push_back(c.key);
  in.parameter_labels = sobol_parameter_labels(keys);
  in.correlation = result.uncertainty.correlation;
  std::ostringstream sub;
  sub << "cost " << md(r.at_start.cost) << " -> " << md(r.at_estimate.cost) << ", "
      << r.history.size() << " evaluations";
  if (result.starts.size() > 1) sub << ", best of " << result.starts.size() << " starts";
  sub << " (" << file.source.filename().string() << ")";
  in.subtitle = sub.str();
  return in;
}

CalibrationTexts calibration_texts(const CalibrationFile& file, const MultistartResult& result,
                                   const CalibrationRunInfo& info) {
  CalibrationTexts t;
  // The samples first: a singular covariance fails before anything else is made.
  if (info.posterior_samples > 0)
    t.samples = samples_csv(
        file, posterior_samples(file, result.best_fit().estimate, result.uncertainty,
                                info.posterior_samples, file.base_parameters.simulation.seed));
  t.fit = fit_csv(file, result);
  t.markdown = fit_markdown(file, result);
  t.parameters = parameters_csv(file, result);
  t.correlation = correlation_csv(file, result);
  t.starts = starts_csv(file, result);
  t.history = history_csv(file, result);
  t.summary = calibration_summary_json(file, result, info);
  t.toml = calibrated_toml(file, result);
  return t;
}

void write_calibration_outputs(const std::filesystem::path& dir, const CalibrationFile& file,
                               const MultistartResult& result, const CalibrationRunInfo& info) {
  // Every file's text first, so a failure (of the loader, say) writes nothing.
  const CalibrationTexts t = calibration_texts(file, result, info);
  std::vector<std::pair<std::filesystem::path, std::string>> files = {
      {dir / "fit.csv", t.fit},
      {dir / "fit.md", t.markdown},
      {dir / "parameters.csv", t.parameters},
      {dir / "correlation.csv", t.correlation},
      {dir / "starts.csv", t.starts},
      {dir / "history.csv", t.history}};
  if (t.samples) files.emplace_back(dir / "samples.csv", *t.samples);
  files.emplace_back(dir / "summary.json", t.summary);
  files.emplace_back(dir / "calibrated.toml", t.toml);
  // All written out before any replaces an earlier one (a full disk changes nothing).
  write_files_atomically(files);
}

}  // namespace afsim
