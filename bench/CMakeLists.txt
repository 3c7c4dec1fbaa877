# Google Benchmark microbenchmarks (see BENCHMARKS.md once written).
file(GLOB AFSIM_BENCH_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp")
foreach(src IN LISTS AFSIM_BENCH_SOURCES)
  get_filename_component(name "${src}" NAME_WE)
  add_executable(${name} "${src}")
  target_link_libraries(${name} PRIVATE afsim_core benchmark::benchmark)
endforeach()
