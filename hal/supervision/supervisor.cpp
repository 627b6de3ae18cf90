#include "hal/supervision/supervisor.h"

namespace hqpctl::hal {
namespace {
void enter(JointSupervision& s, JointMode m) {
  s.mode = m;
  s.cycles_in_mode = 0;
}
bool running(JointMode m) { return m == JointMode::kEnabling || m == JointMode::kActive; }
}  // namespace

SupervisorConfigStatus SupervisorBase::configure_feedback(const JointFeedbackLimits* limits, std::size_t n) {
  config_error_joint_ = -1;
  if (limits == nullptr || n != count_) return SupervisorConfigStatus::kWrongCount;
  if (check_feedback_options(options_.feedback) != FeedbackOptionsStatus::kOk)
    return SupervisorConfigStatus::kBadOptions;
  for (std::size_t i = 0; i < count_; ++i) {
    if (joints_[i].mode != JointMode::kDisabled) return SupervisorConfigStatus::kBusy;
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (check_feedback_limits(limits[i]) != FeedbackLimitsStatus::kOk) {
      config_error_joint_ = static_cast<std::int32_t>(i);
      return SupervisorConfigStatus::kBadLimits;
    }
  }
  for (std::size_t i = 0; i < n; ++i) limits_[i] = limits[i];
  limits_configured_ = true;
  return SupervisorConfigStatus::kOk;
}

RequestStatus SupervisorBase::request_enable() {
  for (std::size_t i = 0; i < count_; ++i) {
    if (joints_[i].faults != kFaultNone) return RequestStatus::kRejectedFaulted;
    if (joints_[i].mode != JointMode::kDisabled) return RequestStatus::kRejectedBusy;
  }
  for (std::size_t i = 0; i < count_; ++i) {
    enter(joints_[i], JointMode::kEnabling);
    reset_feedback_check(joints_[i].feedback);  // the first reply becomes the jump reference
  }
  update_status();
  return RequestStatus::kAccepted;
}

RequestStatus SupervisorBase::request_disable() {
  bool any = false;
  for (std::size_t i = 0; i < count_; ++i) {
    if (running(joints_[i].mode)) {
      enter(joints_[i], JointMode::kDamping);
      any = true;
    }
  }
  update_status();
  return any ? RequestStatus::kAccepted : RequestStatus::kRejectedBusy;
}

RequestStatus SupervisorBase::request_recovery() {
  bool any = false;
  for (std::size_t i = 0; i < count_; ++i) {
    const JointMode m = joints_[i].mode;
    if (m != JointMode::kFaulted && m != JointMode::kDisabled) return RequestStatus::kRejectedBusy;
    any = any || m == JointMode::kFaulted;
  }
  if (!any) return RequestStatus::kRejectedBusy;
  for (std::size_t i = 0; i < count_; ++i) {
    if (joints_[i].mode == JointMode::kFaulted) enter(joints_[i], JointMode::kRecovering);
  }
  update_status();
  return RequestStatus::kAccepted;
}

std::uint16_t SupervisorBase::detect(std::size_t i, const JointObservation& o) {
  JointSupervision& s = joints_[i];
  std::uint16_t bits = kFaultNone;
  if (s.mode == JointMode::kActive && s.cycles_since_reply >= options_.reply_deadline_cycles) {
    bits |= kFaultDeadline;
  }
  if (s.mode == JointMode::kEnabling && !o.reply && s.cycles_in_mode >= options_.reply_deadline_cycles) {
    bits |= kFaultDeadline;
  }
  if (o.fault != DriveFault::kNone) bits |= kFaultDriveError;
  if (o.bus == BusState::kBusOff) bits |= kFaultBusOff;
  if (o.bus == BusState::kLinkDown) bits |= kFaultLinkDown;
  if (s.mode == JointMode::kActive && !o.command_finite) bits |= kFaultNonFiniteCommand;
  FeedbackSample f;
  f.replies = o.replies > 0 ? o.replies : (o.reply ? 1u : 0u);
  f.rejected_values = o.rejected_values;
  f.q = o.q;
  f.qd = o.qd;
  f.tau = o.tau;
  f.tau_command = o.tau_command;
  if (check_feedback(f, limits_configured_ ? &limits_[i] : nullptr, options_.feedback, s.feedback)) {
    bits |= s.feedback.run_bits;
  }
  return bits;
}

JointAction SupervisorBase::act(JointSupervision& s, const JointObservation& o) {
  switch (s.mode) {
    case JointMode::kDisabled:
    case JointMode::kFaulted:
      return JointAction::kNone;
    case JointMode::kEnabling:
      if (s.cycles_in_mode > 0 && o.reply) {
        enter(s, JointMode::kActive);
        return JointAction::kCommand;
      }
      // First step: the enable frame. Then damping frames (harmless, and MIT drives only answer
      // what they receive) until the first reply.
      return s.cycles_in_mode == 0 ? JointAction::kEnable : JointAction::kDamp;
    case JointMode::kActive:
      return JointAction::kCommand;
    case JointMode::kDamping:
      if (s.cycles_in_mode < options_.damping_cycles) return JointAction::kDamp;
      enter(s, JointMode::kDisabling);
      [[fallthrough]];
    case JointMode::kDisabling:
      if (s.cycles_in_mode < options_.disable_repeats) return JointAction::kDisable;
      enter(s, s.faults != kFaultNone ? JointMode::kFaulted : JointMode::kDisabled);
      return JointAction::kNone;
    case JointMode::kRecovering:
      if (s.cycles_in_mode > 0 && o.reply && o.fault == DriveFault::kNone && can_transmit(o.bus)) {
        s.faults = kFaultNone;
        enter(s, JointMode::kDisabled);
        return JointAction::kNone;
      }
      if (s.cycles_in_mode >= options_.recovery_timeout_cycles) {
        enter(s, JointMode::kFaulted);
        return JointAction::kNone;
      }
      return JointAction::kProbe;
  }
  return JointAction::kNone;
}

void SupervisorBase::step(const JointObservation* obs, JointAction* actions) {
  ++status_.step;
  bool stop = false;
  for (std::size_t i = 0; i < count_; ++i) {
    JointSupervision& s = joints_[i];
    if (obs[i].reply) {
      s.cycles_since_reply = 0;
    } else if (s.cycles_since_reply < UINT32_MAX) {
      ++s.cycles_since_reply;
    }
    if (!running(s.mode)) continue;
    const std::uint16_t bits = detect(i, obs[i]);
    if (bits == kFaultNone) continue;
    s.faults |= bits;
    enter(s, JointMode::kDamping);
    stop = true;
    if (status_.first_faulted_joint < 0) {
      status_.first_faulted_joint = static_cast<std::int32_t>(i);
      status_.first_fault = bits;
      status_.fault_step = status_.step;
    }
  }
  if (stop) {
    for (std::size_t i = 0; i < count_; ++i) {
      if (running(joints_[i].mode)) {
        joints_[i].faults |= kFaultRobotStop;
        enter(joints_[i], JointMode::kDamping);
      }
    }
  }
  for (std::size_t i = 0; i < count_; ++i) {
    actions[i] = act(joints_[i], obs[i]);
    ++joints_[i].cycles_in_mode;
  }
  update_status();
}

void SupervisorBase::update_status() {
  bool stopping = false, faulted = false, recovering = false, enabling = false, active = false;
  std::uint16_t faults = kFaultNone;
  for (std::size_t i = 0; i < count_; ++i) {
    const JointSupervision& s = joints_[i];
    faults |= s.faults;
    stopping = stopping || s.mode == JointMode::kDamping || s.mode == JointMode::kDisabling;
    faulted = faulted || s.mode == JointMode::kFaulted;
    recovering = recovering || s.mode == JointMode::kRecovering;
    enabling = enabling || s.mode == JointMode::kEnabling;
    active = active || s.mode == JointMode::kActive;
  }
  status_.faults = faults;
  if (stopping) {
    status_.mode = RobotMode::kStopping;
  } else if (recovering) {
    status_.mode = RobotMode::kRecovering;
  } else if (faulted) {
    status_.mode = RobotMode::kFaulted;
  } else if (enabling) {
    status_.mode = RobotMode::kEnabling;
  } else if (active) {
    status_.mode = RobotMode::kRunning;
  } else {
    status_.mode = RobotMode::kDisabled;
  }
  if (faults == kFaultNone) {
    status_.first_faulted_joint = -1;
    status_.first_fault = kFaultNone;
  }
}

}  // namespace hqpctl::hal
