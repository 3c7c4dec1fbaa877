#pragma once
// Force-included (-include) into every translation unit of the fuzz build (AFSIM_FUZZ), before
// toml++: toml++'s internal assertions (TOML_ASSERT, and TOML_ASSERT_ASSUME without NDEBUG)
// call toml_assert_failed instead of assert(). Without a handler it aborts like assert(); the
// fuzz target installs one that lets the known toml++ 3.3.0 precondition violations
// (fuzz/README.md) continue as in the Debian library and aborts on any other.
#include <cstdio>
#include <cstdlib>

namespace afsim::fuzz {

using TomlAssertHandler = void (*)(const char* expr, const char* file, int line);
inline TomlAssertHandler toml_assert_handler = nullptr;

inline void toml_assert_failed(const char* expr, const char* file, int line) {
  if (toml_assert_handler) {
    toml_assert_handler(expr, file, line);
    return;
  }
  std::fprintf(stderr, "%s:%d: toml++ assertion failed: %s\n", file, line, expr);
  std::abort();
}

}  // namespace afsim::fuzz

#define TOML_ASSERT(expr) \
  ((expr) ? static_cast<void>(0) : ::afsim::fuzz::toml_assert_failed(#expr, __FILE__, __LINE__))
