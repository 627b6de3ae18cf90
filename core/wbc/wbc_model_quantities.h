#pragma once
// Everything the tasks need from rigid-body dynamics, as plain fixed-size data. The task library
// depends on this struct only, not on core/model: an adapter (model_adapter.h) fills it from
// core/model on the target; host tests may fill it from MuJoCo as an independent oracle.
//
// Equations of motion with point contacts (all with respect to u = [v_W, w_B, qd]):
//   M(q) u_dot + h(q, u) = S^T tau + sum_i J_i^T f_i,      S = [0_{12x6} I_12]
// f_i is the world-frame force the ground exerts on foot i at its contact point.
#include <Eigen/Core>
#include <array>

#include "core/wbc/wbc_dims.h"

namespace hqpctl::wbc {

template <typename Scalar>
struct WbcModelQuantities {
  using Vec3 = Eigen::Matrix<Scalar, 3, 1>;
  /// Joint-space inertia (including motor armature on the joint diagonal).
  Eigen::Matrix<Scalar, kNv, kNv> M = Eigen::Matrix<Scalar, kNv, kNv>::Identity();
  /// Nonlinear effects: Coriolis, centrifugal, gravity, minus modelled passive forces (damping).
  Eigen::Matrix<Scalar, kNv, 1> h = Eigen::Matrix<Scalar, kNv, 1>::Zero();
  /// World-aligned translational Jacobian of each foot's contact point: r_dot_i = J_i u.
  std::array<Eigen::Matrix<Scalar, 3, kNv>, kNumFeet> J_foot{};
  /// Bias acceleration of each contact point: r_ddot_i = J_i u_dot + Jdot_u_i.
  std::array<Vec3, kNumFeet> Jdot_u_foot{};
  /// World position of each contact point.
  std::array<Vec3, kNumFeet> foot_pos{};
  /// Total mass (used for the nominal force scale and by tests).
  Scalar total_mass = Scalar(0);
};

}  // namespace hqpctl::wbc
