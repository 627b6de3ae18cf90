#include "alloc_counter.h"

#include <atomic>
#include <cstddef>

namespace {
std::atomic<std::int64_t> g_allocations{0};
inline void count_one() { g_allocations.fetch_add(1, std::memory_order_relaxed); }
}  // namespace

#if defined(__SANITIZE_ADDRESS__)
// Declared here rather than through <sanitizer/allocator_interface.h>: GCC's libasan provides the
// function, but Debian ships that header only on clang's include path.
extern "C" int __sanitizer_install_malloc_and_free_hooks(void (*malloc_hook)(const volatile void*, std::size_t),
                                                         void (*free_hook)(const volatile void*));
namespace {
void on_malloc(const volatile void*, std::size_t) { count_one(); }
void on_free(const volatile void*) {}
const int g_hooks_installed = __sanitizer_install_malloc_and_free_hooks(on_malloc, on_free);
}  // namespace
namespace hqpctl::test {
bool heap_counting_active() { return g_hooks_installed != 0; }
}  // namespace hqpctl::test
#else
// glibc's real allocator entry points; our definitions below take precedence over libc's for
// every caller in the process (the executable's symbols win in dynamic symbol resolution).
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void __libc_free(void*);

void* malloc(std::size_t n) {
  count_one();
  return __libc_malloc(n);
}
void* calloc(std::size_t k, std::size_t n) {
  count_one();
  return __libc_calloc(k, n);
}
void* realloc(void* p, std::size_t n) {
  count_one();
  return __libc_realloc(p, n);
}
void free(void* p) { __libc_free(p); }
void* memalign(std::size_t a, std::size_t n) {
  count_one();
  return __libc_memalign(a, n);
}
void* aligned_alloc(std::size_t a, std::size_t n) {
  count_one();
  return __libc_memalign(a, n);
}
int posix_memalign(void** out, std::size_t a, std::size_t n) {
  count_one();
  void* p = __libc_memalign(a, n);
  if (p == nullptr) return 12;  // ENOMEM
  *out = p;
  return 0;
}
}
namespace hqpctl::test {
bool heap_counting_active() {
  // Self-check: one real allocation must move the counter, or counting is broken.
  const std::int64_t before = heap_allocations_total();
  void* volatile p = malloc(16);
  free(p);
  return heap_allocations_total() > before;
}
}  // namespace hqpctl::test
#endif

namespace hqpctl::test {
std::int64_t heap_allocations_total() { return g_allocations.load(std::memory_order_relaxed); }
}  // namespace hqpctl::test
