// hal/can/can_timing.h: frame lengths against hand counts and against the stuffed bit
// sequence built here from ISO 11898-1's frame layout, and the one-bus schedule (arbitration,
// replies after their commands) against timelines worked out by hand.
#include <CppUTest/TestHarness.h>

#include <cstdint>
#include <random>
#include <vector>

#include "hal/can/can_timing.h"

using namespace hqpctl::hal;

namespace {

// The stuffed region SOF .. CRC of a standard data frame, bit by bit, then its length on the
// wire with the stuff bits a transmitter inserts (after 5 equal bits, one of the other value,
// which counts towards the next run) and the 13 fixed-form bits after the CRC (CRC delimiter,
// ACK slot + delimiter, EOF 7) plus the 3-bit interframe space.
int exact_bits_standard(std::uint32_t id, const std::uint8_t* data, int n) {
  std::vector<int> b;
  auto put = [&b](std::uint32_t v, int bits) {
    for (int i = bits - 1; i >= 0; --i) b.push_back(static_cast<int>((v >> i) & 1u));
  };
  put(0, 1);  // SOF
  put(id, 11);
  put(0, 1);                              // RTR (data frame)
  put(0, 1);                              // IDE
  put(0, 1);                              // r0
  put(static_cast<std::uint32_t>(n), 4);  // DLC
  for (int i = 0; i < n; ++i) put(data[i], 8);
  std::uint32_t crc = 0;  // CRC-15/CAN over SOF .. data
  for (int bit : b) {
    const std::uint32_t next = static_cast<std::uint32_t>(bit) ^ ((crc >> 14) & 1u);
    crc = (crc << 1) & 0x7FFFu;
    if (next) crc ^= 0x4599u;
  }
  put(crc, 15);
  int stuffed = 0, run = 0, last = -1;
  for (int bit : b) {
    run = bit == last ? run + 1 : 1;
    last = bit;
    if (run == 5) {  // a stuff bit of the other value follows
      ++stuffed;
      last = 1 - bit;
      run = 1;
    }
  }
  return static_cast<int>(b.size()) + stuffed + 10 + 3;
}

TimedFrame at(std::uint32_t id, int len, std::int64_t ready_ns = 0) {
  CanFrame f;
  f.id = id;
  f.len = static_cast<std::uint8_t>(len);
  TimedFrame t;
  t.key = can_arbitration_key(f);
  t.bits = can_frame_bits_worst(f);
  t.ready_ns = ready_ns;
  return t;
}

}  // namespace

TEST_GROUP(CanTiming){};

TEST(CanTiming, FrameLengthsAreTheStandardsCounts) {
  LONGS_EQUAL(135, can_frame_bits_worst(false, false, 8));  // 47 + 64 + floor(97 / 4)
  LONGS_EQUAL(111, can_frame_bits_best(false, false, 8));
  LONGS_EQUAL(115, can_frame_bits_worst(false, false, 6));  // an MIT reply: 47 + 48 + 20
  LONGS_EQUAL(55, can_frame_bits_worst(false, false, 0));
  LONGS_EQUAL(55, can_frame_bits_worst(false, true, 8));   // a remote frame carries no data
  LONGS_EQUAL(160, can_frame_bits_worst(true, false, 8));  // 67 + 64 + floor(117 / 4)
  LONGS_EQUAL(131, can_frame_bits_best(true, false, 8));
}

TEST(CanTiming, RealStuffingLiesBetweenBestAndWorstCase) {
  std::mt19937 rng(5);
  int max_seen = 0;
  for (int k = 0; k < 20000; ++k) {
    const int n = static_cast<int>(rng() % 9u);
    std::uint8_t d[8];
    // Half the payloads are runs of 0x00 / 0xFF, which stuff the most.
    for (int i = 0; i < n; ++i) d[i] = (k & 1) ? static_cast<std::uint8_t>(rng()) : ((rng() & 1u) ? 0x00 : 0xFF);
    const std::uint32_t id = (k & 2) ? rng() & 0x7FFu : 0u;
    const int exact = exact_bits_standard(id, d, n);
    CHECK_TRUE(exact >= can_frame_bits_best(false, false, n));
    CHECK_TRUE(exact <= can_frame_bits_worst(false, false, n));
    if (n == 8 && exact > max_seen) max_seen = exact;
  }
  CHECK_TRUE(max_seen > 125);  // the bound is not loose by more than a few bits
}

TEST(CanTiming, ArbitrationOrder) {
  CanFrame a, b;
  a.id = 0x123;
  b.id = 0x123u << 18;  // extended, same base id
  b.flags = CanFrame::kExtended;
  CHECK_TRUE(can_arbitration_key(a) < can_arbitration_key(b));
  CanFrame r = a;
  r.flags = CanFrame::kRemote;
  CHECK_TRUE(can_arbitration_key(a) < can_arbitration_key(r));
  CHECK_TRUE(can_arbitration_key(r) < can_arbitration_key(b));  // IDE decides after RTR/SRR
  b.id = 0x122u << 18 | 0x3FFFFu;
  CHECK_TRUE(can_arbitration_key(b) < can_arbitration_key(a));  // the base id first
}

TEST(CanTiming, QueuedFramesGoLowestIdFirstWithoutPreemption) {
  TimedFrame f[3] = {at(3, 8), at(1, 8), at(2, 8, 10000)};  // id 2 ready at 10 us
  LONGS_EQUAL(405000, schedule_can_frames(f, 3, 1000000));
  LONGS_EQUAL(0, f[1].start_ns);       // id 1 first
  LONGS_EQUAL(135000, f[2].start_ns);  // id 2 was ready during id 1: next
  LONGS_EQUAL(270000, f[0].start_ns);
  LONGS_EQUAL(405000, f[0].done_ns);
}

TEST(CanTiming, AReplyStartsAfterItsCommandAndItsLatency) {
  // Command to drive 5 (id 5), command to drive 6, drive 5's reply (id 0, 6 bytes).
  TimedFrame f[3] = {at(5, 8), at(6, 8), at(0, 6)};
  f[2].after = 0;
  f[2].latency_ns = 10000;  // the reply is queued 10 us after the command arrived
  LONGS_EQUAL(385000, schedule_can_frames(f, 3, 1000000));
  LONGS_EQUAL(135000, f[1].start_ns);  // the bus does not wait for the reply
  LONGS_EQUAL(270000, f[2].start_ns);
  f[2].latency_ns = 0;  // ready when command 5 ends: beats command 6 (id 0 < 6)
  LONGS_EQUAL(385000, schedule_can_frames(f, 3, 1000000));
  LONGS_EQUAL(135000, f[2].start_ns);
  LONGS_EQUAL(250000, f[1].start_ns);
  // 500 kbit/s: every time doubles.
  LONGS_EQUAL(770000, schedule_can_frames(f, 3, 500000));
}

TEST(CanTiming, TheQuadrupedOnOneBusNeedsFourMilliseconds) {
  // 12 MIT commands (8 bytes), each answered by a 6-byte reply, and the 7 IMU frames.
  TimedFrame f[31];
  for (int j = 0; j < 12; ++j) {
    f[j] = at(static_cast<std::uint32_t>(j + 1), 8);
    f[12 + j] = at(0, 6);
    f[12 + j].after = j;
  }
  for (int i = 0; i < 7; ++i) f[24 + i] = at(0x090u + static_cast<std::uint32_t>(i), 8);
  // 12 x 135 + 12 x 115 + 7 x 135 bit times, back to back.
  LONGS_EQUAL((12 * 135 + 12 * 115 + 7 * 135) * 1000LL, schedule_can_frames(f, 31, 1000000));
  // The IMU frames have the highest ids: they go last, long after a 1 ms cycle.
  CHECK_TRUE(f[24].start_ns > 1000000);
}

TEST(CanTiming, BadDependenciesAreReported) {
  TimedFrame f[2] = {at(1, 8), at(2, 8)};
  f[0].after = 1;
  f[1].after = 0;
  LONGS_EQUAL(-1, schedule_can_frames(f, 2, 1000000));
  f[1].after = 5;
  LONGS_EQUAL(-1, schedule_can_frames(f, 2, 1000000));
  LONGS_EQUAL(-1, schedule_can_frames(f, 0, 0));
}
