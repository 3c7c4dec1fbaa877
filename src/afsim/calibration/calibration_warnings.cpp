#include "afsim/calibration/calibration_warnings.hpp"

#include <cmath>
#include <iomanip>
#include <sstream>

#include "afsim/calibration/uncertainty.hpp"
#include "afsim/solver/validated_tolerances.hpp"

namespace afsim {

std::optional<std::string> calibration_tolerance_warning(const CalibrationFile& file) {
  const auto w = tolerance_warning(file.base_parameters);
  if (!w) return std::nullopt;
  const ValidatedTolerance v = validated_tolerance(file.base_parameters);
  std::ostringstream os;
  os << *w << ": set solver.rtol = " << v.rtol << " and solver.atol = " << v.atol
     << " in the base config";
  return os.str();
}

std::vector<std::string> calibration_warnings(const CalibrationFile& file,
                                              const MultistartResult& result) {
  std::vector<std::string> out;
  const FitResult& best = result.best_fit();
  for (std::size_t s = 0; s < result.starts.size(); ++s)
    if (result.starts[s].failed)
      out.push_back("start " + std::to_string(s + 1) +
                    " failed: " + result.starts[s].fit.termination);
  if (!best.converged)
    out.push_back("the fit did not converge (" + best.termination +
                  "): the estimate is the best point found");
  const ParameterUncertainty& u = result.uncertainty;
  if (!std::isnan(u.condition) && !u.identifiable) {
    std::ostringstream os;
    os << "the targets do not identify the parameters (condition " << std::setprecision(3)
       << u.condition << " > " << kIdentifiableCondition
       << "): " << weakest_direction_words(file, u);
    out.push_back(os.str());
  }
  for (std::size_t j = 0; j < file.parameters.size(); ++j) {
    if (!u.at_bound[j]) continue;
    const auto& c = file.parameters[j];
    std::ostringstream os;  // 6 significant digits, whatever came before
    os << c.key << " = " << best.estimate[j] << " is at a bound of [" << c.lower << ", " << c.upper
       << "]: its interval is one-sided; widen the bounds or fix it";
    out.push_back(os.str());
  }
  return out;
}

}  // namespace afsim
