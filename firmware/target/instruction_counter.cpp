#include "firmware/target/instruction_counter.h"

#include "firmware/target/vectors.h"

namespace hqpctl::firmware {
namespace {

// SysTick registers (Armv7-M ARM, B3.3).
volatile std::uint32_t& syst_csr() { return *reinterpret_cast<volatile std::uint32_t*>(0xE000E010u); }
volatile std::uint32_t& syst_rvr() { return *reinterpret_cast<volatile std::uint32_t*>(0xE000E014u); }
volatile std::uint32_t& syst_cvr() { return *reinterpret_cast<volatile std::uint32_t*>(0xE000E018u); }

constexpr std::uint32_t kCsrEnable = 1u << 0;
constexpr std::uint32_t kCsrTickInt = 1u << 1;
constexpr std::uint32_t kCsrProcessorClock = 1u << 2;
constexpr std::uint32_t kReload = 0x00FFFFFFu;  // 24-bit counter: full range

volatile std::uint32_t g_wraps = 0;
std::uint32_t g_reload = kReload;

}  // namespace

void InstructionCounter::start() {
  if ((syst_csr() & kCsrEnable) != 0u) return;
  restart(kReload);
}

void InstructionCounter::restart(std::uint32_t reload) {
  syst_csr() = 0u;
  reload &= kReload;
  if (reload == 0u) reload = 1u;
  g_reload = reload;
  syst_rvr() = reload;
  syst_cvr() = 0u;  // any write clears the counter and COUNTFLAG
  g_wraps = 0u;
  syst_csr() = kCsrEnable | kCsrTickInt | kCsrProcessorClock;
}

std::uint64_t InstructionCounter::now() {
  // Read wraps, counter, wraps again: if a wrap interrupt came in between, read again.
  std::uint32_t wraps = 0;
  std::uint32_t value = 0;
  do {
    wraps = g_wraps;
    value = syst_cvr();
  } while (wraps != g_wraps);
  // The counter runs RVR, RVR-1, ..., 1, 0, RVR, ...; the wrap interrupt comes on the step
  // to 0 (as does COUNTFLAG). So 0 is the first tick of the new period and RVR the second:
  // elapsed ticks in the period are 0 for 0 and RVR + 1 - value otherwise. (Using
  // RVR - value instead runs backwards by a whole period while the counter reads 0: QEMU
  // shows this right after enabling, which counts as a wrap.)
  const std::uint64_t period = static_cast<std::uint64_t>(g_reload) + 1u;
  const std::uint64_t in_period = value == 0u ? 0u : period - value;
  const std::uint64_t ticks = static_cast<std::uint64_t>(wraps) * period + in_period;
  return ticks * kInstructionsPerTick;
}

std::uint64_t InstructionCounter::overhead() {
  const std::uint64_t a = now();
  const std::uint64_t b = now();
  return b - a;
}

}  // namespace hqpctl::firmware

// The vector table points SysTick here (startup.cpp).
extern "C" void SysTick_Handler() { hqpctl::firmware::g_wraps = hqpctl::firmware::g_wraps + 1u; }
