#pragma once
// The recording of a control run, frame by frame: what the controller received and what it
// sent in every cycle. hqp_sim writes it (`--record FILE`, host), the fw_control image reads it
// back under QEMU and replays the received frames into its CAN receive ring, then compares what
// it sends with what the host sent (firmware/control_task, firmware/replay/frame_compare.h).
//
// Layout, little-endian, no padding (written and read byte by byte, so the host's and the
// target's struct layouts never matter):
//
//   header, 64 bytes:
//     [0..8)   magic "HQPREPL1"
//     [8..12)  u32 version (1)
//     [12..16) u32 cycles
//     [16..20) u32 scalar bits of the recording controller (64 double, 32 float)
//     [20..24) u32 reserved (0)
//     [24..32) f64 control period, s
//     [32..40) f64 stand height the controller was configured with, m
//     [40..48) u64 seed of the run
//     [48..64) scenario name, NUL-padded
//   then per cycle:
//     cycle header, 12 bytes: u8 mode (firmware::Mode), u8 phase (LoopPhase after the step),
//       u16 frames received, u16 frames sent, u16 reserved, u32 fault bits after the step
//     the received frames, then the sent frames, 16 bytes each:
//       u32 id, u8 len, u8 flags, u16 reserved, u8 data[8]
//
// Received = every frame the control step took from the bus in that cycle (replies, IMU frames,
// foreign frames), in order; sent = every frame it queued (commands, enable/disable frames).
// The simulation's own lockstep frames (SYNC, STEP_DONE) are not part of it.
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "hal/can/can_frame.h"

namespace hqpctl::firmware::replay {

inline constexpr char kMagic[8] = {'H', 'Q', 'P', 'R', 'E', 'P', 'L', '1'};
inline constexpr std::uint32_t kVersion = 1;
inline constexpr std::size_t kHeaderBytes = 64;
inline constexpr std::size_t kCycleHeaderBytes = 12;
inline constexpr std::size_t kFrameBytes = 16;
inline constexpr std::size_t kScenarioChars = 16;

struct Header {
  std::uint32_t version = kVersion;
  std::uint32_t cycles = 0;
  std::uint32_t scalar_bits = 64;
  double period_s = 1e-3;
  double stand_height_m = 0.0;
  std::uint64_t seed = 0;
  char scenario[kScenarioChars + 1] = {};
};

struct CycleHeader {
  std::uint8_t mode = 0;
  std::uint8_t phase = 0;
  std::uint16_t received = 0;
  std::uint16_t sent = 0;
  std::uint32_t faults = 0;
};

enum class HeaderStatus : std::uint8_t { kOk = 0, kBadMagic = 1, kBadVersion = 2 };

namespace detail {
inline void put_u16(std::uint8_t* p, std::uint16_t v) {
  p[0] = static_cast<std::uint8_t>(v);
  p[1] = static_cast<std::uint8_t>(v >> 8);
}
inline void put_u32(std::uint8_t* p, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}
inline void put_u64(std::uint8_t* p, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}
inline std::uint16_t get_u16(const std::uint8_t* p) {
  return static_cast<std::uint16_t>(p[0] | (static_cast<std::uint16_t>(p[1]) << 8));
}
inline std::uint32_t get_u32(const std::uint8_t* p) {
  std::uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v |= static_cast<std::uint32_t>(p[i]) << (8 * i);
  return v;
}
inline std::uint64_t get_u64(const std::uint8_t* p) {
  std::uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v |= static_cast<std::uint64_t>(p[i]) << (8 * i);
  return v;
}
inline void put_f64(std::uint8_t* p, double v) {
  std::uint64_t bits = 0;
  std::memcpy(&bits, &v, 8);
  put_u64(p, bits);
}
inline double get_f64(const std::uint8_t* p) {
  const std::uint64_t bits = get_u64(p);
  double v = 0.0;
  std::memcpy(&v, &bits, 8);
  return v;
}
}  // namespace detail

inline void encode_header(const Header& h, std::uint8_t (&out)[kHeaderBytes]) {
  std::memset(out, 0, kHeaderBytes);
  std::memcpy(out, kMagic, 8);
  detail::put_u32(out + 8, h.version);
  detail::put_u32(out + 12, h.cycles);
  detail::put_u32(out + 16, h.scalar_bits);
  detail::put_f64(out + 24, h.period_s);
  detail::put_f64(out + 32, h.stand_height_m);
  detail::put_u64(out + 40, h.seed);
  for (std::size_t i = 0; i < kScenarioChars && h.scenario[i] != '\0'; ++i) {
    out[48 + i] = static_cast<std::uint8_t>(h.scenario[i]);
  }
}

inline HeaderStatus decode_header(const std::uint8_t (&in)[kHeaderBytes], Header& h) {
  if (std::memcmp(in, kMagic, 8) != 0) return HeaderStatus::kBadMagic;
  h.version = detail::get_u32(in + 8);
  if (h.version != kVersion) return HeaderStatus::kBadVersion;
  h.cycles = detail::get_u32(in + 12);
  h.scalar_bits = detail::get_u32(in + 16);
  h.period_s = detail::get_f64(in + 24);
  h.stand_height_m = detail::get_f64(in + 32);
  h.seed = detail::get_u64(in + 40);
  for (std::size_t i = 0; i < kScenarioChars; ++i) h.scenario[i] = static_cast<char>(in[48 + i]);
  h.scenario[kScenarioChars] = '\0';
  return HeaderStatus::kOk;
}

inline void encode_cycle_header(const CycleHeader& c, std::uint8_t (&out)[kCycleHeaderBytes]) {
  out[0] = c.mode;
  out[1] = c.phase;
  detail::put_u16(out + 2, c.received);
  detail::put_u16(out + 4, c.sent);
  detail::put_u16(out + 6, 0);
  detail::put_u32(out + 8, c.faults);
}

inline CycleHeader decode_cycle_header(const std::uint8_t (&in)[kCycleHeaderBytes]) {
  CycleHeader c;
  c.mode = in[0];
  c.phase = in[1];
  c.received = detail::get_u16(in + 2);
  c.sent = detail::get_u16(in + 4);
  c.faults = detail::get_u32(in + 8);
  return c;
}

inline void encode_frame(const hal::CanFrame& f, std::uint8_t* out) {
  detail::put_u32(out, f.id);
  out[4] = f.len;
  out[5] = f.flags;
  detail::put_u16(out + 6, 0);
  std::memcpy(out + 8, f.data, 8);
}

inline hal::CanFrame decode_frame(const std::uint8_t* in) {
  hal::CanFrame f;
  f.id = detail::get_u32(in);
  f.len = in[4];
  f.flags = in[5];
  std::memcpy(f.data, in + 8, 8);
  return f;
}

}  // namespace hqpctl::firmware::replay
