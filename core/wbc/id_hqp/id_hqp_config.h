#pragma once
// Configuration of the inverse-dynamics HQP controller (README.md "Inverse-dynamics HQP for any
// robot"): task kinds, contact axes, statuses, options, and the constexpr capacity arithmetic.
// Everything is a value; nothing here allocates.
#include <cstdint>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/wbc/balance/contact.h"

namespace hqpctl::wbc::id_hqp {

/// Task kinds. Each writes a fixed number of equality rows (task_rows) on its level.
enum class TaskKind : std::uint8_t {
  kFramePosition = 0,     ///< 3 rows: origin of a frame (world axes)
  kFrameOrientation = 1,  ///< 3 rows: orientation of a frame (world axes)
  kFramePose = 2,         ///< 6 rows: both
  kCom = 3,               ///< 3 rows: centre of mass (world axes)
  kPosture = 4,           ///< n rows: every actuated joint
  kRegularization = 5,    ///< nx rows: u_dot = 0, sqrt(Q) s_f (F - F_def) = 0
};
inline constexpr int kNumTaskKinds = 6;

/// Equality rows of one task of this kind for a robot with nv velocities, n actuated joints and
/// nx decision variables (-1 for an unknown kind).
constexpr int task_rows(TaskKind kind, int n, int nx) {
  return kind == TaskKind::kFramePosition      ? 3
         : kind == TaskKind::kFrameOrientation ? 3
         : kind == TaskKind::kFramePose        ? 6
         : kind == TaskKind::kCom              ? 3
         : kind == TaskKind::kPosture          ? n
         : kind == TaskKind::kRegularization   ? nx
                                               : -1;
}

/// Axes the contact's wrench components are expressed in (the origin is always the frame's).
enum class ContactAxes : std::uint8_t {
  kFrame = 0,    ///< the frame's own axes (its z axis is the surface normal into the robot)
  kFlipped = 1,  ///< the frame turned by pi about its x axis: R diag(1, -1, -1) (the humanoid's
                 ///< knee pads and hands, whose site z points out of the pad)
  kWorld = 2,    ///< world axes at the frame origin (point feet on flat ground whose site turns
                 ///< with the shank)
};

enum class IdHqpStatus : std::uint8_t {
  kOk = 0,
  kInvalidInput = 1,      ///< NaN/Inf in q, v, references or gains; bad quaternion; bad frame
  kNotConfigured = 2,     ///< no task or contact configuration installed
  kCapacityExceeded = 3,  ///< the configuration needs more rows/columns than the capacities
  kModelFailed = 4,       ///< core/model returned an error
  kSolverFailed = 5,      ///< the HQP's first level is not optimal, or a non-finite solution
  /// Commands ARE valid: a level below the first did not reach its optimum; x is the optimum of
  /// the levels above it, so dynamics, torque limits and the contact model still hold.
  kLowerLevelNotOptimal = 6,
};
const char* to_string(IdHqpStatus s);

/// A contact of the controller: a Table II row (core/wbc/balance) and the axes of its components.
template <class T>
struct Contact {
  ContactSpec<T> spec;
  ContactAxes axes = ContactAxes::kFrame;
};

/// One task: kind, level (>= 1; level 0 is dynamics, torque limits and contacts), weight inside
/// its level, and PD gains (diagonal; position/linear then orientation/angular; the posture task
/// uses kp_lin(0), kd_lin(0) for every joint; regularization none).
template <class T>
struct Task {
  TaskKind kind = TaskKind::kRegularization;
  int level = 1;
  bool active = true;  ///< an inactive task writes no rows (e.g. a swing-foot task during stance)
  int frame = -1;      ///< kFramePosition / kFrameOrientation / kFramePose: frame index
  T weight = T(1);
  Eigen::Matrix<T, 3, 1> kp_lin = Eigen::Matrix<T, 3, 1>::Zero();
  Eigen::Matrix<T, 3, 1> kd_lin = Eigen::Matrix<T, 3, 1>::Zero();
  Eigen::Matrix<T, 3, 1> kp_ang = Eigen::Matrix<T, 3, 1>::Zero();
  Eigen::Matrix<T, 3, 1> kd_ang = Eigen::Matrix<T, 3, 1>::Zero();
};

/// Desired motion of a Cartesian task (world axes): the frame origin (or CoM) and orientation,
/// their velocities and feed-forward accelerations.
template <class T>
struct TaskReference {
  Eigen::Matrix<T, 3, 1> position = Eigen::Matrix<T, 3, 1>::Zero();
  Eigen::Quaternion<T> orientation = Eigen::Quaternion<T>::Identity();
  Eigen::Matrix<T, 3, 1> velocity = Eigen::Matrix<T, 3, 1>::Zero();
  Eigen::Matrix<T, 3, 1> angular_velocity = Eigen::Matrix<T, 3, 1>::Zero();
  Eigen::Matrix<T, 3, 1> acceleration = Eigen::Matrix<T, 3, 1>::Zero();
  Eigen::Matrix<T, 3, 1> angular_acceleration = Eigen::Matrix<T, 3, 1>::Zero();
};

template <class T>
struct IdHqpOptions {
  /// Control period [s]: q_des / qd_des integrate the joint accelerations over dt.
  T dt = T(1e-3);
  /// Contact rows J_c u_dot = -Jdot_c u - contact_kd J_c u: damps residual contact velocity
  /// (0 = the rigid-contact ideal, r_ddot = 0).
  T contact_kd = T(0);
  /// Force rows of the regularization task are scaled by this times sqrt(Q_i) of their contact:
  /// 1 N of force costs like force_scale m/s^2 of acceleration.
  T force_scale = T(1e-2);
  /// Force unit of the decision variables [N]: x holds F / force_unit, so that force and
  /// acceleration columns have comparable magnitudes in the level QPs (F ~ m g, u_dot ~ 1).
  /// <= 0 (the default): the robot's weight m |g|.
  T force_unit = T(0);
  /// Joint impedance sent with tau_ff (MIT mode); 0 = pure torque control.
  T joint_kp = T(0);
  T joint_kd = T(0);
  /// Damping gain of the safe command when a step fails (tau_ff = 0, kp = 0, kd = this).
  T fallback_kd = T(1);
};

/// Capacities of a controller from the robot (nv, n) and its compile-time contact and task
/// lists (kinds): the sums the HQP's storage needs. Never hand-summed.
struct Capacity {
  int nv = 0;
  int n = 0;
  int contacts = 0;
  int force_cols = 0;    ///< sum of contact_dim
  int contact_rows = 0;  ///< sum of contact_num_rows (inequalities (6))
  int nx = 0;            ///< nv + force_cols
  int tasks = 0;
  int task_rows = 0;  ///< sum of task_rows (with nx for the regularization)
  int levels = 0;     ///< 1 (dynamics, torques, contacts) + one per task at most
  int eq_rows = 0;    ///< 6 dynamics + force_cols contact motion + task_rows
  int ineq_rows = 0;  ///< n torque limits + contact_rows
  bool valid = false;
};

template <int NC, int NT>
constexpr Capacity capacity(int nv, int n, const ContactKind (&contacts)[NC], const TaskKind (&tasks)[NT]) {
  Capacity c;
  c.nv = nv;
  c.n = n;
  c.contacts = NC;
  c.valid = nv == n + 6;
  for (int k = 0; k < NC; ++k) {
    c.force_cols += contact_dim(contacts[k]);
    c.contact_rows += contact_num_rows(contacts[k]);
    c.valid = c.valid && contact_dim(contacts[k]) > 0;
  }
  c.nx = nv + c.force_cols;
  c.tasks = NT;
  for (int t = 0; t < NT; ++t) {
    const int r = task_rows(tasks[t], n, c.nx);
    c.valid = c.valid && r >= 0;
    c.task_rows += r;
  }
  c.levels = 1 + NT;
  c.eq_rows = 6 + c.force_cols + c.task_rows;
  c.ineq_rows = n + c.contact_rows;
  return c;
}

}  // namespace hqpctl::wbc::id_hqp
