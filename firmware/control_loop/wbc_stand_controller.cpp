#include "firmware/control_loop/wbc_stand_controller.h"

namespace hqpctl::firmware {

template <typename Scalar>
WbcStandController<Scalar>::WbcStandController(const WbcStandOptions<Scalar>& options)
    : opt_(options), wbc_(options.wbc) {
  adapter_.apply_limits(wbc_.options());
}

template <typename Scalar>
void WbcStandController<Scalar>::set_phase_hook(const PhaseHook& hook) {
  hook_ = hook;
  wbc::WbcPhaseHook h;
  if (hook.mark != nullptr) {
    h.ctx = this;
    h.mark = [](void* ctx, wbc::WbcPhase p) {
      static_cast<WbcStandController*>(ctx)->hook_(p == wbc::WbcPhase::kAssembled ? StepPhase::kAssembly
                                                                                  : StepPhase::kSolve);
    };
  }
  wbc_.set_phase_hook(h);
}

template <typename Scalar>
void WbcStandController<Scalar>::to_wbc_state(const RobotState<Scalar>& s) {
  for (int k = 0; k < 3; ++k) ws_.q(k) = s.base.position[static_cast<std::size_t>(k)];
  for (int k = 0; k < 4; ++k) ws_.q(3 + k) = s.base.quat_wxyz[static_cast<std::size_t>(k)];
  for (int k = 0; k < 3; ++k) ws_.u(k) = s.base.linear_vel_world[static_cast<std::size_t>(k)];
  for (int k = 0; k < 3; ++k) ws_.u(3 + k) = s.base.angular_vel_body[static_cast<std::size_t>(k)];
  for (int j = 0; j < kNumJoints; ++j) {
    ws_.q(7 + j) = s.q[static_cast<std::size_t>(j)];
    ws_.u(6 + j) = s.qd[static_cast<std::size_t>(j)];
  }
}

template <typename Scalar>
void WbcStandController<Scalar>::start(const RobotState<Scalar>& state) {
  to_wbc_state(state);
  adapter_.fill(ws_, mq_);
  // Capture the pose the robot is in (crouched or standing), then rise to the stand height
  // with the orientation level: a min-jerk move, so the feet never see a force step.
  gen_.reset(state.time, ws_.q, mq_.foot_pos);
  gen_.move_base(state.time, opt_.stand_height, Eigen::Quaternion<Scalar>::Identity(), opt_.rise_time);
  lifting_ = false;
  wbc_.reset();  // a (re)start must not warm-start from another state's working sets
}

template <typename Scalar>
void WbcStandController<Scalar>::step(const RobotState<Scalar>& state, Mode mode, ControllerOutput<Scalar>& out) {
  to_wbc_state(state);
  out.solver_iterations = 0;
  if (adapter_.fill(ws_, mq_) != wbc::WbcStatus::kOk) {
    out.status = ControllerStatus::invalid_input;
    return;
  }
  // Three legs requested: start the lift (retried while the generator is still busy putting the
  // foot back). Four legs requested: put the foot back down (from any phase of the lift).
  if (mode == Mode::three_legs && !lifting_) lifting_ = gen_.lift_foot(state.time, opt_.lift_foot);
  if (mode == Mode::stand && lifting_) lifting_ = !gen_.lower_foot(state.time);
  gen_.update(state.time, refs_, contacts_);
  for (int j = 0; j < kNumJoints; ++j) refs_.joint_position(j) = opt_.stand_q[static_cast<std::size_t>(j)];
  hook_(StepPhase::kModel);
  last_status_ = wbc_.step(mq_, ws_, refs_, contacts_, cmd_);
  switch (last_status_) {
    case wbc::WbcStatus::kOk: out.status = ControllerStatus::ok; break;
    case wbc::WbcStatus::kLowerLevelNotOptimal:
      // Dynamics, torque limits and friction still hold (first level): keep going, count it.
      ++degraded_;
      out.status = ControllerStatus::ok;
      break;
    case wbc::WbcStatus::kInvalidInput: out.status = ControllerStatus::invalid_input; break;
    default: out.status = ControllerStatus::solver_failed; break;
  }
  const wbc::WbcSolution<Scalar>& sol = wbc_.solution();
  out.solver_iterations = static_cast<std::uint16_t>(sol.hqp_iterations);
  static_assert(kNumJoints == wbc::kNumJoints, "the loop and the controller drive the same robot");
  for (int j = 0; j < kNumJoints; ++j) out.setpoints[static_cast<std::size_t>(j)] = cmd_.joint[static_cast<std::size_t>(j)];
  for (int k = 0; k < kNumLegs; ++k) {
    for (int a = 0; a < 3; ++a) {
      out.contact_force[static_cast<std::size_t>(k)][static_cast<std::size_t>(a)] = sol.force[static_cast<std::size_t>(k)](a);
    }
  }
}

template class WbcStandController<float>;
template class WbcStandController<double>;

}  // namespace hqpctl::firmware
