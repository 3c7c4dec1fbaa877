# Google Benchmark microbenchmarks, one executable per bench_*.cpp (see BENCHMARKS.md).
file(GLOB AFSIM_BENCH_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp")
foreach(src IN LISTS AFSIM_BENCH_SOURCES)
  get_filename_component(name "${src}" NAME_WE)
  add_executable(${name} "${src}")
  target_link_libraries(${name} PRIVATE afsim_core benchmark::benchmark)
endforeach()

# Whole-run benchmark (BENCHMARKS.md): its own program; every method, and the RK4 speed baseline
# (rk4_method.hpp) through the library's OneStepStepper.
# run_environment: the hardware, load, date and memory lines both whole-run programs print.
add_library(afsim_bench_environment STATIC run_environment.cpp)
target_link_libraries(afsim_bench_environment PRIVATE afsim_core)
add_executable(afsim_bench afsim_bench.cpp)
target_link_libraries(afsim_bench PRIVATE afsim_core afsim_bench_environment CLI11::CLI11)

# Soak test (BENCHMARKS.md "Soak"): one long run reported in blocks of beats.
add_executable(afsim_soak afsim_soak.cpp)
target_link_libraries(afsim_soak PRIVATE afsim_core afsim_bench_environment CLI11::CLI11)

# The design of the parameter-space bench (bench/parameter-space.py, docs/reliability.md).
add_executable(parameter_space_design parameter_space_design.cpp)
target_link_libraries(parameter_space_design PRIVATE afsim_core CLI11::CLI11)
