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
