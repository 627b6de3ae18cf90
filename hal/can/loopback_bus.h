#pragma once
// LoopbackBus: an in-process CAN "wire" for unit tests and for the simulation where no vcan0
// exists. Deterministic: no threads, no clock of its own, no heap.
//
//   LoopbackHub hub;                 // the wire (one per simulated bus)
//   LoopbackBus<64> controller(hub); // a node with a 64-frame receive queue
//   LoopbackBus<64> drive(hub);
//   controller.send(f);              // delivered at once to every OTHER attached node whose
//                                    // filters accept it (like SocketCAN without RECV_OWN_MSGS)
//   drive.receive(g, 0);             // FIFO order per node
//
// Semantics chosen to mirror a real bus where that matters to callers:
// - Ordering: each node receives frames in the order they were sent on the hub.
// - Overflow: a node whose queue is full drops the NEW frame and counts rx_overflow (like a full
//   hardware FIFO); the sender still gets kOk (CAN senders never learn about receivers).
// - Timeouts: receive() on an empty queue returns kTimeout at once, whatever timeout_us is:
//   nothing else runs while we would wait, so waiting could not change the result. Time is
//   the hub's simulated clock (set_time_ns/advance_ns), used only to timestamp frames.
// - Fault injection: hub.set_state(kBusOff / kLinkDown) makes send() fail with that status on
//   every node (and receive() report kLinkDown when down); hub.set_tx_full(true) makes every
//   send() return kTxFull. This is how supervision tests provoke bus faults.
// Nodes are not copyable or movable (the hub holds their address); destroying a node detaches it.
#include <cstddef>
#include <cstdint>

#include "hal/can/can_bus.h"
#include "hal/can/can_filter.h"

namespace hqpctl::hal {

class LoopbackHub;

/// Size-erased node: the algorithm, compiled once. Use LoopbackBus<N>, which adds the storage.
class LoopbackPort : public CanBus {
 public:
  LoopbackPort(const LoopbackPort&) = delete;
  LoopbackPort& operator=(const LoopbackPort&) = delete;

  TxStatus send(const CanFrame& frame) override;
  RxStatus receive(CanFrame& out, std::uint32_t timeout_us) override;
  BusState state() const override;
  BusCounters counters() const override { return counters_; }

  /// Acceptance filters for this node (the table must outlive the node). Empty: accept all.
  void set_filters(CanFilterList filters) { filters_ = filters; }
  std::size_t pending() const { return count_; }
  std::size_t capacity() const { return capacity_; }
  bool attached() const { return hub_ != nullptr; }
  /// Number of receive() calls that found the queue empty.
  std::uint32_t timeouts() const { return timeouts_; }

  // Called by the hub only (public so the hub needs no friendship, which would make the
  // protected destructor "accessible" to it).
  void hub_deliver(const CanFrame& frame, std::int64_t now_ns);
  void hub_note_transition(BusState from, BusState to);

 protected:
  LoopbackPort(LoopbackHub& hub, CanFrame* storage, std::size_t capacity);
  ~LoopbackPort();

 private:
  LoopbackHub* hub_ = nullptr;
  CanFrame* slots_;
  std::size_t capacity_;
  std::size_t head_ = 0;   // next frame to read
  std::size_t count_ = 0;  // frames queued
  CanFilterList filters_{};
  BusCounters counters_{};
  std::uint32_t timeouts_ = 0;
};

template <std::size_t RxCapacity>
class LoopbackBus final : public LoopbackPort {
  static_assert(RxCapacity > 0, "a node needs room for at least one frame");

 public:
  explicit LoopbackBus(LoopbackHub& hub) : LoopbackPort(hub, storage_, RxCapacity) {}
  ~LoopbackBus() = default;

 private:
  CanFrame storage_[RxCapacity];
};

class LoopbackHub {
 public:
  static constexpr std::size_t kMaxPorts = 32;

  LoopbackHub() = default;
  LoopbackHub(const LoopbackHub&) = delete;
  LoopbackHub& operator=(const LoopbackHub&) = delete;

  std::size_t ports() const { return count_; }
  /// Simulated time used to stamp delivered frames.
  void set_time_ns(std::int64_t t) { now_ns_ = t; }
  void advance_ns(std::int64_t dt) { now_ns_ += dt; }
  std::int64_t now_ns() const { return now_ns_; }

  /// Fault injection (see the file comment). kErrorActive restores normal operation.
  void set_state(BusState s);
  BusState state() const { return state_; }
  void set_tx_full(bool full) { tx_full_ = full; }
  bool tx_full() const { return tx_full_; }

 private:
  friend class LoopbackPort;
  bool attach(LoopbackPort* p);
  void detach(LoopbackPort* p);
  void broadcast(const LoopbackPort* from, const CanFrame& frame);

  LoopbackPort* ports_[kMaxPorts] = {};
  std::size_t count_ = 0;
  std::int64_t now_ns_ = 0;
  BusState state_ = BusState::kErrorActive;
  bool tx_full_ = false;
  // Transitions, so every node can report them in its counters.
  std::uint32_t bus_off_events_ = 0;
  std::uint32_t link_down_events_ = 0;
  std::uint32_t recoveries_ = 0;
};

}  // namespace hqpctl::hal
