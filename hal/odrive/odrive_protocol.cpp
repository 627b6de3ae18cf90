#include "hal/odrive/odrive_protocol.h"

#include <cmath>
#include <cstring>

namespace hqpctl::hal::odrive {
namespace {
CanFrame frame(std::uint8_t node, Cmd cmd, std::uint8_t len) {
  CanFrame f;
  f.id = make_id(node, cmd);
  f.len = len;
  return f;
}
bool is(const CanFrame& f, Cmd cmd, std::uint8_t min_len) {
  return !f.extended() && !f.remote() && !f.error() && cmd_of(f.id) == static_cast<std::uint8_t>(cmd) &&
         f.len >= min_len && f.len <= CanFrame::kClassicMaxLength;
}
std::int16_t scaled_i16(float x, float scale) {
  const float v = std::round(x * scale);
  if (v >= 32767.0f) return 32767;
  if (v <= -32768.0f) return -32768;
  return static_cast<std::int16_t>(v);
}
}  // namespace

void put_u32(std::uint8_t* p, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}
void put_f32(std::uint8_t* p, float v) {
  std::uint32_t u;
  std::memcpy(&u, &v, 4);
  put_u32(p, u);
}
void put_i16(std::uint8_t* p, std::int16_t v) {
  const auto u = static_cast<std::uint16_t>(v);
  p[0] = static_cast<std::uint8_t>(u & 0xFFu);
  p[1] = static_cast<std::uint8_t>(u >> 8);
}
std::uint32_t get_u32(const std::uint8_t* p) {
  return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
         (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
}
float get_f32(const std::uint8_t* p) {
  const std::uint32_t u = get_u32(p);
  float v;
  std::memcpy(&v, &u, 4);
  return v;
}
std::int16_t get_i16(const std::uint8_t* p) {
  return static_cast<std::int16_t>(static_cast<std::uint16_t>(p[0] | (p[1] << 8)));
}

CanFrame set_axis_state(std::uint8_t node, AxisState s) {
  CanFrame f = frame(node, Cmd::kSetAxisState, 4);
  put_u32(f.data, static_cast<std::uint32_t>(s));
  return f;
}
CanFrame set_controller_mode(std::uint8_t node, ControlMode c, InputMode i) {
  CanFrame f = frame(node, Cmd::kSetControllerMode, 8);
  put_u32(f.data, static_cast<std::uint32_t>(c));
  put_u32(f.data + 4, static_cast<std::uint32_t>(i));
  return f;
}
bool set_input_pos(std::uint8_t node, float pos, float vel_ff, float torque_ff, CanFrame& out) {
  if (!std::isfinite(pos) || !std::isfinite(vel_ff) || !std::isfinite(torque_ff)) return false;
  CanFrame f = frame(node, Cmd::kSetInputPos, 8);
  put_f32(f.data, pos);
  put_i16(f.data + 4, scaled_i16(vel_ff, 1000.0f));
  put_i16(f.data + 6, scaled_i16(torque_ff, 1000.0f));
  out = f;
  return true;
}
bool set_input_torque(std::uint8_t node, float torque, CanFrame& out) {
  if (!std::isfinite(torque)) return false;
  CanFrame f = frame(node, Cmd::kSetInputTorque, 4);
  put_f32(f.data, torque);
  out = f;
  return true;
}
bool set_absolute_position(std::uint8_t node, float pos, CanFrame& out) {
  if (!std::isfinite(pos)) return false;
  CanFrame f = frame(node, Cmd::kSetAbsolutePosition, 4);
  put_f32(f.data, pos);
  out = f;
  return true;
}
CanFrame clear_errors(std::uint8_t node) {
  CanFrame f = frame(node, Cmd::kClearErrors, 1);
  f.data[0] = 0;  // identify: off
  return f;
}
CanFrame request(std::uint8_t node, Cmd cmd) {
  CanFrame f = frame(node, cmd, 0);
  f.flags = CanFrame::kRemote;
  return f;
}

bool decode_heartbeat(const CanFrame& f, Heartbeat& out) {
  if (!is(f, Cmd::kHeartbeat, 5)) return false;
  Heartbeat h;
  h.axis_error = get_u32(f.data);
  h.axis_state = f.data[4];
  if (f.len >= 6) h.procedure_result = f.data[5];
  if (f.len >= 7) h.trajectory_done = (f.data[6] & 1u) != 0;
  out = h;
  return true;
}
bool decode_encoder_estimates(const CanFrame& f, EncoderEstimates& out) {
  if (!is(f, Cmd::kEncoderEstimates, 8)) return false;
  EncoderEstimates e{get_f32(f.data), get_f32(f.data + 4)};
  if (!std::isfinite(e.pos_turns) || !std::isfinite(e.vel_turns_s)) return false;
  out = e;
  return true;
}
bool decode_torques(const CanFrame& f, Torques& out) {
  if (!is(f, Cmd::kGetTorques, 8)) return false;
  Torques t{get_f32(f.data), get_f32(f.data + 4)};
  if (!std::isfinite(t.target) || !std::isfinite(t.estimate)) return false;
  out = t;
  return true;
}
bool decode_temperatures(const CanFrame& f, Temperatures& out) {
  if (!is(f, Cmd::kGetTemperature, 8)) return false;
  Temperatures t{get_f32(f.data), get_f32(f.data + 4)};
  if (!std::isfinite(t.fet_c) || !std::isfinite(t.motor_c)) return false;
  out = t;
  return true;
}

}  // namespace hqpctl::hal::odrive
