// Fault handling: any fault (and any exception nobody expects) ends the program with exit
// code 1 and a one-line report, never a hang. Runs on its own small stack (mps2.ld), so a
// stack overflow can still be reported.
#include <cstdint>

#include "firmware/target/console.h"
#include "firmware/target/semihosting.h"
#include "firmware/target/vectors.h"

extern "C" {
extern std::uint32_t __fault_stack_top;
}

extern "C" __attribute__((naked, noreturn)) void Fault_Handler() {
  __asm__ volatile(
      "mov r1, lr\n"  // EXC_RETURN: bit 2 says which stack holds the frame
      "tst lr, #4\n"
      "ite eq\n"
      "mrseq r0, msp\n"
      "mrsne r0, psp\n"
      "ldr r2, =__fault_stack_top\n"
      "mov sp, r2\n"
      "b hqpctl_fault_report\n"
      ".ltorg\n");
}

namespace {

std::uint32_t read_register(std::uint32_t address) { return *reinterpret_cast<volatile std::uint32_t*>(address); }

const char* exception_name(std::uint32_t number) {
  switch (number) {
    case 2:
      return "NMI";
    case 3:
      return "HardFault";
    case 4:
      return "MemManage";
    case 5:
      return "BusFault";
    case 6:
      return "UsageFault";
    case 11:
      return "SVCall";
    case 12:
      return "DebugMonitor";
    case 14:
      return "PendSV";
    default:
      return number >= 16 ? "IRQ" : "exception";
  }
}

// The frame is only read if it lies in data RAM: after a stack overflow the stacked
// pointer points below RAM and reading it would fault again.
bool frame_readable(const std::uint32_t* frame) {
  const auto a = reinterpret_cast<std::uintptr_t>(frame);
  return a >= 0x20000000u && a + 8u * sizeof(std::uint32_t) <= 0x20400000u && (a & 3u) == 0u;
}

}  // namespace

extern "C" void hqpctl_fault_report(const std::uint32_t* frame, std::uint32_t exc_return) {
  std::uint32_t ipsr = 0;
  __asm__ volatile("mrs %0, ipsr" : "=r"(ipsr));
  const std::uint32_t number = ipsr & 0x1FFu;
  {
    hqpctl::firmware::Console out;
    out.text("FAULT: ").text(exception_name(number)).text(" (exception ").unsigned_integer(number).text(")");
    if (frame_readable(frame)) {
      out.text(" pc=").hex(frame[6]).text(" lr=").hex(frame[5]);
    } else {
      out.text(" sp=")
          .hex(static_cast<std::uint32_t>(reinterpret_cast<std::uintptr_t>(frame)))
          .text(" (not in RAM: stack overflow?)");
    }
    // CFSR, HFSR, MMFAR, BFAR: System Control Block fault status (Armv7-M ARM, B3.2).
    out.text(" cfsr=")
        .hex(read_register(0xE000ED28u))
        .text(" hfsr=")
        .hex(read_register(0xE000ED2Cu))
        .text(" mmfar=")
        .hex(read_register(0xE000ED34u))
        .text(" bfar=")
        .hex(read_register(0xE000ED38u))
        .text(" exc_return=")
        .hex(exc_return)
        .newline();
  }
  hqpctl::firmware::semihost_abort();
}
