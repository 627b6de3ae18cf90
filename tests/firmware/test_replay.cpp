// firmware/replay on the host: the recording's byte layout (replay_format.h) against bytes
// written out by hand from the documented layout, and the per-cycle comparison of sent frames
// (frame_compare.h) on MIT setpoint frames packed by hand from the MIT bit layout (16-bit
// position, then 12-bit velocity, kp, kd, torque, big-endian), not by the codec under test.
#include <cstdint>
#include <cstring>

#include "CppUTest/TestHarness.h"
#include "firmware/replay/frame_compare.h"
#include "firmware/replay/replay_format.h"

namespace {

using hqpctl::hal::CanFrame;
namespace replay = hqpctl::firmware::replay;

CanFrame setpoint(std::uint32_t id, std::uint16_t p, std::uint16_t v, std::uint16_t kp, std::uint16_t kd,
                  std::uint16_t t) {
  CanFrame f;
  f.id = id;
  f.len = 8;
  f.flags = 0;
  f.data[0] = static_cast<std::uint8_t>(p >> 8);
  f.data[1] = static_cast<std::uint8_t>(p & 0xFF);
  f.data[2] = static_cast<std::uint8_t>(v >> 4);
  f.data[3] = static_cast<std::uint8_t>(((v & 0xF) << 4) | (kp >> 8));
  f.data[4] = static_cast<std::uint8_t>(kp & 0xFF);
  f.data[5] = static_cast<std::uint8_t>(kd >> 4);
  f.data[6] = static_cast<std::uint8_t>(((kd & 0xF) << 4) | (t >> 8));
  f.data[7] = static_cast<std::uint8_t>(t & 0xFF);
  return f;
}

// The enter-motor-mode frame: FF x 7, FC.
CanFrame enter_motor_mode(std::uint32_t id) {
  CanFrame f;
  f.id = id;
  f.len = 8;
  for (int i = 0; i < 7; ++i) f.data[i] = 0xFF;
  f.data[7] = 0xFC;
  return f;
}

}  // namespace

TEST_GROUP(ReplayFormat){};

TEST(ReplayFormat, HeaderBytesAreTheDocumentedLayout) {
  replay::Header h;
  h.cycles = 3000;
  h.scalar_bits = 32;
  h.period_s = 1e-3;
  h.stand_height_m = 0.3;
  h.seed = 0x0102030405060708ull;
  std::strcpy(h.scenario, "three-legs");
  std::uint8_t b[replay::kHeaderBytes];
  replay::encode_header(h, b);
  MEMCMP_EQUAL("HQPREPL1", b, 8);
  const std::uint8_t version_cycles_bits[12] = {1, 0, 0, 0, 0xB8, 0x0B, 0, 0, 32, 0, 0, 0};
  MEMCMP_EQUAL(version_cycles_bits, b + 8, 12);
  double period = 0.0;
  std::memcpy(&period, b + 24, 8);  // the host is little-endian IEEE 754, as the format
  DOUBLES_EQUAL(1e-3, period, 0.0);
  const std::uint8_t seed[8] = {8, 7, 6, 5, 4, 3, 2, 1};
  MEMCMP_EQUAL(seed, b + 40, 8);
  STRCMP_EQUAL("three-legs", reinterpret_cast<const char*>(b + 48));

  replay::Header back;
  CHECK(replay::decode_header(b, back) == replay::HeaderStatus::kOk);
  UNSIGNED_LONGS_EQUAL(3000, back.cycles);
  DOUBLES_EQUAL(0.3, back.stand_height_m, 0.0);
  b[0] = 'X';
  CHECK(replay::decode_header(b, back) == replay::HeaderStatus::kBadMagic);
}

TEST(ReplayFormat, FrameBytesAreTheDocumentedLayout) {
  const std::uint8_t bytes[replay::kFrameBytes] = {0x34, 0x12, 0, 0, 6, 0, 0, 0, 1, 2, 3, 4, 5, 6, 0, 0};
  const CanFrame f = replay::decode_frame(bytes);
  UNSIGNED_LONGS_EQUAL(0x1234, f.id);
  UNSIGNED_LONGS_EQUAL(6, f.len);
  UNSIGNED_LONGS_EQUAL(5, f.data[4]);
  std::uint8_t again[replay::kFrameBytes] = {};
  replay::encode_frame(f, again);
  MEMCMP_EQUAL(bytes, again, replay::kFrameBytes);
}

TEST_GROUP(FrameCompare) {
  replay::CommandTolerance tau_one;
  void setup() override { tau_one.t = 1; }
};

TEST(FrameCompare, IdenticalFramesAreBitEqual) {
  const CanFrame a[2] = {setpoint(1, 32768, 2048, 100, 200, 2048), enter_motor_mode(2)};
  const replay::CycleDiff d = replay::compare_sent_frames(a, 2, a, 2, replay::CommandTolerance{});
  CHECK(d.status == replay::CompareStatus::kEqual);
  LONGS_EQUAL(-1, d.frame);
}

TEST(FrameCompare, OneTorqueCodeIsWithinATorqueToleranceOfOne) {
  const CanFrame ref[2] = {setpoint(1, 32768, 2048, 100, 200, 2048), setpoint(2, 1000, 2000, 0, 50, 4095)};
  const CanFrame got[2] = {ref[0], setpoint(2, 1000, 2000, 0, 50, 4094)};
  replay::CycleDiff d = replay::compare_sent_frames(got, 2, ref, 2, tau_one);
  CHECK(d.status == replay::CompareStatus::kWithinTolerance);
  LONGS_EQUAL(1, d.frame);
  LONGS_EQUAL(1, d.frames_not_equal);
  UNSIGNED_LONGS_EQUAL(1, d.max_abs.t);
  UNSIGNED_LONGS_EQUAL(0, d.max_abs.p);
  // bit-equal required: the same difference fails, and names the field, frame and sign
  d = replay::compare_sent_frames(got, 2, ref, 2, replay::CommandTolerance{});
  CHECK(d.status == replay::CompareStatus::kBeyondTolerance);
  LONGS_EQUAL(1, d.frame);
  UNSIGNED_LONGS_EQUAL(2, d.id);
  CHECK(d.field == replay::CommandField::kT);
  LONGS_EQUAL(-1, d.code_diff);
}

TEST(FrameCompare, EveryFieldIsCheckedAgainstItsOwnTolerance) {
  const CanFrame ref = setpoint(3, 40000, 1000, 500, 600, 700);
  const CanFrame off[5] = {setpoint(3, 40002, 1000, 500, 600, 700), setpoint(3, 40000, 998, 500, 600, 700),
                           setpoint(3, 40000, 1000, 503, 600, 700), setpoint(3, 40000, 1000, 500, 596, 700),
                           setpoint(3, 40000, 1000, 500, 600, 702)};
  const replay::CommandField field[5] = {replay::CommandField::kP, replay::CommandField::kV, replay::CommandField::kKp,
                                         replay::CommandField::kKd, replay::CommandField::kT};
  const std::int32_t diff[5] = {2, -2, 3, -4, 2};
  for (int k = 0; k < 5; ++k) {
    const replay::CycleDiff d = replay::compare_sent_frames(&off[k], 1, &ref, 1, tau_one);
    CHECK(d.status == replay::CompareStatus::kBeyondTolerance);
    CHECK(d.field == field[k]);
    LONGS_EQUAL(diff[k], d.code_diff);
  }
  replay::CommandTolerance wide;
  wide.p = wide.v = 2;
  wide.kp = 3;
  wide.kd = 4;
  wide.t = 2;
  for (int k = 0; k < 5; ++k) {
    CHECK(replay::compare_sent_frames(&off[k], 1, &ref, 1, wide).status == replay::CompareStatus::kWithinTolerance);
  }
}

TEST(FrameCompare, OtherIdsSpecialFramesAndCountsMustBeIdentical) {
  const CanFrame ref = setpoint(4, 100, 100, 100, 100, 100);
  replay::CommandTolerance any;
  any.p = any.v = any.kp = any.kd = any.t = 0xFFFF;
  const CanFrame other_id = setpoint(5, 100, 100, 100, 100, 100);
  CHECK(replay::compare_sent_frames(&other_id, 1, &ref, 1, any).status == replay::CompareStatus::kFrameDiffers);
  const CanFrame special = enter_motor_mode(4);
  CHECK(replay::compare_sent_frames(&special, 1, &ref, 1, any).status == replay::CompareStatus::kFrameDiffers);
  const CanFrame two[2] = {ref, ref};
  const replay::CycleDiff d = replay::compare_sent_frames(two, 2, &ref, 1, any);
  CHECK(d.status == replay::CompareStatus::kCountDiffers);
  LONGS_EQUAL(1, d.frame);
}
