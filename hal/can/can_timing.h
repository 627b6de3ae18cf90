#pragma once
// How long classic CAN frames occupy a bus (ISO 11898-1), and in which order and when a set of
// queued frames completes on one bus: arbitration by identifier, no pre-emption.
//
// Bits per data frame with n data bytes (remote frames carry none), interframe space included:
//   11-bit id: 47 + 8n, of which SOF .. CRC (34 + 8n bits) is stuffed: at most one stuff bit per
//              4 bits after the first, floor((33 + 8n) / 4) -> 8 bytes: 111 bits best, 135 worst.
//   29-bit id: 67 + 8n, stuffed region 54 + 8n: worst floor((53 + 8n) / 4) -> 8 bytes: 160.
// The schedule uses the worst case (a frame's real stuffing depends on its bits; a budget must
// hold for every payload).
//
// Arbitration: when the bus goes idle, the ready frame with the lowest arbitration key starts;
// the key is the bit sequence of the arbitration field (base id, then SRR/IDE, then the id
// extension, then RTR), so a standard frame beats an extended one with the same base id and a
// data frame beats a remote one. Plain functions on caller arrays: no heap, usable on the target.
#include <cstdint>

#include "hal/can/can_frame.h"

namespace hqpctl::hal {

/// Worst-case (maximum stuffing) length of a frame on the wire, in bit times, with the 3-bit
/// interframe space.
constexpr int can_frame_bits_worst(bool extended, bool remote, int len) {
  const int n = remote ? 0 : len;
  return extended ? 67 + 8 * n + (53 + 8 * n) / 4 : 47 + 8 * n + (33 + 8 * n) / 4;
}
/// Without any stuff bit.
constexpr int can_frame_bits_best(bool extended, bool remote, int len) {
  const int n = remote ? 0 : len;
  return extended ? 67 + 8 * n : 47 + 8 * n;
}
constexpr int can_frame_bits_worst(const CanFrame& f) { return can_frame_bits_worst(f.extended(), f.remote(), f.len); }

/// Lower wins arbitration.
constexpr std::uint64_t can_arbitration_key(const CanFrame& f) {
  const std::uint64_t rtr = f.remote() ? 1u : 0u;
  if (!f.extended()) return (static_cast<std::uint64_t>(f.id & 0x7FFu) << 32) | (rtr << 31);
  const std::uint64_t base = (f.id >> 18) & 0x7FFu;
  const std::uint64_t ext = f.id & 0x3FFFFu;
  return (base << 32) | (1ull << 31) | (1ull << 30) | (ext << 1) | rtr;  // SRR, IDE recessive
}

/// One frame to schedule. Either ready at `ready_ns` (after = -1), or `latency_ns` after frame
/// `after` completes (a reply to a command). Output: `start_ns`, `done_ns` (end of its
/// interframe space: when the bus is free again; the receiver has the frame 3 bit times
/// earlier, which the schedule ignores as it ignores propagation delay).
struct TimedFrame {
  std::uint64_t key = 0;  // can_arbitration_key
  int bits = 0;           // can_frame_bits_worst
  std::int64_t ready_ns = 0;
  int after = -1;
  std::int64_t latency_ns = 0;
  std::int64_t start_ns = -1;
  std::int64_t done_ns = -1;
};

/// Schedules frames[0..n) on one bus of `bitrate` bit/s from t = 0. Returns the time the bus
/// is last busy (ns), or -1 if a dependency is invalid (after >= n, a cycle). O(n^2).
inline std::int64_t schedule_can_frames(TimedFrame* frames, int n, std::int64_t bitrate) {
  if (bitrate <= 0) return -1;
  for (int i = 0; i < n; ++i) {
    if (frames[i].after >= n) return -1;
    frames[i].start_ns = -1;
    frames[i].done_ns = -1;
  }
  std::int64_t t = 0;
  for (int placed = 0; placed < n; ++placed) {
    int best = -1;
    std::int64_t earliest = -1;  // the next ready time if nothing is ready at t
    for (int i = 0; i < n; ++i) {
      const TimedFrame& f = frames[i];
      if (f.done_ns >= 0) continue;
      std::int64_t ready = f.ready_ns;
      if (f.after >= 0) {
        if (frames[f.after].done_ns < 0) continue;  // its command is not through yet
        ready = frames[f.after].done_ns + f.latency_ns;
      }
      if (ready <= t) {
        if (best < 0 || f.key < frames[best].key) best = i;
      } else if (earliest < 0 || ready < earliest) {
        earliest = ready;
      }
    }
    if (best < 0) {
      if (earliest < 0) return -1;  // only frames waiting on each other: a dependency cycle
      t = earliest;
      --placed;
      continue;
    }
    TimedFrame& f = frames[best];
    f.start_ns = t;
    f.done_ns = t + (static_cast<std::int64_t>(f.bits) * 1000000000 + bitrate - 1) / bitrate;
    t = f.done_ns;
  }
  return t;
}

}  // namespace hqpctl::hal
