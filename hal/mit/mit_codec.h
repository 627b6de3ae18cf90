#pragma once
// MIT Mini Cheetah / CubeMars "MIT mode" frame codec (facts from the open-source drive firmware).
//
// Command, 8 bytes, big-endian bit packing (p 16 bit; v, kp, kd, t 12 bit):
//   [0] p[15:8] [1] p[7:0] [2] v[11:4] [3] v[3:0]<<4 | kp[11:8] [4] kp[7:0]
//   [5] kd[11:4] [6] kd[3:0]<<4 | t[11:8] [7] t[7:0]
// Reply, 6 bytes (8 on newer firmware: temperature, error code), sent on the master's id:
//   [0] motor id [1] p[15:8] [2] p[7:0] [3] v[11:4] [4] v[3:0]<<4 | i[11:8] [5] i[7:0]
//   [6] temperature + offset [7] error (0 none, 1 over-temp, 2 over-current, 3 over-voltage,
//   4 under-voltage, 5 encoder, 6 phase imbalance)
// The reply's current field is scaled with the torque range (the firmware reports
// tau = Kt * gear * i), so it decodes to N*m.
// Special 8-byte frames: FF FF FF FF FF FF FF FC enter motor mode, ..FD exit, ..FE set zero.
//
// Scaling: u = round((clamp(x) - min) / (max - min) * (2^bits - 1)), x = u / (2^bits - 1) * (max - min) + min
// (fraction first: no intermediate overflows for any finite range with a finite width).
// Limits: see check_mit_limits (mit_limits.h); an invalid set gives kBadLimits, nothing written.
// Policies (differ from the reference firmware on purpose):
// - Clamp before encoding (the reference truncates out-of-range values into wrapped garbage).
// - Round to nearest instead of truncating: round-trip error <= half a step, symmetric.
// - NaN or +-Inf in any field: kNonFinite, the output frame is not touched. NaN never reaches
//   the wire; Inf is treated as a broken computation too, not clamped (a saturated "infinite"
//   setpoint is never what the controller meant).
// - A command whose bytes would equal a special frame (only possible with every field at its
//   maximum and tau within 3 steps of it) gets tau lowered to code 0xFFB and reports kClamped.
#include <cstdint>

#include "hal/can/can_frame.h"
#include "hal/joint/joint_types.h"
#include "hal/mit/mit_limits.h"

namespace hqpctl::hal {

enum class MitEncodeStatus : std::uint8_t {
  kOk = 0,
  kClamped = 1,    // written, with at least one field clamped into range
  kNonFinite = 2,  // NaN/Inf input: nothing written
  kBadLimits = 3,  // limits not valid (check_mit_limits): nothing written
};

enum class MitDecodeStatus : std::uint8_t {
  kOk = 0,
  kShort = 1,      // fewer bytes than the frame type needs
  kLong = 2,       // more bytes than the frame type allows (or a reply of 7 bytes)
  kWrongId = 3,    // reply names another motor
  kMalformed = 4,  // extended id, remote or error frame
  kBadLimits = 5,  // limits not valid (check_mit_limits): `out` untouched
  kSpecial = 6,    // decode_mit_command: this is an enter/exit/zero frame, not a setpoint
};

enum class MitFrameKind : std::uint8_t {
  kCommand = 0,
  kEnterMotorMode = 1,
  kExitMotorMode = 2,
  kSetZero = 3,
};

/// The 12/16-bit codes of one command (for tests and tools).
struct MitCommandCodes {
  std::uint16_t p = 0, v = 0, kp = 0, kd = 0, t = 0;
};

struct MitReply {
  std::uint8_t motor_id = 0;
  float q = 0.0f, qd = 0.0f, tau = 0.0f;
  bool has_temperature = false;  // 8-byte reply
  float temperature_c = 0.0f;
  std::uint8_t error_code = 0;
};

/// x -> code in [0, 2^bits - 1], rounded to nearest, clamped: x <= min (and NaN) -> 0,
/// x >= max (and +Inf) -> 2^bits - 1. Defined for every input; for arguments outside its
/// domain (bits not in 1..16, min or max not finite, min >= max, max - min not finite) it
/// returns 0. The codec functions below never get there: they check the limits first.
std::uint32_t mit_float_to_uint(float x, float min, float max, unsigned bits);
/// code -> x in [min, max] (codes above 2^bits - 1 are masked). Outside the domain above: 0.
float mit_uint_to_float(std::uint32_t u, float min, float max, unsigned bits);

MitEncodeStatus encode_mit_command(const MitLimits& limits, std::uint32_t motor_can_id, const JointCommand& cmd,
                                   CanFrame& out);
/// Unpacks the codes of an 8-byte command frame (no limits needed).
MitCommandCodes unpack_mit_command_codes(const CanFrame& frame);
/// For the drive side (simulated drive): exactly 8 bytes, standard id.
MitDecodeStatus decode_mit_command(const MitLimits& limits, const CanFrame& frame, JointCommand& out);

CanFrame make_mit_special(std::uint32_t motor_can_id, MitFrameKind kind);
/// kCommand unless the frame is one of the three special 8-byte patterns.
MitFrameKind classify_mit_frame(const CanFrame& frame);

/// Drive side: reply frame on reply_can_id; with_extras selects the 8-byte form.
MitEncodeStatus encode_mit_reply(const MitLimits& limits, std::uint32_t reply_can_id, const MitReply& reply,
                                 bool with_extras, CanFrame& out);
/// Controller side. Accepts 6 or 8 bytes; checks byte 0 against expected_motor_id.
MitDecodeStatus decode_mit_reply(const MitLimits& limits, std::uint8_t expected_motor_id, const CanFrame& frame,
                                 MitReply& out);

}  // namespace hqpctl::hal
