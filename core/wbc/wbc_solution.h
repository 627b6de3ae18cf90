#pragma once
// What one WBC step computed, beyond the drive commands: the HQP solution and per-level
// diagnostics (how well each priority level was met; a lower level "giving way" shows up here).
#include <Eigen/Core>
#include <array>

#include "core/wbc/wbc_dims.h"
#include "core/wbc/wbc_status.h"

namespace hqpctl::wbc {

template <typename Scalar>
struct LevelReport {
  int eq_rows = 0;
  int ineq_rows = 0;
  Scalar eq_residual_sq = Scalar(0);     // ||A_p x - b_p||^2 (weighted rows)
  Scalar ineq_violation_sq = Scalar(0);  // ||w_p||^2: how far this level's inequalities give way
  int iterations = 0;                    // solver iterations spent on this level
  int status = 0;                        // the HQP's per-level status code (0 = optimal)
};

template <typename Scalar>
struct WbcSolution {
  using Vec3 = Eigen::Matrix<Scalar, 3, 1>;
  WbcStatus status = WbcStatus::kNotConfigured;
  Eigen::Matrix<Scalar, kNv, 1> u_dot = Eigen::Matrix<Scalar, kNv, 1>::Zero();
  /// Contact force on each foot, world frame [N]; exactly zero for swing feet.
  std::array<Vec3, kNumFeet> force{Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};
  /// Joint torques tau = M_a u_dot + h_a - J_a^T f [N m] (before any clamping).
  Eigen::Matrix<Scalar, kNumJoints, 1> tau = Eigen::Matrix<Scalar, kNumJoints, 1>::Zero();
  int num_vars = 0;
  int num_levels = 0;
  std::array<LevelReport<Scalar>, kMaxLevels> levels{};
  int hqp_iterations = 0;  // total over levels
  int hqp_status = 0;      // hqp::Status of the last solve (0 = optimal), to tell why a step failed
};

}  // namespace hqpctl::wbc
