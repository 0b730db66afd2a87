#pragma once
// Counts the heap allocations of a test binary by interposing glibc's malloc, calloc and realloc:
// operator new lands in malloc, and Eigen's dynamic matrices call malloc directly, so counting
// operator new alone would miss a temporary VecX. Include it in exactly one source of a binary.
//
// Under AddressSanitizer the interposers are left out: ASan replaces malloc itself, and ours would
// run inside ASan's start-up, before its shadow memory exists (the binary dies in the dynamic
// loader, before main). Tests that count open with GECCO_REQUIRE_ALLOCATION_COUNTING() and skip there;
// the normal build runs them.
#include <gtest/gtest.h>

#include <atomic>
#include <cstddef>

#if defined(__SANITIZE_ADDRESS__)
#define GECCO_ALLOCATION_COUNTING 0
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define GECCO_ALLOCATION_COUNTING 0
#endif
#endif
#ifndef GECCO_ALLOCATION_COUNTING
#define GECCO_ALLOCATION_COUNTING 1
#endif

namespace gecco::testing {

inline std::atomic<bool> g_counting_allocations{false};
inline std::atomic<long> g_allocations{0};

/// Heap allocations made while `f` runs (on any thread of the process).
template <typename F>
long allocationsDuring(F&& f) {
  g_allocations = 0;
  g_counting_allocations = true;
  f();
  g_counting_allocations = false;
  return g_allocations.load();
}

}  // namespace gecco::testing

#if GECCO_ALLOCATION_COUNTING
namespace gecco::testing::detail {
inline void countAllocation() {
  if (g_counting_allocations.load(std::memory_order_relaxed)) g_allocations.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace gecco::testing::detail

extern "C" void* __libc_malloc(std::size_t);
extern "C" void* __libc_calloc(std::size_t, std::size_t);
extern "C" void* __libc_realloc(void*, std::size_t);
extern "C" void* malloc(std::size_t n) {
  gecco::testing::detail::countAllocation();
  return __libc_malloc(n);
}
extern "C" void* calloc(std::size_t n, std::size_t size) {
  gecco::testing::detail::countAllocation();
  return __libc_calloc(n, size);
}
extern "C" void* realloc(void* p, std::size_t n) {
  gecco::testing::detail::countAllocation();
  return __libc_realloc(p, n);
}
#endif

#define GECCO_REQUIRE_ALLOCATION_COUNTING()                                                          \
  do {                                                                                               \
    if (!GECCO_ALLOCATION_COUNTING)                                                                  \
      GTEST_SKIP() << "allocation counting interposes malloc, which AddressSanitizer replaces; the " \
                      "normal build runs this test";                                                 \
  } while (0)
