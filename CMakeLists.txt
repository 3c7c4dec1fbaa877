cmake_minimum_required(VERSION 3.25)
project(afsim VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(AFSIM_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(AFSIM_WERROR "Treat warnings as errors" ON)
option(AFSIM_BUILD_TESTS "Build the GoogleTest suite" ON)
option(AFSIM_BUILD_BENCH "Build the Google Benchmark suite" ON)
option(AFSIM_FUZZ "Build the libFuzzer targets of fuzz/ (clang; instruments the whole library)" OFF)

add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
  # GCC 12 reports false -Wrestrict positives inside libstdc++ string concatenation.
  $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>)
if(AFSIM_WERROR)
  add_compile_options(-Werror)
endif()
if(AFSIM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()
if(AFSIM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "AFSIM_FUZZ needs clang: -DCMAKE_CXX_COMPILER=clang++ (see `make fuzz`)")
  endif()
  # Coverage instrumentation everywhere; only the fuzz targets link the libFuzzer runtime.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
    -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

# The WebAssembly build (`make web`, docs/web.md): configured by emcmake, it builds the layers
# model ... simulation and the page's module (web/CMakeLists.txt) only. CVODES (SUNDIALS) and
# libcrypto are native-only: AFSIM_WITH_CVODES and AFSIM_WITH_OPENSSL are OFF there (the
# one-step methods integrate; an RR file's SHA-256 is not computed). toml++ is compiled
# header-only and Eigen is header-only: both from Debian's headers, reached through a directory
# of links (generated/web-include) so that no other /usr/include header enters the build.
if(EMSCRIPTEN)
  set(AFSIM_WEB ON)
else()
  set(AFSIM_WEB OFF)
endif()
option(AFSIM_WITH_CVODES "The CVODES stepper (solver.method = \"cvodes\"; SUNDIALS)" ON)
option(AFSIM_WITH_OPENSSL "SHA-256 of recorded RR files with libcrypto (OpenSSL)" ON)
if(AFSIM_WEB)
  set(AFSIM_WITH_CVODES OFF)
  set(AFSIM_WITH_OPENSSL OFF)
  set(AFSIM_BUILD_TESTS OFF)
  set(AFSIM_BUILD_BENCH OFF)
  set(web_include "${CMAKE_BINARY_DIR}/generated/web-include")
  file(MAKE_DIRECTORY "${web_include}")
  file(CREATE_LINK /usr/include/toml++ "${web_include}/toml++" SYMBOLIC)
  file(CREATE_LINK /usr/include/eigen3/Eigen "${web_include}/Eigen" SYMBOLIC)
  add_library(afsim_web_toml INTERFACE)
  target_include_directories(afsim_web_toml SYSTEM INTERFACE "${web_include}")
  target_compile_definitions(afsim_web_toml INTERFACE TOML_HEADER_ONLY=1)
  # The loader's and the solver's errors are C++ exceptions: emscripten disables them unless
  # asked (JavaScript exception handling; Debian's 3.1.6 ships no wasm-exception libraries).
  add_compile_options(-fexceptions)
  add_link_options(-fexceptions)
  add_library(afsim_web_eigen INTERFACE)
  target_include_directories(afsim_web_eigen SYSTEM INTERFACE "${web_include}")
  target_compile_definitions(afsim_web_eigen INTERFACE EIGEN_DONT_PARALLELIZE)
else()
  if(AFSIM_WITH_CVODES)
    find_package(SUNDIALS 6 REQUIRED)
  endif()
  find_package(Eigen3 3.3 REQUIRED NO_MODULE)
  find_package(CLI11 REQUIRED)
  find_package(tomlplusplus REQUIRED)
  find_package(nlohmann_json 3 REQUIRED)
  find_package(Threads REQUIRED)
  # libcrypto: SHA-256 of recorded RR files (provenance in summary.json).
  if(AFSIM_WITH_OPENSSL)
    find_package(OpenSSL 3 REQUIRED COMPONENTS Crypto)
  endif()
  # Ceres Solver (Debian libceres-dev): the bound-constrained Levenberg-Marquardt fit of
  # `afsim calibrate` (src/afsim/calibration/fit.cpp, docs/calibration.md).
  find_package(Ceres 2 REQUIRED)
endif()

set(AFSIM_TOML tomlplusplus::tomlplusplus)
if(AFSIM_WEB)
  set(AFSIM_TOML afsim_web_toml)
endif()
if(AFSIM_FUZZ)
  # toml++ compiled in header-only mode (the same Debian 3.3 sources) instead of linking the
  # uninstrumented shared library, so the fuzzer also gets coverage and sanitizer checks
  # inside the TOML parser; its assertions go to the fuzz target (fuzz/toml_assert_hook.hpp).
  add_library(afsim_toml_header_only INTERFACE)
  target_include_directories(afsim_toml_header_only SYSTEM INTERFACE
    "$<TARGET_PROPERTY:tomlplusplus::tomlplusplus,INTERFACE_INCLUDE_DIRECTORIES>")
  target_compile_definitions(afsim_toml_header_only INTERFACE TOML_HEADER_ONLY=1)
  target_compile_options(afsim_toml_header_only INTERFACE
    "SHELL:-include ${CMAKE_SOURCE_DIR}/fuzz/toml_assert_hook.hpp")
  set(AFSIM_TOML afsim_toml_header_only)
endif()

# Presets are data files in presets/; they are embedded into the library so the
# binary works from any directory, and the files stay the editable source.
set(AFSIM_PRESETS anselmino2015-af nsr korakianitis-shi-2006)
set(AFSIM_PRESET_ENTRIES "")
foreach(p IN LISTS AFSIM_PRESETS)
  file(READ "${CMAKE_SOURCE_DIR}/presets/${p}.toml" content)
  string(APPEND AFSIM_PRESET_ENTRIES "    {\"${p}\", R\"afsimpreset(${content})afsimpreset\"},\n")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${CMAKE_SOURCE_DIR}/presets/${p}.toml")
endforeach()
file(READ "${CMAKE_SOURCE_DIR}/data/reference/anselmino2015_table1.csv" AFSIM_REFERENCE_TABLE1)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${CMAKE_SOURCE_DIR}/data/reference/anselmino2015_table1.csv")
configure_file(cmake/embedded_data.cpp.in "${CMAKE_BINARY_DIR}/generated/embedded_data.cpp" @ONLY)
configure_file(cmake/version.hpp.in "${CMAKE_BINARY_DIR}/generated/afsim/version.hpp" @ONLY)
# The git commit of the build (version.hpp, build_commit()): written now, so the file exists,
# and again at every build, which rewrites it only when the commit changed.
set(AFSIM_BUILD_COMMIT_CPP "${CMAKE_BINARY_DIR}/generated/build_commit.cpp")
set(AFSIM_WRITE_BUILD_COMMIT "${CMAKE_COMMAND}" "-DSOURCE_DIR=${CMAKE_SOURCE_DIR}"
  "-DOUTPUT=${AFSIM_BUILD_COMMIT_CPP}" -P "${CMAKE_SOURCE_DIR}/cmake/write_build_commit.cmake")
execute_process(COMMAND ${AFSIM_WRITE_BUILD_COMMIT})
add_custom_target(afsim_build_commit COMMAND ${AFSIM_WRITE_BUILD_COMMIT}
  BYPRODUCTS "${AFSIM_BUILD_COMMIT_CPP}" VERBATIM)

# The library is one static target per layer (ARCHITECTURE.md), each linking only the layers
# below it: afsim_layer(NAME DEPENDS ...) builds src/afsim/NAME/*.cpp into afsim_NAME. The graph
# is also written to generated/afsim_layers.txt, and tests/architecture/test_layers.cpp fails
# when a file includes a layer its target does not link (directly or through a lower layer).
set(AFSIM_LAYER_GRAPH "")
set(AFSIM_LAYERS "")
function(afsim_layer name)
  cmake_parse_arguments(PARSE_ARGV 1 L "" "" "DEPENDS;EXTRA_SOURCES;EXCLUDE")
  file(GLOB sources CONFIGURE_DEPENDS "${CMAKE_SOURCE_DIR}/src/afsim/${name}/*.cpp")
  foreach(x IN LISTS L_EXCLUDE)
    list(REMOVE_ITEM sources "${CMAKE_SOURCE_DIR}/src/afsim/${name}/${x}")
  endforeach()
  if(NOT sources AND NOT L_EXTRA_SOURCES)
    # A layer of headers only (the solver without CVODES): an empty file anchors its archive.
    set(anchor "${CMAKE_BINARY_DIR}/generated/afsim_${name}_anchor.cpp")
    file(CONFIGURE OUTPUT "${anchor}" CONTENT "// The ${name} layer is headers only here.\n")
    set(sources "${anchor}")
  endif()
  add_library(afsim_${name} STATIC ${sources} ${L_EXTRA_SOURCES})
  set_target_properties(afsim_${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  foreach(dep IN LISTS L_DEPENDS)
    target_link_libraries(afsim_${name} PUBLIC afsim_${dep})
  endforeach()
  string(REPLACE ";" " " deps "${L_DEPENDS}")
  set(AFSIM_LAYER_GRAPH "${AFSIM_LAYER_GRAPH}${name}: ${deps}\n" PARENT_SCOPE)
  set(AFSIM_LAYERS ${AFSIM_LAYERS} ${name} PARENT_SCOPE)
endfunction()

afsim_layer(model EXTRA_SOURCES "${AFSIM_BUILD_COMMIT_CPP}")
add_dependencies(afsim_model afsim_build_commit)
target_include_directories(afsim_model PUBLIC "$<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/src>"
  "$<BUILD_INTERFACE:${CMAKE_BINARY_DIR}/generated>" "$<INSTALL_INTERFACE:include>")
afsim_layer(rhythm DEPENDS model)
# Without CVODES the solver layer is the one-step methods only: the CVODES stepper and its
# SUNDIALS linear solver and vector operations are left out, and solver.method = "cvodes" is
# refused when a run starts (simulation/heart_integrator.cpp).
set(AFSIM_CVODES_SOURCES cvodes_stepper.cpp fixed_size_linear_solver.cpp optimised_vector_ops.cpp)
if(AFSIM_WITH_CVODES)
  afsim_layer(solver DEPENDS model)
  target_link_libraries(afsim_solver PUBLIC SUNDIALS::cvodes_shared SUNDIALS::nvecserial_shared
    SUNDIALS::sunmatrixdense_shared SUNDIALS::sunlinsoldense_shared Eigen3::Eigen)
  target_compile_definitions(afsim_solver PUBLIC AFSIM_WITH_CVODES=1)
else()
  afsim_layer(solver DEPENDS model EXCLUDE ${AFSIM_CVODES_SOURCES})
  if(AFSIM_WEB)
    target_link_libraries(afsim_solver PUBLIC afsim_web_eigen)
  else()
    target_link_libraries(afsim_solver PUBLIC Eigen3::Eigen)
  endif()
  target_compile_definitions(afsim_solver PUBLIC AFSIM_WITH_CVODES=0)
endif()
afsim_layer(analysis DEPENDS model)
afsim_layer(input DEPENDS rhythm analysis
  EXTRA_SOURCES "${CMAKE_BINARY_DIR}/generated/embedded_data.cpp")
target_link_libraries(afsim_input PUBLIC ${AFSIM_TOML})
if(AFSIM_WITH_OPENSSL)
  target_link_libraries(afsim_input PUBLIC OpenSSL::Crypto)
  target_compile_definitions(afsim_input PRIVATE AFSIM_WITH_OPENSSL=1)
else()
  target_compile_definitions(afsim_input PRIVATE AFSIM_WITH_OPENSSL=0)
endif()
afsim_layer(simulation DEPENDS rhythm solver analysis)
# The WebAssembly build stops here: the page's module (web/) links input and simulation.
if(AFSIM_WEB)
  add_subdirectory(web)
  return()
endif()
afsim_layer(output DEPENDS simulation input)
# Threads: the worker pool (output/worker_pool.hpp) of the study, the sweep and the fit.
target_link_libraries(afsim_output PUBLIC nlohmann_json::nlohmann_json Threads::Threads)
afsim_layer(study DEPENDS output)
afsim_layer(figures DEPENDS output)
afsim_layer(sweep DEPENDS output)
afsim_layer(calibration DEPENDS sweep figures)
target_link_libraries(afsim_calibration PRIVATE Ceres::ceres)
# Under the sanitizers the library is compiled at -O1, so that the simulations the tests run stay
# fast enough, except these files: they run for a negligible part of any test (parsing, output
# text, a sweep's bookkeeping, a 6 x 6 eigenproblem) but their templates (Eigen, nlohmann-json,
# toml++) are costly to optimise: at -O0 their compile takes about half as long (uncertainty.cpp
# 15.2 s -> 6.6 s with clang 14 and ASan; BENCHMARKS.md, "CI time").
if(AFSIM_SANITIZE)
  set_source_files_properties(
    src/afsim/calibration/uncertainty.cpp src/afsim/calibration/calibration_outputs.cpp
    src/afsim/calibration/calibration_file.cpp src/afsim/sweep/sweep_runner.cpp
    src/afsim/sweep/mpi_pool.cpp src/afsim/sweep/sensitivity.cpp src/afsim/sweep/design.cpp
    src/afsim/output/run_output.cpp src/afsim/study/study_outputs.cpp
    src/afsim/input/toml_values.cpp src/afsim/figures/study_figures.cpp
    PROPERTIES COMPILE_OPTIONS -O0)
endif()
file(WRITE "${CMAKE_BINARY_DIR}/generated/afsim_layers.txt"
  "# layer: the layers its target links (CMakeLists.txt afsim_layer), bottom to top\n${AFSIM_LAYER_GRAPH}")

# afsim_core: the whole library, for the programs (app/, python/, bench/, tests/, fuzz/), and
# afsim::afsim for a project that uses the installed library (find_package(afsim)).
add_library(afsim_core INTERFACE)
target_link_libraries(afsim_core INTERFACE afsim_calibration afsim_study)
add_library(afsim::afsim ALIAS afsim_core)

# MPI (Debian libopenmpi-dev, openmpi-bin): `mpirun -n K afsim sweep ...` spreads the cases of a
# sweep over ranks (src/afsim/sweep/mpi_pool.*, docs/sweeps.md). Optional: without it the build
# is the same and sweeps run on threads only.
option(AFSIM_WITH_MPI "Use MPI for sweeps when it is found" ON)
if(AFSIM_WITH_MPI AND NOT AFSIM_FUZZ)
  find_package(MPI COMPONENTS CXX QUIET)
endif()
if(MPI_CXX_FOUND)
  message(STATUS "MPI found: afsim sweep runs across ranks under mpirun")
  target_link_libraries(afsim_sweep PRIVATE MPI::MPI_CXX)
  target_compile_definitions(afsim_sweep PRIVATE AFSIM_HAVE_MPI=1)
else()
  message(STATUS "MPI not found: afsim sweep runs on threads only")
endif()

file(GLOB AFSIM_APP_SOURCES CONFIGURE_DEPENDS "${CMAKE_SOURCE_DIR}/app/*.cpp")
add_executable(afsim ${AFSIM_APP_SOURCES})
target_link_libraries(afsim PRIVATE afsim_core CLI11::CLI11)
# Unity build: every app/*.cpp includes CLI11 (header-only, most of each file's compile time), so
# the program is compiled as two translation units instead of ten (BENCHMARKS.md, "CI time").
# Two groups because study_command.cpp and sweep_command.cpp each define a file-local
# all_cores(). A file-local name defined twice in one group is a "redefinition" error: rename
# it or move the file to the other group.
set_target_properties(afsim PROPERTIES UNITY_BUILD ON UNITY_BUILD_MODE GROUP)
# Under the sanitizers the program's own code (option parsing, CLI11) at -O0, as the test files:
# what the tests run in it is the library's simulation, compiled at -O1.
if(AFSIM_SANITIZE)
  target_compile_options(afsim PRIVATE -O0)
endif()
foreach(src IN LISTS AFSIM_APP_SOURCES)
  if(src MATCHES "/(sweep|sensitivity)_command\\.cpp$")
    set_source_files_properties("${src}" PROPERTIES UNITY_GROUP sweep)
  else()
    set_source_files_properties("${src}" PROPERTIES UNITY_GROUP commands)
  endif()
endforeach()

# cmake --install BUILD [--prefix P] (docs/install.md): bin/afsim; the library as static
# archives, one per layer (lib/libafsim_*.a: the layers the programs link, no shared-library ABI
# to keep stable between versions, and a consumer links only the layers it uses); the headers
# (include/afsim/...); and the CMake package (lib/cmake/afsim: afsimConfig.cmake finds the
# dependencies, afsimTargets.cmake defines afsim::afsim and afsim::<layer>). Components: cli,
# dev, and python (python/CMakeLists.txt); CPack makes a .deb of each (below).
# Not from a fuzz build (its TOML target is a local header-only build of the parser).
if(NOT AFSIM_FUZZ)
  include(GNUInstallDirs)
  include(CMakePackageConfigHelpers)
  install(TARGETS afsim RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}" COMPONENT cli)
  set(AFSIM_EXPORTED_TARGETS afsim_core)
  foreach(layer IN LISTS AFSIM_LAYERS)
    set_target_properties(afsim_${layer} PROPERTIES EXPORT_NAME ${layer})
    list(APPEND AFSIM_EXPORTED_TARGETS afsim_${layer})
  endforeach()
  set_target_properties(afsim_core PROPERTIES EXPORT_NAME afsim)
  install(TARGETS ${AFSIM_EXPORTED_TARGETS} EXPORT afsimTargets
    ARCHIVE DESTINATION "${CMAKE_INSTALL_LIBDIR}" COMPONENT dev)
  install(DIRECTORY "${CMAKE_SOURCE_DIR}/src/afsim" DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}"
    COMPONENT dev FILES_MATCHING PATTERN "*.hpp")
  install(FILES "${CMAKE_BINARY_DIR}/generated/afsim/version.hpp"
    DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}/afsim" COMPONENT dev)
  set(AFSIM_CMAKE_DIR "${CMAKE_INSTALL_LIBDIR}/cmake/afsim")
  install(EXPORT afsimTargets NAMESPACE afsim:: DESTINATION "${AFSIM_CMAKE_DIR}" COMPONENT dev)
  set(AFSIM_CONFIG_WITH_MPI ${MPI_CXX_FOUND})
  configure_package_config_file(cmake/afsimConfig.cmake.in
    "${CMAKE_BINARY_DIR}/afsimConfig.cmake" INSTALL_DESTINATION "${AFSIM_CMAKE_DIR}")
  write_basic_package_version_file("${CMAKE_BINARY_DIR}/afsimConfigVersion.cmake"
    COMPATIBILITY SameMinorVersion)
  install(FILES "${CMAKE_BINARY_DIR}/afsimConfig.cmake" "${CMAKE_BINARY_DIR}/afsimConfigVersion.cmake"
    DESTINATION "${AFSIM_CMAKE_DIR}" COMPONENT dev)
endif()

if(AFSIM_FUZZ)
  # A fuzz build directory holds the fuzz targets only (tests and benchmarks are built and
  # run by the normal and the AFSIM_SANITIZE builds).
  if(AFSIM_BUILD_TESTS OR AFSIM_BUILD_BENCH)
    message(STATUS "AFSIM_FUZZ: tests and benchmarks are not built in this build directory")
  endif()
  add_subdirectory(fuzz)
endif()
if(AFSIM_BUILD_TESTS AND NOT AFSIM_FUZZ)
  enable_testing()
  add_subdirectory(tests)
endif()
# The Python module `afsim` (docs/python.md): built when pybind11 and Python 3's development
# files are found, skipped otherwise; its pytest suite is a CTest test (label python).
# Not in the sanitizer build: an ASan-instrumented extension cannot load into an uninstrumented
# interpreter (the ASan runtime must come first), and the pytest suite runs in the normal build.
if(NOT AFSIM_FUZZ AND NOT AFSIM_SANITIZE)
  add_subdirectory(python)
endif()
if(AFSIM_BUILD_BENCH AND NOT AFSIM_FUZZ)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(bench)
  endif()
endif()

# cpack -G DEB (in the build directory): one Debian package per install component (docs/install.md):
# afsim (the program), afsim-dev (archives, headers, CMake package) and python3-afsim (the
# module), their shared-library dependencies found by dpkg-shlibdeps (Debian dpkg-dev).
if(NOT AFSIM_FUZZ)
  set(CPACK_GENERATOR DEB)
  set(CPACK_PACKAGE_NAME afsim)
  set(CPACK_PACKAGE_VERSION "${PROJECT_VERSION}")
  set(CPACK_PACKAGE_VENDOR "afsim")
  set(CPACK_PACKAGE_CONTACT "afsim developers <afsim@users.noreply.github.com>")
  set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "lumped-parameter simulator of the human circulation in atrial fibrillation")
  set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
  set(CPACK_DEB_COMPONENT_INSTALL ON)
  set(CPACK_COMPONENTS_ALL cli dev python)
  set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
  set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
  set(CPACK_DEBIAN_PACKAGE_SECTION science)
  set(CPACK_DEBIAN_CLI_PACKAGE_NAME afsim)
  set(CPACK_DEBIAN_CLI_PACKAGE_SUGGESTS "gnuplot-nox")
  set(CPACK_DEBIAN_DEV_PACKAGE_NAME afsim-dev)
  # Static archives: a consumer links their dependencies itself (afsimConfig.cmake finds them).
  set(CPACK_DEBIAN_DEV_PACKAGE_DEPENDS "libsundials-dev, libeigen3-dev, libtomlplusplus-dev, \
nlohmann-json3-dev, libssl-dev, libceres-dev, cmake")
  set(CPACK_DEBIAN_PYTHON_PACKAGE_NAME python3-afsim)
  set(CPACK_DEBIAN_PYTHON_PACKAGE_DEPENDS "python3, python3-numpy, python3-pandas, python3-matplotlib")
  set(CPACK_DEBIAN_PYTHON_PACKAGE_SECTION python)
  include(CPack)
  cpack_add_component(cli DISPLAY_NAME "afsim program")
  cpack_add_component(dev DISPLAY_NAME "afsim library, headers and CMake package")
  cpack_add_component(python DISPLAY_NAME "afsim Python module")
endif()
