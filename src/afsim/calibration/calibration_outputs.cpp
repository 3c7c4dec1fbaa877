#include "afsim/calibration/calibration_outputs.hpp"

#include <cmath>
#include <sstream>

#include "afsim/calibration/residuals.hpp"
#include "afsim/calibration/uncertainty.hpp"
#include "afsim/input/config_loader.hpp"
#include "afsim/output/atomic_file.hpp"
#include "afsim/output/csv_cells.hpp"

namespace afsim {

namespace {

/// The fraction of a parameter's range (in its scale) within which an estimate is "at a bound".
constexpr double kNearBoundFraction = 0.01;

std::string number(double v) { return csv::format_number(v); }

std::string rate_cell(const CalibrationFile& file, const CalibrationTarget& t) {
  const auto rate = file.rates()[t.rate];
  return rate ? number(*rate) : number(file.base_parameters.rhythm.hr_bpm);
}

/// A message as one CSV cell: no commas, quotes or line breaks.
std::string plain_cell(std::string s) {
  for (char& c : s)
    if (c == ',' || c == '"' || c == '\n' || c == '\r') c = c == ',' ? ';' : ' ';
  return s;
}

}  // namespace

bool near_bound(const CalibrationParameter& c, double x) {
  const double z = to_unit(c, x);
  return z <= kNearBoundFraction || z >= 1 - kNearBoundFraction;
}

const std::set<std::string>& calibration_output_names() {
  static const std::set<std::string> names = {"fit.csv", "parameters.csv", "correlation.csv",
                                              "history.csv", "calibrated.toml"};
  return names;
}

std::string fit_csv(const CalibrationFile& file, const FitResult& r) {
  std::ostringstream os;
  os << "index,statistic,unit,hr_bpm,value,sd,start,fitted,start_residual_sd,residual_sd\n";
  for (std::size_t i = 0; i < file.targets.size(); ++i) {
    const auto& t = file.targets[i];
    os << index_info(t.index).key << ',' << to_string(t.statistic) << ','
       << index_info(t.index).unit << ',' << rate_cell(file, t) << ',' << number(t.value) << ','
       << number(t.sd) << ',' << number(r.at_start.model.at(i)) << ','
       << number(r.at_estimate.model.at(i)) << ',' << number(r.at_start.residuals.at(i)) << ','
       << number(r.at_estimate.residuals.at(i)) << '\n';
  }
  return os.str();
}

namespace {

/// The uncertainty at the estimate, or every number nan when the fit made no Jacobian there.
ParameterUncertainty uncertainty_of(const CalibrationFile& file, const FitResult& r) {
  if (!r.jacobian.empty()) return gauss_newton_uncertainty(file, r);
  const std::size_t n = file.parameters.size();
  const double nan = std::nan("");
  ParameterUncertainty u;
  u.sd.assign(n, nan), u.lower95.assign(n, nan), u.upper95.assign(n, nan);
  u.correlation.assign(n * n, nan), u.weakest_direction.assign(n, nan);
  u.condition = nan;
  return u;
}

}  // namespace

std::string parameters_csv(const CalibrationFile& file, const FitResult& r) {
  const ParameterUncertainty u = uncertainty_of(file, r);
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

std::string correlation_csv(const CalibrationFile& file, const FitResult& r) {
  const ParameterUncertainty u = uncertainty_of(file, r);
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

std::string history_csv(const CalibrationFile& file, const FitResult& r) {
  std::ostringstream os;
  os << "evaluation,kind,column";
  for (const auto& c : file.parameters) os << ',' << c.key;
  os << ",cost,status,error\n";
  for (std::size_t k = 0; k < r.history.size(); ++k) {
    const auto& h = r.history[k];
    os << k + 1 << ',' << to_string(h.kind) << ',';
    if (h.kind == FitEvaluation::Kind::jacobian_column) os << file.parameters[h.column].key;
    for (const double x : h.evaluation.x) os << ',' << number(x);
    os << ',' << (h.evaluation.ok ? number(h.evaluation.cost) : "nan") << ','
       << (h.evaluation.ok ? "ok" : "failed") << ',' << plain_cell(h.evaluation.error) << '\n';
  }
  return os.str();
}

std::string calibrated_toml(const CalibrationFile& file, const FitResult& r) {
  const Parameters p = TargetResiduals(file).parameters_at(r.estimate, 0);
  std::ostringstream os;
  os << "# afsim calibrate " << file.source.string() << ": the estimate";
  for (std::size_t j = 0; j < file.parameters.size(); ++j)
    os << (j ? ", " : " ") << file.parameters[j].key << " = " << number(r.estimate[j]);
  os << ".\n# A complete config: afsim run --config THIS_FILE";
  if (file.hr_bpm.size() > 1)
    os << " (at " << number(file.hr_bpm[0]) << " bpm; --hr for the others)";
  os << "\n" << parameters_to_toml(p);
  return os.str();
}

void write_calibration_outputs(const std::filesystem::path& dir, const CalibrationFile& file,
                               const FitResult& result) {
  // Every file's text first, so a failure (of the loader, say) writes nothing.
  const std::string fit = fit_csv(file, result), parameters = parameters_csv(file, result),
                    correlation = correlation_csv(file, result),
                    history = history_csv(file, result), toml = calibrated_toml(file, result);
  write_file_atomically(dir / "fit.csv", fit);
  write_file_atomically(dir / "parameters.csv", parameters);
  write_file_atomically(dir / "correlation.csv", correlation);
  write_file_atomically(dir / "history.csv", history);
  write_file_atomically(dir / "calibrated.toml", toml);
}

}  // namespace afsim
