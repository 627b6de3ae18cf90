// Vector table and reset sequence for the MPS2 boards (and any Armv7-M part with the same
// link script layout). Order of the reset sequence, and why:
//  1. enable the FPU (CPACR CP10/CP11 full access): with -mfloat-abi=hard the compiler may
//     use FP registers anywhere, even in memcpy/memset, and an FP instruction with the FPU
//     off is a UsageFault (NOCP). Done in assembly before any compiled code runs.
//  2. paint the stack with a pattern, so stack_high_water() can report the deepest use.
//  3. copy .data from its load address (no-op when it is loaded in place) and zero .bss.
//  4. MPU guard at the bottom of the stack (stack_guard.h).
//  5. start the SysTick instruction counter, run static constructors (__libc_init_array),
//     then main and exit(main's result). exit runs atexit handlers and ends in our _exit
//     (below), a semihosting SYS_EXIT_EXTENDED: main's result becomes QEMU's exit status.
// Not called, on purpose: newlib/rdimon's initialise_monitor_handles. It initialises newlib
// stdio (__sinit), which takes its FILE table from the heap (_malloc_r; the heap trap caught
// it). The images write through semihosting directly (console.h) and need no stdio.
#include <cstdint>

#include "firmware/target/instruction_counter.h"
#include "firmware/target/semihosting.h"
#include "firmware/target/stack_guard.h"
#include "firmware/target/stack_usage.h"
#include "firmware/target/vectors.h"

extern "C" {
// Linker script symbols (mps2.ld).
extern std::uint32_t __stack_top;
extern std::uint32_t __stack_bottom;
extern std::uint32_t __data_start__;
extern std::uint32_t __data_end__;
extern std::uint32_t __data_load__;
extern std::uint32_t __bss_start__;
extern std::uint32_t __bss_end__;
// newlib.
void __libc_init_array();
// With -nostartfiles there are no crti/crtn: __libc_init_array calls _init, exit calls _fini.
void _init();
void _fini();
}

namespace {

using Handler = void (*)();

// Armv7-M vector table: initial stack pointer, then 15 system exceptions, then external
// interrupts (the MPS2 FPGA images have 32+; all but the weak handlers above go to
// Fault_Handler).
struct VectorTable {
  const void* initial_stack_pointer;
  Handler system[15];
  Handler external[48];
};

constexpr Handler F = &Fault_Handler;

}  // namespace

// Handlers an image may define (firmware/control_task does); by default they are faults like
// every other unexpected exception: weak, tail-branching to Fault_Handler, which reads the
// exception number and the stacked frame itself. Numbers: the MPS2 AN385/AN386/AN500 map.
#define HQPCTL_WEAK_FAULT(name) \
  extern "C" __attribute__((weak, naked)) void name() { __asm__ volatile("b Fault_Handler"); }
HQPCTL_WEAK_FAULT(PendSV_Handler)
HQPCTL_WEAK_FAULT(UART0RX_IRQHandler)  // IRQ 0
HQPCTL_WEAK_FAULT(UART0TX_IRQHandler)  // IRQ 1
HQPCTL_WEAK_FAULT(TIMER0_IRQHandler)   // IRQ 8
HQPCTL_WEAK_FAULT(TIMER1_IRQHandler)   // IRQ 9
#undef HQPCTL_WEAK_FAULT

extern "C" __attribute__((section(".vectors"), used)) const VectorTable hqpctl_vector_table = {
    &__stack_top,
    {
        &Reset_Handler,                      // 1 Reset
        F,                                   // 2 NMI
        F,                                   // 3 HardFault
        F,                                   // 4 MemManage
        F,                                   // 5 BusFault
        F,                                   // 6 UsageFault
        nullptr, nullptr, nullptr, nullptr,  // 7-10 reserved
        F,                                   // 11 SVCall
        F,                                   // 12 DebugMonitor
        nullptr,                             // 13 reserved
        &PendSV_Handler,                     // 14 PendSV
        &SysTick_Handler,                    // 15 SysTick
    },
    {&UART0RX_IRQHandler,
     &UART0TX_IRQHandler,
     F,
     F,
     F,
     F,
     F,
     F,
     &TIMER0_IRQHandler,
     &TIMER1_IRQHandler,
     F,
     F,
     F,
     F,
     F,
     F,
     F,
     F,
     F,
     F,
     F,
     F,
     F,
     F,
     F,
     F,
     F,
     F,
     F,
     F,
     F,
     F,
     F,
     F,
     F,
     F,
     F,
     F,
     F,
     F,
     F,
     F,
     F,
     F,
     F,
     F,
     F,
     F},
};

// Steps 1 and 2 in assembly: no compiled code may run before the FPU is enabled.
extern "C" __attribute__((naked, noreturn)) void Reset_Handler() {
  __asm__ volatile(
      "ldr r0, =0xE000ED88\n"  // CPACR
      "ldr r1, [r0]\n"
      "orr r1, r1, #(0xF << 20)\n"  // CP10, CP11: full access
      "str r1, [r0]\n"
      "dsb\n"
      "isb\n"
      "ldr r0, =__stack_top\n"  // also on a debugger-started core: SP from the table
      "mov sp, r0\n"
      "ldr r0, =__stack_bottom\n"  // paint [__stack_bottom, sp) with the pattern
      "mov r1, sp\n"
      "ldr r2, =0x5AFE57AC\n"  // kStackPaint (stack_usage.h)
      "1:\n"
      "cmp r0, r1\n"
      "bhs 2f\n"
      "str r2, [r0], #4\n"
      "b 1b\n"
      "2:\n"
      "bl hqpctl_start\n"  // steps 3-5 up to the constructors
      "bl main\n"          // from assembly: C++ forbids calling main from C++ code
      "bl exit\n"          // r0 = main's result
      "b .\n"
      ".ltorg\n");
}

static_assert(hqpctl::firmware::kStackPaint == 0x5AFE57ACu, "keep Reset_Handler's pattern in sync");

extern "C" void _init() {}
extern "C" void _fini() {}

// Replaces librdimon's _exit (its own archive member, so ours wins without a clash): that
// one probes the semihosting features through the monitor handles we do not initialise.
extern "C" void _exit(int code) { hqpctl::firmware::semihost_exit(code); }

extern "C" void hqpctl_start() {
  // Vector table base (a no-op on QEMU where it is already 0; on a part that boots from a
  // different alias it makes the table above the one in use).
  *reinterpret_cast<volatile std::uint32_t*>(0xE000ED08u) =
      static_cast<std::uint32_t>(reinterpret_cast<std::uintptr_t>(&hqpctl_vector_table));

  // Plain volatile loops, not memcpy/memset: the C library is not initialised yet.
  const volatile std::uint32_t* src = &__data_load__;
  volatile std::uint32_t* dst = &__data_start__;
  if (src != dst) {
    while (dst < &__data_end__) *dst++ = *src++;
  }
  for (volatile std::uint32_t* p = &__bss_start__; p < &__bss_end__;) *p++ = 0u;

  hqpctl::firmware::enable_stack_guard();
  hqpctl::firmware::InstructionCounter::start();
  __libc_init_array();
}
