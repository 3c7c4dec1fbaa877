#include "afsim/calibration/multistart.hpp"

#include <chrono>
#include <stdexcept>
#include <utility>

#include "afsim/sweep/design.hpp"

namespace afsim {

std::vector<std::vector<double>> start_points(const CalibrationFile& file, std::size_t starts) {
  if (starts == 0) throw std::invalid_argument("start_points: at least one start");
  const std::size_t n = file.parameters.size();
  std::vector<std::vector<double>> points;
  std::vector<double> first;
  for (const auto& c : file.parameters) first.push_back(c.start);
  points.push_back(std::move(first));
  if (starts == 1) return points;
  const LatinHypercube h = latin_hypercube(starts - 1, n, file.base_parameters.simulation.seed);
  for (std::size_t i = 0; i + 1 < starts; ++i) {
    std::vector<double> x(n);
    for (std::size_t j = 0; j < n; ++j) x[j] = from_unit(file.parameters[j], h.unit(i, j));
    points.push_back(std::move(x));
  }
  return points;
}

MultistartResult fit_from_starts(const CalibrationFile& file, const MultistartOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<std::vector<double>> points = start_points(file, options.starts);
  MultistartResult out;
  bool any = false;
  for (std::size_t s = 0; s < points.size(); ++s) {
    FitOptions fo;
    fo.threads = options.threads;
    fo.cancel = options.cancel;
    if (options.on_evaluation)
      fo.on_evaluation = [&, s](std::size_t count, const FitEvaluation& e) {
        options.on_evaluation(s, count, e);
      };
    StartResult r;
    r.origin = s == 0 ? "file" : "hypercube";
    try {
      r.fit = fit_calibration(file, fo, points[s]);
    } catch (const FitFailure& e) {
      r.failed = true;
      r.fit.start = r.fit.estimate = points[s];
      r.fit.termination = e.what();
      r.fit.history = e.history;
      if (!r.fit.history.empty()) r.fit.at_start = r.fit.history.front().evaluation;
      for (const auto& h : r.fit.history) r.fit.failed_evaluations += h.evaluation.ok ? 0 : 1;
    }
    if (!r.failed && (!any || r.fit.at_estimate.cost < out.best_fit().at_estimate.cost)) {
      out.starts.push_back(std::move(r));
      out.best = s;
      any = true;
    } else {
      out.starts.push_back(std::move(r));
    }
  }
  if (!any) throw FitFailure(out.starts.front().fit.termination);
  const FitResult& best = out.best_fit();
  out.uncertainty = best.jacobian.empty() ? unknown_uncertainty(file.parameters.size())
                                          : gauss_newton_uncertainty(file, best);
  out.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace afsim
