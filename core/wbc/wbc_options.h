#pragma once
// Tunable parameters of the whole-body controller, with defaults for a 12-15 kg quadruped with
// AK80-6-class drives. Comments say why a default is what it is.
#include <Eigen/Core>

#include "core/wbc/wbc_dims.h"

namespace hqpctl::wbc {

template <typename Scalar>
struct WbcOptions {
  using Vec3 = Eigen::Matrix<Scalar, 3, 1>;
  /// Control period [s]: integrates u_dot into q_des / qd_des for the drives.
  Scalar dt = Scalar(1e-3);

  // --- contact model ---
  /// Friction coefficient of the pyramid |f_t| <= mu f_n (per tangent). The pyramid's corners
  /// reach mu*sqrt(2): pass a conservative mu (rubber on floor ~0.8; 0.6 leaves margin).
  Scalar mu = Scalar(0.6);
  /// Minimum normal force of a stance foot [N]: keeps the foot loaded so it does not lift off
  /// under model error (the paper's f_min).
  Scalar f_min = Scalar(3);
  /// Maximum normal force of a stance foot [N] (scaled by ContactSchedule::load_scale).
  Scalar f_max = Scalar(300);

  // --- actuators ---
  /// Symmetric joint torque limit [N m] per joint (tau_min = -tau_max).
  Eigen::Matrix<Scalar, kNumJoints, 1> tau_max = Eigen::Matrix<Scalar, kNumJoints, 1>::Constant(Scalar(18));

  // --- task gains (accelerations = PD on errors) ---
  // Base: ~ 4-5 Hz closed-loop bandwidth with critical damping (kd = 2 sqrt(kp)); fast enough
  // to reject pushes, slow enough for the 1 ms loop and drive latency.
  Vec3 base_position_kp = Vec3::Constant(Scalar(400));
  Vec3 base_position_kd = Vec3::Constant(Scalar(40));
  Vec3 base_orientation_kp = Vec3::Constant(Scalar(400));
  Vec3 base_orientation_kd = Vec3::Constant(Scalar(40));
  // Swing feet: stiffer than the base, the leg is light.
  Scalar swing_kp = Scalar(900);
  Scalar swing_kd = Scalar(60);
  /// Damps residual velocity of stance feet (J u_dot = -Jdot u - kd J u): 0 = rigid-contact ideal.
  Scalar stance_kd = Scalar(0);
  Scalar posture_kp = Scalar(100);
  Scalar posture_kd = Scalar(20);
  /// Regularization: force rows are scaled by this (1 N ~ 0.01 m/s^2), so the level trades
  /// accelerations against forces in comparable units for a ~15 kg robot.
  Scalar force_regularization_scale = Scalar(1e-2);

  // --- drive commands ---
  /// Joint-level impedance sent with tau_ff; q_des/qd_des integrate the HQP's joint
  /// accelerations over dt. Small gains: the WBC's torques do the work, the drive's PD only
  /// smooths over one period of latency.
  Scalar joint_kp = Scalar(0);
  Scalar joint_kd = Scalar(0.2);
  /// Damping gain used when the step fails (tau_ff = 0, kp = 0, kd = this).
  Scalar fallback_kd = Scalar(1.0);
};

}  // namespace hqpctl::wbc
