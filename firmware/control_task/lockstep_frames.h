#pragma once
// The two frames of the simulation's lockstep protocol (host_sim/sim/lockstep.h describes the
// protocol): SYNC(k) from the controller after its step k, STEP_DONE(k) from the robot side after
// its physics period k. Here, below host_sim, because both ends use them: the host's controller
// side and the fw_control image in processor-in-the-loop mode (image/serial_link.cpp).
// SYNC is CANopen's SYNC identifier (0x080); STEP_DONE (0x081) is ours. Both carry k as a
// little-endian uint32 so a lost or foreign frame is detected, never silently mis-stepped.
// These two frames exist only in the simulation; on a robot the 1 kHz timer is the clock.
#include <cstdint>
#include <cstring>

#include "hal/can/can_frame.h"

namespace hqpctl::firmware {

inline constexpr std::uint32_t kSyncId = 0x080;
inline constexpr std::uint32_t kStepDoneId = 0x081;

inline hal::CanFrame make_lockstep_frame(std::uint32_t id, std::uint32_t cycle) {
  hal::CanFrame f;
  f.id = id;
  f.len = 4;
  std::memcpy(f.data, &cycle, 4);
  return f;
}

// Only a standard 4-byte data frame: a remote request or an error report on the id carries no
// cycle number.
inline bool is_lockstep_frame(const hal::CanFrame& f, std::uint32_t id, std::uint32_t* cycle) {
  if (f.extended() || f.remote() || f.error() || f.id != id || f.len != 4) return false;
  std::memcpy(cycle, f.data, 4);
  return true;
}

}  // namespace hqpctl::firmware
