#pragma once
// A CanBus in front of another that keeps what passed through it in the current cycle: every
// frame sent (accepted by the inner bus) and every frame received. The recorder and the bus
// meter are this plus what they do with a cycle's frames. Host only.
#include <cstdint>
#include <vector>

#include "hal/can/can_bus.h"

namespace hqpctl::sim {

class TapBus : public hal::CanBus {
 public:
  explicit TapBus(hal::CanBus& inner) : inner_(inner) {}
  TapBus(const TapBus&) = delete;
  TapBus& operator=(const TapBus&) = delete;

  hal::TxStatus send(const hal::CanFrame& frame) final {
    const hal::TxStatus s = inner_.send(frame);
    if (s == hal::TxStatus::kOk) sent_.push_back(frame);
    return s;
  }
  hal::RxStatus receive(hal::CanFrame& out, std::uint32_t timeout_us) final {
    const hal::RxStatus s = inner_.receive(out, timeout_us);
    if (s == hal::RxStatus::kOk) received_.push_back(out);
    return s;
  }
  hal::BusState state() const final { return inner_.state(); }
  hal::BusCounters counters() const final { return inner_.counters(); }

 protected:
  ~TapBus() = default;
  hal::CanBus& inner_;
  std::vector<hal::CanFrame> sent_, received_;  // this cycle's; the derived class clears them
};

}  // namespace hqpctl::sim
