#pragma once
// The extension module afsim._afsim (docs/python.md): what its files share. The Python package
// python/afsim/ wraps these functions (DataFrames, dicts); here everything crosses as lists,
// NumPy arrays and JSON text.
//
// Threading: every simulation runs in a worker thread while the calling thread waits with the
// GIL released, waking every kSignalPoll to take the GIL and run PyErr_CheckSignals; a pending
// KeyboardInterrupt (Ctrl-C) sets the run's cancel flag, which run_simulation checks between
// beats (simulation/run.hpp), and is raised once the worker has stopped. Python threads can
// therefore run simulations in parallel, and Ctrl-C stops a long run within a beat.
#include <pybind11/pybind11.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <future>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "afsim/input/config_loader.hpp"
#include "afsim/model/parameters.hpp"

namespace afsim::python {

namespace py = pybind11;

/// One entry of the keyword `set`: a typed value (key, value) from a dict, or TOML text
/// "key=value" from a list (`key` empty), with what gave it for messages ("set['heart.lv.V0_ml']",
/// "set[0] 'heart.lv.V0_ml=5'"), so that errors name the Python keyword, not --set.
struct SetEntry {
  std::string key;
  ConfigOverride::Value value;
  std::string text;
  std::string origin;
};

/// The options that build a parameter set, as the CLI's (app/commands.cpp, ModelOptions):
/// a preset, `set` overrides, and the keywords rhythm, hr, beats, transient, seed (the CLI's
/// shortcuts, input/run_shortcuts.hpp, named by the keyword in messages); `rr_s` plays back a
/// recorded series of RR intervals given as data (in place of --rr-file).
struct ModelArgs {
  std::optional<std::string> preset;
  std::vector<SetEntry> overrides;  ///< in order, as --set
  std::optional<std::string> rhythm;
  std::optional<double> hr_bpm;
  std::optional<std::int64_t> beats;
  std::optional<std::int64_t> transient;
  std::optional<std::int64_t> seed;  ///< negative: the loader's range error
  std::optional<std::vector<double>> rr_s;
};

/// The `set` entries of the Python package's _overrides: a list of (key, value, text, origin)
/// tuples with value a bool, int, float or str (None for text). An int outside int64 is a
/// ConfigError naming the entry.
std::vector<SetEntry> set_entries(const py::list& entries);

/// "NAME: VALUE is out of range: must be RANGE", the wording of the config loader's range
/// errors, for the checks the module makes itself (threads, trace_beats, trace_dt).
[[noreturn]] void throw_out_of_range(const std::string& name, double value,
                                     const std::string& range);

/// The validated parameter set of `a`, through the config loader as the CLI builds it.
/// Throws ConfigError (ValueError in Python) with the loader's messages.
Parameters resolve_parameters(const ModelArgs& a);
/// A Python UserWarning when the integration method runs looser than its validated tolerances
/// (solver/validated_tolerances.hpp), before a run, study or comparison.
void warn_if_tolerance_unvalidated(const Parameters& p);

/// JSON as text: the Python side decodes it with json.loads.
inline py::str json_text(const nlohmann::json& j) { return py::str(j.dump()); }

inline constexpr std::chrono::milliseconds kSignalPoll{50};

/// Runs body() (which must honour `cancel`) in a worker thread with the GIL released, checking
/// for signals every kSignalPoll (see the header comment). Returns body()'s result, rethrows
/// its exception, or raises the pending Python exception (KeyboardInterrupt) after an
/// interrupt.
template <class F>
auto run_interruptibly(std::atomic<bool>& cancel, F&& body) -> decltype(body()) {
  using Result = decltype(body());
  std::packaged_task<Result()> task(std::forward<F>(body));
  std::future<Result> result = task.get_future();
  bool interrupted = false;
  {
    py::gil_scoped_release release;
    std::jthread worker(std::move(task));
    while (result.wait_for(kSignalPoll) != std::future_status::ready) {
      py::gil_scoped_acquire acquire;
      if (PyErr_CheckSignals() != 0) {
        interrupted = true;
        cancel.store(true);
        break;
      }
    }
  }  // joins the worker (with the GIL released): a cancelled run stops at its next beat
  if (interrupted) throw py::error_already_set();
  return result.get();
}

void register_parameters(py::module_& m);
void register_run(py::module_& m);
void register_studies(py::module_& m);
void register_calibrate(py::module_& m);

}  // namespace afsim::python
