#pragma once
// The bus interface every CAN backend implements: SocketCanBus (hal/linux, Linux host),
// LoopbackBus (in-process, tests and simulation), McuCanBus (ring buffers an MCU CAN
// peripheral's ISRs fill and drain).
//
// Contract, for every implementation:
// - send() never blocks longer than the backend's documented bound (a full queue is a status,
//   kTxFull, after a bounded retry) and never allocates.
// - receive(frame, timeout_us) waits at most timeout_us (0 = poll). Error frames are consumed
//   internally and mapped to state(); only data/remote frames are returned.
// - state() and counters() are cheap and may be called every control cycle.
// No virtual destructor on purpose: buses are owned by value by whoever creates them (no
// polymorphic delete, which would pull operator delete into heap-free targets); the destructor
// is protected so deleting through CanBus* does not compile.
#include <cstdint>

#include "hal/can/can_frame.h"
#include "hal/can/can_status.h"

namespace hqpctl::hal {

class CanBus {
 public:
  virtual TxStatus send(const CanFrame& frame) = 0;
  virtual RxStatus receive(CanFrame& out, std::uint32_t timeout_us) = 0;
  virtual BusState state() const = 0;
  virtual BusCounters counters() const = 0;

 protected:
  CanBus() = default;
  CanBus(const CanBus&) = default;
  CanBus& operator=(const CanBus&) = default;
  ~CanBus() = default;
};

}  // namespace hqpctl::hal
