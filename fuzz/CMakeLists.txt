# libFuzzer targets, built with AFSIM_FUZZ=ON and clang (see fuzz/README.md, `make fuzz`):
# fuzz_config (config loader) and fuzz_rr_file (RR-file parser).
add_executable(fuzz_config fuzz_config.cpp)
target_link_libraries(fuzz_config PRIVATE afsim_core)
target_compile_options(fuzz_config PRIVATE -fsanitize=fuzzer)
target_link_options(fuzz_config PRIVATE -fsanitize=fuzzer)

add_executable(fuzz_rr_file fuzz_rr_file.cpp)
target_link_libraries(fuzz_rr_file PRIVATE afsim_core)
target_compile_options(fuzz_rr_file PRIVATE -fsanitize=fuzzer)
target_link_options(fuzz_rr_file PRIVATE -fsanitize=fuzzer)
