#include "core/wbc/stack_config.h"

#include <cmath>

namespace hqpctl::wbc {

const char* to_string(TaskKind kind) {
  switch (kind) {
    case TaskKind::kDynamics:
      return "dynamics";
    case TaskKind::kTorqueLimits:
      return "torque_limits";
    case TaskKind::kFriction:
      return "friction";
    case TaskKind::kStanceFeet:
      return "stance_feet";
    case TaskKind::kSwingFeet:
      return "swing_feet";
    case TaskKind::kBasePosition:
      return "base_position";
    case TaskKind::kBaseOrientation:
      return "base_orientation";
    case TaskKind::kPosture:
      return "posture";
    case TaskKind::kRegularization:
      return "regularization";
  }
  return "unknown";
}

bool StackConfig::add(int level, TaskKind kind, float weight) {
  if (level < 0 || level >= kMaxLevels) return false;
  while (num_levels <= level) {
    levels[num_levels].num_tasks = 0;
    ++num_levels;
  }
  LevelConfig& l = levels[level];
  if (l.num_tasks >= kMaxTasksPerLevel) return false;
  l.tasks[l.num_tasks] = TaskEntry{kind, weight};
  ++l.num_tasks;
  return true;
}

bool StackConfig::valid() const {
  if (num_levels == 0 || num_levels > kMaxLevels) return false;
  bool seen[kNumTaskKinds] = {};
  int total = 0;
  for (int p = 0; p < num_levels; ++p) {
    const LevelConfig& l = levels[p];
    if (l.num_tasks > kMaxTasksPerLevel) return false;
    for (int t = 0; t < l.num_tasks; ++t) {
      const int k = static_cast<int>(l.tasks[t].kind);
      if (k < 0 || k >= kNumTaskKinds || seen[k]) return false;
      const float w = l.tasks[t].weight;
      if (!std::isfinite(w) || w < 0.0f) return false;
      seen[k] = true;
      ++total;
    }
  }
  return total > 0;
}

StackConfig StackConfig::default_stack() {
  StackConfig s;
  s.add(0, TaskKind::kDynamics);
  s.add(0, TaskKind::kTorqueLimits);
  s.add(0, TaskKind::kFriction);
  s.add(1, TaskKind::kStanceFeet);
  s.add(1, TaskKind::kSwingFeet);
  s.add(2, TaskKind::kBasePosition);
  s.add(2, TaskKind::kBaseOrientation);
  s.add(3, TaskKind::kPosture);
  // Regularization on its own, last level (not weighted inside the posture level): with 4
  // stance feet u_dot is fixed by the levels above, and the posture rows projected into the
  // remaining freedom are pure rounding noise. In float that noise outweighs 1e-4-weighted
  // regularization rows, and the internal contact forces came out at the friction corners
  // (20 N off, measured); a level of its own decides them exactly in float and double.
  s.add(4, TaskKind::kRegularization);
  return s;
}

}  // namespace hqpctl::wbc
