#include "firmware/control_loop/wbc_stand_controller.h"

#include <cmath>

namespace hqpctl::firmware {

template <typename Scalar>
WbcStandController<Scalar>::WbcStandController(const WbcStandOptions<Scalar>& options)
    : opt_(options), wbc_(options.wbc), est_(options.estimator) {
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

// r_i and rdot_i of the estimator: each foot relative to the base, in base axes, from the joints
// alone (forward kinematics with the base at the origin; positions only, no dynamics).
template <typename Scalar>
bool WbcStandController<Scalar>::foot_kinematics(const RobotState<Scalar>& s,
                                                 estimation::EstimatorInput<Scalar, kNumLegs>& in) {
  using Robot = model::robots::Quadruped;
  typename model::Model<Scalar, Robot>::ConfigVector q = model::Model<Scalar, Robot>::ConfigVector::Zero();
  q(3) = Scalar(1);
  for (int j = 0; j < kNumJoints; ++j) q(7 + j) = s.q[static_cast<std::size_t>(j)];
  if (model::forward_kinematics(adapter_.model(), adapter_.data(), q) != model::Status::kOk) return false;
  Eigen::Matrix<Scalar, 6, Robot::kNv> J;
  for (int k = 0; k < kNumLegs; ++k) {
    const int frame = Robot::kContactFrames[k];
    model::Transform<Scalar> X;
    if (model::frame_placement(adapter_.model(), adapter_.data(), frame, X) != model::Status::kOk) return false;
    if (model::frame_jacobian(adapter_.model(), adapter_.data(), frame, model::Ref::kWorldAligned, J) !=
        model::Status::kOk)
      return false;
    in.foot_rel.col(k) = X.p;
    Eigen::Matrix<Scalar, 3, 1> v = Eigen::Matrix<Scalar, 3, 1>::Zero();
    for (int j = 0; j < kNumJoints; ++j) v += J.template block<3, 1>(0, 6 + j) * s.qd[static_cast<std::size_t>(j)];
    in.foot_rel_vel.col(k) = v;
  }
  return true;
}

// The estimator's step (first: init from the IMU's gravity direction, yaw 0, and the feet on the
// ground), then state_est := the estimate. False on invalid input or a failed estimator.
template <typename Scalar>
bool WbcStandController<Scalar>::estimate(const RobotState<Scalar>& s, bool first) {
  using Vec3 = Eigen::Matrix<Scalar, 3, 1>;
  estimation::EstimatorInput<Scalar, kNumLegs> in;
  for (int k = 0; k < 3; ++k) in.gyro(k) = s.imu.gyro[static_cast<std::size_t>(k)];
  for (int k = 0; k < 3; ++k) in.accel(k) = s.imu.accel[static_cast<std::size_t>(k)];
  for (int k = 0; k < kNumLegs; ++k) in.stance[k] = contacts_.stance[static_cast<std::size_t>(k)];
  in.dt = opt_.wbc.dt;
  if (!foot_kinematics(s, in)) return false;
  if (first) {
    // Roll and pitch from the ground plane under the four feet (all stand at start), not from
    // the accelerometer: at start-up the robot settles onto its feet and one sample can carry
    // metres per second squared of its own acceleration. The normal of the plane through the
    // feet, from the cross product of its diagonals (FL-RR, FR-RL), is the world's up in base
    // axes. Yaw 0 defines the world's x axis; the height puts the feet on the ground.
    Vec3 up = Vec3(in.foot_rel.col(3) - in.foot_rel.col(0)).cross(Vec3(in.foot_rel.col(2) - in.foot_rel.col(1)));
    if (up.z() < Scalar(0)) up = -up;
    up = up.norm() > Scalar(0) ? Vec3(up.normalized()) : Vec3::UnitZ();
    // The rotation taking `up` to e_z about their common normal (not FromTwoVectors: its
    // antiparallel case runs an SVD, whose Householder blocks take workspace from malloc).
    const Vec3 axis = up.cross(Vec3::UnitZ());
    const Scalar sin_a = axis.norm(), cos_a = up.z();
    Eigen::Quaternion<Scalar> q0 = Eigen::Quaternion<Scalar>::Identity();
    if (sin_a > Scalar(1e-9))
      q0 = Eigen::Quaternion<Scalar>(Eigen::AngleAxis<Scalar>(std::atan2(sin_a, cos_a), axis / sin_a));
    Scalar z = Scalar(0);
    for (int k = 0; k < kNumLegs; ++k) z += opt_.estimator.ground_height - (q0 * Vec3(in.foot_rel.col(k))).z();
    for (int k = 0; k < kNumLegs; ++k) in.stance[k] = true;
    est_status_ = est_.init(Vec3(Scalar(0), Scalar(0), z / Scalar(kNumLegs)), q0, in);
  } else {
    est_status_ = est_.update(in);
  }
  if (est_status_ != estimation::EstimatorStatus::kOk) return false;
  const Vec3 p = est_.position(), v = est_.velocity(), w = est_.angular_velocity();
  const Eigen::Quaternion<Scalar>& q = est_.orientation();
  for (int k = 0; k < 3; ++k) {
    est_base_.position[static_cast<std::size_t>(k)] = p(k);
    est_base_.linear_vel_world[static_cast<std::size_t>(k)] = v(k);
    est_base_.angular_vel_body[static_cast<std::size_t>(k)] = w(k);
  }
  est_base_.quat_wxyz = {q.w(), q.x(), q.y(), q.z()};
  return true;
}

template <typename Scalar>
void WbcStandController<Scalar>::start(const RobotState<Scalar>& measured) {
  RobotState<Scalar> state = measured;
  if (opt_.estimate_base) {
    if (!estimate(measured, true)) est_base_ = BaseMeasurement<Scalar>{};  // step() reports it
    state.base = est_base_;
  }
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
void WbcStandController<Scalar>::step(const RobotState<Scalar>& measured, Mode mode, ControllerOutput<Scalar>& out) {
  out.solver_iterations = 0;
  RobotState<Scalar> state = measured;
  if (opt_.estimate_base) {
    if (!estimate(measured, !est_.initialized())) {
      out.status = ControllerStatus::invalid_input;
      return;
    }
    state.base = est_base_;
  }
  to_wbc_state(state);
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
    case wbc::WbcStatus::kOk:
      out.status = ControllerStatus::ok;
      break;
    case wbc::WbcStatus::kLowerLevelNotOptimal:
      // Dynamics, torque limits and friction still hold (first level): keep going, count it.
      ++degraded_;
      out.status = ControllerStatus::ok;
      break;
    case wbc::WbcStatus::kInvalidInput:
      out.status = ControllerStatus::invalid_input;
      break;
    default:
      out.status = ControllerStatus::solver_failed;
      break;
  }
  const wbc::WbcSolution<Scalar>& sol = wbc_.solution();
  out.solver_iterations = static_cast<std::uint16_t>(sol.hqp_iterations);
  static_assert(kNumJoints == wbc::kNumJoints, "the loop and the controller drive the same robot");
  for (int j = 0; j < kNumJoints; ++j)
    out.setpoints[static_cast<std::size_t>(j)] = cmd_.joint[static_cast<std::size_t>(j)];
  for (int k = 0; k < kNumLegs; ++k) {
    for (int a = 0; a < 3; ++a) {
      out.contact_force[static_cast<std::size_t>(k)][static_cast<std::size_t>(a)] =
          sol.force[static_cast<std::size_t>(k)](a);
    }
  }
}

template class WbcStandController<float>;
template class WbcStandController<double>;

}  // namespace hqpctl::firmware
