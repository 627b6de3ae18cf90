#include "hal/mit/mit_limits.h"

#include <cmath>

namespace hqpctl::hal {
namespace {
MitLimitsStatus check_range(float lo, float hi) {
  if (!std::isfinite(lo) || !std::isfinite(hi)) return MitLimitsStatus::kNonFinite;
  if (!(lo < hi)) return MitLimitsStatus::kEmptyRange;
  const float width = hi - lo;
  if (!std::isfinite(width)) return MitLimitsStatus::kRangeOverflow;
  if (!(width > 0.0f)) return MitLimitsStatus::kEmptyRange;  // lo < hi but the difference flushed to 0
  return MitLimitsStatus::kOk;
}
MitLimits make(float v, float t) {
  MitLimits l;
  l.v_min = -v;
  l.v_max = v;
  l.t_min = -t;
  l.t_max = t;
  return l;
}
}  // namespace

MitLimitsStatus check_mit_limits(const MitLimits& l) {
  MitLimitsStatus s = check_range(l.p_min, l.p_max);
  if (s == MitLimitsStatus::kOk) s = check_range(l.v_min, l.v_max);
  if (s == MitLimitsStatus::kOk) s = check_range(l.kp_min, l.kp_max);
  if (s == MitLimitsStatus::kOk) s = check_range(l.kd_min, l.kd_max);
  if (s == MitLimitsStatus::kOk) s = check_range(l.t_min, l.t_max);
  if (s != MitLimitsStatus::kOk) return s;
  if (!std::isfinite(l.temperature_offset_c)) return MitLimitsStatus::kNonFinite;
  if (l.kp_min < 0.0f || l.kd_min < 0.0f) return MitLimitsStatus::kNegativeGain;
  return MitLimitsStatus::kOk;
}

MitLimits mit_limits_for(MitDriveModel model) {
  switch (model) {
    case MitDriveModel::kAk80_6_V2:
      return make(76.0f, 12.0f);
    case MitDriveModel::kAk10_9_V2:
      return make(50.0f, 65.0f);
    case MitDriveModel::kAk60_6_V2:
      return make(45.0f, 15.0f);
    case MitDriveModel::kAk70_10:
      return make(50.0f, 25.0f);
    case MitDriveModel::kMiniCheetah:
      return make(65.0f, 18.0f);
    case MitDriveModel::kAk80_6_V2_Belt1_5:
      return make(76.0f, 18.0f);
  }
  return MitLimits{};
}

}  // namespace hqpctl::hal
