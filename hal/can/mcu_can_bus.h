#pragma once
// McuCanBus: the shape a microcontroller CAN peripheral driver implements (no OS, no heap).
// The bus is two SPSC rings between interrupt context and the control loop:
//
//   control loop (thread)            |  peripheral driver (ISRs, provided by firmware/)
//   send(f) -> TX ring -> kick_tx()  |  isr_next_tx(f): TX mailbox free, fetch next frame
//   receive(f) <- RX ring            |  isr_on_receive(f): frame arrived (FIFO interrupt)
//   state()                          |  isr_set_state(s): error/status interrupt (ESR, PSR...)
//
// kick_tx (a hook, may be null) is called by send() after queueing: the driver writes the frame
// into an idle mailbox or pends its TX interrupt. receive(f, timeout_us) busy-polls for at most
// timeout_us when a clock hook is given, else it only polls once (the 1 kHz loop never waits).
// Timestamps come from the clock hook at ISR time (0 without one).
// Worst cases: send() O(1), never waits (full ring = kTxFull at once: retrying inside a 1 kHz
// control step would only steal time from it); receive() <= timeout_us.
#include <atomic>
#include <cstdint>

#include "hal/can/can_bus.h"
#include "hal/can/spsc_ring.h"

namespace hqpctl::hal {

struct McuCanHooks {
  void (*kick_tx)(void* ctx) = nullptr;         // start transmission if the peripheral is idle
  std::int64_t (*now_ns)(void* ctx) = nullptr;  // monotonic clock, for timeouts and timestamps
  void* ctx = nullptr;
};

class McuCanBusBase : public CanBus {
 public:
  McuCanBusBase(const McuCanBusBase&) = delete;
  McuCanBusBase& operator=(const McuCanBusBase&) = delete;

  // Control-loop side (CanBus).
  TxStatus send(const CanFrame& frame) override;
  RxStatus receive(CanFrame& out, std::uint32_t timeout_us) override;
  BusState state() const override { return static_cast<BusState>(state_.load(std::memory_order_acquire)); }
  BusCounters counters() const override;
  void set_hooks(const McuCanHooks& hooks) { hooks_ = hooks; }

  // Interrupt side.
  /// RX interrupt: queue a received frame. False when the ring is full (frame dropped, counted).
  bool isr_on_receive(const CanFrame& frame);
  /// TX interrupt: the next frame to put into a mailbox. False when nothing is queued.
  bool isr_next_tx(CanFrame& out) { return tx_->pop(out); }
  /// Status interrupt: new error state (bus-off, passive, ...). Counts transitions.
  void isr_set_state(BusState s);
  /// Error interrupt: count one error frame / protocol error.
  void isr_count_error_frame() { error_frames_.fetch_add(1, std::memory_order_relaxed); }

 protected:
  McuCanBusBase(SpscRingBase<CanFrame>& rx, SpscRingBase<CanFrame>& tx) : rx_(&rx), tx_(&tx) {}
  ~McuCanBusBase() = default;

 private:
  SpscRingBase<CanFrame>* rx_;
  SpscRingBase<CanFrame>* tx_;
  McuCanHooks hooks_{};
  std::atomic<std::uint8_t> state_{static_cast<std::uint8_t>(BusState::kErrorActive)};
  // Thread-written counters.
  BusCounters thread_counters_{};
  // ISR-written counters (atomic: read by the thread).
  std::atomic<std::uint32_t> rx_overflow_{0};
  std::atomic<std::uint32_t> error_frames_{0};
  std::atomic<std::uint32_t> bus_off_events_{0};
  std::atomic<std::uint32_t> link_down_events_{0};
  std::atomic<std::uint32_t> recoveries_{0};
};

template <std::uint32_t RxCapacity, std::uint32_t TxCapacity>
class McuCanBus final : public McuCanBusBase {
 public:
  McuCanBus() : McuCanBusBase(rx_ring_, tx_ring_) {}

 private:
  SpscRing<CanFrame, RxCapacity> rx_ring_;
  SpscRing<CanFrame, TxCapacity> tx_ring_;
};

}  // namespace hqpctl::hal
