#pragma once
// Faults the simulated CAN bus can inject between the robot side (drives, IMU stand-in) and the
// controller side, as `hqp_sim --fault KIND[:key=value,...]` (several --fault allowed). Data and
// parsing only; fault_bus.h applies them. Host only.
//
// Kinds (what reaches the application on a classic CAN bus):
//   drop       frames lost (receiver FIFO overrun, a sender that gave up)
//   delay      frames arrive `cycles` control cycles late (a congested or buffered bus)
//   duplicate  a frame arrives twice (CAN's "last bit of EOF" double reception)
//   corrupt    bit flips as a receiver samples them; the CRC-15 check decides: detected ->
//              error frame, the sender retransmits, its transmit error counter rises (ISO 11898
//              fault confinement: +8 per error, -1 per success, bus-off above 255); undetected
//              -> the corrupted frame reaches the application (rare: Hamming distance 6)
//   wrongid    a drive's reply names another motor (byte 0 = the motor id of `as`)
//   flood      `n` foreign frames with identifier `id` every cycle, delivered in priority order
//              among the cycle's frames (a babbling node)
//   frozen     a drive repeats its last reply from before the fault (stale encoder, stuck firmware)
//   garbage    valid reply frames with random position, velocity and torque fields
//   spoof      a second reply for a drive in the same cycle, its position off by `offset` rad
//   busoff     a node (the controller or one drive) is bus-off for the fault's duration
#include <cstdint>
#include <string>
#include <vector>

namespace hqpctl::sim {

enum class FaultKind : int {
  drop = 0,
  delay = 1,
  duplicate = 2,
  corrupt = 3,
  wrong_id = 4,
  flood = 5,
  frozen = 6,
  garbage = 7,
  spoof = 8,
  bus_off = 9,
};

// Which frames a fault acts on: the drives' replies (robot -> controller: replies and IMU
// frames), the controller's commands (controller -> robot), or both.
enum class FaultDirection : int { reply = 0, command = 1, both = 2 };

inline constexpr int kAllJoints = -1;
inline constexpr int kImuTarget = -2;       // joint=imu: the IMU stand-in's 7 frames
inline constexpr int kControllerNode = -1;  // busoff node=controller
// A flood is at most this many frames per cycle: the loopback receive queues hold 256 frames.
inline constexpr unsigned kMaxFloodPerCycle = 200;

struct FaultSpec {
  FaultKind kind = FaultKind::drop;
  double rate = 1.0;       // probability per matching frame (corrupt: per transmission attempt)
  double at = 1.0;         // s: first cycle of the fault
  double duration = -1.0;  // s; < 0: until the end of the run
  int joint = kAllJoints;  // 0..11, kAllJoints or kImuTarget (drive-level kinds: a joint)
  FaultDirection direction = FaultDirection::reply;
  long long count = -1;        // at most this many frames acted on (corrupt: attempts); < 0: no limit
  unsigned cycles = 1;         // delay
  unsigned bits = 1;           // corrupt: bit flips per corrupted attempt
  double recover = -1.0;       // corrupt: s a node stays bus-off after its TEC passed 255; < 0: never
  unsigned per_cycle = 50;     // flood: frames per cycle
  std::uint32_t id = 0x000;    // flood: identifier
  int as_joint = -1;           // wrongid: the joint the reply claims to be from; -1: joint + 1 (mod 12)
  double offset = 0.2;         // spoof: rad added to the position
  int node = kControllerNode;  // busoff: kControllerNode or a joint 0..11
  std::string text;            // the spec as given
};

const char* to_string(FaultKind k);

// Parses "KIND[:key=value,...]" into *out; false with *error set on anything unknown, out of
// range or not meaningful for the kind. num_joints bounds joint/as/node.
bool parse_fault_spec(const std::string& text, int num_joints, FaultSpec* out, std::string* error);

// The syntax, for --help and the README.
const char* fault_syntax_help();

}  // namespace hqpctl::sim
