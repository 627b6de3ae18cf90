#pragma once
// JointDriver for an ODrive axis over CAN Simple.
//
// The ODrive has no MIT-style impedance frame, so the impedance law is evaluated here, at the
// controller's rate, from the latest encoder estimate, and sent as a torque setpoint:
//   tau = kp (q_des - q) + kd (qd_des - qd) + tau_ff, clamped to +-torque_limit,
// with the axis in TORQUE_CONTROL / PASSTHROUGH. Its stiffness is therefore limited by the
// encoder-estimate rate and bus latency (one cycle), unlike an MIT drive's 40 kHz inner loop.
// Joint units: q = sign * pos_turns * 2 pi / gear_ratio, tau_joint = sign * gear_ratio * tau_motor.
// enable: Set_Controller_Mode(torque, passthrough) + Set_Axis_State(CLOSED_LOOP);
// disable: Set_Axis_State(IDLE); set_zero: Set_Absolute_Position(0) (firmware 0.6).
// Accepted frames: heartbeat (state, axis error -> fault kOther), encoder estimates (q, qd:
// counted as the "reply" for deadlines), torques (tau), temperature (motor temperature).
// Decoded values are checked after the conversion to joint units: a value that is non-finite
// there (3e38 turns is a finite float, but 3e38 * 2 pi is +inf) or beyond the config's sanity
// bounds rejects the whole frame (kRejected, counters().rejected_values; state() unchanged).
// The sanity bounds only keep garbage out of state(); whether a value is plausible for the
// joint is the supervisor's check (hal/supervision/feedback_check.h) with the robot's limits.
#include <cstdint>

#include "hal/can/can_bus.h"
#include "hal/joint/joint_driver.h"
#include "hal/odrive/odrive_protocol.h"

namespace hqpctl::hal {

struct OdriveDriverConfig {
  std::uint8_t node_id = 0;    // 0..63
  float gear_ratio = 1.0f;     // motor turns per joint turn
  float direction = 1.0f;      // +1 or -1
  float torque_limit = 10.0f;  // |motor torque| sent, N*m
  // Sanity bounds on decoded feedback, joint units. 100 rad (16 joint turns): the estimate is
  // multi-turn, but no leg joint turns that far from its zero, and float still resolves
  // 8 urad there. 1000 rad/s: above the no-load speed of any motor an ODrive runs (~900 rad/s
  // at 8600 rpm) with a gear ratio >= 1. 1000 N*m: above the peak joint torque of any drive
  // in this class by an order of magnitude.
  float max_abs_position_rad = 100.0f;
  float max_abs_velocity_rad_s = 1000.0f;
  float max_abs_torque_nm = 1000.0f;
};

/// gear_ratio finite and > 0, direction +1 or -1, torque_limit finite and >= 0, sanity bounds
/// finite and > 0. An invalid config: command() returns kBadConfig, every feedback frame is
/// rejected (rejected_values).
bool odrive_config_valid(const OdriveDriverConfig& c);

class OdriveJointDriver final : public JointDriver {
 public:
  OdriveJointDriver(CanBus& bus, const OdriveDriverConfig& config)
      : bus_(&bus), config_(config), config_valid_(odrive_config_valid(config)) {}

  TxStatus enable() override;
  TxStatus disable() override;
  TxStatus set_zero() override;
  CommandStatus command(const JointCommand& cmd) override;
  FrameMatch on_frame(const CanFrame& frame) override;
  const JointState& state() const override { return state_; }
  const JointDriverCounters& counters() const override { return counters_; }
  TxStatus last_tx_status() const override { return last_tx_; }
  /// Clear_Errors frame (the supervisor's recovery step for ODrive axes).
  TxStatus clear_errors();
  /// Motor torque (N*m) of the last command() that was sent.
  float last_motor_torque() const { return last_motor_torque_; }

 private:
  TxStatus send(const CanFrame& f);
  FrameMatch reject_values();

  CanBus* bus_;
  OdriveDriverConfig config_;
  bool config_valid_;
  JointState state_{};
  JointDriverCounters counters_{};
  TxStatus last_tx_ = TxStatus::kOk;
  float last_motor_torque_ = 0.0f;
};

}  // namespace hqpctl::hal
