// MPU guard at the bottom of the stack: the lowest 32 bytes of the stack area become
// no-access, so an overflow faults on the first word past the end (exit code 1 through the
// fault handler) instead of running on into whatever lies below.
// Why: on the MPS2 boards the addresses below data RAM are not all unmapped (QEMU has
// read-as-zero/write-ignored device windows there), so without the guard an overflow ran
// ~58 MiB down before it faulted.
#pragma once

#include <cstddef>

namespace hqpctl::firmware {

// Size of the guard region: the MPU minimum, and what stack_usage.h leaves out.
inline constexpr std::size_t kStackGuardBytes = 32;

// Enables the MPU with one no-access region on [__stack_bottom, __stack_bottom + 32) and the
// default memory map for everything else (PRIVDEFENA). HardFault runs with the MPU off
// (HFNMIENA = 0), so the fault handler can always report. Returns false (and does nothing)
// if the core has no MPU.
bool enable_stack_guard();

}  // namespace hqpctl::firmware
