#pragma once
// Counts heap allocations for "the hot path does not allocate" tests. Include it in exactly one
// translation unit of a test binary of its own: it interposes malloc (glibc's __libc_malloc does
// the work), through which Eigen and the standard library both allocate.

#include <atomic>
#include <cstddef>

extern "C" void* __libc_malloc(std::size_t size);

namespace multiarm::test {
inline std::atomic<bool> g_counting{false};
inline std::atomic<long> g_allocations{0};
}  // namespace multiarm::test

extern "C" void* malloc(std::size_t size) {
  if (multiarm::test::g_counting.load(std::memory_order_relaxed)) {
    multiarm::test::g_allocations.fetch_add(1, std::memory_order_relaxed);
  }
  return __libc_malloc(size);
}
