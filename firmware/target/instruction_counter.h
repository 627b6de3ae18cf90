// Counts executed instructions on the emulated target with SysTick.
//
// Why SysTick: DWT CYCCNT reads 0 under QEMU (not modelled). With `-icount shift=0` QEMU
// advances its virtual clock by exactly 1 ns per executed instruction, and SysTick on the
// MPS2 boards runs from the 25 MHz system clock, so one SysTick tick is 40 ns = 40
// instructions, deterministically (same count on every run and machine). Without -icount
// the count follows host wall-clock time instead and means nothing; ctest always passes
// -icount shift=0 to images that report counts.
//
// Resolution: 40 instructions. Range: 64-bit (SysTick wraps every 2^24 ticks; the SysTick
// interrupt counts the wraps). On real hardware the same code counts core clock cycles / 1
// (set kInstructionsPerTick to 1 there, or use DWT CYCCNT).
#pragma once

#include <cstdint>

namespace hqpctl::firmware {

class InstructionCounter {
 public:
  static constexpr std::uint32_t kInstructionsPerTick = 40;  // 1 ns/insn at 25 MHz

  // Starts SysTick (processor clock, reload 2^24 - 1, wrap interrupt on) unless it runs.
  // The reset sequence calls it, so images just call now().
  static void start();
  // Restarts from 0 with a given reload value (1..2^24-1): tests use a short period to
  // exercise the wrap handling without running 671 million instructions.
  static void restart(std::uint32_t reload);
  // Instructions since start(), in steps of kInstructionsPerTick.
  static std::uint64_t now();
  // Cost of a now() - now() pair with nothing in between, in instructions: subtract it from
  // short measurements.
  static std::uint64_t overhead();
};

}  // namespace hqpctl::firmware
