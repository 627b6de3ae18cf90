#include "hal/odrive/odrive_joint_driver.h"

#include <cmath>

namespace hqpctl::hal {
namespace {
constexpr float kTwoPi = 6.28318530717958647692f;
bool positive_finite(float x) { return std::isfinite(x) && x > 0.0f; }
bool within(float x, float bound) { return std::isfinite(x) && std::fabs(x) <= bound; }
}  // namespace

bool odrive_config_valid(const OdriveDriverConfig& c) {
  return positive_finite(c.gear_ratio) && (c.direction == 1.0f || c.direction == -1.0f) &&
         std::isfinite(c.torque_limit) && c.torque_limit >= 0.0f && positive_finite(c.max_abs_position_rad) &&
         positive_finite(c.max_abs_velocity_rad_s) && positive_finite(c.max_abs_torque_nm);
}

FrameMatch OdriveJointDriver::reject_values() {
  ++counters_.rejected_values;
  return FrameMatch::kRejected;
}

TxStatus OdriveJointDriver::send(const CanFrame& f) {
  last_tx_ = bus_->send(f);
  if (last_tx_ != TxStatus::kOk) ++counters_.send_failures;
  return last_tx_;
}

TxStatus OdriveJointDriver::enable() {
  const TxStatus s =
      send(odrive::set_controller_mode(config_.node_id, odrive::ControlMode::kTorque, odrive::InputMode::kPassthrough));
  if (s != TxStatus::kOk) return s;
  return send(odrive::set_axis_state(config_.node_id, odrive::AxisState::kClosedLoopControl));
}

TxStatus OdriveJointDriver::disable() {
  return send(odrive::set_axis_state(config_.node_id, odrive::AxisState::kIdle));
}

TxStatus OdriveJointDriver::set_zero() {
  CanFrame f;
  odrive::set_absolute_position(config_.node_id, 0.0f, f);
  return send(f);
}

TxStatus OdriveJointDriver::clear_errors() { return send(odrive::clear_errors(config_.node_id)); }

CommandStatus OdriveJointDriver::command(const JointCommand& c) {
  if (!config_valid_) {
    ++counters_.rejected_config;
    return CommandStatus::kBadConfig;
  }
  const float tau_joint = c.kp * (c.q_des - state_.q) + c.kd * (c.qd_des - state_.qd) + c.tau_ff;
  if (!std::isfinite(tau_joint)) {
    ++counters_.rejected_nonfinite;
    return CommandStatus::kNonFinite;
  }
  float tau_motor = config_.direction * tau_joint / config_.gear_ratio;
  bool clamped = false;
  if (tau_motor > config_.torque_limit) {
    tau_motor = config_.torque_limit;
    clamped = true;
  } else if (tau_motor < -config_.torque_limit) {
    tau_motor = -config_.torque_limit;
    clamped = true;
  }
  if (clamped) ++counters_.clamped_commands;
  CanFrame f;
  odrive::set_input_torque(config_.node_id, tau_motor, f);
  if (send(f) != TxStatus::kOk) return CommandStatus::kBusError;
  last_motor_torque_ = tau_motor;
  ++counters_.commands_sent;
  return clamped ? CommandStatus::kClamped : CommandStatus::kSent;
}

FrameMatch OdriveJointDriver::on_frame(const CanFrame& f) {
  if (f.extended() || f.error() || odrive::node_of(f.id) != config_.node_id || f.id > CanFrame::kStandardIdMask) {
    return FrameMatch::kNotMine;
  }
  const auto cmd = static_cast<odrive::Cmd>(odrive::cmd_of(f.id));
  switch (cmd) {
    case odrive::Cmd::kHeartbeat: {
      odrive::Heartbeat h;
      if (!odrive::decode_heartbeat(f, h)) break;
      state_.raw_error = h.axis_error;
      state_.fault = h.axis_error == 0 ? DriveFault::kNone : DriveFault::kOther;
      state_.enabled = h.axis_state == static_cast<std::uint8_t>(odrive::AxisState::kClosedLoopControl);
      return FrameMatch::kAccepted;
    }
    case odrive::Cmd::kEncoderEstimates: {
      odrive::EncoderEstimates e;
      if (!odrive::decode_encoder_estimates(f, e)) break;
      const float q = config_.direction * e.pos_turns * kTwoPi / config_.gear_ratio;
      const float qd = config_.direction * e.vel_turns_s * kTwoPi / config_.gear_ratio;
      if (!config_valid_ || !within(q, config_.max_abs_position_rad) || !within(qd, config_.max_abs_velocity_rad_s)) {
        return reject_values();
      }
      state_.q = q;
      state_.qd = qd;
      ++state_.replies;
      state_.last_reply_ns = f.timestamp_ns;
      ++counters_.replies_ok;
      return FrameMatch::kAccepted;
    }
    case odrive::Cmd::kGetTorques: {
      odrive::Torques t;
      if (!odrive::decode_torques(f, t)) break;
      const float tau = config_.direction * t.estimate * config_.gear_ratio;
      if (!config_valid_ || !within(tau, config_.max_abs_torque_nm)) return reject_values();
      state_.tau = tau;
      return FrameMatch::kAccepted;
    }
    case odrive::Cmd::kGetTemperature: {
      odrive::Temperatures t;
      if (!odrive::decode_temperatures(f, t)) break;
      state_.temperature_c = t.motor_c;
      state_.has_temperature = true;
      return FrameMatch::kAccepted;
    }
    default:
      return FrameMatch::kNotMine;  // host->drive commands echoed by other nodes, other messages
  }
  if (f.remote()) return FrameMatch::kNotMine;  // someone's request for this message
  if (f.len < 8) {
    ++counters_.rejected_short;
  } else {
    ++counters_.rejected_malformed;
  }
  return FrameMatch::kRejected;
}

}  // namespace hqpctl::hal
