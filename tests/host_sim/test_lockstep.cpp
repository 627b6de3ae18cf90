// The pieces that cross the bus: the IMU stand-in's frames, the lockstep protocol, and the
// simulated MIT drive's torque law — each against values worked out here.
#include <CppUTest/TestHarness.h>

#include <cmath>

#include "firmware/control_loop/can_imu.h"
#include "hal/can/loopback_bus.h"
#include "hal/mit/mit_codec.h"
#include "host_sim/sim/lockstep.h"
#include "host_sim/sim/sim_drive.h"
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
  LONGS_EQUAL(1, rx.samples());     // the NaN set is dropped
  LONGS_EQUAL(1, rx.malformed());
  DOUBLES_EQUAL(2.0, rx.last().position[1], 0.0);  // the last good sample stays
  f[3].len = 4;
  CHECK_TRUE(rx.accept(f[3]));
  LONGS_EQUAL(2, rx.malformed());
}

TEST_GROUP(Lockstep){};

TEST(Lockstep, ControllerReadsOneCycleUpToStepDone) {
  hal::LoopbackHub hub;
  hal::LoopbackBus<64> ctrl_port(hub), robot(hub);
  sim::LockstepControllerBus bus(ctrl_port, 1000);
  bus.start();
  hal::CanFrame f;
  LONGS_EQUAL(static_cast<int>(hal::RxStatus::kTimeout), static_cast<int>(bus.receive(f, 0)));  // nothing to wait for yet
  LONGS_EQUAL(static_cast<int>(hal::TxStatus::kOk), static_cast<int>(bus.end_cycle()));           // SYNC(0)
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

TEST_GROUP(SimDrive){};

TEST(SimDrive, AppliesTheMitLawToTheDecodedSetpointAndAnswersEveryFrame) {
  const hal::MitLimits lim = sim::limits_for_joint(1);  // a hip: AK80-6 ranges
  sim::SimDrive d(2, 0, lim);
  hal::CanFrame reply;
  // Out of motor mode: no torque, but an answer.
  DOUBLES_EQUAL(0.0, d.torque(0.1, 0.0), 0.0);
  CHECK_FALSE(d.on_frame(hal::make_mit_special(3, hal::MitFrameKind::kEnterMotorMode), 0, 0, &reply));
  CHECK_TRUE(d.on_frame(hal::make_mit_special(2, hal::MitFrameKind::kEnterMotorMode), 0.5, -1.0, &reply));
  CHECK_TRUE(d.enabled());
  hal::MitReply r;
  LONGS_EQUAL(static_cast<int>(hal::MitDecodeStatus::kOk), static_cast<int>(hal::decode_mit_reply(lim, 2, reply, r)));
  DOUBLES_EQUAL(0.5, r.q, 25.0 / 65535.0);  // one 16-bit position step
  DOUBLES_EQUAL(-1.0, r.qd, 152.0 / 4095.0);  // one 12-bit velocity step
  hal::JointCommand c;
  c.q_des = 0.8f;
  c.qd_des = 0.5f;
  c.kp = 40.0f;
  c.kd = 1.5f;
  c.tau_ff = 2.0f;
  hal::CanFrame cmd;
  hal::encode_mit_command(lim, 2, c, cmd);
  CHECK_TRUE(d.on_frame(cmd, 0.7, 0.1, &reply));
  // The law, by hand, on the command as sent (quantization: <= half a step per field).
  const double q = 0.7, qd = 0.1;
  const double expect = 40.0 * (0.8 - q) + 1.5 * (0.5 - qd) + 2.0;  // = 6.6 N m
  const double tol = 0.5 * (500.0 / 4095) * 0.1 + 40.0 * 0.5 * 25.0 / 65535 + 0.5 * (5.0 / 4095) * 0.4 +
                     1.5 * 0.5 * 152.0 / 4095 + 0.5 * 24.0 / 4095;
  DOUBLES_EQUAL(expect, d.torque(q, qd), tol);
  // Saturation at the drive's torque range.
  DOUBLES_EQUAL(12.0, d.torque(-3.0, 0.0), 1e-6);
  DOUBLES_EQUAL(-12.0, d.torque(3.0, 0.0), 1e-6);
  // The knee's range is wider (belt).
  sim::SimDrive knee(3, 0, sim::limits_for_joint(2));
  knee.on_frame(hal::make_mit_special(3, hal::MitFrameKind::kEnterMotorMode), 0, 0, &reply);
  hal::encode_mit_command(sim::limits_for_joint(2), 3, c, cmd);
  knee.on_frame(cmd, 0, 0, &reply);
  DOUBLES_EQUAL(18.0, knee.torque(-3.0, 0.0), 1e-6);
  // Exit motor mode: limp.
  d.on_frame(hal::make_mit_special(2, hal::MitFrameKind::kExitMotorMode), 0, 0, &reply);
  DOUBLES_EQUAL(0.0, d.torque(q, qd), 0.0);
}
