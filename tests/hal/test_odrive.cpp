// hal/odrive: CAN Simple frames against byte vectors worked out by hand (id = node << 5 | cmd,
// little-endian IEEE-754 floats), and the joint driver.
#include <CppUTest/TestHarness.h>

#include <cmath>

#include "hal/can/loopback_bus.h"
#include "hal/odrive/odrive_joint_driver.h"
#include "hal/odrive/odrive_protocol.h"

using namespace hqpctl::hal;
namespace od = hqpctl::hal::odrive;

namespace {
void check_bytes(const std::uint8_t* expected, std::uint8_t len, const CanFrame& f) {
  LONGS_EQUAL(len, f.len);
  for (int i = 0; i < len; ++i) BYTES_EQUAL(expected[i], f.data[i]);
}
}  // namespace

TEST_GROUP(OdriveProtocol){};

TEST(OdriveProtocol, HostToDriveVectors) {
  CanFrame f = od::set_axis_state(3, od::AxisState::kClosedLoopControl);
  LONGS_EQUAL(0x67, f.id);  // 3 << 5 | 0x07
  const std::uint8_t closed_loop[4] = {0x08, 0, 0, 0};
  check_bytes(closed_loop, 4, f);

  f = od::set_controller_mode(3, od::ControlMode::kTorque, od::InputMode::kPassthrough);
  LONGS_EQUAL(0x6B, f.id);
  const std::uint8_t mode[8] = {1, 0, 0, 0, 1, 0, 0, 0};
  check_bytes(mode, 8, f);

  CHECK(od::set_input_torque(3, 1.5f, f));  // 1.5f = 0x3FC00000
  LONGS_EQUAL(0x6E, f.id);
  const std::uint8_t torque[4] = {0x00, 0x00, 0xC0, 0x3F};
  check_bytes(torque, 4, f);

  CHECK(od::set_input_pos(1, 2.0f, 0.5f, -0.25f, f));  // 2.0f = 0x40000000, 500 = 0x01F4, -250 = 0xFF06
  LONGS_EQUAL(0x2C, f.id);
  const std::uint8_t pos[8] = {0x00, 0x00, 0x00, 0x40, 0xF4, 0x01, 0x06, 0xFF};
  check_bytes(pos, 8, f);

  f = od::clear_errors(63);
  LONGS_EQUAL(0x7F8, f.id);  // 63 << 5 | 0x18
  f = od::request(2, od::Cmd::kEncoderEstimates);
  LONGS_EQUAL(0x49, f.id);
  CHECK(f.remote());
  LONGS_EQUAL(0, f.len);
}

TEST(OdriveProtocol, NonFiniteNeverEncoded) {
  CanFrame f;
  f.id = 0x5;
  CHECK_FALSE(od::set_input_torque(1, std::nanf(""), f));
  CHECK_FALSE(od::set_input_pos(1, 0.0f, INFINITY, 0.0f, f));
  CHECK_FALSE(od::set_absolute_position(1, -INFINITY, f));
  LONGS_EQUAL(0x5, f.id);
}

TEST(OdriveProtocol, DriveToHostDecoding) {
  // Encoder estimates: pos 0.25 (0x3E800000), vel -1.0 (0xBF800000).
  const std::uint8_t enc[8] = {0x00, 0x00, 0x80, 0x3E, 0x00, 0x00, 0x80, 0xBF};
  od::EncoderEstimates e;
  CHECK(od::decode_encoder_estimates(make_frame(od::make_id(2, od::Cmd::kEncoderEstimates), enc, 8), e));
  DOUBLES_EQUAL(0.25, e.pos_turns, 0.0);
  DOUBLES_EQUAL(-1.0, e.vel_turns_s, 0.0);
  CHECK_FALSE(od::decode_encoder_estimates(make_frame(od::make_id(2, od::Cmd::kEncoderEstimates), enc, 4), e));
  CHECK_FALSE(od::decode_encoder_estimates(make_frame(od::make_id(2, od::Cmd::kHeartbeat), enc, 8), e));
  // Heartbeat: axis_error 0x00000010, state 8, result 0, trajectory done.
  const std::uint8_t hb[8] = {0x10, 0, 0, 0, 8, 0, 1, 0};
  od::Heartbeat h;
  CHECK(od::decode_heartbeat(make_frame(od::make_id(2, od::Cmd::kHeartbeat), hb, 8), h));
  LONGS_EQUAL(0x10, h.axis_error);
  LONGS_EQUAL(8, h.axis_state);
  CHECK(h.trajectory_done);
}

TEST_GROUP(OdriveJointDriver) {
  LoopbackHub hub;
  LoopbackBus<32> host{hub};
  LoopbackBus<32> drive{hub};
};

TEST(OdriveJointDriver, EnableSetsTorqueModeThenClosedLoop) {
  OdriveDriverConfig cfg;
  cfg.node_id = 5;
  OdriveJointDriver d(host, cfg);
  CHECK(d.enable() == TxStatus::kOk);
  CHECK(d.disable() == TxStatus::kOk);
  CanFrame f;
  CHECK(drive.receive(f, 0) == RxStatus::kOk);
  LONGS_EQUAL(od::make_id(5, od::Cmd::kSetControllerMode), f.id);
  CHECK(drive.receive(f, 0) == RxStatus::kOk);
  LONGS_EQUAL(od::make_id(5, od::Cmd::kSetAxisState), f.id);
  LONGS_EQUAL(8, od::get_u32(f.data));
  CHECK(drive.receive(f, 0) == RxStatus::kOk);
  LONGS_EQUAL(1, od::get_u32(f.data));  // idle
}

TEST(OdriveJointDriver, StateFromFramesAndImpedanceLaw) {
  OdriveDriverConfig cfg;
  cfg.node_id = 2;
  cfg.torque_limit = 1.5f;
  OdriveJointDriver d(host, cfg);
  const std::uint8_t enc[8] = {0x00, 0x00, 0x80, 0x3E, 0x00, 0x00, 0x80, 0xBF};
  const std::uint8_t hb[8] = {0x10, 0, 0, 0, 8, 0, 0, 0};
  CHECK(d.on_frame(make_frame(od::make_id(2, od::Cmd::kEncoderEstimates), enc, 8)) == FrameMatch::kAccepted);
  CHECK(d.on_frame(make_frame(od::make_id(3, od::Cmd::kEncoderEstimates), enc, 8)) == FrameMatch::kNotMine);
  CHECK(d.on_frame(make_frame(od::make_id(2, od::Cmd::kEncoderEstimates), enc, 3)) == FrameMatch::kRejected);
  CHECK(d.on_frame(make_frame(od::make_id(2, od::Cmd::kHeartbeat), hb, 8)) == FrameMatch::kAccepted);
  const double pi = 3.14159265358979;
  DOUBLES_EQUAL(pi / 2, d.state().q, 1e-6);
  DOUBLES_EQUAL(-2 * pi, d.state().qd, 1e-5);
  CHECK(d.state().fault == DriveFault::kOther);
  LONGS_EQUAL(0x10, d.state().raw_error);
  CHECK(d.state().enabled);
  LONGS_EQUAL(1, d.counters().rejected_short);
  LONGS_EQUAL(1, d.state().replies);

  // tau = 0.4 (0.2) + 0.05 (0 - (-2 pi)) + 0.3 = 0.08 + 0.314159 + 0.3 = 0.694159 (inside the limit)
  JointCommand c;
  c.q_des = static_cast<float>(pi / 2 + 0.2);
  c.kp = 0.4f;
  c.kd = 0.05f;
  c.tau_ff = 0.3f;
  CHECK(d.command(c) == CommandStatus::kSent);
  CanFrame f;
  CHECK(drive.receive(f, 0) == RxStatus::kOk);
  LONGS_EQUAL(od::make_id(2, od::Cmd::kSetInputTorque), f.id);
  DOUBLES_EQUAL(0.08 + 0.05 * 2 * pi + 0.3, od::get_f32(f.data), 1e-5);
  c.tau_ff = 5.0f;
  CHECK(d.command(c) == CommandStatus::kClamped);
  CHECK(drive.receive(f, 0) == RxStatus::kOk);
  DOUBLES_EQUAL(1.5, od::get_f32(f.data), 0.0);
  c.kp = std::nanf("");
  CHECK(d.command(c) == CommandStatus::kNonFinite);
  CHECK(drive.receive(f, 0) == RxStatus::kTimeout);
}
