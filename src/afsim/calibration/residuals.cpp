#include "afsim/calibration/residuals.hpp"

#include <chrono>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "afsim/input/config_loader.hpp"

namespace afsim {

Parameters TargetResiduals::parameters_at(const std::vector<double>& x, std::size_t rate) const {
  if (x.size() != file_.parameters.size())
    throw std::invalid_argument("TargetResiduals: " + std::to_string(x.size()) + " values for " +
                                std::to_string(file_.parameters.size()) + " parameters");
  ConfigRequest request = file_.base;
  const auto rates = file_.rates();
  if (rates.at(rate))
    request.overrides.emplace_back("rhythm.hr_bpm", *rates[rate],
                                   file_.source.string() + ": hr_bpm");
  for (std::size_t j = 0; j < x.size(); ++j)
    request.overrides.emplace_back(file_.parameters[j].key, x[j], file_.parameters[j].origin);
  try {
    return load_parameters(request);
  } catch (const ConfigError& e) {
    // A value's range names its [[parameter]] line; a relation between values (theta_min_deg
    // below theta_max_deg, say) names the base only: then the values come first.
    const std::string message = e.what();
    if (message.starts_with(file_.source.string() + ":")) throw CalibrationError(message);
    std::ostringstream at;
    at << file_.source.string() << ": at";
    for (std::size_t j = 0; j < x.size(); ++j)
      at << (j ? ", " : " ") << file_.parameters[j].key << " = " << x[j];
    throw CalibrationError(at.str() + ": " + message);
  }
}

double TargetResiduals::model_value(const CalibrationTarget& target, const RunSummary& summary) {
  const IndexStatistic& s = summary.indexes[static_cast<std::size_t>(target.index)];
  return target.statistic == TargetStatistic::mean ? s.mean : s.sd;
}

Evaluation TargetResiduals::evaluate(const std::vector<double>& x,
                                     const std::atomic<bool>* cancel) const {
  const auto t0 = std::chrono::steady_clock::now();
  Evaluation e;
  e.x = x;
  const auto rates = file_.rates();
  std::vector<RunSummary> summaries;
  try {
    for (std::size_t k = 0; k < rates.size(); ++k) {
      RunOptions options;
      options.cancel = cancel;
      summaries.push_back(run_simulation(parameters_at(x, k), options));
    }
  } catch (const Interrupted&) {
    throw;
  } catch (const std::exception& ex) {  // CalibrationError, SolverError (NoCompleteBeat), ...
    e.error = ex.what();
  }
  if (e.error.empty()) {
    for (const auto& t : file_.targets) {
      const double m = model_value(t, summaries[t.rate]);
      if (!std::isfinite(m)) {
        e.error = std::string(index_info(t.index).key) + " (" + to_string(t.statistic) +
                  ") is undefined in the run (" + t.origin + ")";
        break;
      }
      e.model.push_back(m);
      e.residuals.push_back((m - t.value) / t.sd);
      e.cost += 0.5 * e.residuals.back() * e.residuals.back();
    }
  }
  e.ok = e.error.empty();
  if (!e.ok) e.model.clear(), e.residuals.clear(), e.cost = 0;
  e.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return e;
}

}  // namespace afsim
