#include "hal/can/loopback_bus.h"

namespace hqpctl::hal {

LoopbackPort::LoopbackPort(LoopbackHub& hub, CanFrame* storage, std::size_t capacity)
    : slots_(storage), capacity_(capacity) {
  if (hub.attach(this)) hub_ = &hub;  // hub full: the node stays detached (attached() false)
}

LoopbackPort::~LoopbackPort() {
  if (hub_ != nullptr) hub_->detach(this);
}

BusState LoopbackPort::state() const { return hub_ != nullptr ? hub_->state() : BusState::kLinkDown; }

TxStatus LoopbackPort::send(const CanFrame& frame) {
  if (!is_valid_for_send(frame)) {
    ++counters_.tx_errors;
    return TxStatus::kInvalidFrame;
  }
  const BusState s = state();
  if (s == BusState::kLinkDown) {
    ++counters_.tx_errors;
    return TxStatus::kLinkDown;
  }
  if (s == BusState::kBusOff) {
    ++counters_.tx_errors;
    return TxStatus::kBusOff;
  }
  if (hub_->tx_full()) {
    ++counters_.tx_full;
    return TxStatus::kTxFull;
  }
  ++counters_.tx_frames;
  hub_->broadcast(this, frame);
  return TxStatus::kOk;
}

RxStatus LoopbackPort::receive(CanFrame& out, std::uint32_t /*timeout_us: see header*/) {
  if (state() == BusState::kLinkDown) return RxStatus::kLinkDown;
  if (count_ == 0) {
    ++timeouts_;
    return RxStatus::kTimeout;
  }
  out = slots_[head_];
  head_ = (head_ + 1) % capacity_;
  --count_;
  ++counters_.rx_frames;
  return RxStatus::kOk;
}

void LoopbackPort::hub_deliver(const CanFrame& frame, std::int64_t now_ns) {
  if (!filters_accept(filters_, frame)) {
    ++counters_.rx_filtered;
    return;
  }
  if (count_ == capacity_) {
    ++counters_.rx_overflow;
    return;
  }
  CanFrame& slot = slots_[(head_ + count_) % capacity_];
  slot = frame;
  slot.timestamp_ns = now_ns;
  ++count_;
}

bool LoopbackHub::attach(LoopbackPort* p) {
  if (count_ == kMaxPorts) return false;
  ports_[count_++] = p;
  return true;
}

void LoopbackHub::detach(LoopbackPort* p) {
  for (std::size_t i = 0; i < count_; ++i) {
    if (ports_[i] == p) {
      for (std::size_t j = i + 1; j < count_; ++j) ports_[j - 1] = ports_[j];
      --count_;
      ports_[count_] = nullptr;
      return;
    }
  }
}

void LoopbackHub::broadcast(const LoopbackPort* from, const CanFrame& frame) {
  for (std::size_t i = 0; i < count_; ++i) {
    if (ports_[i] != from) ports_[i]->hub_deliver(frame, now_ns_);
  }
}

void LoopbackHub::set_state(BusState s) {
  if (s == state_) return;
  const bool was_faulted = !can_transmit(state_);
  if (s == BusState::kBusOff) ++bus_off_events_;
  if (s == BusState::kLinkDown) ++link_down_events_;
  if (was_faulted && can_transmit(s)) ++recoveries_;
  for (std::size_t i = 0; i < count_; ++i) ports_[i]->hub_note_transition(state_, s);
  state_ = s;
}

void LoopbackPort::hub_note_transition(BusState from, BusState to) {
  if (to == BusState::kBusOff) ++counters_.bus_off_events;
  if (to == BusState::kLinkDown) ++counters_.link_down_events;
  if (!can_transmit(from) && can_transmit(to)) ++counters_.link_recoveries;
}

}  // namespace hqpctl::hal
