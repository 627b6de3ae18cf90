// hal/mit: codec against byte vectors worked out by hand from the documented layout, range
// ends, clamping, NaN/Inf, special frames, malformed replies; the joint driver on a loopback.
#include <CppUTest/TestHarness.h>

#include <cmath>
#include <limits>

#include "hal/can/loopback_bus.h"
#include "hal/mit/mit_codec.h"
#include "hal/joint/joint_dispatch.h"
#include "hal/mit/mit_joint_driver.h"

using namespace hqpctl::hal;

namespace {
const MitLimits kAk80 = mit_limits_for(MitDriveModel::kAk80_6_V2);
void check_bytes(const std::uint8_t (&expected)[8], const CanFrame& f) {
  LONGS_EQUAL(8, f.len);
  for (int i = 0; i < 8; ++i) BYTES_EQUAL(expected[i], f.data[i]);
}
JointCommand cmd(float q, float qd, float kp, float kd, float t) {
  JointCommand c;
  c.q_des = q;
  c.qd_des = qd;
  c.kp = kp;
  c.kd = kd;
  c.tau_ff = t;
  return c;
}
}  // namespace

TEST_GROUP(MitCodec){};

TEST(MitCodec, HandComputedCommandVector) {
  // AK80-6: q 1 rad -> (13.5)(65535)/25 = 35388.9 -> 35389 = 0x8A3D; qd 10 -> 86*4095/152 =
  // 2316.9 -> 0x90D; kp 100 -> 819 = 0x333; kd 1 -> 0x333; tau -3 -> 9*4095/24 = 1535.6 -> 0x600.
  // Bytes: 8A 3D | 90 | D<<4|3 | 33 | 33 | 3<<4|6 | 00.
  CanFrame f;
  CHECK(encode_mit_command(kAk80, 0x05, cmd(1.0f, 10.0f, 100.0f, 1.0f, -3.0f), f) == MitEncodeStatus::kOk);
  LONGS_EQUAL(0x05, f.id);
  CHECK_FALSE(f.extended());
  const std::uint8_t expected[8] = {0x8A, 0x3D, 0x90, 0xD3, 0x33, 0x33, 0x36, 0x00};
  check_bytes(expected, f);
  const MitCommandCodes c = unpack_mit_command_codes(f);
  LONGS_EQUAL(0x8A3D, c.p);
  LONGS_EQUAL(0x90D, c.v);
  LONGS_EQUAL(0x333, c.kp);
  LONGS_EQUAL(0x333, c.kd);
  LONGS_EQUAL(0x600, c.t);
}

TEST(MitCodec, RangeEndsGiveAllZeroAndAllOnes) {
  CanFrame f;
  CHECK(encode_mit_command(kAk80, 1, cmd(-12.5f, -76.0f, 0.0f, 0.0f, -12.0f), f) == MitEncodeStatus::kOk);
  const std::uint8_t zeros[8] = {0, 0, 0, 0, 0, 0, 0, 0};
  check_bytes(zeros, f);
  CHECK(encode_mit_command(kAk80, 1, cmd(12.5f, 76.0f, 500.0f, 5.0f, 12.0f), f) == MitEncodeStatus::kOk);
  const std::uint8_t ones[8] = {0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF};
  check_bytes(ones, f);
  CHECK(classify_mit_frame(f) == MitFrameKind::kCommand);  // FF..FF is not a special frame
  JointCommand back;
  CHECK(decode_mit_command(kAk80, f, back) == MitDecodeStatus::kOk);
  DOUBLES_EQUAL(12.5, back.q_des, 1e-6);
  DOUBLES_EQUAL(76.0, back.qd_des, 1e-5);
  DOUBLES_EQUAL(500.0, back.kp, 1e-4);
  DOUBLES_EQUAL(5.0, back.kd, 1e-6);
  DOUBLES_EQUAL(12.0, back.tau_ff, 1e-6);
}

TEST(MitCodec, RoundTripErrorAtMostHalfAStep) {
  const double step_p = 25.0 / 65535.0, step_v = 152.0 / 4095.0, step_t = 24.0 / 4095.0;
  for (int i = 0; i <= 1000; ++i) {
    const float s = static_cast<float>(i) / 1000.0f;
    const JointCommand c =
        cmd(-12.5f + 25.0f * s, -76.0f + 152.0f * s, 500.0f * s, 5.0f * (1.0f - s), -12.0f + 24.0f * s);
    CanFrame f;
    CHECK(encode_mit_command(kAk80, 1, c, f) != MitEncodeStatus::kNonFinite);
    JointCommand b;
    if (classify_mit_frame(f) != MitFrameKind::kCommand) FAIL("command encoded as a special frame");
    CHECK(decode_mit_command(kAk80, f, b) == MitDecodeStatus::kOk);
    DOUBLES_EQUAL(c.q_des, b.q_des, 0.5 * step_p + 1e-5);
    DOUBLES_EQUAL(c.qd_des, b.qd_des, 0.5 * step_v + 1e-5);
    DOUBLES_EQUAL(c.kp, b.kp, 0.5 * 500.0 / 4095.0 + 1e-4);
    DOUBLES_EQUAL(c.kd, b.kd, 0.5 * 5.0 / 4095.0 + 1e-6);
    DOUBLES_EQUAL(c.tau_ff, b.tau_ff, 0.5 * step_t + 1e-5);
  }
}

TEST(MitCodec, BeyondRangeIsClampedAndReported) {
  CanFrame f;
  CHECK(encode_mit_command(kAk80, 1, cmd(100.0f, -1000.0f, 900.0f, -1.0f, 1e9f), f) == MitEncodeStatus::kClamped);
  JointCommand b;
  CHECK(decode_mit_command(kAk80, f, b) == MitDecodeStatus::kOk);
  DOUBLES_EQUAL(12.5, b.q_des, 1e-6);
  DOUBLES_EQUAL(-76.0, b.qd_des, 1e-6);
  DOUBLES_EQUAL(500.0, b.kp, 1e-4);
  DOUBLES_EQUAL(0.0, b.kd, 1e-9);
  DOUBLES_EQUAL(12.0, b.tau_ff, 1e-6);
  // The truncating reference would wrap 13 rad into a small code; clamping must not.
  CHECK(encode_mit_command(kAk80, 1, cmd(13.0f, 0, 0, 0, 0), f) == MitEncodeStatus::kClamped);
  LONGS_EQUAL(0xFFFF, unpack_mit_command_codes(f).p);
}

TEST(MitCodec, NanAndInfNeverReachTheWire) {
  const float bad[] = {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(),
                       -std::numeric_limits<float>::infinity()};
  for (float x : bad) {
    for (int field = 0; field < 5; ++field) {
      JointCommand c = cmd(0.1f, 0.2f, 10.0f, 0.5f, 0.3f);
      float* fields[5] = {&c.q_des, &c.qd_des, &c.kp, &c.kd, &c.tau_ff};
      *fields[field] = x;
      CanFrame f;
      f.id = 0x7AB;
      f.len = 3;
      f.data[0] = 0x5A;
      CHECK(encode_mit_command(kAk80, 1, c, f) == MitEncodeStatus::kNonFinite);
      LONGS_EQUAL(0x7AB, f.id);  // untouched
      LONGS_EQUAL(3, f.len);
      BYTES_EQUAL(0x5A, f.data[0]);
    }
  }
}

TEST(MitCodec, BadLimitsRejected) {
  MitLimits l = kAk80;
  l.kd_max = l.kd_min;
  CanFrame f;
  CHECK(encode_mit_command(l, 1, cmd(0, 0, 0, 0, 0), f) == MitEncodeStatus::kBadLimits);
  l = kAk80;
  l.p_max = std::numeric_limits<float>::quiet_NaN();
  CHECK(encode_mit_command(l, 1, cmd(0, 0, 0, 0, 0), f) == MitEncodeStatus::kBadLimits);
}

TEST(MitCodec, SpecialFramesAndTheirNearMisses) {
  const std::uint8_t enter[8] = {0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFC};
  const std::uint8_t exit_[8] = {0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFD};
  const std::uint8_t zero[8] = {0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFE};
  CanFrame f = make_mit_special(3, MitFrameKind::kEnterMotorMode);
  LONGS_EQUAL(3, f.id);
  check_bytes(enter, f);
  CHECK(classify_mit_frame(f) == MitFrameKind::kEnterMotorMode);
  f = make_mit_special(3, MitFrameKind::kExitMotorMode);
  check_bytes(exit_, f);
  CHECK(classify_mit_frame(f) == MitFrameKind::kExitMotorMode);
  f = make_mit_special(3, MitFrameKind::kSetZero);
  check_bytes(zero, f);
  CHECK(classify_mit_frame(f) == MitFrameKind::kSetZero);
  f.len = 7;
  CHECK(classify_mit_frame(f) == MitFrameKind::kCommand);
  // A command with every field at max and tau code 0xFFD would be "exit motor mode".
  const float tau_ffd = static_cast<float>(0xFFD) * 24.0f / 4095.0f - 12.0f;
  CHECK(encode_mit_command(kAk80, 3, cmd(12.5f, 76.0f, 500.0f, 5.0f, tau_ffd), f) == MitEncodeStatus::kClamped);
  CHECK(classify_mit_frame(f) == MitFrameKind::kCommand);
  LONGS_EQUAL(0xFFB, unpack_mit_command_codes(f).t);
  JointCommand b;
  CHECK(decode_mit_command(kAk80, make_mit_special(3, MitFrameKind::kSetZero), b) == MitDecodeStatus::kSpecial);
}

TEST(MitCodec, HandComputedReplyVector) {
  // 01 | 8A 3D | 90 | D<<4|6 | 00 | 70 | 02: motor 1, p 0x8A3D, v 0x90D, i 0x600, 70-40 = 30 C,
  // error 2 (over-current).
  const std::uint8_t bytes[8] = {0x01, 0x8A, 0x3D, 0x90, 0xD6, 0x00, 70, 2};
  const CanFrame f = make_frame(0, bytes, 8);
  MitReply r;
  CHECK(decode_mit_reply(kAk80, 1, f, r) == MitDecodeStatus::kOk);
  DOUBLES_EQUAL(35389.0 * 25.0 / 65535.0 - 12.5, r.q, 1e-5);
  DOUBLES_EQUAL(2317.0 * 152.0 / 4095.0 - 76.0, r.qd, 1e-4);
  DOUBLES_EQUAL(1536.0 * 24.0 / 4095.0 - 12.0, r.tau, 1e-5);
  CHECK(r.has_temperature);
  DOUBLES_EQUAL(30.0, r.temperature_c, 1e-6);
  LONGS_EQUAL(2, r.error_code);
  // And the encoder produces the same bytes from those values.
  CanFrame g;
  CHECK(encode_mit_reply(kAk80, 0, r, true, g) == MitEncodeStatus::kOk);
  check_bytes(bytes, g);
  // 6-byte form.
  CanFrame s = make_frame(0, bytes, 6);
  CHECK(decode_mit_reply(kAk80, 1, s, r) == MitDecodeStatus::kOk);
  CHECK_FALSE(r.has_temperature);
  LONGS_EQUAL(0, r.error_code);
}

TEST(MitCodec, MalformedRepliesRejected) {
  const std::uint8_t bytes[8] = {0x01, 0x8A, 0x3D, 0x90, 0xD6, 0x00, 70, 0};
  MitReply r;
  r.q = 42.0f;
  CHECK(decode_mit_reply(kAk80, 1, make_frame(0, bytes, 5), r) == MitDecodeStatus::kShort);
  CHECK(decode_mit_reply(kAk80, 1, make_frame(0, bytes, 0), r) == MitDecodeStatus::kShort);
  CHECK(decode_mit_reply(kAk80, 1, make_frame(0, bytes, 7), r) == MitDecodeStatus::kLong);
  CanFrame long_frame = make_frame(0, bytes, 8);
  long_frame.len = 12;  // a corrupted length from a bad driver
  CHECK(decode_mit_reply(kAk80, 1, long_frame, r) == MitDecodeStatus::kLong);
  CHECK(decode_mit_reply(kAk80, 2, make_frame(0, bytes, 8), r) == MitDecodeStatus::kWrongId);
  CanFrame ext = make_frame(0, bytes, 8, true);
  CHECK(decode_mit_reply(kAk80, 1, ext, r) == MitDecodeStatus::kMalformed);
  DOUBLES_EQUAL(42.0, r.q, 0.0);  // untouched by every rejection
}

TEST_GROUP(MitJointDriver) {
  LoopbackHub hub;
  LoopbackBus<32> controller{hub};
  LoopbackBus<32> wire{hub};  // plays the drive side by hand
  MitDriverConfig config() {
    MitDriverConfig c;
    c.motor_id = 4;
    c.reply_can_id = 0;
    c.limits = kAk80;
    return c;
  }
};

TEST(MitJointDriver, SendsSpecialAndCommandFrames) {
  MitJointDriver d(controller, config());
  CHECK(d.enable() == TxStatus::kOk);
  CHECK(d.command(cmd(1.0f, 10.0f, 100.0f, 1.0f, -3.0f)) == CommandStatus::kSent);
  CHECK(d.command(cmd(20.0f, 0, 0, 0, 0)) == CommandStatus::kClamped);
  CHECK(d.command(cmd(std::nanf(""), 0, 0, 0, 0)) == CommandStatus::kNonFinite);
  CHECK(d.set_zero() == TxStatus::kOk);
  CHECK(d.disable() == TxStatus::kOk);
  CanFrame f;
  CHECK(wire.receive(f, 0) == RxStatus::kOk);
  CHECK(classify_mit_frame(f) == MitFrameKind::kEnterMotorMode);
  LONGS_EQUAL(4, f.id);
  CHECK(wire.receive(f, 0) == RxStatus::kOk);
  const std::uint8_t expected[8] = {0x8A, 0x3D, 0x90, 0xD3, 0x33, 0x33, 0x36, 0x00};
  check_bytes(expected, f);
  CHECK(wire.receive(f, 0) == RxStatus::kOk);  // clamped one
  CHECK(wire.receive(f, 0) == RxStatus::kOk);
  CHECK(classify_mit_frame(f) == MitFrameKind::kSetZero);  // NaN command sent nothing
  CHECK(wire.receive(f, 0) == RxStatus::kOk);
  CHECK(classify_mit_frame(f) == MitFrameKind::kExitMotorMode);
  CHECK(wire.receive(f, 0) == RxStatus::kTimeout);
  LONGS_EQUAL(2, d.counters().commands_sent);
  LONGS_EQUAL(1, d.counters().clamped_commands);
  LONGS_EQUAL(1, d.counters().rejected_nonfinite);
}

TEST(MitJointDriver, AcceptsItsRepliesAndCountsRejects) {
  MitJointDriver d(controller, config());
  d.enable();
  hub.set_time_ns(123456);
  const std::uint8_t good[8] = {0x04, 0x8A, 0x3D, 0x90, 0xD6, 0x00, 70, 1};
  const std::uint8_t other[8] = {0x05, 0x00, 0x00, 0x00, 0x00, 0x00, 70, 0};
  wire.send(make_frame(0, good, 8));
  wire.send(make_frame(0, other, 8));     // another motor's reply
  wire.send(make_frame(0, good, 4));      // short
  wire.send(make_frame(0, good, 7));      // odd length
  wire.send(make_frame(0, good, 0));      // no motor id at all
  wire.send(make_frame(0x123, good, 8));  // another CAN id
  FrameMatch m[6];
  CanFrame f;
  for (auto& x : m) {
    CHECK(controller.receive(f, 0) == RxStatus::kOk);
    x = d.on_frame(f);
  }
  CHECK(m[0] == FrameMatch::kAccepted);
  CHECK(m[1] == FrameMatch::kNotMine);
  CHECK(m[2] == FrameMatch::kRejected);
  CHECK(m[3] == FrameMatch::kRejected);
  CHECK(m[4] == FrameMatch::kRejected);
  CHECK(m[5] == FrameMatch::kNotMine);
  const JointState& s = d.state();
  DOUBLES_EQUAL(35389.0 * 25.0 / 65535.0 - 12.5, s.q, 1e-5);
  CHECK(s.fault == DriveFault::kOverTemperature);
  CHECK(s.enabled);
  LONGS_EQUAL(1, s.replies);
  LONGS_EQUAL(123456, s.last_reply_ns);
  LONGS_EQUAL(1000, reply_age_ns(s, 124456));
  LONGS_EQUAL(2, d.counters().rejected_short);
  LONGS_EQUAL(1, d.counters().rejected_long);
  LONGS_EQUAL(1, d.counters().replies_ok);
}

TEST(MitJointDriver, DispatchCountsUnclaimedAndRejectedFrames) {
  MitDriverConfig c4 = config();
  MitDriverConfig c6 = config();
  c6.motor_id = 6;
  MitJointDriver d4(controller, c4), d6(controller, c6);
  JointDriver* drivers[2] = {&d4, &d6};
  const std::uint8_t r4[8] = {0x04, 0x80, 0x00, 0x80, 0x08, 0x00, 70, 0};
  const std::uint8_t r6[8] = {0x06, 0x80, 0x00, 0x80, 0x08, 0x00, 70, 0};
  const std::uint8_t r5[8] = {0x05, 0x80, 0x00, 0x80, 0x08, 0x00, 70, 0};
  wire.send(make_frame(0, r4, 8));
  wire.send(make_frame(0, r5, 8));     // motor 5: nobody's -> unclaimed (wrong id)
  wire.send(make_frame(0, r6, 6));     // 6-byte reply of motor 6
  wire.send(make_frame(0, r6, 3));     // motor 6, too short -> rejected by d6
  wire.send(make_frame(0x55, r4, 8));  // unknown CAN id -> unclaimed
  DispatchCounters dc;
  LONGS_EQUAL(3, dispatch_frames(controller, drivers, 2, 3, dc));  // bounded by max_frames
  LONGS_EQUAL(2, dispatch_frames(controller, drivers, 2, 16, dc));
  LONGS_EQUAL(5, dc.frames);
  LONGS_EQUAL(2, dc.accepted);
  LONGS_EQUAL(1, dc.rejected);
  LONGS_EQUAL(2, dc.unclaimed);
  LONGS_EQUAL(1, d4.state().replies);
  LONGS_EQUAL(1, d6.state().replies);
  LONGS_EQUAL(1, d6.counters().rejected_short);
  LONGS_EQUAL(0, d4.counters().rejected_short);
}
