// Exception handlers of the target runtime, referenced by the vector table (startup.cpp).
#pragma once

#include <cstdint>

extern "C" {
void Reset_Handler();
void Fault_Handler();    // NMI, HardFault, MemManage, BusFault, UsageFault, unexpected IRQs
void SysTick_Handler();  // instruction_counter.cpp
// Weak, default Fault_Handler (startup.cpp); an image defines the ones it uses.
void PendSV_Handler();
void UART0RX_IRQHandler();
void UART0TX_IRQHandler();
void TIMER0_IRQHandler();
void TIMER1_IRQHandler();
// Called by Fault_Handler on its own stack: frame = exception frame (r0-r3, r12, lr, pc,
// xpsr) or nullptr if the faulting stack pointer was not in RAM; exc_return = lr on entry.
[[noreturn]] void hqpctl_fault_report(const std::uint32_t* frame, std::uint32_t exc_return);
// C++ part of the reset sequence (data, bss, instruction counter, constructors), called by
// Reset_Handler once the FPU is on; Reset_Handler then calls main and exit.
void hqpctl_start();
// newlib's exit ends here.
[[noreturn]] void _exit(int code);
}
