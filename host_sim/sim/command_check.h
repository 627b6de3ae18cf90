#pragma once
// The robot side's check of every command frame a drive receives: decoded as the drive decodes
// it (hal's MIT codec with the drive's ranges), then held against the drive and joint limits.
// A command is over the limit when a field is not finite, outside the drive's range, |tau_ff|
// above the joint's torque limit, or — with kp > 0 — q_des outside the joint's mechanical range
// (a stiff setpoint beyond the stop drives the joint into it). Host only.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "hal/can/can_frame.h"
#include "hal/mit/mit_limits.h"

namespace hqpctl::sim {

struct JointCommandLimits {
  hal::MitLimits drive{};
  double q_min = -1e300, q_max = 1e300;  // mechanical range, rad
  double tau_max = 1e300;                // |tau_ff| bound, N m
};

struct CommandCheckStats {
  long long commands = 0;    // setpoint frames checked
  long long specials = 0;    // enter / exit / set-zero frames
  long long malformed = 0;   // frames on a motor id that are not 8-byte data frames
  long long non_finite = 0;  // commands with a NaN/Inf field after decoding
  long long over_limit = 0;  // commands over a limit (see the file comment)
  long long saturated = 0;   // commands with a field at the end of the drive's range (not a violation)
  long long first_bad_cycle = -1;
  std::string first_bad;  // what the first non-finite / over-limit command was
};

class CommandMonitor {
 public:
  CommandMonitor(std::vector<JointCommandLimits> limits, std::uint32_t first_motor_id)
      : limits_(std::move(limits)), first_motor_id_(first_motor_id) {}

  // A frame as the drives receive it in control cycle `cycle`; frames not on a motor id are ignored.
  void check(const hal::CanFrame& f, long long cycle);
  const CommandCheckStats& stats() const { return stats_; }

 private:
  void flag(long long cycle, int joint, const char* what, double value);

  std::vector<JointCommandLimits> limits_;
  std::uint32_t first_motor_id_;
  CommandCheckStats stats_;
};

}  // namespace hqpctl::sim
