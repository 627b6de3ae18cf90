#include "firmware/target/stack_usage.h"

#include "firmware/target/stack_guard.h"

extern "C" {
extern std::uint32_t __stack_top;
extern std::uint32_t __stack_bottom;
}

namespace hqpctl::firmware {

std::size_t stack_high_water() {
  // The stack grows down from __stack_top: the first word from the bottom that no longer
  // holds the pattern is the deepest one ever written.
  // Skip the MPU guard: reading it faults, and nothing may be written there anyway.
  const volatile std::uint32_t* p = &__stack_bottom + kStackGuardBytes / sizeof(std::uint32_t);
  while (p < &__stack_top && *p == kStackPaint) ++p;
  return static_cast<std::size_t>(reinterpret_cast<std::uintptr_t>(&__stack_top) - reinterpret_cast<std::uintptr_t>(p));
}

std::size_t stack_size() {
  return static_cast<std::size_t>(reinterpret_cast<std::uintptr_t>(&__stack_top) -
                                  reinterpret_cast<std::uintptr_t>(&__stack_bottom)) -
         kStackGuardBytes;
}

}  // namespace hqpctl::firmware
