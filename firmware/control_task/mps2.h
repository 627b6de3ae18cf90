#pragma once
// The few devices of the MPS2 boards (QEMU mps2-an500 / mps2-an386: the AN385 peripheral map)
// the fw_control image uses, as register accesses: the NVIC and PendSV, the CMSDK APB timer 0
// (the 1 kHz control tick) and the CMSDK APB UART 0 (the serial link of the processor-in-the-
// loop mode). Register layouts from Arm's CMSDK technical reference (DDI 0479) and the
// Armv7-M architecture reference (B3.4 NVIC, B3.2 SCB). Target only.
#include <cstdint>

namespace hqpctl::firmware::mps2 {

inline volatile std::uint32_t& reg(std::uint32_t address) {
  return *reinterpret_cast<volatile std::uint32_t*>(address);
}

// ---- interrupts ----
enum class Irq : std::uint8_t { kUart0Rx = 0, kUart0Tx = 1, kTimer0 = 8, kTimer1 = 9 };

// Priorities (upper bits count; lower = more urgent). SysTick (the instruction counter's wrap)
// above everything so counts stay exact; the UART's receive above the tick so no byte is lost;
// the step (PendSV) below everything.
inline constexpr std::uint8_t kPrioritySysTick = 0x00;
inline constexpr std::uint8_t kPriorityUart = 0x40;
inline constexpr std::uint8_t kPriorityTimer = 0x80;
inline constexpr std::uint8_t kPriorityStep = 0xE0;

inline void irq_enable(Irq irq) {
  const auto n = static_cast<std::uint32_t>(irq);
  reg(0xE000E100u + 4u * (n / 32u)) = 1u << (n % 32u);  // NVIC_ISER
}
inline void irq_disable(Irq irq) {
  const auto n = static_cast<std::uint32_t>(irq);
  reg(0xE000E180u + 4u * (n / 32u)) = 1u << (n % 32u);  // NVIC_ICER
}
// Sets the interrupt pending by software (NVIC_ISPR): its handler runs as if the device raised it.
inline void irq_pend(Irq irq) {
  const auto n = static_cast<std::uint32_t>(irq);
  reg(0xE000E200u + 4u * (n / 32u)) = 1u << (n % 32u);
}
inline void irq_set_priority(Irq irq, std::uint8_t priority) {
  *reinterpret_cast<volatile std::uint8_t*>(0xE000E400u + static_cast<std::uint32_t>(irq)) = priority;  // NVIC_IPR
}
// System handler priorities: SHPR3 holds PendSV [23:16] and SysTick [31:24].
inline void set_system_priorities(std::uint8_t pendsv, std::uint8_t systick) {
  volatile std::uint32_t& shpr3 = reg(0xE000ED20u);
  shpr3 =
      (shpr3 & 0x0000FFFFu) | (static_cast<std::uint32_t>(pendsv) << 16) | (static_cast<std::uint32_t>(systick) << 24);
}
inline void pend_pendsv() { reg(0xE000ED04u) = 1u << 28; }  // ICSR.PENDSVSET
inline void enable_interrupts() { __asm__ volatile("cpsie i" ::: "memory"); }
inline void disable_interrupts() { __asm__ volatile("cpsid i" ::: "memory"); }
inline void wait_for_interrupt() { __asm__ volatile("dsb\n wfi" ::: "memory"); }

// ---- CMSDK APB timer (0: 0x40000000, IRQ 8), counts down at the 25 MHz peripheral clock ----
class Timer {
 public:
  static constexpr std::uint32_t kBase = 0x40000000u;
  static constexpr std::uint32_t kClockHz = 25000000u;
  // Periodic interrupt every period_ticks clocks of 25 MHz (>= 2), then running.
  static void start(std::uint32_t period_ticks) {
    ctrl() = 0u;
    reload() = period_ticks - 1u;  // the counter runs reload, ..., 0: reload + 1 clocks
    value() = period_ticks - 1u;
    clear();
    ctrl() = kEnable | kIrqEnable;
  }
  // Freezes / continues the count where it is (the processor-in-the-loop clock gate).
  static void pause() { ctrl() = kIrqEnable; }
  static void resume() { ctrl() = kEnable | kIrqEnable; }
  static void stop() { ctrl() = 0u; }
  static void clear() { reg(kBase + 0x0Cu) = 1u; }  // INTCLEAR
  static std::uint32_t current() { return value(); }

 private:
  static constexpr std::uint32_t kEnable = 1u << 0;
  static constexpr std::uint32_t kIrqEnable = 1u << 3;
  static volatile std::uint32_t& ctrl() { return reg(kBase + 0x00u); }
  static volatile std::uint32_t& value() { return reg(kBase + 0x04u); }
  static volatile std::uint32_t& reload() { return reg(kBase + 0x08u); }
};

// ---- CMSDK APB UART 0 (0x40004000; RX IRQ 0, TX IRQ 1) ----
class Uart {
 public:
  static constexpr std::uint32_t kBase = 0x40004000u;
  // TX and RX on, their interrupts on; the fastest divisor QEMU's model accepts (16: the
  // minimum of the CMSDK UART). QEMU does not pace the bytes by the baud rate.
  static void start() {
    reg(kBase + 0x10u) = 16u;   // BAUDDIV
    reg(kBase + 0x0Cu) = 0xFu;  // INTCLEAR: everything
    reg(kBase + 0x08u) = kTxEnable | kRxEnable | kTxIrq | kRxIrq;
  }
  static bool rx_ready() { return (state() & kRxFull) != 0u; }
  static bool tx_full() { return (state() & kTxFull) != 0u; }
  static std::uint8_t read() { return static_cast<std::uint8_t>(reg(kBase + 0x00u)); }
  static void write(std::uint8_t b) { reg(kBase + 0x00u) = b; }
  static void clear_rx_irq() { reg(kBase + 0x0Cu) = kIntRx; }
  static void clear_tx_irq() { reg(kBase + 0x0Cu) = kIntTx; }
  static std::uint32_t state() { return reg(kBase + 0x04u); }

 private:
  static constexpr std::uint32_t kTxFull = 1u << 0;
  static constexpr std::uint32_t kRxFull = 1u << 1;
  static constexpr std::uint32_t kTxEnable = 1u << 0;
  static constexpr std::uint32_t kRxEnable = 1u << 1;
  static constexpr std::uint32_t kTxIrq = 1u << 2;
  static constexpr std::uint32_t kRxIrq = 1u << 3;
  static constexpr std::uint32_t kIntTx = 1u << 0;
  static constexpr std::uint32_t kIntRx = 1u << 1;
};

}  // namespace hqpctl::firmware::mps2
