#include "firmware/control_loop/control_loop.h"

#include "hal/joint/joint_dispatch.h"
#include "hal/supervision/supervised_action.h"

namespace hqpctl::firmware {
namespace {
template <typename Scalar>
hal::SupervisorOptions supervisor_options(const ControlLoopOptions<Scalar>& o) {
  hal::SupervisorOptions s = o.supervision;
  s.feedback.period_s = static_cast<float>(o.period);  // one source for the period
  return s;
}
}  // namespace

template <typename Scalar>
ControlLoop<Scalar>::ControlLoop(hal::CanBus& bus, hal::JointDriver* const (&drives)[kNumJoints],
                                 Controller<Scalar>& controller, CanImuReceiver<Scalar>& imu,
                                 const ControlLoopOptions<Scalar>& options, CpuClock cpu_clock)
    : bus_(bus),
      controller_(controller),
      imu_(imu),
      opt_(options),
      cpu_clock_(cpu_clock),
      sup_(kNumJoints, supervisor_options(options)) {
  for (int i = 0; i < kNumJoints; ++i) drives_[i] = drives[i];
  config_status_ = sup_.configure_feedback(options.joint_limits.data(), kNumJoints);
  if (config_status_ == hal::SupervisorConfigStatus::kOk) {
    sup_.request_enable();
  } else {
    report_.faults |= kLoopFaultConfig;
    report_.phase = LoopPhase::disabled;
  }
}

template <typename Scalar>
void ControlLoop<Scalar>::read_bus() {
  hal::DispatchCounters c;
  report_.frames_read = static_cast<std::uint32_t>(hal::dispatch_frames(
      bus_, drives_, kNumJoints, opt_.max_frames_per_cycle, c,
      [this](const hal::CanFrame& f) { return imu_.accept(f) || (imu_sensor_ != nullptr && imu_sensor_->accept(f)); }));
  report_.frames_unclaimed = c.unclaimed;
}

template <typename Scalar>
void ControlLoop<Scalar>::assemble_state() {
  state_.time = static_cast<Scalar>(cycle_) * opt_.period;
  for (int i = 0; i < kNumJoints; ++i) {
    const hal::JointState& js = drives_[i]->state();
    const auto k = static_cast<std::size_t>(i);
    state_.q[k] = static_cast<Scalar>(js.q);
    state_.qd[k] = static_cast<Scalar>(js.qd);
    state_.tau[k] = static_cast<Scalar>(js.tau);
  }
  state_.base = imu_.last();
  if (imu_sensor_ != nullptr) state_.imu = imu_sensor_->last();
}

template <typename Scalar>
std::uint32_t ControlLoop<Scalar>::base_samples() const {
  if (opt_.base_source == BaseSource::kImuSensor) return imu_sensor_ != nullptr ? imu_sensor_->samples() : 0u;
  return imu_.samples();
}

template <typename Scalar>
void ControlLoop<Scalar>::decode() {
  read_bus();
  assemble_state();
  if (base_samples() != imu_samples_seen_) {
    imu_samples_seen_ = base_samples();
    cycles_without_imu_ = 0;
  } else if (cycles_without_imu_ < 0xFFFFFFFFu) {
    ++cycles_without_imu_;
  }
  if (requested_faults_ != 0) {  // request_stop(): from this step on, damping
    report_.faults |= requested_faults_;
    requested_faults_ = 0;
    if (!stop_requested_) sup_.request_disable();
    stop_requested_ = true;
  }
}

// True when out_ holds a command to send: the controller ran on a fresh base sample, or the
// sample is late but inside its deadline and the last command is held.
template <typename Scalar>
bool ControlLoop<Scalar>::run_controller(Mode mode) {
  report_.controller_ns = 0;
  report_.solver_iterations = 0;
  report_.command_held = false;
  const bool running = sup_.status().mode == hal::RobotMode::kRunning && !stop_requested_;
  bool have_command = false;
  if (running && base_samples() > 0 && cycles_without_imu_ == 0) {
    if (!started_) {
      controller_.start(state_);
      started_ = true;
    }
    const std::int64_t t0 = cpu_clock_ ? cpu_clock_() : 0;
    controller_.step(state_, mode, out_);
    report_.controller_ns = cpu_clock_ ? cpu_clock_() - t0 : 0;
    report_.controller_status = out_.status;
    report_.solver_iterations = out_.solver_iterations;
    have_command = out_.status == ControllerStatus::ok;
    last_command_ok_ = have_command;
    if (!have_command) report_.faults |= kLoopFaultController;
  } else if (running && started_ && last_command_ok_ && cycles_without_imu_ < opt_.imu_deadline_cycles) {
    have_command = true;  // out_ keeps the last command
    report_.command_held = true;
  }
  if (running && started_ && cycles_without_imu_ >= opt_.imu_deadline_cycles) report_.faults |= kLoopFaultImu;
  if (running && (report_.faults & (kLoopFaultController | kLoopFaultImu)) != 0) {
    sup_.request_disable();  // damping, then disable frames: the same bounded path as a fault
    stop_requested_ = true;
  }
  return have_command;
}

// One observation per joint, one action back; cmd gets what each joint would be sent.
template <typename Scalar>
void ControlLoop<Scalar>::supervise(bool have_command, hal::JointCommand (&cmd)[kNumJoints],
                                    hal::JointAction (&act)[kNumJoints]) {
  hal::JointObservation obs[kNumJoints];
  const hal::BusState bus_state = bus_.state();
  for (int i = 0; i < kNumJoints; ++i) {
    // Before the controller's first step (or without a command): damping, never a stale setpoint.
    cmd[i] = have_command ? out_.setpoints[static_cast<std::size_t>(i)].template cast<float>()
                          : hal::damping_command(static_cast<float>(opt_.damping_kd));
    obs[i] = hal::observe(*drives_[i], seen_[i], bus_state, cmd[i]);
  }
  sup_.step(obs, act);
}

template <typename Scalar>
void ControlLoop<Scalar>::write_drives(const hal::JointCommand (&cmd)[kNumJoints],
                                       const hal::JointAction (&act)[kNumJoints], bool* any_damp, bool* all_disabled) {
  *any_damp = false;
  *all_disabled = true;
  for (int i = 0; i < kNumJoints; ++i) {
    hal::apply_action(*drives_[i], act[i], cmd[i], static_cast<float>(opt_.damping_kd));
    JointSetpoint<Scalar>& s = sent_[static_cast<std::size_t>(i)];
    s = JointSetpoint<Scalar>{};
    if (act[i] == hal::JointAction::kCommand) {
      s = cmd[i].template cast<Scalar>();
    } else if (act[i] == hal::JointAction::kDamp) {
      s.kd = opt_.damping_kd;
    }
    const hal::JointMode jm = sup_.joint(static_cast<std::size_t>(i)).mode;
    *any_damp = *any_damp || jm == hal::JointMode::kDamping || jm == hal::JointMode::kDisabling;
    *all_disabled = *all_disabled && (jm == hal::JointMode::kFaulted || jm == hal::JointMode::kDisabled);
  }
}

template <typename Scalar>
void ControlLoop<Scalar>::update_phase(bool any_damp, bool all_disabled) {
  const hal::RobotStatus& rs = sup_.status();
  report_.faults = (report_.faults & kLoopFaultMask) | rs.faults;
  report_.faulted_joint = rs.first_faulted_joint;
  // The branches are in priority order: a configuration error is "disabled" before anything
  // else, a stop or a latched fault only after the damping phase has run.
  if (config_status_ != hal::SupervisorConfigStatus::kOk) {  // NOLINT(bugprone-branch-clone)
    report_.phase = LoopPhase::disabled;
  } else if (rs.mode == hal::RobotMode::kRunning && !stop_requested_) {
    report_.phase = LoopPhase::running;
  } else if (any_damp || rs.mode == hal::RobotMode::kStopping) {
    report_.phase = LoopPhase::damping;
  } else if (stop_requested_ || rs.mode == hal::RobotMode::kFaulted || (started_ && all_disabled)) {
    report_.phase = LoopPhase::disabled;
  } else {
    report_.phase = LoopPhase::enabling;
  }
}

template <typename Scalar>
const CycleReport<Scalar>& ControlLoop<Scalar>::step(Mode mode) {
  decode();  // drives and IMU → state
  hook_(StepPhase::kDecode);
  const bool have_command = run_controller(mode);
  hal::JointCommand cmd[kNumJoints];
  hal::JointAction act[kNumJoints];
  supervise(have_command, cmd, act);
  hook_(StepPhase::kSupervision);
  bool any_damp = false;
  bool all_disabled = true;
  write_drives(cmd, act, &any_damp, &all_disabled);
  hook_(StepPhase::kEncode);
  update_phase(any_damp, all_disabled);
  ++cycle_;
  return report_;
}

template class ControlLoop<float>;
template class ControlLoop<double>;

}  // namespace hqpctl::firmware
