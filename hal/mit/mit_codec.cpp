#include "hal/mit/mit_codec.h"

#include <cmath>

namespace hqpctl::hal {
namespace {

constexpr std::uint8_t kSpecialLast[] = {0xFC, 0xFD, 0xFE};  // enter, exit, zero

bool finite(const JointCommand& c) {
  return std::isfinite(c.q_des) && std::isfinite(c.qd_des) && std::isfinite(c.kp) && std::isfinite(c.kd) &&
         std::isfinite(c.tau_ff);
}

bool outside(float x, float lo, float hi) { return x < lo || x > hi; }

// Arguments for which the scaling is defined: 1..16 bits (the MIT fields use 12 and 16; also
// keeps 1u << bits defined) and a finite range with a finite, non-zero width.
bool code_args_ok(float min, float max, unsigned bits) {
  if (bits < 1u || bits > 16u) return false;
  if (!std::isfinite(min) || !std::isfinite(max) || !(min < max)) return false;
  const float width = max - min;
  return std::isfinite(width) && width > 0.0f;
}

// The scaling itself, for arguments known to be in the domain (the codec functions check the
// whole limit set once). top = 2^bits - 1; a constant at the codec's call sites.
inline std::uint32_t to_code(float x, float min, float max, std::uint32_t top) {
  if (!(x > min)) return 0;  // also NaN: the lowest code, never garbage
  if (x >= max) return top;
  // The fraction first: x < max gives (x - min) <= (max - min) in float (rounding is
  // monotonic), so frac is in [0, 1] and frac * top + 0.5 is in [0.5, top + 0.5] for every
  // finite range. Scaling by top before dividing overflows to +inf for wide ranges (top * 3e38),
  // and converting inf to an integer is undefined behaviour.
  const float scaled = (x - min) / (max - min) * static_cast<float>(top) + 0.5f;
  return scaled < static_cast<float>(top) ? static_cast<std::uint32_t>(scaled) : top;
}

inline float from_code(std::uint32_t u, float min, float max, std::uint32_t top) {
  // Fraction first for the same reason: u * (max - min) overflows for wide ranges.
  const float x = static_cast<float>(u & top) / static_cast<float>(top) * (max - min) + min;
  return x < min ? min : (x > max ? max : x);  // exact ends despite rounding
}

}  // namespace

std::uint32_t mit_float_to_uint(float x, float min, float max, unsigned bits) {
  if (!code_args_ok(min, max, bits)) return 0;
  return to_code(x, min, max, (1u << bits) - 1u);
}

float mit_uint_to_float(std::uint32_t u, float min, float max, unsigned bits) {
  if (!code_args_ok(min, max, bits)) return 0.0f;
  return from_code(u, min, max, (1u << bits) - 1u);
}

MitEncodeStatus encode_mit_command(const MitLimits& l, std::uint32_t motor_can_id, const JointCommand& c,
                                   CanFrame& out) {
  if (!mit_limits_valid(l)) return MitEncodeStatus::kBadLimits;
  if (!finite(c)) return MitEncodeStatus::kNonFinite;
  bool clamped = outside(c.q_des, l.p_min, l.p_max) || outside(c.qd_des, l.v_min, l.v_max) ||
                 outside(c.kp, l.kp_min, l.kp_max) || outside(c.kd, l.kd_min, l.kd_max) ||
                 outside(c.tau_ff, l.t_min, l.t_max);
  const std::uint32_t p = to_code(c.q_des, l.p_min, l.p_max, 0xFFFFu);
  const std::uint32_t v = to_code(c.qd_des, l.v_min, l.v_max, 0xFFFu);
  const std::uint32_t kp = to_code(c.kp, l.kp_min, l.kp_max, 0xFFFu);
  const std::uint32_t kd = to_code(c.kd, l.kd_min, l.kd_max, 0xFFFu);
  std::uint32_t t = to_code(c.tau_ff, l.t_min, l.t_max, 0xFFFu);
  // Never emit a special frame by accident (see header).
  if (p == 0xFFFFu && v == 0xFFFu && kp == 0xFFFu && kd == 0xFFFu && t >= 0xFFCu && t <= 0xFFEu) {
    t = 0xFFBu;
    clamped = true;
  }
  CanFrame f;
  f.id = motor_can_id;
  f.len = 8;
  f.data[0] = static_cast<std::uint8_t>(p >> 8);
  f.data[1] = static_cast<std::uint8_t>(p & 0xFFu);
  f.data[2] = static_cast<std::uint8_t>(v >> 4);
  f.data[3] = static_cast<std::uint8_t>(((v & 0xFu) << 4) | (kp >> 8));
  f.data[4] = static_cast<std::uint8_t>(kp & 0xFFu);
  f.data[5] = static_cast<std::uint8_t>(kd >> 4);
  f.data[6] = static_cast<std::uint8_t>(((kd & 0xFu) << 4) | (t >> 8));
  f.data[7] = static_cast<std::uint8_t>(t & 0xFFu);
  out = f;
  return clamped ? MitEncodeStatus::kClamped : MitEncodeStatus::kOk;
}

MitCommandCodes unpack_mit_command_codes(const CanFrame& f) {
  MitCommandCodes c;
  c.p = static_cast<std::uint16_t>((f.data[0] << 8) | f.data[1]);
  c.v = static_cast<std::uint16_t>((f.data[2] << 4) | (f.data[3] >> 4));
  c.kp = static_cast<std::uint16_t>(((f.data[3] & 0xFu) << 8) | f.data[4]);
  c.kd = static_cast<std::uint16_t>((f.data[5] << 4) | (f.data[6] >> 4));
  c.t = static_cast<std::uint16_t>(((f.data[6] & 0xFu) << 8) | f.data[7]);
  return c;
}

MitDecodeStatus decode_mit_command(const MitLimits& l, const CanFrame& f, JointCommand& out) {
  if (!mit_limits_valid(l)) return MitDecodeStatus::kBadLimits;
  if (f.extended() || f.remote() || f.error()) return MitDecodeStatus::kMalformed;
  if (f.len < 8) return MitDecodeStatus::kShort;
  if (f.len > 8) return MitDecodeStatus::kLong;
  if (classify_mit_frame(f) != MitFrameKind::kCommand) return MitDecodeStatus::kSpecial;
  const MitCommandCodes c = unpack_mit_command_codes(f);
  out.q_des = from_code(c.p, l.p_min, l.p_max, 0xFFFFu);
  out.qd_des = from_code(c.v, l.v_min, l.v_max, 0xFFFu);
  out.kp = from_code(c.kp, l.kp_min, l.kp_max, 0xFFFu);
  out.kd = from_code(c.kd, l.kd_min, l.kd_max, 0xFFFu);
  out.tau_ff = from_code(c.t, l.t_min, l.t_max, 0xFFFu);
  return MitDecodeStatus::kOk;
}

CanFrame make_mit_special(std::uint32_t motor_can_id, MitFrameKind kind) {
  CanFrame f;
  f.id = motor_can_id;
  f.len = 8;
  for (int i = 0; i < 7; ++i) f.data[i] = 0xFF;
  switch (kind) {
    case MitFrameKind::kEnterMotorMode:
      f.data[7] = kSpecialLast[0];
      break;
    case MitFrameKind::kExitMotorMode:
      f.data[7] = kSpecialLast[1];
      break;
    case MitFrameKind::kSetZero:
      f.data[7] = kSpecialLast[2];
      break;
    case MitFrameKind::kCommand:
      f.data[7] = kSpecialLast[1];
      break;  // no "special command": exit is the safe choice
  }
  return f;
}

MitFrameKind classify_mit_frame(const CanFrame& f) {
  if (f.len != 8) return MitFrameKind::kCommand;
  for (int i = 0; i < 7; ++i) {
    if (f.data[i] != 0xFF) return MitFrameKind::kCommand;
  }
  switch (f.data[7]) {
    case 0xFC:
      return MitFrameKind::kEnterMotorMode;
    case 0xFD:
      return MitFrameKind::kExitMotorMode;
    case 0xFE:
      return MitFrameKind::kSetZero;
    default:
      return MitFrameKind::kCommand;
  }
}

MitEncodeStatus encode_mit_reply(const MitLimits& l, std::uint32_t reply_can_id, const MitReply& r, bool with_extras,
                                 CanFrame& out) {
  if (!mit_limits_valid(l)) return MitEncodeStatus::kBadLimits;
  if (!std::isfinite(r.q) || !std::isfinite(r.qd) || !std::isfinite(r.tau) ||
      (with_extras && !std::isfinite(r.temperature_c))) {
    return MitEncodeStatus::kNonFinite;
  }
  const bool clamped =
      outside(r.q, l.p_min, l.p_max) || outside(r.qd, l.v_min, l.v_max) || outside(r.tau, l.t_min, l.t_max);
  const std::uint32_t p = to_code(r.q, l.p_min, l.p_max, 0xFFFFu);
  const std::uint32_t v = to_code(r.qd, l.v_min, l.v_max, 0xFFFu);
  const std::uint32_t t = to_code(r.tau, l.t_min, l.t_max, 0xFFFu);
  CanFrame f;
  f.id = reply_can_id;
  f.len = with_extras ? 8 : 6;
  f.data[0] = r.motor_id;
  f.data[1] = static_cast<std::uint8_t>(p >> 8);
  f.data[2] = static_cast<std::uint8_t>(p & 0xFFu);
  f.data[3] = static_cast<std::uint8_t>(v >> 4);
  f.data[4] = static_cast<std::uint8_t>(((v & 0xFu) << 4) | (t >> 8));
  f.data[5] = static_cast<std::uint8_t>(t & 0xFFu);
  if (with_extras) {
    float temp = r.temperature_c + l.temperature_offset_c;
    temp = temp < 0.0f ? 0.0f : (temp > 255.0f ? 255.0f : temp);
    f.data[6] = static_cast<std::uint8_t>(std::lround(temp));
    f.data[7] = r.error_code;
  }
  out = f;
  return clamped ? MitEncodeStatus::kClamped : MitEncodeStatus::kOk;
}

MitDecodeStatus decode_mit_reply(const MitLimits& l, std::uint8_t expected_motor_id, const CanFrame& f, MitReply& out) {
  if (!mit_limits_valid(l)) return MitDecodeStatus::kBadLimits;
  if (f.extended() || f.remote() || f.error()) return MitDecodeStatus::kMalformed;
  if (f.len < 6) return MitDecodeStatus::kShort;
  if (f.len != 6 && f.len != 8) return MitDecodeStatus::kLong;
  if (f.data[0] != expected_motor_id) return MitDecodeStatus::kWrongId;
  const std::uint32_t p = (static_cast<std::uint32_t>(f.data[1]) << 8) | f.data[2];
  const std::uint32_t v = (static_cast<std::uint32_t>(f.data[3]) << 4) | (f.data[4] >> 4);
  const std::uint32_t t = ((static_cast<std::uint32_t>(f.data[4]) & 0xFu) << 8) | f.data[5];
  MitReply r;
  r.motor_id = f.data[0];
  r.q = from_code(p, l.p_min, l.p_max, 0xFFFFu);
  r.qd = from_code(v, l.v_min, l.v_max, 0xFFFu);
  r.tau = from_code(t, l.t_min, l.t_max, 0xFFFu);
  if (f.len == 8) {
    r.has_temperature = true;
    r.temperature_c = static_cast<float>(f.data[6]) - l.temperature_offset_c;
    r.error_code = f.data[7];
  }
  out = r;
  return MitDecodeStatus::kOk;
}

}  // namespace hqpctl::hal
