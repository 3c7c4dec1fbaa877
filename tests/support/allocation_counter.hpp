#pragma once
// Counts every call of the global operator new in a test executable (include it in exactly one
// file of the executable: it replaces operator new and delete). allocation_count() is the number
// of allocations so far; compare it before and after the code that must not allocate.
//
// Under AddressSanitizer the allocator is ASan's, and replacing operator new beside it makes it
// report mismatched new/free pairs, so nothing is replaced there and
// AFSIM_COUNT_ALLOCATIONS is not defined: a test skips itself then.
#include <atomic>
#include <cstdlib>
#include <new>

namespace afsim::testing_support {
inline std::atomic<long> g_allocations{0};
inline long allocation_count() { return g_allocations.load(std::memory_order_relaxed); }
}  // namespace afsim::testing_support

#if !defined(__SANITIZE_ADDRESS__)
#define AFSIM_COUNT_ALLOCATIONS 1

// Not inlined: GCC would otherwise see free() of what `new` returned and warn
// (-Wmismatched-new-delete) at every inlined new/delete pair, not knowing both are replaced.
[[gnu::noinline]] void* operator new(std::size_t n) {
  afsim::testing_support::g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
[[gnu::noinline]] void operator delete(void* p) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#endif
