// Physical-consistency tasks: floating-base dynamics, torque limits, friction pyramid.
#include <cmath>

#include "core/wbc/tasks/tasks.h"

namespace hqpctl::wbc {

template <typename Scalar>
Eigen::Matrix<Scalar, 3, 3> contact_frame(const Eigen::Matrix<Scalar, 3, 1>& normal) {
  using Vec3 = Eigen::Matrix<Scalar, 3, 1>;
  Scalar nn = normal.norm();
  const Vec3 n = (nn > Scalar(1e-9) && std::isfinite(nn)) ? Vec3(normal / nn) : Vec3::UnitZ();
  // First tangent: world x projected onto the contact plane (world y if x is nearly normal).
  Vec3 seed = std::abs(n.x()) < Scalar(0.9) ? Vec3::UnitX() : Vec3::UnitY();
  Vec3 t1 = (seed - seed.dot(n) * n).normalized();
  Vec3 t2 = n.cross(t1);
  Eigen::Matrix<Scalar, 3, 3> F;
  F.col(0) = t1;
  F.col(1) = t2;
  F.col(2) = n;
  return F;
}

template <typename Scalar>
WbcStatus write_dynamics(const TaskInput<Scalar>& in, Scalar sqrt_w, StackRows<Scalar>& rows) {
  const int r = rows.add_eq(6);
  if (r < 0) return WbcStatus::kCapacityExceeded;
  const auto& m = *in.model;
  rows.A.template block<6, kNv>(r, 0) = sqrt_w * m.M.template topRows<6>();
  for (int k = 0; k < kNumFeet; ++k) {
    const int c = in.force_col[k];
    if (c < 0) continue;
    // J_u^T: (6 x 3) = first 6 columns of the 3 x 18 foot Jacobian, transposed.
    rows.A.template block<6, 3>(r, c) = -sqrt_w * m.J_foot[k].template leftCols<6>().transpose();
  }
  rows.b.template segment<6>(r) = -sqrt_w * m.h.template head<6>();
  return WbcStatus::kOk;
}

template <typename Scalar>
WbcStatus write_torque_limits(const TaskInput<Scalar>& in, Scalar sqrt_w, StackRows<Scalar>& rows) {
  const int r = rows.add_ineq(kNumJoints);
  if (r < 0) return WbcStatus::kCapacityExceeded;
  const auto& m = *in.model;
  rows.C.template block<kNumJoints, kNv>(r, 0) = sqrt_w * m.M.template bottomRows<kNumJoints>();
  for (int k = 0; k < kNumFeet; ++k) {
    const int c = in.force_col[k];
    if (c < 0) continue;
    rows.C.template block<kNumJoints, 3>(r, c) = -sqrt_w * m.J_foot[k].template rightCols<kNumJoints>().transpose();
  }
  const auto h_a = m.h.template tail<kNumJoints>();
  rows.lower.template segment<kNumJoints>(r) = sqrt_w * (-in.options->tau_max - h_a);
  rows.upper.template segment<kNumJoints>(r) = sqrt_w * (in.options->tau_max - h_a);
  return WbcStatus::kOk;
}

template <typename Scalar>
WbcStatus write_friction(const TaskInput<Scalar>& in, Scalar sqrt_w, StackRows<Scalar>& rows) {
  const auto& o = *in.options;
  for (int k = 0; k < kNumFeet; ++k) {
    const int c = in.force_col[k];
    if (c < 0) continue;
    const int r = rows.add_ineq(5);
    if (r < 0) return WbcStatus::kCapacityExceeded;
    const Eigen::Matrix<Scalar, 3, 3> F = contact_frame<Scalar>(in.contacts->normal[k]);
    const Eigen::Matrix<Scalar, 3, 1> n = F.col(2);
    for (int t = 0; t < 2; ++t) {
      const Eigen::Matrix<Scalar, 3, 1> tt = F.col(t);
      // t.f - mu n.f <= 0   and   t.f + mu n.f >= 0   <=>   |t.f| <= mu n.f
      rows.C.template block<1, 3>(r + 2 * t, c) = sqrt_w * (tt - o.mu * n).transpose();
      rows.upper(r + 2 * t) = Scalar(0);
      rows.C.template block<1, 3>(r + 2 * t + 1, c) = sqrt_w * (tt + o.mu * n).transpose();
      rows.lower(r + 2 * t + 1) = Scalar(0);
    }
    Scalar scale = in.contacts->load_scale[k];
    scale = scale < Scalar(0) ? Scalar(0) : (scale > Scalar(1) ? Scalar(1) : scale);
    const Scalar fmax = scale * o.f_max;
    const Scalar fmin = o.f_min < fmax ? o.f_min : fmax;  // an unloading foot may go below f_min
    rows.C.template block<1, 3>(r + 4, c) = sqrt_w * n.transpose();
    rows.lower(r + 4) = sqrt_w * fmin;
    rows.upper(r + 4) = sqrt_w * fmax;
  }
  return WbcStatus::kOk;
}

#define HQPCTL_WBC_INSTANTIATE(S)                                                   \
  template Eigen::Matrix<S, 3, 3> contact_frame<S>(const Eigen::Matrix<S, 3, 1>&);  \
  template WbcStatus write_dynamics<S>(const TaskInput<S>&, S, StackRows<S>&);      \
  template WbcStatus write_torque_limits<S>(const TaskInput<S>&, S, StackRows<S>&); \
  template WbcStatus write_friction<S>(const TaskInput<S>&, S, StackRows<S>&);
HQPCTL_WBC_INSTANTIATE(float)
HQPCTL_WBC_INSTANTIATE(double)
#undef HQPCTL_WBC_INSTANTIATE

}  // namespace hqpctl::wbc
