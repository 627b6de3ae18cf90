// Motion tasks: stance and swing feet, base pose, posture, regularization.
#include "core/wbc/so3.h"
#include "core/wbc/tasks/tasks.h"

namespace hqpctl::wbc {

template <typename Scalar>
WbcStatus write_stance_feet(const TaskInput<Scalar>& in, Scalar sqrt_w, StackRows<Scalar>& rows) {
  const auto& m = *in.model;
  for (int k = 0; k < kNumFeet; ++k) {
    if (!in.contacts->stance[k]) continue;
    const int r = rows.add_eq(3);
    if (r < 0) return WbcStatus::kCapacityExceeded;
    // r'' = J u_dot + Jdot u = -kd r'  (r' = J u; kd = 0: the rigid-contact ideal r'' = 0)
    rows.A.template block<3, kNv>(r, 0) = sqrt_w * m.J_foot[k];
    rows.b.template segment<3>(r) = -sqrt_w * (m.Jdot_u_foot[k] + in.options->stance_kd * (m.J_foot[k] * in.state->u));
  }
  return WbcStatus::kOk;
}

template <typename Scalar>
WbcStatus write_swing_feet(const TaskInput<Scalar>& in, Scalar sqrt_w, StackRows<Scalar>& rows) {
  const auto& m = *in.model;
  const auto& o = *in.options;
  for (int k = 0; k < kNumFeet; ++k) {
    if (in.contacts->stance[k]) continue;
    const int r = rows.add_eq(3);
    if (r < 0) return WbcStatus::kCapacityExceeded;
    const auto& ref = in.refs->feet[k];
    const Eigen::Matrix<Scalar, 3, 1> vel = m.J_foot[k] * in.state->u;
    // r'' = J u_dot + Jdot u (differentiate r' = J u): the slides' "- Jdot u" has the wrong sign.
    const Eigen::Matrix<Scalar, 3, 1> acc_cmd =
        ref.acceleration + o.swing_kd * (ref.velocity - vel) + o.swing_kp * (ref.position - m.foot_pos[k]);
    rows.A.template block<3, kNv>(r, 0) = sqrt_w * m.J_foot[k];
    rows.b.template segment<3>(r) = sqrt_w * (acc_cmd - m.Jdot_u_foot[k]);
  }
  return WbcStatus::kOk;
}

template <typename Scalar>
WbcStatus write_base_position(const TaskInput<Scalar>& in, Scalar sqrt_w, StackRows<Scalar>& rows) {
  const int r = rows.add_eq(3);
  if (r < 0) return WbcStatus::kCapacityExceeded;
  const auto& o = *in.options;
  const auto& ref = in.refs->base;
  // q[0:3] integrates u[0:3] (world-frame velocity of the base origin), so p'' = u_dot[0:3].
  const Eigen::Matrix<Scalar, 3, 1> p = in.state->q.template head<3>();
  const Eigen::Matrix<Scalar, 3, 1> v = in.state->u.template head<3>();
  const Eigen::Matrix<Scalar, 3, 1> acc = ref.acceleration + o.base_position_kd.cwiseProduct(ref.velocity - v) +
                                          o.base_position_kp.cwiseProduct(ref.position - p);
  for (int i = 0; i < 3; ++i) rows.A(r + i, i) = sqrt_w;
  rows.b.template segment<3>(r) = sqrt_w * acc;
  return WbcStatus::kOk;
}

template <typename Scalar>
WbcStatus write_base_orientation(const TaskInput<Scalar>& in, Scalar sqrt_w, StackRows<Scalar>& rows) {
  const int r = rows.add_eq(3);
  if (r < 0) return WbcStatus::kCapacityExceeded;
  const auto& o = *in.options;
  const auto& ref = in.refs->base;
  // u[3:6] = w_B. Since d/dt (R w_B) = R w_B' (the w x w term vanishes), the body-frame
  // derivative u_dot[3:6] is the world angular acceleration seen in the body: R^T alpha.
  const Eigen::Matrix<Scalar, 3, 3> Rt = in.base_orientation.toRotationMatrix().transpose();
  const Eigen::Matrix<Scalar, 3, 1> w = in.state->u.template segment<3>(3);
  const Eigen::Matrix<Scalar, 3, 1> e =
      orientation_error_body<Scalar>(in.base_orientation, ref.orientation.normalized());
  const Eigen::Matrix<Scalar, 3, 1> acc = Rt * ref.angular_acceleration +
                                          o.base_orientation_kd.cwiseProduct(Rt * ref.angular_velocity - w) +
                                          o.base_orientation_kp.cwiseProduct(e);
  for (int i = 0; i < 3; ++i) rows.A(r + i, 3 + i) = sqrt_w;
  rows.b.template segment<3>(r) = sqrt_w * acc;
  return WbcStatus::kOk;
}

template <typename Scalar>
WbcStatus write_posture(const TaskInput<Scalar>& in, Scalar sqrt_w, StackRows<Scalar>& rows) {
  const int r = rows.add_eq(kNumJoints);
  if (r < 0) return WbcStatus::kCapacityExceeded;
  const auto& o = *in.options;
  const auto q = in.state->q.template tail<kNumJoints>();
  const auto qd = in.state->u.template tail<kNumJoints>();
  for (int i = 0; i < kNumJoints; ++i) rows.A(r + i, 6 + i) = sqrt_w;
  rows.b.template segment<kNumJoints>(r) =
      sqrt_w * (o.posture_kp * (in.refs->joint_position - q) + o.posture_kd * (in.refs->joint_velocity - qd));
  return WbcStatus::kOk;
}

template <typename Scalar>
WbcStatus write_regularization(const TaskInput<Scalar>& in, Scalar sqrt_w, StackRows<Scalar>& rows) {
  const int n = in.nx;
  const int r = rows.add_eq(n);
  if (r < 0) return WbcStatus::kCapacityExceeded;
  const Scalar s = in.options->force_regularization_scale;
  for (int i = 0; i < n; ++i) rows.A(r + i, i) = sqrt_w * (i < kNv ? Scalar(1) : s);
  return WbcStatus::kOk;
}

template <typename Scalar>
WbcStatus write_task(TaskKind kind, const TaskInput<Scalar>& in, Scalar sqrt_w, StackRows<Scalar>& rows) {
  const int k = static_cast<int>(kind);
  const int eq0 = rows.num_eq;
  const int in0 = rows.num_ineq;
  WbcStatus s = WbcStatus::kInvalidStack;
  switch (kind) {
    case TaskKind::kDynamics:
      s = write_dynamics(in, sqrt_w, rows);
      break;
    case TaskKind::kTorqueLimits:
      s = write_torque_limits(in, sqrt_w, rows);
      break;
    case TaskKind::kFriction:
      s = write_friction(in, sqrt_w, rows);
      break;
    case TaskKind::kStanceFeet:
      s = write_stance_feet(in, sqrt_w, rows);
      break;
    case TaskKind::kSwingFeet:
      s = write_swing_feet(in, sqrt_w, rows);
      break;
    case TaskKind::kBasePosition:
      s = write_base_position(in, sqrt_w, rows);
      break;
    case TaskKind::kBaseOrientation:
      s = write_base_orientation(in, sqrt_w, rows);
      break;
    case TaskKind::kPosture:
      s = write_posture(in, sqrt_w, rows);
      break;
    case TaskKind::kRegularization:
      s = write_regularization(in, sqrt_w, rows);
      break;
  }
  if (k >= 0 && k < kNumTaskKinds) {
    rows.eq_task_begin[k] = eq0;
    rows.eq_task_count[k] = rows.num_eq - eq0;
    rows.ineq_task_begin[k] = in0;
    rows.ineq_task_count[k] = rows.num_ineq - in0;
  }
  return s;
}

#define HQPCTL_WBC_INSTANTIATE(S)                                                      \
  template WbcStatus write_stance_feet<S>(const TaskInput<S>&, S, StackRows<S>&);      \
  template WbcStatus write_swing_feet<S>(const TaskInput<S>&, S, StackRows<S>&);       \
  template WbcStatus write_base_position<S>(const TaskInput<S>&, S, StackRows<S>&);    \
  template WbcStatus write_base_orientation<S>(const TaskInput<S>&, S, StackRows<S>&); \
  template WbcStatus write_posture<S>(const TaskInput<S>&, S, StackRows<S>&);          \
  template WbcStatus write_regularization<S>(const TaskInput<S>&, S, StackRows<S>&);   \
  template WbcStatus write_task<S>(TaskKind, const TaskInput<S>&, S, StackRows<S>&);
HQPCTL_WBC_INSTANTIATE(float)
HQPCTL_WBC_INSTANTIATE(double)
#undef HQPCTL_WBC_INSTANTIATE

}  // namespace hqpctl::wbc
