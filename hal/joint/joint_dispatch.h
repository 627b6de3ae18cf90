#pragma once
// The read half of a control cycle: drain a bus and hand each frame to the drivers on it.
#include <cstddef>
#include <cstdint>

#include "hal/can/can_bus.h"
#include "hal/joint/joint_driver.h"

namespace hqpctl::hal {

struct DispatchCounters {
  std::uint32_t frames = 0;     // frames read from the bus
  std::uint32_t accepted = 0;   // taken by a driver as a valid reply
  std::uint32_t rejected = 0;   // addressed to a driver but malformed (the driver counts why)
  std::uint32_t unclaimed = 0;  // no driver recognised it (wrong/unknown id)
};

/// Reads at most max_frames frames without waiting (timeout 0) and offers each to the drivers
/// in order until one claims it; a frame no driver claims goes to `other` (a callable
/// `bool(const CanFrame&)`, true = consumed: e.g. an IMU receiver on the same bus) and is
/// unclaimed only if `other` declines it too. Bounded: O(max_frames * n_drivers). Returns the
/// frames read.
template <class Other>
std::size_t dispatch_frames(CanBus& bus, JointDriver* const* drivers, std::size_t n_drivers, std::size_t max_frames,
                            DispatchCounters& counters, Other&& other) {
  std::size_t read = 0;
  CanFrame f;
  while (read < max_frames && bus.receive(f, 0) == RxStatus::kOk) {
    ++read;
    ++counters.frames;
    FrameMatch m = FrameMatch::kNotMine;
    for (std::size_t i = 0; i < n_drivers && m == FrameMatch::kNotMine; ++i) m = drivers[i]->on_frame(f);
    if (m == FrameMatch::kAccepted) ++counters.accepted;
    if (m == FrameMatch::kRejected) ++counters.rejected;
    if (m == FrameMatch::kNotMine && !other(f)) ++counters.unclaimed;
  }
  return read;
}

/// The same without a consumer of foreign frames.
inline std::size_t dispatch_frames(CanBus& bus, JointDriver* const* drivers, std::size_t n_drivers,
                                   std::size_t max_frames, DispatchCounters& counters) {
  return dispatch_frames(bus, drivers, n_drivers, max_frames, counters, [](const CanFrame&) { return false; });
}

}  // namespace hqpctl::hal
