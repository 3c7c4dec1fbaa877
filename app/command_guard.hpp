#pragma once
// Maps every failure class of a command to its one-line message on stderr and its exit code
// (README.md "Exit codes", docs/bad-input-messages.md).
#include <iostream>
#include <stdexcept>
#include <string>

#include "afsim/figures/figure_set.hpp"
#include "afsim/input/config_loader.hpp"
#include "afsim/output/atomic_file.hpp"
#include "afsim/simulation/run.hpp"
#include "afsim/solver/validated_tolerances.hpp"
#include "commands.hpp"

namespace afsim::app {

/// The error line: `msg` with a control character as \xHH (printable_in_message), so that
/// whatever text of the input a message quotes, stderr gets exactly one line.
inline void fail_line(const std::string& msg) {
  std::cerr << "afsim: error: " << printable_in_message(msg) << '\n';
}

/// Before any simulation of a command that draws figures: gnuplot must be on PATH, or the
/// command stops at once as an input error (exit 2), naming `alternative` (e.g. "add
/// --no-figures"), instead of failing after the whole simulation.
inline void require_gnuplot_before_simulating(const std::string& alternative) {
  try {
    require_gnuplot();
  } catch (const std::runtime_error& e) {
    throw ConfigError(std::string(e.what()) + ", or " + alternative);
  }
}

/// A warning on stderr (not an error: the run goes on) when the integration method runs looser
/// than its validated tolerances (solver/validated_tolerances.hpp).
inline void warn_if_tolerance_unvalidated(const Parameters& p) {
  if (const auto w = tolerance_warning(p)) {
    const ValidatedTolerance v = validated_tolerance(p);
    std::cerr << "afsim: warning: " << *w << ": add --set solver.rtol=" << v.rtol
              << " --set solver.atol=" << v.atol << '\n';
  }
}

/// Runs `body` (which returns an exit code) and turns an exception into its message and code.
template <class F>
int guarded(F&& body) {
  try {
    return body();
  } catch (const ConfigError& e) {
    fail_line(e.what());
    return kInputError;
  } catch (const OutputError& e) {
    fail_line(e.what());
    return kInputError;
  } catch (const Interrupted&) {
    std::cerr << "afsim: interrupted; no output written\n";
    return kInterrupted;
  } catch (const SolverError& e) {
    fail_line(std::string("simulation failed: ") + e.what());
    return kSimulationFailure;
  } catch (const std::invalid_argument& e) {
    fail_line(e.what());
    return kInputError;
  } catch (const std::exception& e) {
    fail_line(e.what());
    return kSimulationFailure;
  }
}

}  // namespace afsim::app
