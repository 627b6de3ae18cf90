#include "hal/mit/mit_limits.h"

#include <cmath>

namespace hqpctl::hal {
namespace {
bool range_ok(float lo, float hi) { return std::isfinite(lo) && std::isfinite(hi) && lo < hi; }
MitLimits make(float v, float t) {
  MitLimits l;
  l.v_min = -v;
  l.v_max = v;
  l.t_min = -t;
  l.t_max = t;
  return l;
}
}  // namespace

bool mit_limits_valid(const MitLimits& l) {
  return range_ok(l.p_min, l.p_max) && range_ok(l.v_min, l.v_max) && range_ok(l.kp_min, l.kp_max) &&
         range_ok(l.kd_min, l.kd_max) && range_ok(l.t_min, l.t_max) && std::isfinite(l.temperature_offset_c);
}

MitLimits mit_limits_for(MitDriveModel model) {
  switch (model) {
    case MitDriveModel::kAk80_6_V2: return make(76.0f, 12.0f);
    case MitDriveModel::kAk10_9_V2: return make(50.0f, 65.0f);
    case MitDriveModel::kAk60_6_V2: return make(45.0f, 15.0f);
    case MitDriveModel::kAk70_10: return make(50.0f, 25.0f);
    case MitDriveModel::kMiniCheetah: return make(65.0f, 18.0f);
  }
  return MitLimits{};
}

}  // namespace hqpctl::hal
