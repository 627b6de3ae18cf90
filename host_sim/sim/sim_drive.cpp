#include "host_sim/sim/sim_drive.h"

#include <algorithm>

#include "hal/mit/mit_codec.h"

namespace hqpctl::sim {

SimDrive::SimDrive(std::uint8_t motor_id, std::uint32_t reply_can_id, const hal::MitLimits& limits)
    : motor_id_(motor_id), reply_can_id_(reply_can_id), limits_(limits) {}

bool SimDrive::on_frame(const hal::CanFrame& frame, double q_sensed, double qd_sensed,
                        hal::CanFrame* reply) {
  if (frame.extended() || frame.id != motor_id_) return false;
  switch (hal::classify_mit_frame(frame)) {
    case hal::MitFrameKind::kEnterMotorMode:
      enabled_ = true;
      break;
    case hal::MitFrameKind::kExitMotorMode:
      enabled_ = false;
      setpoint_ = hal::JointCommand{};
      break;
    case hal::MitFrameKind::kSetZero:
      break;  // the plant's zero is the model's; nothing to re-zero in simulation
    case hal::MitFrameKind::kCommand: {
      hal::JointCommand c;
      if (hal::decode_mit_command(limits_, frame, c) == hal::MitDecodeStatus::kOk) {
        setpoint_ = c;
        ++commands_;
      } else {
        ++rejected_;
      }
      break;
    }
  }
  hal::MitReply r;
  r.motor_id = motor_id_;
  r.q = static_cast<float>(q_sensed);
  r.qd = static_cast<float>(qd_sensed);
  r.tau = static_cast<float>(last_tau_);
  r.has_temperature = true;
  r.temperature_c = 30.0f;
  r.error_code = 0;
  hal::encode_mit_reply(limits_, reply_can_id_, r, true, *reply);
  return true;
}

double SimDrive::torque(double q, double qd) {
  if (!enabled_) {
    last_tau_ = 0.0;
    return 0.0;
  }
  const hal::JointCommand& c = setpoint_;
  const double tau = static_cast<double>(c.kp) * (static_cast<double>(c.q_des) - q) +
                     static_cast<double>(c.kd) * (static_cast<double>(c.qd_des) - qd) +
                     static_cast<double>(c.tau_ff);
  last_tau_ = std::clamp(tau, static_cast<double>(limits_.t_min), static_cast<double>(limits_.t_max));
  return last_tau_;
}

}  // namespace hqpctl::sim
