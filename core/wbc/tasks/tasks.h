#pragma once
// The task library. Each task appends its rows to the current level of a StackRows pool, scaled
// by sqrt(weight), and returns kCapacityExceeded if they do not fit. Derivations in README.md.
#include "core/wbc/stack_config.h"
#include "core/wbc/stack_rows.h"
#include "core/wbc/tasks/task_input.h"
#include "core/wbc/wbc_status.h"

namespace hqpctl::wbc {

/// Floating-base rows of the EoM: M_u u_dot - J_u^T f = -h_u (6 equalities).
template <typename Scalar>
WbcStatus write_dynamics(const TaskInput<Scalar>& in, Scalar sqrt_w, StackRows<Scalar>& rows);

/// -tau_max - h_a <= M_a u_dot - J_a^T f <= tau_max - h_a (12 two-sided inequalities).
template <typename Scalar>
WbcStatus write_torque_limits(const TaskInput<Scalar>& in, Scalar sqrt_w, StackRows<Scalar>& rows);

/// Per stance foot, in its contact frame (t1, t2, n): |t_i . f| <= mu n . f, and
/// f_min <= n . f <= load_scale * f_max (5 inequalities per stance foot).
template <typename Scalar>
WbcStatus write_friction(const TaskInput<Scalar>& in, Scalar sqrt_w, StackRows<Scalar>& rows);

/// Stance feet do not accelerate: J u_dot = -Jdot u - stance_kd J u (3 per stance foot).
template <typename Scalar>
WbcStatus write_stance_feet(const TaskInput<Scalar>& in, Scalar sqrt_w, StackRows<Scalar>& rows);

/// Swing feet track r_des: J u_dot + Jdot u = r''_des + kd (r'_des - J u) + kp (r_des - r).
template <typename Scalar>
WbcStatus write_swing_feet(const TaskInput<Scalar>& in, Scalar sqrt_w, StackRows<Scalar>& rows);

/// Base position: p'' = a_des + kd (v_des - v) + kp (p_des - p) (3 equalities on u_dot[0:3]).
template <typename Scalar>
WbcStatus write_base_position(const TaskInput<Scalar>& in, Scalar sqrt_w, StackRows<Scalar>& rows);

/// Base orientation in the body frame: w_B' = R^T alpha_des + kd (R^T w_des - w_B)
/// + kp log(R^T R_des) (3 equalities on u_dot[3:6]).
template <typename Scalar>
WbcStatus write_base_orientation(const TaskInput<Scalar>& in, Scalar sqrt_w, StackRows<Scalar>& rows);

/// Joint posture: q_j'' = kp (q_des - q) + kd (qd_des - qd) (12 equalities).
template <typename Scalar>
WbcStatus write_posture(const TaskInput<Scalar>& in, Scalar sqrt_w, StackRows<Scalar>& rows);

/// Regularization: u_dot = 0 and s f = 0 (s = force_regularization_scale).
template <typename Scalar>
WbcStatus write_regularization(const TaskInput<Scalar>& in, Scalar sqrt_w, StackRows<Scalar>& rows);

/// Dispatch by kind; records which rows the task wrote in rows.*_task_*.
template <typename Scalar>
WbcStatus write_task(TaskKind kind, const TaskInput<Scalar>& in, Scalar sqrt_w, StackRows<Scalar>& rows);

/// Orthonormal contact frame (t1, t2, n) from a normal (need not be unit): columns of the result.
template <typename Scalar>
Eigen::Matrix<Scalar, 3, 3> contact_frame(const Eigen::Matrix<Scalar, 3, 1>& normal);

}  // namespace hqpctl::wbc
