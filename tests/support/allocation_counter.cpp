// Without sanitizers: glibc's malloc family is interposed here and forwarded to glibc's own entry points.
// Under AddressSanitizer, whose runtime owns malloc, its allocation hook does the counting instead.
#include "support/allocation_counter.hpp"

#include <atomic>
#include <cstdlib>

namespace {
std::atomic<bool> g_counting{false};
std::atomic<bool> g_this_thread_only{false};
std::atomic<std::size_t> g_allocations{0};
thread_local bool t_counted = false;  // the thread that started counting with this_thread_only
inline void count() {
  if (g_counting.load(std::memory_order_relaxed) && (!g_this_thread_only.load(std::memory_order_relaxed) || t_counted))
    g_allocations.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace

// GCC says __SANITIZE_ADDRESS__, clang __has_feature(address_sanitizer).
#if defined(__has_feature)
#if __has_feature(address_sanitizer)
#define RMPKIT_UNDER_ASAN 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__)
#define RMPKIT_UNDER_ASAN 1
#endif

#if defined(RMPKIT_UNDER_ASAN)
// Declared here: g++ ships the runtime but not <sanitizer/allocator_interface.h>.
extern "C" int __sanitizer_install_malloc_and_free_hooks(void (*malloc_hook)(const volatile void*, std::size_t),
                                                         void (*free_hook)(const volatile void*));
namespace {
void onMalloc(const volatile void*, std::size_t) { count(); }
void onFree(const volatile void*) {}
const int g_hooks_installed = __sanitizer_install_malloc_and_free_hooks(onMalloc, onFree);
}  // namespace
#else
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);

void* malloc(std::size_t size) {
  count();
  return __libc_malloc(size);
}
void* calloc(std::size_t n, std::size_t size) {
  count();
  return __libc_calloc(n, size);
}
void* realloc(void* pointer, std::size_t size) {
  count();
  return __libc_realloc(pointer, size);
}
void* memalign(std::size_t alignment, std::size_t size) {
  count();
  return __libc_memalign(alignment, size);
}
void* aligned_alloc(std::size_t alignment, std::size_t size) {
  count();
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t size) {
  count();
  void* pointer = __libc_memalign(alignment, size);
  if (pointer == nullptr) return 12;  // ENOMEM
  *out = pointer;
  return 0;
}
}
#endif

namespace rmpkit::test {

void startCountingAllocations(bool this_thread_only) {
  g_allocations.store(0);
  t_counted = this_thread_only;
  g_this_thread_only.store(this_thread_only);
  g_counting.store(true);
}

std::size_t stopCountingAllocations() {
  g_counting.store(false);
  t_counted = false;
  return g_allocations.load();
}

}  // namespace rmpkit::test
