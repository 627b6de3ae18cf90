#pragma once
// A simulated MIT-mode drive on any CanBus (host side): what a Mini Cheetah / CubeMars drive
// does with our frames, so the joint driver, the supervisor and the simulation can be tested
// without hardware.
//
// Protocol behaviour (as the open-source firmware does it):
// - Answers every 8-byte frame on its id (commands and the special frames) with one reply on
//   reply_can_id: 8 bytes (temperature, error code) or 6 (long_reply = false). Frames on its
//   id with another length are counted as malformed and not answered.
// - FF..FC enters motor mode, FF..FD leaves it, FF..FE sets the current position as zero. The
//   setpoint is reset to "all zero" on every mode change, so a stale setpoint never acts.
// - Commands are decoded through the same 12/16-bit quantisation as on the wire and stored as
//   the setpoint; they act only in motor mode.
// Drive law (its inner loop runs far faster than the bus, so it is evaluated at whatever state
// the physics asks for): tau = kp (q_des - q) + kd (qd_des - qd) + tau_ff, saturated to
// [t_min, t_max]; 0 outside motor mode or while a fault is injected.
// Physics interface: the plant calls set_plant_state(q, qd) and torque(q, qd); step_builtin()
// is a one-line inertia + viscous plant for tests that need motion without MuJoCo.
// Fault injection: set_fault (reported in the error byte, torque 0), set_silent (no replies:
// a missed deadline), set_temperature.
#include <cstddef>
#include <cstdint>

#include "hal/can/can_bus.h"
#include "hal/joint/joint_types.h"
#include "hal/mit/mit_codec.h"

namespace hqpctl::hal {

struct SimMitDriveConfig {
  std::uint8_t motor_id = 1;
  std::uint32_t reply_can_id = 0;
  MitLimits limits{};
  bool long_reply = true;       // 8-byte replies with temperature and error code
  float temperature_c = 30.0f;  // initial temperature
};

struct SimMitDriveCounters {
  std::uint32_t frames = 0;          // frames addressed to this drive
  std::uint32_t commands = 0;        // setpoints accepted
  std::uint32_t specials = 0;        // enter/exit/zero frames
  std::uint32_t malformed = 0;       // wrong length / extended / remote on our id
  std::uint32_t replies = 0;         // replies sent
  std::uint32_t reply_failures = 0;  // reply bus send() != kOk
};

class SimMitDrive {
 public:
  explicit SimMitDrive(const SimMitDriveConfig& config) : config_(config), temperature_c_(config.temperature_c) {}

  /// Handles one frame: returns true if it was addressed to this drive (then a reply was sent
  /// on reply_bus, unless silent or malformed).
  bool handle(const CanFrame& frame, CanBus& reply_bus);
  /// Drains bus without waiting (at most max_frames) and handles each frame; replies go to the
  /// same bus. Returns frames read.
  std::size_t service(CanBus& bus, std::size_t max_frames = 64);

  void set_plant_state(float q, float qd) {
    q_ = q;
    qd_ = qd;
  }
  /// Drive torque at plant state (q, qd) with the current setpoint (see file comment).
  float torque(float q, float qd) const;
  float torque() const { return torque(q_, qd_); }
  /// Test plant: inertia * qdd = torque - viscous * qd, semi-implicit Euler.
  void step_builtin(float dt, float inertia, float viscous);

  bool motor_mode() const { return motor_mode_; }
  const JointCommand& setpoint() const { return setpoint_; }
  float plant_q() const { return q_; }
  float plant_qd() const { return qd_; }
  float zero_offset() const { return zero_offset_; }
  const SimMitDriveCounters& counters() const { return counters_; }
  const SimMitDriveConfig& config() const { return config_; }

  void set_fault(DriveFault f) { fault_ = f; }
  void set_silent(bool silent) { silent_ = silent; }
  void set_temperature(float c) { temperature_c_ = c; }

 private:
  void reply(CanBus& bus);

  SimMitDriveConfig config_;
  JointCommand setpoint_{};
  bool motor_mode_ = false;
  float q_ = 0.0f, qd_ = 0.0f;  // plant (output shaft) state
  float zero_offset_ = 0.0f;    // drive q = plant q - zero_offset
  float temperature_c_;
  DriveFault fault_ = DriveFault::kNone;
  bool silent_ = false;
  SimMitDriveCounters counters_{};
};

}  // namespace hqpctl::hal
