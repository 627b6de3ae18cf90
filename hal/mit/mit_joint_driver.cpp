#include "hal/mit/mit_joint_driver.h"

namespace hqpctl::hal {

TxStatus MitJointDriver::send(const CanFrame& f) {
  last_tx_ = bus_->send(f);
  if (last_tx_ != TxStatus::kOk) ++counters_.send_failures;
  return last_tx_;
}

TxStatus MitJointDriver::enable() {
  requested_enabled_ = true;
  return send(make_mit_special(config_.motor_id, MitFrameKind::kEnterMotorMode));
}

TxStatus MitJointDriver::disable() {
  requested_enabled_ = false;
  return send(make_mit_special(config_.motor_id, MitFrameKind::kExitMotorMode));
}

TxStatus MitJointDriver::set_zero() { return send(make_mit_special(config_.motor_id, MitFrameKind::kSetZero)); }

CommandStatus MitJointDriver::command(const JointCommand& cmd) {
  CanFrame f;
  const MitEncodeStatus e = encode_mit_command(config_.limits, config_.motor_id, cmd, f);
  if (e == MitEncodeStatus::kBadLimits) {
    ++counters_.rejected_config;
    return CommandStatus::kBadConfig;
  }
  if (e == MitEncodeStatus::kNonFinite) {
    ++counters_.rejected_nonfinite;
    return CommandStatus::kNonFinite;
  }
  if (e == MitEncodeStatus::kClamped) ++counters_.clamped_commands;
  if (send(f) != TxStatus::kOk) return CommandStatus::kBusError;
  ++counters_.commands_sent;
  return e == MitEncodeStatus::kClamped ? CommandStatus::kClamped : CommandStatus::kSent;
}

FrameMatch MitJointDriver::on_frame(const CanFrame& f) {
  if (f.id != config_.reply_can_id || f.extended() || f.error()) return FrameMatch::kNotMine;
  if (f.remote()) {
    ++counters_.rejected_malformed;
    return FrameMatch::kRejected;
  }
  if (f.len >= 1 && f.data[0] != config_.motor_id) return FrameMatch::kNotMine;
  MitReply r;
  switch (decode_mit_reply(config_.limits, config_.motor_id, f, r)) {
    case MitDecodeStatus::kOk:
      break;
    case MitDecodeStatus::kShort:
      ++counters_.rejected_short;
      return FrameMatch::kRejected;
    case MitDecodeStatus::kLong:
      ++counters_.rejected_long;
      return FrameMatch::kRejected;
    case MitDecodeStatus::kWrongId:
      ++counters_.rejected_wrong_id;
      return FrameMatch::kRejected;
    default:
      ++counters_.rejected_malformed;
      return FrameMatch::kRejected;
  }
  state_.q = r.q;
  state_.qd = r.qd;
  state_.tau = r.tau;
  state_.has_temperature = r.has_temperature;
  if (r.has_temperature) {
    state_.temperature_c = r.temperature_c;
    state_.raw_error = r.error_code;
    state_.fault = r.error_code <= 6 ? static_cast<DriveFault>(r.error_code) : DriveFault::kOther;
  }
  state_.enabled = requested_enabled_;
  ++state_.replies;
  state_.last_reply_ns = f.timestamp_ns;
  ++counters_.replies_ok;
  return FrameMatch::kAccepted;
}

}  // namespace hqpctl::hal
