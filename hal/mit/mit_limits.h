#pragma once
// Ranges of the MIT-mode fields. They are NOT part of the protocol: each drive model and
// firmware version scales the same 16/12-bit fields with its own ranges, so both sides must be
// configured with the same table (a mismatch silently scales everything wrong).
#include <cstdint>

namespace hqpctl::hal {

struct MitLimits {
  float p_min = -12.5f, p_max = 12.5f;   // position, rad (16 bit)
  float v_min = -76.0f, v_max = 76.0f;   // velocity, rad/s (12 bit)
  float kp_min = 0.0f, kp_max = 500.0f;  // stiffness, N*m/rad (12 bit)
  float kd_min = 0.0f, kd_max = 5.0f;    // damping, N*m*s/rad (12 bit)
  float t_min = -12.0f, t_max = 12.0f;   // torque, N*m (12 bit; also scales the reply's current field)
  // Temperature byte of the 8-byte reply: temperature_c = byte - temperature_offset_c.
  // Firmware-specific (some send plain degrees: set 0).
  float temperature_offset_c = 40.0f;
};

/// What is wrong with a limit set (the first problem found, fields in declaration order).
enum class MitLimitsStatus : std::uint8_t {
  kOk = 0,
  kNonFinite = 1,      // a bound or the temperature offset is NaN or +-Inf
  kEmptyRange = 2,     // min >= max (degenerate or reversed range): no code spacing exists
  kRangeOverflow = 3,  // max - min is not a finite float (e.g. -3e38..3e38): the scale overflows
  kNegativeGain = 4,   // kp_min or kd_min < 0: a code could command a destabilising gain
};

/// A limit set is valid when every bound and the temperature offset are finite, every range has
/// min < max with a finite, non-zero width max - min, and the gain ranges start at >= 0. Only
/// then does every conversion below stay finite and inside [min, max] (what the codec needs to
/// be free of undefined behaviour for any input). Every codec function checks this first and
/// answers kBadLimits otherwise.
MitLimitsStatus check_mit_limits(const MitLimits& l);
inline bool mit_limits_valid(const MitLimits& l) { return check_mit_limits(l) == MitLimitsStatus::kOk; }

/// Ranges of known drives (check against your drive's firmware before use).
enum class MitDriveModel : std::uint8_t {
  kAk80_6_V2 = 0,    // CubeMars AK80-6 V2: +-12.5 rad, +-76 rad/s, +-12 N*m, kp 0..500, kd 0..5
  kAk10_9_V2 = 1,    // CubeMars AK10-9 V2: +-12.5 rad, +-50 rad/s, +-65 N*m
  kAk60_6_V2 = 2,    // CubeMars AK60-6 V2: +-12.5 rad, +-45 rad/s, +-15 N*m
  kAk70_10 = 3,      // CubeMars AK70-10: +-12.5 rad, +-50 rad/s, +-25 N*m
  kMiniCheetah = 4,  // Mini Cheetah actuator (open-source firmware): +-12.5 rad, +-65 rad/s, +-18 N*m
  // AK80-6 V2 behind a 1.5:1 belt with its firmware's torque range set to the joint side's
  // +-18 N*m (position and velocity ranges as the AK80-6 V2): the bundled quadruped's knees.
  kAk80_6_V2_Belt1_5 = 5,
};

MitLimits mit_limits_for(MitDriveModel model);

}  // namespace hqpctl::hal
