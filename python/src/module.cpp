// The extension module afsim._afsim (docs/python.md): its functions (parameters_binding.cpp,
// run_binding.cpp, study_binding.cpp, calibrate_binding.cpp) and the mapping of afsim's failures
// to Python exceptions, the CLI's classes (app/commands.cpp, guarded) with the CLI's messages:
//   ConfigError (and RrFileError), std::invalid_argument -> afsim.ConfigError (a ValueError)
//   SolverError -> afsim.SimulationError (a RuntimeError), "simulation failed: <what>"
//   FitFailure (every start of a calibration failed) -> afsim.SimulationError, <what> as the CLI
//   Interrupted -> KeyboardInterrupt; any other std::exception -> RuntimeError
#include <pybind11/pybind11.h>

#include <stdexcept>

#include "afsim/calibration/fit.hpp"
#include "afsim/input/config_loader.hpp"
#include "afsim/simulation/run.hpp"
#include "afsim/solver/stepper.hpp"
#include "bindings.hpp"

namespace py = pybind11;

PYBIND11_MODULE(_afsim, m) {
  m.doc() = "afsim's C++ core; use the package afsim (docs/python.md)";
  // Heap references that live as long as the interpreter (the module keeps them too).
  static py::handle config_error =
      py::exception<afsim::ConfigError>(m, "ConfigError", PyExc_ValueError).release();
  static py::handle simulation_error =
      py::exception<afsim::SolverError>(m, "SimulationError", PyExc_RuntimeError).release();
  py::register_exception_translator([](std::exception_ptr e) {
    try {
      if (e) std::rethrow_exception(e);
    } catch (const afsim::ConfigError& x) {
      PyErr_SetString(config_error.ptr(), x.what());
    } catch (const std::invalid_argument& x) {
      PyErr_SetString(config_error.ptr(), x.what());
    } catch (const afsim::Interrupted&) {
      PyErr_SetString(PyExc_KeyboardInterrupt, "interrupted");
    } catch (const afsim::SolverError& x) {
      PyErr_SetString(simulation_error.ptr(),
                      (std::string("simulation failed: ") + x.what()).c_str());
    } catch (const afsim::FitFailure& x) {
      PyErr_SetString(simulation_error.ptr(), x.what());
    }
  });
  afsim::python::register_parameters(m);
  afsim::python::register_run(m);
  afsim::python::register_studies(m);
  afsim::python::register_calibrate(m);
}
