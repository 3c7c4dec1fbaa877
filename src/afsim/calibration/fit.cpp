#include "afsim/calibration/fit.hpp"

#include <ceres/ceres.h>
#include <glog/logging.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <utility>

#include "afsim/output/worker_pool.hpp"
#include "afsim/simulation/run.hpp"

namespace afsim {

const char* to_string(FitEvaluation::Kind k) {
  return k == FitEvaluation::Kind::point ? "point" : "jacobian";
}

double to_unit(const CalibrationParameter& c, double x) {
  if (c.scale == ParameterScale::log) return std::log(x / c.lower) / std::log(c.upper / c.lower);
  return (x - c.lower) / (c.upper - c.lower);
}

double from_unit(const CalibrationParameter& c, double z) {
  z = std::clamp(z, 0.0, 1.0);
  if (c.scale == ParameterScale::log) return c.lower * std::pow(c.upper / c.lower, z);
  // The end points exactly, whatever the rounding of lower + z (upper - lower).
  if (z == 1.0) return c.upper;
  return c.lower + z * (c.upper - c.lower);
}

bool near_bound(const CalibrationParameter& c, double x) {
  // The fraction of a parameter's range (in its scale) within which an estimate is at a bound.
  constexpr double kNearBoundFraction = 0.01;
  const double z = to_unit(c, x);
  return z <= kNearBoundFraction || z >= 1 - kNearBoundFraction;
}

namespace {

/// Runs the evaluations of the fit and keeps their history; remembers the last point so the
/// Jacobian at an accepted step does not simulate that point again.
class Evaluator {
 public:
  Evaluator(const CalibrationFile& file, const FitOptions& options, FitResult& result)
      : file_(file), residuals_(file), options_(options), result_(result) {}

  std::vector<double> values(const double* z) const {
    std::vector<double> x(file_.parameters.size());
    for (std::size_t j = 0; j < x.size(); ++j) x[j] = from_unit(file_.parameters[j], z[j]);
    return x;
  }

  /// The evaluation at z (a point of the fit), the last one again if z is the last point.
  const Evaluation& at(const double* z) {
    const std::vector<double> zz(z, z + file_.parameters.size());
    if (last_ && last_z_ == zz) return result_.history[*last_].evaluation;
    record({FitEvaluation::Kind::point, 0, residuals_.evaluate(values(z), options_.cancel)});
    last_z_ = zz, last_ = result_.history.size() - 1;
    return result_.history.back().evaluation;  // valid until the next evaluation
  }

  /// The evaluations of the Jacobian's columns (column j at points[j]), on up to
  /// FitOptions::threads threads, recorded in column order. Interrupted propagates.
  std::vector<Evaluation> columns(const std::vector<std::vector<double>>& points) {
    const std::size_t n = points.size();
    std::vector<Evaluation> out(n);
    std::vector<std::exception_ptr> errors(n);
    for_each_index(n, options_.threads, [&](std::size_t j) {
      try {
        out[j] = residuals_.evaluate(values(points[j].data()), options_.cancel);
      } catch (...) {
        errors[j] = std::current_exception();
      }
    });
    for (const auto& e : errors)
      if (e) std::rethrow_exception(e);
    for (std::size_t j = 0; j < n; ++j) record({FitEvaluation::Kind::jacobian_column, j, out[j]});
    return out;
  }

  const CalibrationFile& file() const { return file_; }
  bool interrupted = false;

 private:
  void record(FitEvaluation e) {
    if (!e.evaluation.ok) ++result_.failed_evaluations;
    result_.history.push_back(std::move(e));
    if (options_.on_evaluation)
      options_.on_evaluation(result_.history.size(), result_.history.back());
  }

  const CalibrationFile& file_;
  TargetResiduals residuals_;
  const FitOptions& options_;
  FitResult& result_;
  std::vector<double> last_z_;
  std::optional<std::size_t> last_;  ///< its index in the history
};

class SimulationCost final : public ceres::CostFunction {
 public:
  explicit SimulationCost(Evaluator& evaluator) : evaluator_(evaluator) {
    set_num_residuals(static_cast<int>(evaluator.file().targets.size()));
    mutable_parameter_block_sizes()->push_back(
        static_cast<std::int32_t>(evaluator.file().parameters.size()));
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    try {
      return evaluate(parameters[0], residuals, jacobians ? jacobians[0] : nullptr);
    } catch (const Interrupted&) {
      evaluator_.interrupted = true;
      return false;
    }
  }

 private:
  bool evaluate(const double* z, double* residuals, double* jacobian) const {
    const auto& file = evaluator_.file();
    const std::size_t n = file.parameters.size(), m = file.targets.size();
    // A copy: the history (and the reference) may move with the next evaluations.
    const Evaluation centre = evaluator_.at(z);
    if (!centre.ok) return false;
    std::copy(centre.residuals.begin(), centre.residuals.end(), residuals);
    if (!jacobian) return true;
    std::vector<double> zz(z, z + n);
    // Ceres may ask for the Jacobian at one point twice (after accepting a step, and again to
    // start the next iteration): the simulations of the first time are reused.
    if (zz == jacobian_z_) {
      std::copy(jacobian_.begin(), jacobian_.end(), jacobian);
      return true;
    }
    const double h = file.fit.step;
    std::vector<double> steps(n);
    std::vector<std::vector<double>> points(n, zz);
    for (std::size_t j = 0; j < n; ++j) {
      // Forward, or backward where a forward step would leave the box.
      steps[j] = zz[j] + h <= 1.0 ? h : -h;
      points[j][j] += steps[j];
    }
    const std::vector<Evaluation> columns = evaluator_.columns(points);
    for (std::size_t j = 0; j < n; ++j) {
      if (!columns[j].ok) return false;
      for (std::size_t i = 0; i < m; ++i)
        jacobian[i * n + j] = (columns[j].residuals[i] - centre.residuals[i]) / steps[j];
    }
    jacobian_z_ = zz;
    jacobian_.assign(jacobian, jacobian + m * n);
    return true;
  }

  Evaluator& evaluator_;
  mutable std::vector<double> jacobian_z_, jacobian_;  ///< the last Jacobian and its point
};

class StopWhenInterrupted final : public ceres::IterationCallback {
 public:
  explicit StopWhenInterrupted(const Evaluator& e) : evaluator_(e) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary&) override {
    return evaluator_.interrupted ? ceres::SOLVER_ABORT : ceres::SOLVER_CONTINUE;
  }

 private:
  const Evaluator& evaluator_;
};

}  // namespace

FitResult fit_calibration(const CalibrationFile& file, const FitOptions& options) {
  std::vector<double> start;
  for (const auto& c : file.parameters) start.push_back(c.start);
  return fit_calibration(file, options, start);
}

FitResult fit_calibration(const CalibrationFile& file, const FitOptions& options,
                          const std::vector<double>& start) {
  FitResult result;
  const std::size_t n = file.parameters.size(), m = file.targets.size();
  if (n == 0 || m < n)
    throw std::invalid_argument("fit_calibration: needs 1 <= parameters <= targets");
  if (start.size() != n) throw std::invalid_argument("fit_calibration: one start per parameter");
  result.start = start;

  Evaluator evaluator(file, options, result);
  std::vector<double> z(n);
  for (std::size_t j = 0; j < n; ++j) z[j] = to_unit(file.parameters[j], start[j]);

  ceres::Problem::Options problem_options;
  problem_options.cost_function_ownership = ceres::TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  problem.AddResidualBlock(new SimulationCost(evaluator), nullptr, z.data());
  for (std::size_t j = 0; j < n; ++j) {
    problem.SetParameterLowerBound(z.data(), static_cast<int>(j), 0.0);
    problem.SetParameterUpperBound(z.data(), static_cast<int>(j), 1.0);
  }
  // Ceres logs through glog, to stderr, whatever logging_type says (e.g. "Terminating: Residual
  // and Jacobian evaluation failed" when the start fails or a fit is interrupted): afsim reports
  // those itself, in one line, so glog keeps only its fatal messages.
  static std::once_flag quiet_glog;
  std::call_once(quiet_glog, [] { FLAGS_minloglevel = google::GLOG_FATAL; });
  StopWhenInterrupted stop(evaluator);
  ceres::Solver::Options so;
  so.minimizer_type = ceres::TRUST_REGION;
  so.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = file.fit.max_iterations;
  so.function_tolerance = file.fit.function_tolerance;
  so.parameter_tolerance = file.fit.parameter_tolerance;
  so.gradient_tolerance = 0;  // the FD gradient is too noisy to stop on
  so.num_threads = 1;
  so.logging_type = ceres::SILENT;
  so.minimizer_progress_to_stdout = false;
  so.callbacks.push_back(&stop);
  so.update_state_every_iteration = false;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  if (evaluator.interrupted) throw Interrupted();

  result.at_start = result.history.empty() ? Evaluation{} : result.history.front().evaluation;
  if (!result.at_start.ok) {
    const std::string why = result.at_start.error.empty() ? summary.message : result.at_start.error;
    throw FitFailure(file.source.string() + ": the start point fails: " + why,
                     std::move(result.history));
  }
  result.iterations = static_cast<int>(summary.iterations.size()) - 1;
  result.converged = summary.termination_type == ceres::CONVERGENCE;
  result.termination = summary.message;
  result.estimate = evaluator.values(z.data());

  // The evaluation at the estimate and the last Jacobian made there (in natural units).
  std::vector<double> z_estimate = z;
  for (std::size_t k = 0; k < result.history.size(); ++k) {
    const auto& h = result.history[k];
    if (h.kind != FitEvaluation::Kind::point || !h.evaluation.ok ||
        h.evaluation.x != result.estimate)
      continue;
    result.at_estimate = h.evaluation;
    std::vector<double> jac(m * n);
    std::size_t found = 0;
    for (std::size_t q = k + 1; q < result.history.size() && q <= k + n; ++q) {
      const auto& col = result.history[q];
      if (col.kind != FitEvaluation::Kind::jacobian_column || !col.evaluation.ok) break;
      const std::size_t j = col.column;
      const double dx = col.evaluation.x[j] - result.estimate[j];
      for (std::size_t i = 0; i < m; ++i)
        jac[i * n + j] = (col.evaluation.residuals[i] - h.evaluation.residuals[i]) / dx;
      ++found;
    }
    if (found == n) result.jacobian = std::move(jac);
  }
  if (!result.at_estimate.ok) {  // not evaluated as a point (cannot happen with Ceres' LM)
    TargetResiduals r(file);
    result.at_estimate = r.evaluate(result.estimate, options.cancel);
  }
  return result;
}

}  // namespace afsim
