// Calls operator new (libstdc++'s, which calls malloc): the heap trap must catch it too
// and end QEMU with exit code 3.
#include <new>

#include "firmware/target/console.h"

namespace {
int* volatile g_keep = nullptr;
}

int main() {
  {
    hqpctl::firmware::Console out;
    out.text("heap trap image: calling operator new").newline();
  }
  void* (*volatile allocate)(std::size_t) = &::operator new;
  g_keep = static_cast<int*>(allocate(sizeof(int)));
  return 4;  // not reached
}
