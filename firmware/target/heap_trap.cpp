// The target has no heap. Every way into it ends the program with exit code 3 (heap_used):
//  - the images link with --wrap for malloc, calloc, realloc, free and newlib's reentrant
//    _malloc_r/_calloc_r/_realloc_r/_free_r, so each call lands in a __wrap_ function here;
//  - _sbrk (weak in librdimon) is replaced, for any allocator path the wraps miss.
// operator new/delete reach malloc/free and are caught the same way.
// Why trap instead of a zero-size heap that fails: a failing malloc returns nullptr, which
// code may handle silently; a trap makes any use visible in the test (distinct exit code).
#include <cstddef>

#include "firmware/target/console.h"
#include "firmware/target/semihosting.h"

namespace {

[[noreturn]] void heap_trap(const char* who) {
  {
    hqpctl::firmware::Console out;
    out.text("HEAP USED: ").text(who).text(" called; the target has no heap").newline();
  }
  hqpctl::firmware::semihost_exit(static_cast<int>(hqpctl::firmware::ExitCode::heap_used));
}

}  // namespace

struct _reent;

extern "C" {
// Declarations first: -Wmissing-declarations.
void* __wrap_malloc(std::size_t);
void* __wrap_calloc(std::size_t, std::size_t);
void* __wrap_realloc(void*, std::size_t);
void __wrap_free(void*);
void* __wrap__malloc_r(_reent*, std::size_t);
void* __wrap__calloc_r(_reent*, std::size_t, std::size_t);
void* __wrap__realloc_r(_reent*, void*, std::size_t);
void __wrap__free_r(_reent*, void*);
void* _sbrk(std::ptrdiff_t);

void* __wrap_malloc(std::size_t) { heap_trap("malloc"); }
void* __wrap_calloc(std::size_t, std::size_t) { heap_trap("calloc"); }
void* __wrap_realloc(void*, std::size_t) { heap_trap("realloc"); }
// free(nullptr) is legal and harmless (newlib's exit path may call it); anything else
// means something was allocated, which cannot have happened without a trap first.
void __wrap_free(void* p) {
  if (p != nullptr) heap_trap("free");
}
void* __wrap__malloc_r(_reent*, std::size_t) { heap_trap("_malloc_r"); }
void* __wrap__calloc_r(_reent*, std::size_t, std::size_t) { heap_trap("_calloc_r"); }
void* __wrap__realloc_r(_reent*, void*, std::size_t) { heap_trap("_realloc_r"); }
void __wrap__free_r(_reent*, void* p) {
  if (p != nullptr) heap_trap("_free_r");
}
void* _sbrk(std::ptrdiff_t) { heap_trap("_sbrk"); }
}
