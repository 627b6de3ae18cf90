#pragma once
// Lockstep on simulated time across a CAN bus: the controller and the simulated robot (drives,
// IMU stand-in, physics) take turns, so the result does not depend on how fast either side or
// the bus is, and the same seed gives the same log on the loopback bus, on vcan0 in one
// process, and on vcan0 with the drives in another process (sim_drives).
//
// One control cycle k:
//   controller: reads replies + IMU frames until STEP_DONE(k-1) → control step → sends one
//               command per drive → SYNC(k)
//   robot side: reads commands until SYNC(k); every drive answers its command with a reply
//               (the drive's state before the step); IMU frames; one physics period; STEP_DONE(k)
// The two frames are firmware/control_task/lockstep_frames.h (the fw_control image uses them too).
#include <cstdint>
#include <cstring>

#include "firmware/control_task/lockstep_frames.h"
#include "hal/can/can_bus.h"

namespace hqpctl::sim {

using firmware::is_lockstep_frame;
using firmware::kStepDoneId;
using firmware::kSyncId;
using firmware::make_lockstep_frame;

enum class LockstepStatus : int { ok = 0, timeout = 1, out_of_step = 2, bus_error = 3, plant_failed = 4 };

inline const char* to_string(LockstepStatus s) {
  switch (s) {
    case LockstepStatus::ok:
      return "ok";
    case LockstepStatus::timeout:
      return "timeout (the other side is silent)";
    case LockstepStatus::out_of_step:
      return "out of step (wrong cycle number)";
    case LockstepStatus::bus_error:
      return "bus error";
    case LockstepStatus::plant_failed:
      return "plant failed (simulation unstable)";
  }
  return "unknown";
}

// The controller's view of the bus: a CanBus that, within a cycle, hands out the robot side's
// frames until STEP_DONE and then reports "empty" (kTimeout), however long that took in wall
// time; so the control step's ordinary "drain the receive queue" reads exactly one cycle's
// frames. end_cycle() sends SYNC. `wall_timeout_us` bounds each wait: a silent robot side
// (crashed sim_drives, no vcan0) ends the run with a status instead of hanging.
class LockstepControllerBus final : public hal::CanBus {
 public:
  LockstepControllerBus(hal::CanBus& inner, std::uint32_t wall_timeout_us)
      : inner_(inner), wall_timeout_us_(wall_timeout_us) {}

  hal::TxStatus send(const hal::CanFrame& frame) override { return inner_.send(frame); }

  hal::RxStatus receive(hal::CanFrame& out, std::uint32_t /*timeout_us*/) override {
    if (cycle_done_) return hal::RxStatus::kTimeout;
    for (;;) {
      hal::CanFrame f;
      const hal::RxStatus s = inner_.receive(f, wall_timeout_us_);
      if (s != hal::RxStatus::kOk) {
        status_ = s == hal::RxStatus::kTimeout ? LockstepStatus::timeout : LockstepStatus::bus_error;
        cycle_done_ = true;
        return s;
      }
      std::uint32_t k = 0;
      if (is_lockstep_frame(f, kStepDoneId, &k)) {
        if (k != expected_done_) status_ = LockstepStatus::out_of_step;
        cycle_done_ = true;
        return hal::RxStatus::kTimeout;
      }
      // Replies are stamped with the cycle's simulated time, not the bus's wall clock: reply
      // deadlines (supervision) then mean the same on every bus, however slow it is.
      f.timestamp_ns = now_ns_;
      out = f;
      return hal::RxStatus::kOk;
    }
  }

  hal::BusState state() const override { return inner_.state(); }
  hal::BusCounters counters() const override { return inner_.counters(); }

  // Sends SYNC(cycle) after the cycle's commands; the next receive()s wait for STEP_DONE(cycle).
  // Frames of this cycle the control step did not read (its read loop is bounded: a flood can
  // exceed it) are discarded first and counted, as an overrun receive FIFO loses them: each
  // cycle starts with the robot side's frames of the cycle before, never older ones.
  hal::TxStatus end_cycle() {
    hal::CanFrame f;
    while (!cycle_done_ && receive(f, 0) == hal::RxStatus::kOk) ++unread_;
    const hal::TxStatus s = inner_.send(make_lockstep_frame(kSyncId, cycle_));
    expected_done_ = cycle_;
    ++cycle_;
    cycle_done_ = false;
    return s;
  }
  // Simulated time of the cycle about to be read (stamps the frames it hands out).
  void set_time_ns(std::int64_t t) { now_ns_ = t; }
  // Before the first end_cycle() there is nothing to wait for.
  void start() { cycle_done_ = true; }

  LockstepStatus status() const { return status_; }
  std::uint32_t cycle() const { return cycle_; }
  // Frames discarded unread at the end of their cycle (see end_cycle), in all.
  std::uint64_t unread() const { return unread_; }

 private:
  hal::CanBus& inner_;
  std::uint32_t wall_timeout_us_;
  std::uint32_t cycle_ = 0;
  std::uint32_t expected_done_ = 0;
  bool cycle_done_ = true;
  std::int64_t now_ns_ = 0;
  std::uint64_t unread_ = 0;
  LockstepStatus status_ = LockstepStatus::ok;
};

}  // namespace hqpctl::sim
