// The pieces that cross the bus: the IMU stand-in's frames, the lockstep protocol, and the
// simulated MIT drive's torque law — each against values worked out here.
#include <CppUTest/TestHarness.h>
// after TestHarness.h (it needs SimpleString)
#include <CppUTest/MemoryLeakWarningPlugin.h>

#include <vector>

#include <cmath>
#include <cstring>

#include "firmware/control_loop/can_imu.h"
#include "hal/can/loopback_bus.h"
#include "hal/mit/mit_codec.h"
#include "host_sim/sim/lockstep.h"
#include "host_sim/sim/sim_robot.h"

using namespace hqpctl;

TEST_GROUP(CanImu){};

TEST(CanImu, SevenFramesCarryTheBaseStateAsFloat32) {
  firmware::BaseMeasurement<double> b;
  b.position = {0.1, -0.2, 0.3};
  b.quat_wxyz = {0.99, 0.01, -0.02, 0.1};
  b.linear_vel_world = {1.5, -2.5, 0.25};
  b.angular_vel_body = {-0.5, 0.75, 3.0};
  hal::CanFrame f[firmware::kImuFrames];
  firmware::encode_imu(b, 42u, 0x090, f);
  for (int i = 0; i < firmware::kImuFrames; ++i) {
    LONGS_EQUAL(0x090 + i, f[i].id);
    LONGS_EQUAL(8, f[i].len);
  }
  firmware::CanImuReceiver<double> rx(0x090);
  for (int i = 0; i < firmware::kImuFrames - 1; ++i) CHECK_TRUE(rx.accept(f[i]));
  LONGS_EQUAL(0, rx.samples());  // incomplete set: nothing published
  CHECK_TRUE(rx.accept(f[6]));
  LONGS_EQUAL(1, rx.samples());
  LONGS_EQUAL(42, rx.counter());
  // Exactly the float32 rounding of each value, nothing else.
  DOUBLES_EQUAL(static_cast<double>(0.1f), rx.last().position[0], 0.0);
  DOUBLES_EQUAL(static_cast<double>(-0.02f), rx.last().quat_wxyz[2], 0.0);
  DOUBLES_EQUAL(static_cast<double>(-2.5f), rx.last().linear_vel_world[1], 0.0);
  DOUBLES_EQUAL(static_cast<double>(3.0f), rx.last().angular_vel_body[2], 0.0);
  // Not ours: passed on.
  hal::CanFrame other;
  other.id = 0x097;
  other.len = 8;
  CHECK_FALSE(rx.accept(other));
}

TEST(CanImu, NonFiniteOrShortFramesAreCountedNotUsed) {
  firmware::BaseMeasurement<double> b;
  b.position = {1, 2, 3};
  hal::CanFrame f[firmware::kImuFrames];
  firmware::encode_imu(b, 1u, 0x090, f);
  firmware::CanImuReceiver<double> rx(0x090);
  for (auto& fr : f) rx.accept(fr);
  LONGS_EQUAL(1, rx.samples());
  b.position[1] = std::nan("");
  firmware::encode_imu(b, 2u, 0x090, f);
  for (auto& fr : f) rx.accept(fr);
  LONGS_EQUAL(1, rx.samples());  // the NaN set is dropped
  LONGS_EQUAL(1, rx.malformed());
  DOUBLES_EQUAL(2.0, rx.last().position[1], 0.0);  // the last good sample stays
  f[3].len = 4;
  CHECK_TRUE(rx.accept(f[3]));
  LONGS_EQUAL(2, rx.malformed());
}

TEST_GROUP(Lockstep){};

// Found by tests/fuzz (fuzz_can_imu; corpus/can_imu/regression_error_frame, regression_remote_frame): a remote or
// error frame on an IMU id was taken as that frame's 8 data bytes.
TEST(CanImu, RemoteAndErrorFramesAreNotData) {
  firmware::BaseMeasurement<double> b;
  b.position = {1, 2, 3};
  hal::CanFrame f[firmware::kImuFrames];
  firmware::encode_imu(b, 7u, 0x090, f);
  firmware::CanImuReceiver<double> rx(0x090);
  for (int i = 0; i < firmware::kImuFrames - 1; ++i) rx.accept(f[i]);
  hal::CanFrame last = f[firmware::kImuFrames - 1];
  last.flags = hal::CanFrame::kError;
  CHECK_FALSE(rx.accept(last));  // the bus's error report, not the IMU's frame
  last.flags = hal::CanFrame::kRemote;
  CHECK_TRUE(rx.accept(last));  // on an IMU id: consumed, but no data
  LONGS_EQUAL(0, rx.samples());
  LONGS_EQUAL(1, rx.malformed());
  CHECK_TRUE(rx.accept(f[firmware::kImuFrames - 1]));
  LONGS_EQUAL(1, rx.samples());
  LONGS_EQUAL(7, rx.counter());
}

namespace {
// CRC-16/CCITT-FALSE, bit by bit from its definition (poly 0x1021, init 0xFFFF, no reflection,
// no final xor): the reference for the receiver's nibble-table version.
std::uint16_t crc16_bitwise(const std::uint8_t* p, int n) {
  std::uint16_t crc = 0xFFFF;
  for (int i = 0; i < n; ++i) {
    crc = static_cast<std::uint16_t>(crc ^ (p[i] << 8));
    for (int b = 0; b < 8; ++b) crc = static_cast<std::uint16_t>((crc & 0x8000u) ? (crc << 1) ^ 0x1021u : crc << 1);
  }
  return crc;
}

firmware::BaseMeasurement<double> sample(double x) {
  firmware::BaseMeasurement<double> b;
  b.position = {x, 2 * x, 0.5};
  b.quat_wxyz = {1, 0, 0, 0};
  return b;
}
}  // namespace

TEST(CanImu, TheLastFrameCarriesTheCounterAndTheCrcOfTheSet) {
  const std::uint8_t check[] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
  LONGS_EQUAL(0x29B1, crc16_bitwise(check, 9));  // the CRC's published check value
  LONGS_EQUAL(0x29B1, firmware::detail::crc16_ccitt(check, 9));
  hal::CanFrame f[firmware::kImuFrames];
  firmware::encode_imu(sample(0.25), 0x1234u, 0x090, f);
  std::uint8_t bytes[8 * firmware::kImuFrames];
  for (int i = 0; i < firmware::kImuFrames; ++i) std::memcpy(bytes + 8 * i, f[i].data, 8);
  LONGS_EQUAL(0x34, bytes[52]);  // counter, little-endian
  LONGS_EQUAL(0x12, bytes[53]);
  LONGS_EQUAL(crc16_bitwise(bytes, 54), bytes[54] | (bytes[55] << 8));
}

TEST(CanImu, ALostFrameNeverMixesTwoSamples) {
  hal::CanFrame a[firmware::kImuFrames], b[firmware::kImuFrames];
  firmware::encode_imu(sample(1.0), 1u, 0x090, a);
  firmware::encode_imu(sample(2.0), 2u, 0x090, b);
  firmware::CanImuReceiver<double> rx(0x090);
  // Sample a without its frame 4, then sample b without its frame 0: before, frames 0..3 of a
  // and 4..6 of b (or 1..6 of b over a's 0) could become one pose.
  for (int i = 0; i < 7; ++i)
    if (i != 4) rx.accept(a[i]);
  for (int i = 1; i < 7; ++i) rx.accept(b[i]);
  LONGS_EQUAL(0, rx.samples());
  CHECK_TRUE(rx.torn() >= 1);
  // The one loss pattern the order rule cannot see: a's frames 0..2, then b's 3..6 (7 frames
  // lost in between). The CRC rejects it.
  firmware::CanImuReceiver<double> rx2(0x090);
  for (int i = 0; i < 3; ++i) rx2.accept(a[i]);
  for (int i = 3; i < 7; ++i) rx2.accept(b[i]);
  LONGS_EQUAL(0, rx2.samples());
  LONGS_EQUAL(1, rx2.torn());
  // Whole sets still pass, in any sequence after a torn one.
  for (const auto& fr : b) rx2.accept(fr);
  LONGS_EQUAL(1, rx2.samples());
  DOUBLES_EQUAL(2.0, rx2.last().position[0], 0.0);
}

TEST(CanImu, AResentSampleIsNotFresh) {
  hal::CanFrame a[firmware::kImuFrames], b[firmware::kImuFrames];
  firmware::encode_imu(sample(1.0), 7u, 0x090, a);
  firmware::encode_imu(sample(2.0), 8u, 0x090, b);
  firmware::CanImuReceiver<double> rx(0x090);
  for (const auto& fr : a) rx.accept(fr);
  for (const auto& fr : a) rx.accept(fr);  // the same set again
  LONGS_EQUAL(1, rx.samples());
  LONGS_EQUAL(1, rx.repeated());
  for (const auto& fr : b) rx.accept(fr);
  LONGS_EQUAL(2, rx.samples());
  LONGS_EQUAL(8, rx.counter());
  // Every frame twice in a row (CAN's double reception) is still one sample.
  hal::CanFrame c[firmware::kImuFrames];
  firmware::encode_imu(sample(3.0), 9u, 0x090, c);
  for (const auto& fr : c) {
    rx.accept(fr);
    rx.accept(fr);
  }
  LONGS_EQUAL(3, rx.samples());
  LONGS_EQUAL(0, rx.torn());
}

TEST(CanImu, ACorruptedPayloadFailsTheCrc) {
  hal::CanFrame a[firmware::kImuFrames];
  firmware::encode_imu(sample(1.0), 3u, 0x090, a);
  firmware::CanImuReceiver<double> rx(0x090);
  for (int bit = 0; bit < 8 * 8 * firmware::kImuFrames; ++bit) {  // every single-bit flip
    hal::CanFrame g[firmware::kImuFrames];
    for (int i = 0; i < firmware::kImuFrames; ++i) g[i] = a[i];
    g[bit / 64].data[(bit % 64) / 8] ^= static_cast<std::uint8_t>(1u << (bit % 8));
    for (const auto& fr : g) rx.accept(fr);
  }
  LONGS_EQUAL(0, rx.samples());
  LONGS_EQUAL(8 * 8 * firmware::kImuFrames, rx.torn());
}

// Found by tests/fuzz (fuzz_lockstep; corpus/lockstep/regression_remote_sync): a remote frame
// on the SYNC or STEP_DONE id with length 4 was read as a cycle number.
TEST(Lockstep, OnlyStandardDataFramesAreLockstepFrames) {
  std::uint32_t k = 99;
  hal::CanFrame f = sim::make_lockstep_frame(sim::kStepDoneId, 5);
  CHECK_TRUE(sim::is_lockstep_frame(f, sim::kStepDoneId, &k));
  LONGS_EQUAL(5, k);
  for (std::uint8_t flag : {hal::CanFrame::kRemote, hal::CanFrame::kError, hal::CanFrame::kExtended}) {
    f.flags = flag;
    k = 99;
    CHECK_FALSE(sim::is_lockstep_frame(f, sim::kStepDoneId, &k));
    LONGS_EQUAL(99, k);
  }
}

TEST(Lockstep, ControllerReadsOneCycleUpToStepDone) {
  hal::LoopbackHub hub;
  hal::LoopbackBus<64> ctrl_port(hub), robot(hub);
  sim::LockstepControllerBus bus(ctrl_port, 1000);
  bus.start();
  hal::CanFrame f;
  LONGS_EQUAL(static_cast<int>(hal::RxStatus::kTimeout),
              static_cast<int>(bus.receive(f, 0)));                                      // nothing to wait for yet
  LONGS_EQUAL(static_cast<int>(hal::TxStatus::kOk), static_cast<int>(bus.end_cycle()));  // SYNC(0)
  hal::CanFrame got;
  CHECK_TRUE(robot.receive(got, 0) == hal::RxStatus::kOk);
  std::uint32_t k = 99;
  CHECK_TRUE(sim::is_lockstep_frame(got, sim::kSyncId, &k));
  LONGS_EQUAL(0, k);
  const std::uint8_t data[2] = {1, 2};
  robot.send(hal::make_frame(0x000, data, 2));
  robot.send(hal::make_frame(0x090, data, 2));
  robot.send(sim::make_lockstep_frame(sim::kStepDoneId, 0));
  robot.send(hal::make_frame(0x005, data, 2));  // belongs to the next cycle
  bus.set_time_ns(123456);
  CHECK_TRUE(bus.receive(f, 0) == hal::RxStatus::kOk);
  LONGS_EQUAL(0x000, f.id);
  LONGS_EQUAL(123456, f.timestamp_ns);  // stamped with simulated time, not the bus's clock
  CHECK_TRUE(bus.receive(f, 0) == hal::RxStatus::kOk);
  LONGS_EQUAL(0x090, f.id);
  CHECK_TRUE(bus.receive(f, 0) == hal::RxStatus::kTimeout);  // STEP_DONE swallowed: cycle over
  CHECK_TRUE(bus.receive(f, 0) == hal::RxStatus::kTimeout);  // and stays over
  LONGS_EQUAL(static_cast<int>(sim::LockstepStatus::ok), static_cast<int>(bus.status()));
  bus.end_cycle();  // SYNC(1): the next cycle's frame is delivered now
  CHECK_TRUE(bus.receive(f, 0) == hal::RxStatus::kOk);
  LONGS_EQUAL(0x005, f.id);
}

TEST(Lockstep, WrongCycleNumberAndSilenceAreDetected) {
  hal::LoopbackHub hub;
  hal::LoopbackBus<64> ctrl_port(hub), robot(hub);
  sim::LockstepControllerBus bus(ctrl_port, 1000);
  bus.start();
  bus.end_cycle();
  robot.send(sim::make_lockstep_frame(sim::kStepDoneId, 7));
  hal::CanFrame f;
  bus.receive(f, 0);
  LONGS_EQUAL(static_cast<int>(sim::LockstepStatus::out_of_step), static_cast<int>(bus.status()));
  hal::LoopbackBus<64> ctrl2(hub);
  sim::LockstepControllerBus silent(ctrl2, 1000);
  silent.start();
  silent.end_cycle();
  CHECK_TRUE(silent.receive(f, 0) == hal::RxStatus::kTimeout);
  LONGS_EQUAL(static_cast<int>(sim::LockstepStatus::timeout), static_cast<int>(silent.status()));
}

TEST_GROUP(SimRobot){// See test_plant.cpp: libmujoco's parser and CppUTest's new/delete overloads disagree.
                     void setup() override{MemoryLeakWarningPlugin::saveAndDisableNewDeleteOverloads();
}
void teardown() override { MemoryLeakWarningPlugin::restoreNewDeleteOverloads(); }
}
;

// One lockstep cycle by hand: the plant's joints get the MIT law of the command as sent,
// evaluated at the joint state before the step; every command is answered with the state the
// drive sensed; the IMU frames and STEP_DONE follow.
TEST(SimRobot, AppliesTheMitLawOfEachCommandAndAnswersIt) {
  sim::MujocoPlant plant;
  plant.load(HQPCTL_QUADRUPED_MJCF);
  std::vector<double> stand;
  plant.keyframe_joints("stand", &stand);
  plant.reset(stand.data());
  hal::LoopbackHub hub;
  hal::LoopbackBus<128> ctrl(hub), robot_port(hub);
  sim::SimRobot robot(plant, sim::SimRobotOptions{});
  for (std::uint8_t m = 1; m <= 12; ++m) ctrl.send(hal::make_mit_special(m, hal::MitFrameKind::kEnterMotorMode));
  ctrl.send(sim::make_lockstep_frame(sim::kSyncId, 0));
  LONGS_EQUAL(static_cast<int>(sim::LockstepStatus::ok), static_cast<int>(robot.serve_cycle(robot_port, 1000)));
  int replies = 0, imu = 0, done = 0;
  hal::CanFrame f;
  while (ctrl.receive(f, 0) == hal::RxStatus::kOk) {
    std::uint32_t k;
    if (f.id == 0x000)
      ++replies;
    else if (f.id >= 0x090 && f.id <= 0x096)
      ++imu;
    else if (sim::is_lockstep_frame(f, sim::kStepDoneId, &k))
      ++done;
  }
  LONGS_EQUAL(12, replies);
  LONGS_EQUAL(7, imu);
  LONGS_EQUAL(1, done);
  for (int j = 0; j < 12; ++j) DOUBLES_EQUAL(0.0, robot.applied_torque(j), 0.0);  // motor mode, no setpoint yet
  // Cycle 1: a command per joint.
  hal::JointCommand c;
  c.q_des = 0.1f;
  c.qd_des = 0.5f;
  c.kp = 40.0f;
  c.kd = 1.5f;
  c.tau_ff = 2.0f;
  for (int j = 0; j < 12; ++j) {
    hal::CanFrame cmd;
    hal::JointCommand cj = c;
    cj.q_des = static_cast<float>(stand[static_cast<std::size_t>(j)]) + 0.05f;
    hal::encode_mit_command(sim::limits_for_joint(j), static_cast<std::uint32_t>(j + 1), cj, cmd);
    ctrl.send(cmd);
  }
  ctrl.send(sim::make_lockstep_frame(sim::kSyncId, 1));
  std::vector<double> q(12), qd(12);
  for (int j = 0; j < 12; ++j) {
    q[static_cast<std::size_t>(j)] = plant.joint_q(j);
    qd[static_cast<std::size_t>(j)] = plant.joint_qd(j);
  }
  LONGS_EQUAL(static_cast<int>(sim::LockstepStatus::ok), static_cast<int>(robot.serve_cycle(robot_port, 1000)));
  for (int j = 0; j < 12; ++j) {
    const auto i = static_cast<std::size_t>(j);
    // By hand: 40 (q_des - q) + 1.5 (0.5 - qd) + 2; tolerance: half a quantization step of
    // every field times its factor (kp 500/4095, q 25/65535, kd 5/4095, qd 152/4095, tau 24/4095
    // or 36/4095 on the knee), plus float32 rounding.
    const double expect = 40.0 * (stand[i] + 0.05 - q[i]) + 1.5 * (0.5 - qd[i]) + 2.0;
    const double tol = 0.5 * (500.0 / 4095) * 0.1 + 40.0 * 0.5 * 25.0 / 65535 + 0.5 * (5.0 / 4095) * 1.0 +
                       1.5 * 0.5 * 152.0 / 4095 + 0.5 * 36.0 / 4095 + 1e-4;
    DOUBLES_EQUAL(expect, robot.applied_torque(j), tol);
  }
  // Saturation: a far target is clipped to the drive's range (hip 12 N m, knee 18 N m).
  for (int j = 0; j < 12; ++j) {
    hal::CanFrame cmd;
    hal::JointCommand cj;
    cj.q_des = static_cast<float>(stand[static_cast<std::size_t>(j)]) + 2.0f;
    cj.kp = 400.0f;
    hal::encode_mit_command(sim::limits_for_joint(j), static_cast<std::uint32_t>(j + 1), cj, cmd);
    ctrl.send(cmd);
  }
  ctrl.send(sim::make_lockstep_frame(sim::kSyncId, 2));
  robot.serve_cycle(robot_port, 1000);
  DOUBLES_EQUAL(12.0, robot.applied_torque(1), 1e-4);
  DOUBLES_EQUAL(18.0, robot.applied_torque(2), 1e-4);
  // A SYNC with the wrong cycle number is refused.
  ctrl.send(sim::make_lockstep_frame(sim::kSyncId, 9));
  LONGS_EQUAL(static_cast<int>(sim::LockstepStatus::out_of_step),
              static_cast<int>(robot.serve_cycle(robot_port, 1000)));
}
