#pragma once
// Helpers of the solver tests: a measured value is recorded as a test property and printed when
// AFSIM_PRINT_MEASUREMENTS is set (the numbers quoted in the tests' comments come from there);
// a step cap makes a broken stepper that creeps fail its test instead of hanging it.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <string>

namespace afsim::testing_support {

inline void measured(const std::string& name, double value) {
  ::testing::Test::RecordProperty(name, std::to_string(value));
  if (std::getenv("AFSIM_PRINT_MEASUREMENTS") != nullptr)
    std::printf("  measured %s = %.9g\n", name.c_str(), value);
}

template <class Stepper>
bool below_step_cap(const Stepper& st) {
  const auto& c = st.counters();
  if (c.accepted_steps + c.rejected_steps < 200000) return true;
  ADD_FAILURE() << "more than 200000 steps";
  return false;
}

}  // namespace afsim::testing_support
