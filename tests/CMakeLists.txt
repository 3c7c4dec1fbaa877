find_package(GTest REQUIRED)
include(GoogleTest)

# One executable per test file, discovered with gtest_discover_tests.
file(GLOB_RECURSE AFSIM_TEST_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*/test_*.cpp")
foreach(src IN LISTS AFSIM_TEST_SOURCES)
  get_filename_component(name "${src}" NAME_WE)
  get_filename_component(dir "${src}" DIRECTORY)
  get_filename_component(label "${dir}" NAME)
  add_executable(${name} "${src}")
  target_link_libraries(${name} PRIVATE afsim_core GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
  target_compile_definitions(${name} PRIVATE
    AFSIM_BINARY="$<TARGET_FILE:afsim>"
    AFSIM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  add_dependencies(${name} afsim)
  gtest_discover_tests(${name} PROPERTIES LABELS "${label}" DISCOVERY_TIMEOUT 60)
endforeach()
# The MPI half of tests/sweep/test_sweep_cli.cpp (threaded and `mpirun -n 2` sweeps write the
# same cases.csv) runs when afsim is built with MPI; it is skipped otherwise.
if(MPI_CXX_FOUND AND MPIEXEC_EXECUTABLE)
  target_compile_definitions(test_sweep_cli PRIVATE AFSIM_TEST_MPIRUN="${MPIEXEC_EXECUTABLE}")
endif()
# The layer graph that CMakeLists.txt declares (afsim_layer), checked against every include.
target_compile_definitions(test_layers PRIVATE
  AFSIM_LAYER_GRAPH="${CMAKE_BINARY_DIR}/generated/afsim_layers.txt")
