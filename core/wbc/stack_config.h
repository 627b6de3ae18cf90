#pragma once
// The priority stack as configuration: which tasks sit on which level, with which weight inside
// the level. Users reorder and regroup levels (the paper compared "interaction over CoM" with
// "CoM over interaction"); the controller only requires that each task appears at most once.
#include <cstdint>

#include "core/wbc/wbc_dims.h"

namespace hqpctl::wbc {

enum class TaskKind : std::uint8_t {
  kDynamics = 0,         // floating-base rows of the equations of motion (6 equalities)
  kTorqueLimits = 1,     // tau_min <= tau(u_dot, f) <= tau_max (12 two-sided inequalities)
  kFriction = 2,         // friction pyramid + f_min <= f_n <= f_max, per stance foot (5 each)
  kStanceFeet = 3,       // stance feet do not accelerate (3 equalities per stance foot)
  kSwingFeet = 4,        // swing feet track their reference (3 equalities per swing foot)
  kBasePosition = 5,     // base position PD (3 equalities)
  kBaseOrientation = 6,  // base orientation PD on SO(3) (3 equalities)
  kPosture = 7,          // joint posture PD (12 equalities)
  kRegularization = 8,   // small u_dot and small f (18 + 3 per stance foot equalities)
};
inline constexpr int kNumTaskKinds = 9;

const char* to_string(TaskKind kind);

struct TaskEntry {
  TaskKind kind = TaskKind::kRegularization;
  // Weight of this task's rows inside its level (the weighted approach within one priority).
  // Rows are scaled by sqrt(weight), so the level minimizes sum weight * ||residual||^2.
  float weight = 1.0f;
};

struct LevelConfig {
  std::uint8_t num_tasks = 0;
  TaskEntry tasks[kMaxTasksPerLevel]{};
};

struct StackConfig {
  std::uint8_t num_levels = 0;
  LevelConfig levels[kMaxLevels]{};

  /// Appends a task to level `level` (levels are created as needed). False when full.
  bool add(int level, TaskKind kind, float weight = 1.0f);
  /// True when non-empty, within capacity, every task at most once and weights finite >= 0.
  bool valid() const;
  /// Default: [dynamics, torque limits, friction] > [stance feet, swing feet] >
  /// [base position, base orientation] > [posture] > [regularization] (see stack_config.cpp
  /// for why regularization has its own level).
  static StackConfig default_stack();
};

}  // namespace hqpctl::wbc
