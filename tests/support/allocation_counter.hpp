#pragma once
// Counts heap allocations for "the hot path does not allocate" tests. Include it in exactly one
// translation unit of a test binary of its own: it interposes malloc (glibc's __libc_malloc does
// the work), through which Eigen and the standard library both allocate.

#include <atomic>
#include <cstddef>

namespace multiarm::test {
inline std::atomic<bool> g_counting{false};
inline std::atomic<long> g_allocations{0};
}  // namespace multiarm::test

#if defined(__has_feature)
#if __has_feature(address_sanitizer)
#define MULTIARM_TEST_ASAN 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__) || defined(MULTIARM_TEST_ASAN)
// Under AddressSanitizer (tools/sanitizers.sh) malloc is ASan's: its free would reject a block
// from __libc_malloc. Count through the sanitizer's own allocation hook instead.
// (declared here: gcc ships the runtime but not clang's <sanitizer/allocator_interface.h>)
extern "C" int __sanitizer_install_malloc_and_free_hooks(void (*malloc_hook)(const volatile void*, std::size_t),
                                                         void (*free_hook)(const volatile void*));

namespace multiarm::test {
inline void countAllocation(const volatile void*, std::size_t) {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1, std::memory_order_relaxed);
}
inline void ignoreFree(const volatile void*) {}  // the runtime takes both hooks or none
inline const int g_hook_installed = __sanitizer_install_malloc_and_free_hooks(countAllocation, ignoreFree);
}  // namespace multiarm::test
#else
extern "C" void* __libc_malloc(std::size_t size);

extern "C" void* malloc(std::size_t size) {
  if (multiarm::test::g_counting.load(std::memory_order_relaxed)) {
    multiarm::test::g_allocations.fetch_add(1, std::memory_order_relaxed);
  }
  return __libc_malloc(size);
}
#endif
