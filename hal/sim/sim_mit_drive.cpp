#include "hal/sim/sim_mit_drive.h"

namespace hqpctl::hal {

float SimMitDrive::torque(float q, float qd) const {
  if (!motor_mode_ || fault_ != DriveFault::kNone) return 0.0f;
  const float qdrive = q - zero_offset_;
  const float t = setpoint_.kp * (setpoint_.q_des - qdrive) + setpoint_.kd * (setpoint_.qd_des - qd) + setpoint_.tau_ff;
  const MitLimits& l = config_.limits;
  return t < l.t_min ? l.t_min : (t > l.t_max ? l.t_max : t);
}

void SimMitDrive::step_builtin(float dt, float inertia, float viscous) {
  const float qdd = (torque() - viscous * qd_) / inertia;
  qd_ += dt * qdd;
  q_ += dt * qd_;
}

void SimMitDrive::reply(CanBus& bus) {
  if (silent_) return;
  MitReply r;
  r.motor_id = config_.motor_id;
  r.q = q_ - zero_offset_;
  r.qd = qd_;
  r.tau = torque();
  r.temperature_c = temperature_c_;
  r.error_code = static_cast<std::uint8_t>(fault_);
  CanFrame f;
  if (encode_mit_reply(config_.limits, config_.reply_can_id, r, config_.long_reply, f) == MitEncodeStatus::kNonFinite) {
    return;  // a NaN plant: no reply at all is what a broken drive looks like
  }
  if (bus.send(f) == TxStatus::kOk) {
    ++counters_.replies;
  } else {
    ++counters_.reply_failures;
  }
}

bool SimMitDrive::handle(const CanFrame& f, CanBus& reply_bus) {
  if (f.id != config_.motor_id || f.extended() || f.error()) return false;
  ++counters_.frames;
  if (f.remote() || f.len != 8) {
    ++counters_.malformed;
    return true;
  }
  switch (classify_mit_frame(f)) {
    case MitFrameKind::kEnterMotorMode:
    case MitFrameKind::kExitMotorMode:
      motor_mode_ = classify_mit_frame(f) == MitFrameKind::kEnterMotorMode;
      setpoint_ = JointCommand{};
      ++counters_.specials;
      break;
    case MitFrameKind::kSetZero:
      zero_offset_ = q_;
      ++counters_.specials;
      break;
    case MitFrameKind::kCommand: {
      JointCommand c;
      if (decode_mit_command(config_.limits, f, c) == MitDecodeStatus::kOk) {
        setpoint_ = c;
        ++counters_.commands;
      }
      break;
    }
  }
  reply(reply_bus);
  return true;
}

std::size_t SimMitDrive::service(CanBus& bus, std::size_t max_frames) {
  std::size_t n = 0;
  CanFrame f;
  while (n < max_frames && bus.receive(f, 0) == RxStatus::kOk) {
    ++n;
    handle(f, bus);
  }
  return n;
}

}  // namespace hqpctl::hal
