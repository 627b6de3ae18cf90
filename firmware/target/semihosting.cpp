#include "firmware/target/semihosting.h"

namespace hqpctl::firmware {
namespace {

// Operation numbers and reason codes from Arm's "Semihosting for AArch32 and AArch64".
constexpr std::uint32_t kSysWrite0 = 0x04;
constexpr std::uint32_t kSysExit = 0x18;
constexpr std::uint32_t kSysExitExtended = 0x20;
constexpr std::uint32_t kAdpStoppedApplicationExit = 0x20026;
constexpr std::uint32_t kAdpStoppedInternalError = 0x20023;

// On M-profile the semihosting trap is BKPT 0xAB; r0 = operation, r1 = argument.
std::uint32_t semihost_call(std::uint32_t operation, const void* argument) {
  register std::uint32_t r0 __asm__("r0") = operation;
  register const void* r1 __asm__("r1") = argument;
  __asm__ volatile("bkpt 0xab" : "+r"(r0) : "r"(r1) : "memory");
  return r0;
}

}  // namespace

void semihost_write(const char* text) { semihost_call(kSysWrite0, text); }

void semihost_exit(int code) {
  // SYS_EXIT_EXTENDED takes a parameter block {reason, subcode}; QEMU returns the subcode
  // as its exit status. The plain A32/T32 SYS_EXIT cannot carry a code (only 0 or 1).
  static std::uint32_t block[2];
  block[0] = kAdpStoppedApplicationExit;
  block[1] = static_cast<std::uint32_t>(code);
  semihost_call(kSysExitExtended, block);
  // Not reached under a semihosting host; on anything else, stop here visibly.
  for (;;) {
    __asm__ volatile("bkpt 0x00");
  }
}

void semihost_abort() {
  // For SYS_EXIT on AArch32 the reason code is passed directly in r1, not through a block.
  semihost_call(kSysExit, reinterpret_cast<const void*>(kAdpStoppedInternalError));
  for (;;) {
    __asm__ volatile("bkpt 0x00");
  }
}

}  // namespace hqpctl::firmware
