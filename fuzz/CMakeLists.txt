# libFuzzer targets, built with AFSIM_FUZZ=ON and clang (see fuzz/README.md, `make fuzz`).
add_executable(fuzz_config fuzz_config.cpp)
target_link_libraries(fuzz_config PRIVATE afsim_core)
target_compile_options(fuzz_config PRIVATE -fsanitize=fuzzer)
target_link_options(fuzz_config PRIVATE -fsanitize=fuzzer)
