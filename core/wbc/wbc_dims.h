#pragma once
// Dimensions of the quadruped whole-body controller: compile-time capacities. The robot is fixed
// (a floating base, 4 legs x 3 joints, point feet); the number of stance feet is a runtime count.
#include "core/model/robots/quadruped.h"

namespace hqpctl::wbc {

inline constexpr int kNumJoints = model::robots::Quadruped::kNumJoints;  // 4 legs x 3
inline constexpr int kNumFeet = 4;                                       // point feet, 3D force each
inline constexpr int kNv = 6 + kNumJoints;                               // generalized velocities u = [v_W, w_B, qd]
inline constexpr int kNq = 7 + kNumJoints;                               // q = [p_W, quat (w,x,y,z), q_j]
inline constexpr int kMaxVars = kNv + 3 * kNumFeet;                      // x = [u_dot; f of each stance foot]

// Capacity of the level cascade. Every task appears at most once in a stack, so the rows of all
// levels together are bounded by the sum over tasks, whatever the grouping: the rows live in one
// pool and levels are ranges of it.
inline constexpr int kMaxLevels = 6;
inline constexpr int kMaxTasksPerLevel = 9;
// Equality rows: dynamics 6 + feet 3*4 + base 6 + posture 12 + regularization (18 + 12).
inline constexpr int kMaxEqRows = 6 + 3 * kNumFeet + 6 + kNumJoints + kMaxVars;
// Two-sided inequality rows: torque limits 12 + friction 5 per foot (4 pyramid faces, 1 normal).
inline constexpr int kMaxIneqRows = kNumJoints + 5 * kNumFeet;

}  // namespace hqpctl::wbc
