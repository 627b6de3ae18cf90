// Recurses without bound. The stack sits at the base of data RAM (mps2.ld), so it runs
// into unmapped memory below 0x20000000 and faults; the fault handler, on its own stack,
// must end QEMU with exit code 1 instead of letting the stack overwrite .data/.bss.
#include <cstdint>

#include "firmware/target/console.h"

namespace {

volatile std::uint32_t g_sink = 0;
volatile std::uint32_t g_limit = 0xFFFFFFFFu;  // never reached; keeps the recursion finite in name

__attribute__((noinline)) std::uint32_t recurse(std::uint32_t depth) {
  if (depth == g_limit) return 0;
  volatile std::uint32_t frame[64];  // 256 bytes per level, written so it is really used
  for (std::uint32_t i = 0; i < 64; ++i) frame[i] = depth + i;
  g_sink = frame[depth % 64];
  return recurse(depth + 1) + frame[0];  // not a tail call: the frame stays live
}

}  // namespace

int main() {
  {
    hqpctl::firmware::Console out;
    out.text("stack overflow image: recursing").newline();
  }
  return static_cast<int>(recurse(0));
}
