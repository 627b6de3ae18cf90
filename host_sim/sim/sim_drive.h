#pragma once
// One simulated MIT-mode drive as the plant sees it: takes the frames addressed to its motor
// id, answers each with a reply (position, velocity, torque as the real firmware does, in the
// protocol's quantization), and applies the drive-side law
//   tau = kp (q_des - q) + kd (qd_des - qd) + tau_ff,   saturated to the drive's torque range,
// at the physics rate (the real drive runs it at its own 10-40 kHz; the plant's 1 kHz step is
// the finest time it can see). Out of motor mode it applies no torque.
#include <cstdint>

#include "hal/can/can_frame.h"
#include "hal/joint/joint_types.h"
#include "hal/mit/mit_limits.h"

namespace hqpctl::sim {

class SimDrive {
 public:
  SimDrive(std::uint8_t motor_id, std::uint32_t reply_can_id, const hal::MitLimits& limits);

  // True when the frame is addressed to this drive (consumed). Then *reply holds the answer,
  // built from the sensed position and velocity (noise included) and the last applied torque.
  bool on_frame(const hal::CanFrame& frame, double q_sensed, double qd_sensed, hal::CanFrame* reply);

  // Torque the motor applies at the true joint state (0 out of motor mode).
  double torque(double q, double qd);

  bool enabled() const { return enabled_; }
  const hal::JointCommand& setpoint() const { return setpoint_; }
  std::uint32_t commands() const { return commands_; }
  std::uint32_t rejected() const { return rejected_; }

 private:
  std::uint8_t motor_id_;
  std::uint32_t reply_can_id_;
  hal::MitLimits limits_;
  hal::JointCommand setpoint_{};
  bool enabled_ = false;
  double last_tau_ = 0.0;
  std::uint32_t commands_ = 0;
  std::uint32_t rejected_ = 0;
};

}  // namespace hqpctl::sim
