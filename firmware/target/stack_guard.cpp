#include "firmware/target/stack_guard.h"

#include <cstdint>

extern "C" {
extern std::uint32_t __stack_bottom;
}

namespace hqpctl::firmware {
namespace {

volatile std::uint32_t& reg(std::uint32_t address) { return *reinterpret_cast<volatile std::uint32_t*>(address); }

// PMSAv7 MPU registers (Armv7-M ARM, B3.5).
constexpr std::uint32_t kMpuType = 0xE000ED90u;
constexpr std::uint32_t kMpuCtrl = 0xE000ED94u;
constexpr std::uint32_t kMpuRnr = 0xE000ED98u;
constexpr std::uint32_t kMpuRbar = 0xE000ED9Cu;
constexpr std::uint32_t kMpuRasr = 0xE000EDA0u;

constexpr std::uint32_t kCtrlEnable = 1u << 0;
constexpr std::uint32_t kCtrlPrivDefEna = 1u << 2;
constexpr std::uint32_t kRasrEnable = 1u << 0;
constexpr std::uint32_t kRasrSize32 = 4u << 1;  // 2^(SIZE+1) bytes: 32, the minimum
static_assert(kStackGuardBytes == 32, "guard size is the SIZE field above");
constexpr std::uint32_t kRasrNoAccess = 0u << 24;
constexpr std::uint32_t kRasrExecuteNever = 1u << 28;

}  // namespace

bool enable_stack_guard() {
  const std::uint32_t regions = (reg(kMpuType) >> 8) & 0xFFu;
  if (regions == 0u) return false;
  const auto base = static_cast<std::uint32_t>(reinterpret_cast<std::uintptr_t>(&__stack_bottom));
  reg(kMpuCtrl) = 0u;
  reg(kMpuRnr) = 0u;
  reg(kMpuRbar) = base & ~31u;  // the link script aligns the stack; 32-byte region alignment
  reg(kMpuRasr) = kRasrExecuteNever | kRasrNoAccess | kRasrSize32 | kRasrEnable;
  reg(kMpuCtrl) = kCtrlEnable | kCtrlPrivDefEna;
  __asm__ volatile("dsb\n isb" ::: "memory");
  return true;
}

}  // namespace hqpctl::firmware
