# libFuzzer targets, built with AFSIM_FUZZ=ON and clang (see fuzz/README.md, `make fuzz`):
# fuzz_config (config loader) and fuzz_rr_file (RR-file parser). Both reach only the input layer
# and the layers below it (model, rhythm, analysis), so they link afsim_input, not afsim_core:
# `make fuzz` then instruments and compiles those layers only (not solver, simulation, output,
# study, figures, sweep), which is most of the fuzz build's time.
add_executable(fuzz_config fuzz_config.cpp)
target_link_libraries(fuzz_config PRIVATE afsim_input)
target_compile_options(fuzz_config PRIVATE -fsanitize=fuzzer)
target_link_options(fuzz_config PRIVATE -fsanitize=fuzzer)

add_executable(fuzz_rr_file fuzz_rr_file.cpp)
target_link_libraries(fuzz_rr_file PRIVATE afsim_input)
target_compile_options(fuzz_rr_file PRIVATE -fsanitize=fuzzer)
target_link_options(fuzz_rr_file PRIVATE -fsanitize=fuzzer)

# The design file of `afsim sweep` and the calibration file of `afsim calibrate`: their parsers
# live in the sweep and calibration layers, but reach only the input layer and those below it
# (they include nothing else; tests/architecture checks the layers' includes). So these targets
# compile the parsers' own sources and link afsim_input, instead of afsim_sweep or
# afsim_calibration, which would instrument and compile the solver, simulation, output, study
# and figures layers (and Ceres) for them.
add_executable(fuzz_sweep_design fuzz_sweep_design.cpp
  "${CMAKE_SOURCE_DIR}/src/afsim/sweep/design.cpp"
  "${CMAKE_SOURCE_DIR}/src/afsim/sweep/case_parameters.cpp")
target_link_libraries(fuzz_sweep_design PRIVATE afsim_input)
target_compile_options(fuzz_sweep_design PRIVATE -fsanitize=fuzzer)
target_link_options(fuzz_sweep_design PRIVATE -fsanitize=fuzzer)

add_executable(fuzz_calibration_file fuzz_calibration_file.cpp
  "${CMAKE_SOURCE_DIR}/src/afsim/calibration/calibration_file.cpp")
target_link_libraries(fuzz_calibration_file PRIVATE afsim_input)
target_compile_options(fuzz_calibration_file PRIVATE -fsanitize=fuzzer)
target_link_options(fuzz_calibration_file PRIVATE -fsanitize=fuzzer)
