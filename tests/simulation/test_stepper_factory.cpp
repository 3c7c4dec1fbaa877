// RunOptions::stepper_factory (HeartIntegrator's factory constructor): the run integrates with
// the stepper the factory makes, starting at t = 0 from the initial state; an empty factory is
// the stepper of solver.method.
#include <gtest/gtest.h>

#include <cstdint>
#include <memory>
#include <string>

#include "afsim/input/config_loader.hpp"
#include "afsim/simulation/run.hpp"
#include "afsim/solver/cvodes_stepper.hpp"

namespace afsim {
namespace {

/// Delegates to CVODES and counts the calls of advance().
class CountingStepper final : public Stepper {
 public:
  CountingStepper(std::unique_ptr<Stepper> inner, std::int64_t& advances)
      : inner_(std::move(inner)), advances_(advances) {}
  std::string method_name() const override { return "counting " + inner_->method_name(); }
  void reset(double t_s, const double* y) override { inner_->reset(t_s, y); }
  void set_stop_time(double t_stop_s) override { inner_->set_stop_time(t_stop_s); }
  AdvanceResult advance(double t_out_s, std::int64_t max_steps) override {
    ++advances_;
    return inner_->advance(t_out_s, max_steps);
  }
  double t() const override { return inner_->t(); }
  const double* y() const override { return inner_->y(); }
  const int* root_directions() const override { return inner_->root_directions(); }
  void take_integrals(double* out) override { inner_->take_integrals(out); }
  std::string failure_detail() const override { return inner_->failure_detail(); }
  SolverStatistics statistics() const override { return inner_->statistics(); }

 private:
  std::unique_ptr<Stepper> inner_;
  std::int64_t& advances_;
};

Parameters short_run() {
  ConfigRequest req;
  // CVODES explicitly: the test wraps a CvodesStepper and compares with the plain run.
  req.overrides = {"simulation.beats = 3", "simulation.transient_beats = 1",
                   "solver.method = \"cvodes\"", "solver.rtol = 1e-5", "solver.atol = 3e-6"};
  return load_parameters(req);
}

TEST(StepperFactory, TheRunIntegratesWithTheFactorysStepper) {
  const Parameters p = short_run();
  const RunSummary plain = run_simulation(p);

  int made = 0;
  std::int64_t advances = 0;
  State y_start{};
  RunOptions opt;
  opt.stepper_factory = [&](HeartProblem& problem, const State& y0) -> std::unique_ptr<Stepper> {
    ++made;
    y_start = y0;
    return std::make_unique<CountingStepper>(
        std::make_unique<CvodesStepper>(problem, stepper_settings(p), 0.0, y0.data()), advances);
  };
  const RunSummary counted = run_simulation(p, opt);

  EXPECT_EQ(made, 1);
  EXPECT_EQ(y_start, Circulation(p).initial_state());
  // Every root and every beat end is one advance(): at least one per simulated beat.
  EXPECT_GE(advances, counted.solver.events + 4);
  EXPECT_EQ(counted.solver_method, "counting " + plain.solver_method);
  // The same method through the seam: the same numbers, bit for bit.
  EXPECT_EQ(counted.solver.steps, plain.solver.steps);
  for (std::size_t i = 0; i < kIndexCount; ++i)
    EXPECT_EQ(counted.indexes[i].mean, plain.indexes[i].mean) << i;
}

TEST(StepperFactory, AFactoryThatMakesNothingIsAnError) {
  RunOptions opt;
  opt.stepper_factory = [](HeartProblem&, const State&) { return std::unique_ptr<Stepper>(); };
  EXPECT_THROW(run_simulation(short_run(), opt), SolverError);
}

}  // namespace
}  // namespace afsim
