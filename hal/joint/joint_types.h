#pragma once
// What the controller sends to and reads from one joint drive, independent of the protocol.
// Joint-side SI units: rad, rad/s, N*m, N*m/rad, N*m*s/rad, degrees Celsius. float: drive
// protocols carry 12-16 bits, float's 24 are plenty.
#include <cstdint>

#include "core/common/joint_setpoint.h"

namespace hqpctl::hal {

/// Impedance setpoint: the drive applies tau = kp (q_des - q) + kd (qd_des - qd) + tau_ff.
/// The project's one setpoint type (core/common/joint_setpoint.h) in the drives' float.
using JointCommand = ::hqpctl::JointSetpoint<float>;

/// Drive-reported fault, protocol independent. Values 0..6 equal the MIT-mode error byte.
enum class DriveFault : std::uint8_t {
  kNone = 0,
  kOverTemperature = 1,
  kOverCurrent = 2,
  kOverVoltage = 3,
  kUnderVoltage = 4,
  kEncoder = 5,
  kPhaseImbalance = 6,
  kOther = 255,  // any other non-zero code (raw value in JointState::raw_error)
};

/// Latest state reported by the drive.
struct JointState {
  float q = 0.0f;
  float qd = 0.0f;
  float tau = 0.0f;
  float temperature_c = 0.0f;
  bool has_temperature = false;  // this drive/firmware reports a temperature
  DriveFault fault = DriveFault::kNone;
  std::uint32_t raw_error = 0;     // protocol's own error word (MIT byte, ODrive axis error)
  bool enabled = false;            // drive reported (or, for MIT, acknowledged) motor mode
  std::uint32_t replies = 0;       // valid replies received so far (wraps)
  std::int64_t last_reply_ns = 0;  // bus timestamp of the last valid reply; 0 = none yet
};

/// Age of the last reply at time now_ns (on the bus's clock); a huge value when none arrived.
constexpr std::int64_t reply_age_ns(const JointState& s, std::int64_t now_ns) {
  return s.replies == 0 ? INT64_MAX : now_ns - s.last_reply_ns;
}

/// Counters of one driver's frame handling: rejected frames are counted, never used.
struct JointDriverCounters {
  std::uint32_t commands_sent = 0;
  std::uint32_t send_failures = 0;       // bus send() returned anything but kOk
  std::uint32_t rejected_nonfinite = 0;  // commands with NaN/Inf: not sent (see driver)
  std::uint32_t clamped_commands = 0;    // commands with a field outside the drive's range
  std::uint32_t replies_ok = 0;
  std::uint32_t rejected_short = 0;      // frame for us, payload too short
  std::uint32_t rejected_long = 0;       // frame for us, payload too long / odd length
  std::uint32_t rejected_wrong_id = 0;   // reply-id frame whose payload names another drive
  std::uint32_t rejected_malformed = 0;  // extended/remote id where a data frame was expected
  std::uint32_t rejected_values = 0;     // well-formed reply whose values, after unit conversion,
                                         // are non-finite or beyond the driver's sanity bounds
  std::uint32_t rejected_config = 0;     // commands refused because the driver's configuration is invalid
};

}  // namespace hqpctl::hal
