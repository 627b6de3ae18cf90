#pragma once
// What the simulated bus would cost on a real one: every frame the controller sends and
// receives, scheduled per cycle on one classic CAN bus (hal/can/can_timing.h: worst-case
// stuffing, arbitration by identifier, each drive's reply queued when its command is through),
// gives the cycle's bus load and the frames that would complete after the period (late).
// A CanBus between the control loop and the lockstep bus (like RecordingBus). It measures; it
// does not delay delivery — the lockstep still hands every frame over within its cycle, so
// a load above 100% here is a configuration that could not run on the real bus. Host only.
#include <cstdint>
#include <vector>

#include "host_sim/sim/tap_bus.h"

namespace hqpctl::sim {

struct BusLoadStats {
  std::int64_t bitrate = 1000000;
  long long cycles = 0;      // cycles measured
  double load_median = 0.0;  // busy time / period
  double load_max = 0.0;
  long long cycles_with_late = 0;  // cycles in which a frame would complete after the period
  long long late_frames = 0;       // such frames, in all
  int frames_per_cycle_max = 0;
};

class BusMeter final : public TapBus {
 public:
  // Drive replies go to `reply_id` with the drive's motor id in data[0] (MIT mode); a command
  // to motor m has id m.
  BusMeter(hal::CanBus& inner, std::int64_t bitrate, double period_s, std::uint32_t reply_id = 0)
      : TapBus(inner),
        bitrate_(bitrate),
        period_ns_(static_cast<std::int64_t>(period_s * 1e9 + 0.5)),
        reply_id_(reply_id) {}

  // Ends a controller cycle. The frames sent in the previous cycle and the ones received in
  // this one (the robot's answers to them, the IMU set) are one bus window: it is scheduled
  // and counted. Returns that window's load (busy / period), or -1 for the first call.
  double end_cycle();
  BusLoadStats stats() const;
  int last_late_frames() const { return last_late_; }

 private:
  std::int64_t bitrate_;
  std::int64_t period_ns_;
  std::uint32_t reply_id_;
  std::vector<hal::CanFrame> sent_prev_;
  bool first_ = true;
  std::vector<double> loads_;
  long long cycles_with_late_ = 0, late_frames_ = 0;
  int frames_max_ = 0, last_late_ = 0;
};

}  // namespace hqpctl::sim
