// Calls malloc through a volatile pointer (so the compiler cannot remove the call): the
// heap trap must end QEMU with exit code 3 (ExitCode::heap_used).
#include <cstdlib>

#include "firmware/target/console.h"

int main() {
  {
    hqpctl::firmware::Console out;
    out.text("heap trap image: calling malloc").newline();
  }
  void* (*volatile allocate)(std::size_t) = &std::malloc;
  void* p = allocate(16);
  return p == nullptr ? 4 : 5;  // not reached
}
