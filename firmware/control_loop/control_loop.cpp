#include "firmware/control_loop/control_loop.h"

#include <cmath>

namespace hqpctl::firmware {

template <typename Scalar>
ControlLoop<Scalar>::ControlLoop(hal::CanBus& bus, hal::JointDriver* const (&drives)[kNumJoints],
                                 Controller<Scalar>& controller, CanImuReceiver<Scalar>& imu,
                                 const ControlLoopOptions<Scalar>& options, CpuClock cpu_clock)
    : bus_(bus), controller_(controller), imu_(imu), opt_(options), cpu_clock_(cpu_clock) {
  for (int i = 0; i < kNumJoints; ++i) drives_[i] = drives[i];
}

template <typename Scalar>
void ControlLoop<Scalar>::read_bus() {
  report_.frames_read = 0;
  report_.frames_unclaimed = 0;
  hal::CanFrame f;
  while (report_.frames_read < opt_.max_frames_per_cycle && bus_.receive(f, 0) == hal::RxStatus::kOk) {
    ++report_.frames_read;
    hal::FrameMatch m = hal::FrameMatch::kNotMine;
    for (int i = 0; i < kNumJoints && m == hal::FrameMatch::kNotMine; ++i) m = drives_[i]->on_frame(f);
    if (m == hal::FrameMatch::kNotMine && !imu_.accept(f)) ++report_.frames_unclaimed;
  }
}

template <typename Scalar>
void ControlLoop<Scalar>::assemble_state(std::int64_t /*now_ns*/) {
  state_.time = static_cast<Scalar>(cycle_) * opt_.period;
  for (int i = 0; i < kNumJoints; ++i) {
    const hal::JointState& js = drives_[i]->state();
    const auto k = static_cast<std::size_t>(i);
    state_.q[k] = static_cast<Scalar>(js.q);
    state_.qd[k] = static_cast<Scalar>(js.qd);
    state_.tau[k] = static_cast<Scalar>(js.tau);
  }
  state_.base = imu_.last();
}

template <typename Scalar>
void ControlLoop<Scalar>::enter_damping(std::uint32_t why, int joint) {
  if (report_.phase == LoopPhase::running || report_.phase == LoopPhase::enabling) {
    report_.phase = LoopPhase::damping;
    fault_cycle_ = cycle_;
    damping_cycles_ = 0;
    if (report_.faulted_joint < 0) report_.faulted_joint = joint;
  }
  report_.faults |= why;
}

template <typename Scalar>
void ControlLoop<Scalar>::supervise(std::int64_t now_ns) {
  if (!hal::can_transmit(bus_.state())) enter_damping(kFaultBus, -1);
  if (report_.phase == LoopPhase::enabling) {
    bool all = true;
    for (int i = 0; i < kNumJoints; ++i) all = all && drives_[i]->state().replies > 0;
    const bool imu_ok = imu_.samples() > 0;
    if (all && imu_ok) {
      report_.phase = LoopPhase::running;
      imu_samples_seen_ = imu_.samples();
      controller_.start(state_);
    } else if (cycle_ >= static_cast<std::uint64_t>(opt_.max_enable_cycles)) {
      int missing = -1;
      for (int i = 0; i < kNumJoints && missing < 0; ++i) missing = drives_[i]->state().replies == 0 ? i : -1;
      enter_damping(imu_ok ? kFaultEnable : kFaultImu, missing);
    }
    return;
  }
  if (report_.phase != LoopPhase::running) return;
  for (int i = 0; i < kNumJoints; ++i) {
    const hal::JointState& js = drives_[i]->state();
    if (hal::reply_age_ns(js, now_ns) > opt_.reply_deadline_ns) {
      enter_damping(kFaultReplyDeadline, i);
    } else if (js.fault != hal::DriveFault::kNone) {
      enter_damping(kFaultDriveError, i);
    }
  }
  if (imu_.samples() == imu_samples_seen_) enter_damping(kFaultImu, -1);
  imu_samples_seen_ = imu_.samples();
}

template <typename Scalar>
void ControlLoop<Scalar>::write_drives() {
  switch (report_.phase) {
    case LoopPhase::enabling:
      for (int i = 0; i < kNumJoints; ++i) drives_[i]->enable();
      return;
    case LoopPhase::running:
      for (int i = 0; i < kNumJoints; ++i) {
        const JointSetpoint<Scalar>& s = sent_[static_cast<std::size_t>(i)];
        hal::JointCommand c;
        c.q_des = static_cast<float>(s.q_des);
        c.qd_des = static_cast<float>(s.qd_des);
        c.kp = static_cast<float>(s.kp);
        c.kd = static_cast<float>(s.kd);
        c.tau_ff = static_cast<float>(s.tau_ff);
        // A NaN the controller let through is refused by the driver (kNonFinite): damping next.
        if (drives_[i]->command(c) == hal::CommandStatus::kNonFinite) enter_damping(kFaultController, i);
      }
      return;
    case LoopPhase::damping:
      for (int i = 0; i < kNumJoints; ++i) {
        hal::JointCommand c;
        c.kd = static_cast<float>(opt_.damping_kd);
        drives_[i]->command(c);
      }
      return;
    case LoopPhase::disabled:
      for (int i = 0; i < kNumJoints; ++i) drives_[i]->disable();
      return;
  }
}

template <typename Scalar>
const CycleReport<Scalar>& ControlLoop<Scalar>::step(std::int64_t now_ns, Mode mode) {
  read_bus();
  assemble_state(now_ns);
  supervise(now_ns);
  report_.controller_ns = 0;
  report_.solver_iterations = 0;
  if (report_.phase == LoopPhase::running) {
    const std::int64_t t0 = cpu_clock_ ? cpu_clock_() : 0;
    controller_.step(state_, mode, out_);
    report_.controller_ns = cpu_clock_ ? cpu_clock_() - t0 : 0;
    report_.controller_status = out_.status;
    report_.solver_iterations = out_.solver_iterations;
    if (out_.status != ControllerStatus::ok) enter_damping(kFaultController, -1);
  }
  for (int i = 0; i < kNumJoints; ++i) {
    JointSetpoint<Scalar>& s = sent_[static_cast<std::size_t>(i)];
    if (report_.phase == LoopPhase::running) {
      s = out_.setpoints[static_cast<std::size_t>(i)];
    } else {
      s = JointSetpoint<Scalar>{};
      if (report_.phase == LoopPhase::damping) s.kd = opt_.damping_kd;
    }
  }
  write_drives();
  if (report_.phase == LoopPhase::damping && ++damping_cycles_ >= opt_.damping_cycles_before_disable) {
    report_.phase = LoopPhase::disabled;
  }
  ++cycle_;
  return report_;
}

template class ControlLoop<float>;
template class ControlLoop<double>;

}  // namespace hqpctl::firmware
