#include "hal/can/mcu_can_bus.h"

namespace hqpctl::hal {

TxStatus McuCanBusBase::send(const CanFrame& frame) {
  if (!is_valid_for_send(frame)) {
    ++thread_counters_.tx_errors;
    return TxStatus::kInvalidFrame;
  }
  const BusState s = state();
  if (s == BusState::kBusOff || s == BusState::kLinkDown) {
    ++thread_counters_.tx_errors;
    return s == BusState::kBusOff ? TxStatus::kBusOff : TxStatus::kLinkDown;
  }
  if (!tx_->push(frame)) {
    ++thread_counters_.tx_full;
    return TxStatus::kTxFull;
  }
  ++thread_counters_.tx_frames;
  if (hooks_.kick_tx != nullptr) hooks_.kick_tx(hooks_.ctx);
  return TxStatus::kOk;
}

RxStatus McuCanBusBase::receive(CanFrame& out, std::uint32_t timeout_us) {
  if (rx_->pop(out)) {
    ++thread_counters_.rx_frames;
    return RxStatus::kOk;
  }
  if (timeout_us == 0 || hooks_.now_ns == nullptr) {
    return state() == BusState::kLinkDown ? RxStatus::kLinkDown : RxStatus::kTimeout;
  }
  const std::int64_t deadline = hooks_.now_ns(hooks_.ctx) + static_cast<std::int64_t>(timeout_us) * 1000;
  while (hooks_.now_ns(hooks_.ctx) < deadline) {
    if (rx_->pop(out)) {
      ++thread_counters_.rx_frames;
      return RxStatus::kOk;
    }
  }
  return state() == BusState::kLinkDown ? RxStatus::kLinkDown : RxStatus::kTimeout;
}

bool McuCanBusBase::isr_on_receive(const CanFrame& frame) {
  if (frame.error()) {
    error_frames_.fetch_add(1, std::memory_order_relaxed);
    return true;
  }
  CanFrame stamped = frame;
  if (hooks_.now_ns != nullptr) stamped.timestamp_ns = hooks_.now_ns(hooks_.ctx);
  if (!rx_->push(stamped)) {
    rx_overflow_.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  return true;
}

void McuCanBusBase::isr_set_state(BusState s) {
  const BusState old = state();
  if (old == s) return;
  if (s == BusState::kBusOff) bus_off_events_.fetch_add(1, std::memory_order_relaxed);
  if (s == BusState::kLinkDown) link_down_events_.fetch_add(1, std::memory_order_relaxed);
  if (!can_transmit(old) && can_transmit(s)) recoveries_.fetch_add(1, std::memory_order_relaxed);
  state_.store(static_cast<std::uint8_t>(s), std::memory_order_release);
}

BusCounters McuCanBusBase::counters() const {
  BusCounters c = thread_counters_;
  c.rx_overflow = rx_overflow_.load(std::memory_order_relaxed);
  c.error_frames = error_frames_.load(std::memory_order_relaxed);
  c.bus_off_events = bus_off_events_.load(std::memory_order_relaxed);
  c.link_down_events = link_down_events_.load(std::memory_order_relaxed);
  c.link_recoveries = recoveries_.load(std::memory_order_relaxed);
  return c;
}

}  // namespace hqpctl::hal
