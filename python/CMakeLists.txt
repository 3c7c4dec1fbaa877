# The Python module `afsim` (docs/python.md): the package python/afsim/ (pure Python) and the
# pybind11 extension afsim._afsim (python/src/), assembled in <build>/python/afsim/ so that
# PYTHONPATH=<build>/python imports it. Skipped, with a message, without pybind11 or Python 3's
# development files (Debian: pybind11-dev python3-dev, scripts/install-deps.sh).
#
# The interpreter: -DPython3_EXECUTABLE=..., else the first of `python3` on PATH and
# /usr/bin/python3 that imports numpy and pandas (the package needs them; a pyenv or virtualenv
# python3 first on PATH may lack them while Debian's has python3-numpy and python3-pandas).
if(NOT Python3_EXECUTABLE)
  find_program(AFSIM_PATH_PYTHON3 NAMES python3 NO_CACHE)
  foreach(candidate IN ITEMS "${AFSIM_PATH_PYTHON3}" /usr/bin/python3)
    if(candidate AND EXISTS "${candidate}")
      execute_process(COMMAND "${candidate}" -c "import numpy, pandas"
        RESULT_VARIABLE afsim_python_lacks OUTPUT_QUIET ERROR_QUIET)
      if(NOT afsim_python_lacks)
        set(Python3_EXECUTABLE "${candidate}" CACHE FILEPATH "Python 3 of the afsim module")
        break()
      endif()
    endif()
  endforeach()
endif()
find_package(Python3 3.9 COMPONENTS Interpreter Development.Module QUIET)
if(Python3_FOUND)
  find_package(pybind11 2.6 CONFIG QUIET)
endif()
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(STATUS "afsim Python module: not built (needs pybind11 and Python 3 development files)")
  return()
endif()
message(STATUS "afsim Python module: Python ${Python3_VERSION} (${Python3_EXECUTABLE}), "
  "pybind11 ${pybind11_VERSION}")

set(AFSIM_PYTHON_DIR "${CMAKE_BINARY_DIR}/python")
file(GLOB AFSIM_PYTHON_BINDING_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp")
# Compiled as one translation unit (unity build): pybind11's headers and the code they
# instantiate are most of each binding file's compile time. Without link-time optimisation,
# which pybind11_add_module turns on in Release: with one translation unit it has nothing to
# optimise across files (the simulation runs in the static library, not LTO-compiled), and
# it would leave the code generation to a serial link step (BENCHMARKS.md, "CI time").
if(NOT DEFINED CMAKE_INTERPROCEDURAL_OPTIMIZATION)
  set(CMAKE_INTERPROCEDURAL_OPTIMIZATION OFF)
endif()
pybind11_add_module(_afsim MODULE ${AFSIM_PYTHON_BINDING_SOURCES})
set_target_properties(_afsim PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 0)
target_link_libraries(_afsim PRIVATE afsim_core)
set_target_properties(_afsim PROPERTIES LIBRARY_OUTPUT_DIRECTORY "${AFSIM_PYTHON_DIR}/afsim")

# The pure-Python part, copied next to the extension (re-copied when a file changes).
set(AFSIM_PYTHON_FILES __init__.py _calibration.py plot.py)
foreach(f IN LISTS AFSIM_PYTHON_FILES)
  configure_file("${CMAKE_CURRENT_SOURCE_DIR}/afsim/${f}" "${AFSIM_PYTHON_DIR}/afsim/${f}" COPYONLY)
endforeach()

# cmake --install <build> [--prefix P]: the package to P/<AFSIM_PYTHON_INSTALL_DIR>/afsim, by
# default Debian's directory of packages, lib/python3/dist-packages, which /usr/bin/python3
# searches under /usr (the .deb of CPack installs there). Elsewhere: PYTHONPATH=P/lib/python3/
# dist-packages, or `pip install .` into a venv (docs/python.md).
set(AFSIM_PYTHON_INSTALL_DIR "lib/python3/dist-packages"
  CACHE STRING "Directory (relative to the install prefix, or absolute) of the afsim package")
install(TARGETS _afsim LIBRARY DESTINATION "${AFSIM_PYTHON_INSTALL_DIR}/afsim" COMPONENT python)
list(TRANSFORM AFSIM_PYTHON_FILES PREPEND "${CMAKE_CURRENT_SOURCE_DIR}/afsim/")
install(FILES ${AFSIM_PYTHON_FILES} DESTINATION "${AFSIM_PYTHON_INSTALL_DIR}/afsim"
  COMPONENT python)

# The pytest suite (tests/python/), one CTest test per file, label python. Registered only when
# the interpreter has pytest, numpy, pandas and matplotlib (Debian: python3-pytest,
# python3-numpy, python3-pandas, python3-matplotlib).
if(AFSIM_BUILD_TESTS)
  execute_process(COMMAND "${Python3_EXECUTABLE}" -c "import pytest, numpy, pandas, matplotlib"
    RESULT_VARIABLE afsim_pytest_missing OUTPUT_QUIET ERROR_QUIET)
  if(afsim_pytest_missing)
    message(STATUS "afsim Python tests: not registered (${Python3_EXECUTABLE} lacks pytest, "
      "numpy, pandas or matplotlib)")
  else()
    file(GLOB AFSIM_PYTEST_FILES CONFIGURE_DEPENDS "${CMAKE_SOURCE_DIR}/tests/python/test_*.py")
    foreach(t IN LISTS AFSIM_PYTEST_FILES)
      get_filename_component(name "${t}" NAME_WE)
      # No .pytest_cache or __pycache__ in the source tree.
      add_test(NAME python_${name}
        COMMAND "${Python3_EXECUTABLE}" -m pytest "${t}" -q -p no:cacheprovider
        WORKING_DIRECTORY "${CMAKE_BINARY_DIR}")
      # COST: the Python tests take 3-13 s each, so `ctest -j` starts them first rather than
      # last, their place in the order of registration (BENCHMARKS.md, "CI time").
      set_tests_properties(python_${name} PROPERTIES LABELS python COST 10
        ENVIRONMENT "PYTHONPATH=${AFSIM_PYTHON_DIR};PYTHONDONTWRITEBYTECODE=1;MPLBACKEND=Agg;AFSIM_BINARY=$<TARGET_FILE:afsim>;AFSIM_SOURCE_DIR=${CMAKE_SOURCE_DIR}")
    endforeach()
  endif()
endif()
