#pragma once
// Configuration of the passivity-based multi-contact balancing controller (Henze et al., see
// README.md in this folder): task compliances, the task hierarchy (the paper's Table I) and
// the options. Everything is a value; nothing here allocates.
#include <cstdint>
#include <cmath>
#include <limits>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace hqpctl::wbc::passivity {

/// The tasks of the paper: balancing contacts (J_bal, F_bal^cmd from the distribution QP),
/// the CoM frame compliance (J_c, F_c^cpl), the interaction end-effector compliances
/// (J_int, F_int^cpl) and the joint posture compliance (J_pose, tau_pose^cpl).
enum class TaskKind : std::uint8_t { kBalance = 0, kCom = 1, kInteraction = 2, kPosture = 3 };

constexpr std::uint8_t task_bit(TaskKind k) { return static_cast<std::uint8_t>(1u << static_cast<unsigned>(k)); }

/// The paper's Table I.
enum class HierarchyPreset : std::uint8_t {
  kIntOverCom = 0,      ///< 1: bal, 2: int, 3: CoM, 4: pose   (eq. (4) of the paper)
  kComOverInt = 1,      ///< 1: bal, 2: CoM, 3: int, 4: pose
  kConfinedSpaces = 2,  ///< 1: bal, 2: CoM + int, 3: pose
};

/// Task hierarchy as a value: level l (0 = highest priority) holds the tasks whose bits are set
/// in level_tasks[l]. Rules (checked by valid()): balancing alone on level 0 (N_1 = I, the
/// distribution QP owns those columns of Xi), every task on exactly one level.
struct Hierarchy {
  static constexpr int kMaxLevels = 4;
  int num_levels = 0;
  std::uint8_t level_tasks[kMaxLevels] = {0, 0, 0, 0};

  static constexpr Hierarchy preset(HierarchyPreset p) {
    Hierarchy h;
    const std::uint8_t bal = task_bit(TaskKind::kBalance), com = task_bit(TaskKind::kCom);
    const std::uint8_t in = task_bit(TaskKind::kInteraction), pose = task_bit(TaskKind::kPosture);
    switch (p) {
      case HierarchyPreset::kIntOverCom:
        h.num_levels = 4;
        h.level_tasks[0] = bal;
        h.level_tasks[1] = in;
        h.level_tasks[2] = com;
        h.level_tasks[3] = pose;
        break;
      case HierarchyPreset::kComOverInt:
        h.num_levels = 4;
        h.level_tasks[0] = bal;
        h.level_tasks[1] = com;
        h.level_tasks[2] = in;
        h.level_tasks[3] = pose;
        break;
      case HierarchyPreset::kConfinedSpaces:
        h.num_levels = 3;
        h.level_tasks[0] = bal;
        h.level_tasks[1] = static_cast<std::uint8_t>(com | in);
        h.level_tasks[2] = pose;
        break;
    }
    return h;
  }
  constexpr bool valid() const {
    if (num_levels < 1 || num_levels > kMaxLevels) return false;
    if (level_tasks[0] != task_bit(TaskKind::kBalance)) return false;
    unsigned seen = 0;
    for (int l = 0; l < num_levels; ++l) {
      if ((seen & level_tasks[l]) != 0u || level_tasks[l] == 0u || level_tasks[l] > 15u) return false;
      seen |= level_tasks[l];
    }
    return true;
  }
};

/// 6-D Cartesian compliance (diagonal, in world axes): wrench
///   F = [K_t (x - x_d) + D_t (xdot - xdot_d);  K_r log(R R_d^T) + D_r (omega - omega_d)].
template <class T>
struct CartesianGains {
  Eigen::Matrix<T, 3, 1> k_lin = Eigen::Matrix<T, 3, 1>::Zero();  ///< N/m
  Eigen::Matrix<T, 3, 1> d_lin = Eigen::Matrix<T, 3, 1>::Zero();  ///< N s/m
  Eigen::Matrix<T, 3, 1> k_ang = Eigen::Matrix<T, 3, 1>::Zero();  ///< N m/rad
  Eigen::Matrix<T, 3, 1> d_ang = Eigen::Matrix<T, 3, 1>::Zero();  ///< N m s/rad
};

/// Desired pose and twist of a Cartesian task (world axes; the CoM frame: position = CoM,
/// orientation = the base/hip orientation).
template <class T>
struct CartesianReference {
  Eigen::Matrix<T, 3, 1> position = Eigen::Matrix<T, 3, 1>::Zero();
  Eigen::Quaternion<T> orientation = Eigen::Quaternion<T>::Identity();
  Eigen::Matrix<T, 3, 1> velocity = Eigen::Matrix<T, 3, 1>::Zero();
  Eigen::Matrix<T, 3, 1> angular_velocity = Eigen::Matrix<T, 3, 1>::Zero();
};

/// An interaction end effector: a named robot frame with a 6-D pose compliance.
template <class T>
struct InteractionSpec {
  int frame = -1;
  CartesianGains<T> gains;
};

template <class T>
struct PassivityOptions {
  /// CoM frame compliance (translational at the CoM, rotational of the base orientation).
  CartesianGains<T> com_gains;
  /// Joint posture compliance tau_pose = k (q - q_d) + d qdot (same for every joint; per-joint
  /// scaling by posture_scale[] in the controller).
  T posture_k = T(20);
  T posture_d = T(2);
  /// Relative rank tolerance of the null-space bases: a row of J_l Z_l^T whose remaining norm
  /// after pivoting is <= rank_tol * |row of J_l| is dependent on the higher levels.
  /// Default sqrt(eps) * 10: 1.5e-7 (double), 3.5e-3 (float).
  T rank_tol = T(10) * static_cast<T>(std::sqrt(std::numeric_limits<T>::epsilon()));
  /// Damping gain of the safe command when a step fails (tau = -kd qdot, as core/wbc).
  T fallback_kd = T(1);
};

}  // namespace hqpctl::wbc::passivity
