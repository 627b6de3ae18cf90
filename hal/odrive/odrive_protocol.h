#pragma once
// ODrive "CAN Simple" protocol (firmware 0.5/0.6 facts): 11-bit id = node_id << 5 | cmd_id,
// little-endian payloads, floats are IEEE-754 binary32. Units are the motor's: turns, turns/s,
// N*m. Only the messages the joint driver needs are implemented.
#include <cstdint>

#include "hal/can/can_frame.h"

namespace hqpctl::hal::odrive {

enum class Cmd : std::uint8_t {
  kHeartbeat = 0x001,  // drive -> host, cyclic: axis_error u32, axis_state u8, procedure_result u8, trajectory_done u8
  kGetError = 0x003,   // drive -> host: active_errors u32, disarm_reason u32
  kSetAxisState = 0x007,         // host -> drive: requested_state u32
  kEncoderEstimates = 0x009,     // drive -> host (cyclic or on RTR): pos f32 [turns], vel f32 [turns/s]
  kSetControllerMode = 0x00B,    // host -> drive: control_mode u32, input_mode u32
  kSetInputPos = 0x00C,          // host -> drive: pos f32, vel_ff i16 [0.001 turns/s], torque_ff i16 [0.001 N*m]
  kSetInputVel = 0x00D,          // host -> drive: vel f32, torque_ff f32
  kSetInputTorque = 0x00E,       // host -> drive: torque f32 [N*m]
  kGetTemperature = 0x015,       // drive -> host: fet f32, motor f32 [deg C]
  kClearErrors = 0x018,          // host -> drive: identify u8 (0.6; 0.5 ignores the payload)
  kSetAbsolutePosition = 0x019,  // host -> drive (0.6): pos f32 [turns]
  kGetTorques = 0x01C,           // drive -> host (0.6): torque_target f32, torque_estimate f32
};

enum class AxisState : std::uint32_t { kUndefined = 0, kIdle = 1, kClosedLoopControl = 8 };
enum class ControlMode : std::uint32_t { kVoltage = 0, kTorque = 1, kVelocity = 2, kPosition = 3 };
enum class InputMode : std::uint32_t { kInactive = 0, kPassthrough = 1 };

constexpr std::uint32_t kMaxNodeId = 0x3F;
constexpr std::uint32_t make_id(std::uint8_t node_id, Cmd cmd) {
  return (static_cast<std::uint32_t>(node_id & kMaxNodeId) << 5) | static_cast<std::uint32_t>(cmd);
}
constexpr std::uint8_t node_of(std::uint32_t id) { return static_cast<std::uint8_t>((id >> 5) & kMaxNodeId); }
constexpr std::uint8_t cmd_of(std::uint32_t id) { return static_cast<std::uint8_t>(id & 0x1F); }

// Little-endian field access.
void put_u32(std::uint8_t* p, std::uint32_t v);
void put_f32(std::uint8_t* p, float v);
void put_i16(std::uint8_t* p, std::int16_t v);
std::uint32_t get_u32(const std::uint8_t* p);
float get_f32(const std::uint8_t* p);
std::int16_t get_i16(const std::uint8_t* p);

// Host -> drive. NaN/Inf never reach the wire: these return false and leave `out` untouched.
CanFrame set_axis_state(std::uint8_t node, AxisState s);
CanFrame set_controller_mode(std::uint8_t node, ControlMode c, InputMode i);
bool set_input_pos(std::uint8_t node, float pos_turns, float vel_ff, float torque_ff, CanFrame& out);
bool set_input_torque(std::uint8_t node, float torque, CanFrame& out);
bool set_absolute_position(std::uint8_t node, float pos_turns, CanFrame& out);
CanFrame clear_errors(std::uint8_t node);
/// Remote request for a cyclic message (e.g. encoder estimates) when it is not sent cyclically.
CanFrame request(std::uint8_t node, Cmd cmd);

// Drive -> host.
struct Heartbeat {
  std::uint32_t axis_error = 0;
  std::uint8_t axis_state = 0;
  std::uint8_t procedure_result = 0;
  bool trajectory_done = false;
};
struct EncoderEstimates {
  float pos_turns = 0.0f;
  float vel_turns_s = 0.0f;
};
struct Torques {
  float target = 0.0f;
  float estimate = 0.0f;
};
struct Temperatures {
  float fet_c = 0.0f;
  float motor_c = 0.0f;
};
// Decoders check the command id, a standard data frame and the length (>= what they read: 0.5
// firmware sends shorter heartbeats: 5 bytes are enough); false means malformed.
bool decode_heartbeat(const CanFrame& f, Heartbeat& out);
bool decode_encoder_estimates(const CanFrame& f, EncoderEstimates& out);
bool decode_torques(const CanFrame& f, Torques& out);
bool decode_temperatures(const CanFrame& f, Temperatures& out);

}  // namespace hqpctl::hal::odrive
