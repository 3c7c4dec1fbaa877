find_package(GTest REQUIRED)
include(GoogleTest)

# GCC defines __SANITIZE_ADDRESS__ under -fsanitize=address, and the tests look for it
# (support/allocation_counter.hpp, sweep/test_sweep_cli.cpp); clang 14 only answers
# __has_feature(address_sanitizer), so a clang sanitizer build (`make sanitize`) defines it.
if(AFSIM_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  add_compile_definitions(__SANITIZE_ADDRESS__=1)
endif()

# GoogleTest and the standard headers the test files use, precompiled once per build directory
# (the object library afsim_test_pch, same flags as the tests) and reused by every test
# executable: parsing them was about 1 s of each test file's compile, in both CI builds
# (BENCHMARKS.md, "CI time"). The test files still include what they use.
file(CONFIGURE OUTPUT "${CMAKE_CURRENT_BINARY_DIR}/afsim_test_pch.cpp"
  CONTENT "// Anchor of the precompiled test header (tests/CMakeLists.txt).\n")
add_library(afsim_test_pch OBJECT "${CMAKE_CURRENT_BINARY_DIR}/afsim_test_pch.cpp")
target_precompile_headers(afsim_test_pch PRIVATE
  <gtest/gtest.h> <algorithm> <cmath> <cstdio> <cstdlib> <filesystem> <fstream> <functional>
  <map> <memory> <optional> <sstream> <string> <string_view> <vector>)

# One executable per test file. The normal build registers each GoogleTest test as a CTest test
# (gtest_discover_tests). The sanitizer build registers each executable as one CTest test
# instead: a sanitized process takes about 0.1 s to start and exit, and there are 473 tests in
# 45 executables (each runs all of its tests; a failure prints the failing test's output). It
# also skips the fidelity tests, which `make sanitize` does not run (-LE fidelity).
file(GLOB_RECURSE AFSIM_TEST_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*/test_*.cpp")
set(AFSIM_TEST_TARGETS afsim_test_pch)
foreach(src IN LISTS AFSIM_TEST_SOURCES)
  get_filename_component(name "${src}" NAME_WE)
  get_filename_component(dir "${src}" DIRECTORY)
  get_filename_component(label "${dir}" NAME)
  # Not under the sanitizers: the fidelity tests, the Table 1 calibration (a fit of ~60
  # evaluations through the code of the other calibration tests: it checks numbers), and the
  # kill test (60 SIGKILLs of the program: what it checks is the files a killed process leaves,
  # which a sanitizer cannot see, and the paths it interrupts run in the other app tests; 80 s
  # of the sanitize stage's 151 s of tests, 2026-12-25).
  if(AFSIM_SANITIZE AND (label STREQUAL "fidelity" OR name STREQUAL "test_table1_calibration"
                         OR name STREQUAL "test_cli_kills"))
    continue()
  endif()
  add_executable(${name} "${src}")
  target_precompile_headers(${name} REUSE_FROM afsim_test_pch)
  list(APPEND AFSIM_TEST_TARGETS ${name})
  # The tests run the program (AFSIM_BINARY), so it is built before them. With Ninja only the
  # link step waits for it (LINK_DEPENDS), and the test files compile while the library and the
  # program are still compiling; the Makefile generators order whole targets (add_dependencies),
  # which keeps every test file waiting for the program's link (BENCHMARKS.md, "CI time").
  if(CMAKE_GENERATOR MATCHES "Ninja")
    set_property(TARGET ${name} APPEND PROPERTY LINK_DEPENDS "$<TARGET_FILE:afsim>")
  else()
    add_dependencies(${name} afsim)
  endif()
  # `ctest -j` starts the tests of highest COST first; without timings of an earlier run (a
  # clean clone, as in CI) the others go in the order they are registered here. The longest
  # start first, so that the last one to finish is a short one (BENCHMARKS.md, "CI time"):
  # under the sanitizers the executables that run whole simulations or the program (regression
  # about 18 s of CPU, the app, study, figures and sweep ones up to 10 s each); in the normal
  # build the fidelity test (2 s unloaded; the Python tests have a COST in python/CMakeLists.txt).
  set(cost 0)
  if(AFSIM_SANITIZE AND label MATCHES "^(regression|calibration)$")
    set(cost 30)
  elseif(AFSIM_SANITIZE AND label MATCHES "^(app|study|figures|sweep)$")
    set(cost 10)
  elseif(label STREQUAL "fidelity")
    set(cost 30)
  elseif(name STREQUAL "test_table1_calibration")
    set(cost 60)  # a six-parameter fit against Table 1, about 15 s (docs/calibration-table1.md)
  endif()
  if(AFSIM_SANITIZE)
    # The six-parameter known truth (a fit of 28 evaluations, about 35 s of CPU under ASan), the
    # non-identifiable pair (15 s) and the noise coverage (8 s) run through the same code as the
    # fits that stay here (a recovery, a failed evaluation, a failed start): they check numbers,
    # which the normal build does.
    set(filter "")
    if(name STREQUAL "test_calibration_fit")
      set(filter
          "--gtest_filter=-*SixParameters*:*TwoResistancesInSeries*:*WithNoiseTheIntervalsCover*")
    endif()
    add_test(NAME ${name} COMMAND ${name} --gtest_brief=1 ${filter})
    set_tests_properties(${name} PROPERTIES LABELS "${label}" COST ${cost})
  else()
    gtest_discover_tests(${name} PROPERTIES LABELS "${label}" COST ${cost} DISCOVERY_TIMEOUT 60)
  endif()
endforeach()
foreach(target IN LISTS AFSIM_TEST_TARGETS)
  if(AFSIM_SANITIZE)
    target_compile_options(${target} PRIVATE -O0)
  else()
    target_compile_options(${target} PRIVATE $<$<CONFIG:Release>:-O1>)
  endif()
  target_link_libraries(${target} PRIVATE afsim_core GTest::gtest GTest::gtest_main)
  target_include_directories(${target} PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
  target_compile_definitions(${target} PRIVATE
    AFSIM_BINARY="$<TARGET_FILE:afsim>"
    AFSIM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
endforeach()
# The MPI half of tests/sweep/test_sweep_cli.cpp (threaded and `mpirun -n 2` sweeps write the
# same cases.csv) runs when afsim is built with MPI; it is skipped otherwise.
if(MPI_CXX_FOUND AND MPIEXEC_EXECUTABLE)
  target_compile_definitions(test_sweep_cli PRIVATE AFSIM_TEST_MPIRUN="${MPIEXEC_EXECUTABLE}")
endif()
# The layer graph that CMakeLists.txt declares (afsim_layer), checked against every include.
target_compile_definitions(test_layers PRIVATE
  AFSIM_LAYER_GRAPH="${CMAKE_BINARY_DIR}/generated/afsim_layers.txt")
# The numbers that README.md, docs/ and examples/ quote from runs, against the runs their
# markers name (scripts/check-doc-numbers.py; docs/doc-numbers.md). The long runs (the
# 5000-beat study and comparison over five rates) are left to `check-doc-numbers.py --long`.
# Needs only Python's standard library; not in the sanitizer build (the runs are ~20 s of CPU).
find_package(Python3 COMPONENTS Interpreter QUIET)
if(Python3_Interpreter_FOUND AND NOT AFSIM_SANITIZE)
  add_test(NAME doc_numbers COMMAND "${Python3_EXECUTABLE}"
    "${CMAKE_SOURCE_DIR}/scripts/check-doc-numbers.py" --afsim "$<TARGET_FILE:afsim>")
  # The checker itself: a drifted number and a drifted block line are reported as such.
  add_test(NAME doc_numbers_detects_drift COMMAND "${Python3_EXECUTABLE}"
    "${CMAKE_SOURCE_DIR}/scripts/check-doc-numbers.py" --afsim "$<TARGET_FILE:afsim>"
    tests/docs/drifted-numbers.md)
  set_tests_properties(doc_numbers doc_numbers_detects_drift PROPERTIES LABELS docs)
  # About 20 s (its runs, two at a time): started among the first, not last.
  set_tests_properties(doc_numbers PROPERTIES COST 20)
  set_tests_properties(doc_numbers_detects_drift PROPERTIES PASS_REGULAR_EXPRESSION
    "drifted-numbers.md:6: quotes 9.99, run r gives 1.00.*prints: hr_bpm = 60.0  # bpm.*2 problems")
endif()

# The diagnostic patches of bench/diagnostics (BENCHMARKS.md) still apply to the code they
# instrument: a change of those lines must refresh them. Needs a git work tree (not an archive).
find_program(AFSIM_GIT git)
if(AFSIM_GIT AND EXISTS "${CMAKE_SOURCE_DIR}/.git" AND NOT AFSIM_SANITIZE)
  add_test(NAME bench_diagnostic_patches_apply COMMAND "${AFSIM_GIT}" -C "${CMAKE_SOURCE_DIR}"
    apply --check bench/diagnostics/exact-local-quadrature.patch bench/diagnostics/step-log.patch)
  set_tests_properties(bench_diagnostic_patches_apply PROPERTIES LABELS docs)
endif()

# Installing (docs/install.md): the installed program and a find_package(afsim) consumer
# (examples/cpp), and the Debian packages of CPack. Label install; each works in its own
# temporary directory. Not in the sanitizer build: what is installed is the normal build (an
# instrumented archive would need the sanitizer runtime in every consumer).
if(NOT AFSIM_SANITIZE)
add_test(NAME install_consumer COMMAND sh "${CMAKE_CURRENT_SOURCE_DIR}/install/install_and_consume.sh"
  "${CMAKE_SOURCE_DIR}" "${CMAKE_BINARY_DIR}")
add_test(NAME deb_packages COMMAND sh "${CMAKE_CURRENT_SOURCE_DIR}/install/deb_packages.sh"
  "${CMAKE_BINARY_DIR}" "${PROJECT_VERSION}")
set_tests_properties(install_consumer deb_packages PROPERTIES LABELS install COST 20)
endif()

# The page's WebAssembly module (tests/web/, docs/web.md), built by `make web` into
# AFSIM_WEB_SITE (`make test` builds it first when emcc is there): web_wasm_vs_native runs it
# under Node against this build's program on the frozen cases of tests/web/cases.json;
# web_browser drives the page in headless Chromium. Label web. Without emcc (emscripten is
# installed by scripts/install-deps.sh) each only says that it is skipped. Not in the
# sanitizer build (the module is not instrumented; the native side is the normal build's).
if(NOT AFSIM_SANITIZE)
  set(AFSIM_WEB_SITE "${CMAKE_SOURCE_DIR}/build-web/site" CACHE PATH
    "The site `make web` builds (the page and its WebAssembly module)")
  find_program(AFSIM_EMCC emcc)
  find_program(AFSIM_NODE node)
  if(AFSIM_EMCC AND AFSIM_NODE)
    add_test(NAME web_wasm_vs_native COMMAND "${AFSIM_NODE}"
      "${CMAKE_CURRENT_SOURCE_DIR}/web/wasm_vs_native.js" "${AFSIM_WEB_SITE}"
      "$<TARGET_FILE:afsim>" "${CMAKE_SOURCE_DIR}" "${CMAKE_CURRENT_BINARY_DIR}/web-work")
  else()
    add_test(NAME web_wasm_vs_native COMMAND "${CMAKE_COMMAND}" -E echo
      "web_wasm_vs_native skipped: emcc or node not found (scripts/install-deps.sh installs emscripten)")
    set_tests_properties(web_wasm_vs_native PROPERTIES SKIP_REGULAR_EXPRESSION "skipped:")
  endif()
  set_tests_properties(web_wasm_vs_native PROPERTIES LABELS web COST 10)
  # The page in Debian's chromium, headless (puppeteer-core from web/node_modules, which
  # scripts/install-deps.sh installs): screenshots in build/tests/web-browser/.
  find_program(AFSIM_CHROMIUM NAMES chromium PATHS /usr/bin NO_DEFAULT_PATH)
  if(AFSIM_EMCC AND AFSIM_NODE AND AFSIM_CHROMIUM)
    add_test(NAME web_browser COMMAND "${AFSIM_NODE}"
      "${CMAKE_CURRENT_SOURCE_DIR}/web/browser_test.js" "${AFSIM_WEB_SITE}"
      "$<TARGET_FILE:afsim>" "${CMAKE_SOURCE_DIR}" "${CMAKE_CURRENT_BINARY_DIR}/web-browser")
    set_tests_properties(web_browser PROPERTIES ENVIRONMENT "AFSIM_CHROMIUM=${AFSIM_CHROMIUM}"
      TIMEOUT 300)
  else()
    add_test(NAME web_browser COMMAND "${CMAKE_COMMAND}" -E echo
      "web_browser skipped: emcc, node or /usr/bin/chromium not found (scripts/install-deps.sh installs emscripten and chromium)")
    set_tests_properties(web_browser PROPERTIES SKIP_REGULAR_EXPRESSION "skipped:")
  endif()
  set_tests_properties(web_browser PROPERTIES LABELS web COST 10)
endif()
