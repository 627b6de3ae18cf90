// hal/sim + the whole chain on a loopback bus: MIT joint driver -> bus -> simulated drive ->
// reply -> driver -> supervisor, in lockstep at 1 kHz simulated time. The simulated drive is the
// independent observer of what went over the wire.
#include <CppUTest/TestHarness.h>

#include <cmath>

#include "alloc_counter.h"
#include "hal/can/loopback_bus.h"
#include "hal/joint/joint_dispatch.h"
#include "hal/mit/mit_joint_driver.h"
#include "hal/sim/sim_mit_drive.h"
#include "hal/supervision/supervised_action.h"

using namespace hqpctl::hal;

TEST_GROUP(SimMitDrive){};

TEST(SimMitDrive, ProtocolBehaviour) {
  LoopbackHub hub;
  LoopbackBus<16> host(hub), drive_port(hub);
  SimMitDriveConfig cfg;
  cfg.motor_id = 2;
  SimMitDrive drive(cfg);
  drive.set_plant_state(0.5f, 0.0f);
  JointCommand c;
  c.q_des = 1.0f;
  c.kp = 10.0f;
  CanFrame f;
  encode_mit_command(cfg.limits, 2, c, f);
  host.send(f);
  LONGS_EQUAL(1, drive.service(drive_port));
  DOUBLES_EQUAL(0.0, drive.torque(), 0.0);  // not in motor mode: stored, not applied
  host.send(make_mit_special(2, MitFrameKind::kEnterMotorMode));
  drive.service(drive_port);
  CHECK(drive.motor_mode());
  DOUBLES_EQUAL(0.0, drive.setpoint().kp, 0.0);  // reset on mode change
  host.send(f);
  drive.service(drive_port);
  DOUBLES_EQUAL(10.0 * 0.5, drive.torque(), 10.0 * 25.0 / 65535.0 + 500.0 / 4095.0 * 0.5);
  c.kp = 500.0f;
  c.q_des = 12.0f;
  encode_mit_command(cfg.limits, 2, c, f);
  host.send(f);
  drive.service(drive_port);
  DOUBLES_EQUAL(12.0, drive.torque(), 1e-6);  // saturated at t_max
  host.send(make_mit_special(2, MitFrameKind::kSetZero));
  drive.service(drive_port);
  DOUBLES_EQUAL(0.5, drive.zero_offset(), 0.0);
  const std::uint8_t short_cmd[4] = {1, 2, 3, 4};
  host.send(make_frame(2, short_cmd, 4));  // malformed: no reply
  host.send(make_frame(3, short_cmd, 4));  // not ours
  drive.service(drive_port);
  LONGS_EQUAL(1, drive.counters().malformed);
  LONGS_EQUAL(5, drive.counters().replies);
  // Replies: one per valid frame, 8 bytes, on id 0, byte 0 = motor id; the last one says q = 0.
  CanFrame rep;
  int n = 0;
  MitReply last;
  while (host.receive(rep, 0) == RxStatus::kOk) {
    ++n;
    LONGS_EQUAL(0, rep.id);
    LONGS_EQUAL(8, rep.len);
    CHECK(decode_mit_reply(cfg.limits, 2, rep, last) == MitDecodeStatus::kOk);
  }
  LONGS_EQUAL(5, n);
  DOUBLES_EQUAL(0.0, last.q, 25.0 / 65535.0);
  DOUBLES_EQUAL(30.0, last.temperature_c, 0.5);
}

namespace {
// One joint, controller side and drive side on a loopback hub, stepped at 1 kHz.
struct Loop {
  static constexpr std::uint32_t D = 3, K = 20, R = 3;
  LoopbackHub hub;
  LoopbackBus<16> host{hub};
  LoopbackBus<16> drive_port{hub};
  MitDriverConfig dcfg = [] {
    MitDriverConfig c;
    c.motor_id = 7;
    return c;
  }();
  MitJointDriver driver{host, dcfg};
  SimMitDrive drive{[] {
    SimMitDriveConfig c;
    c.motor_id = 7;
    return c;
  }()};
  Supervisor<1> sup{1, [] {
                      SupervisorOptions o;
                      o.reply_deadline_cycles = D;
                      o.damping_cycles = K;
                      o.disable_repeats = R;
                      return o;
                    }()};
  JointDriver* drivers[1] = {&driver};
  DispatchCounters dispatch{};
  ObservationCursor seen{};
  JointAction last_action = JointAction::kNone;

  void cycle(const JointCommand& cmd) {
    // read drives -> supervise -> write drives; then the drive and the plant advance 1 ms.
    dispatch_frames(host, drivers, 1, 16, dispatch);
    const JointObservation o = observe(driver, seen, host.state(), cmd);
    sup.step(&o, &last_action);
    apply_action(driver, last_action, cmd, 2.0f);
    drive.service(drive_port);
    for (int i = 0; i < 10; ++i) drive.step_builtin(1e-4f, 0.01f, 0.05f);
    hub.advance_ns(1000000);
  }
};
}  // namespace

TEST(SimMitDrive, ClosedLoopTracksThenSilentDriveIsDampedAndDisabled) {
  Loop l;
  JointCommand cmd;
  cmd.q_des = 0.8f;
  cmd.kp = 5.0f;
  cmd.kd = 0.3f;
  hqpctl::test::AllocationCounter counter;
  CHECK(l.sup.request_enable() == RequestStatus::kAccepted);
  for (int i = 0; i < 1500; ++i) l.cycle(cmd);
  LONGS_EQUAL(0, counter.allocations());
  CHECK(l.sup.status().mode == RobotMode::kRunning);
  CHECK(l.drive.motor_mode());
  DOUBLES_EQUAL(0.8, l.drive.plant_q(), 0.01);                           // the plant really moved there
  DOUBLES_EQUAL(l.drive.plant_q(), l.driver.state().q, 25.0 / 65535.0);  // and the driver sees it
  LONGS_EQUAL(0, l.dispatch.unclaimed);
  LONGS_EQUAL(0, l.dispatch.rejected);

  // The drive falls silent: D cycles later it receives damping (kp 0, kd 2, tau 0) for K
  // cycles, then exits motor mode.
  l.drive.set_silent(true);
  int cycles = 0;
  while (l.drive.setpoint().kp > 0.0f && cycles < 100) {
    l.cycle(cmd);
    ++cycles;
  }
  // The reply the drive sent in the last healthy cycle is read at the start of the next one, so
  // the first cycle without a reply is the 2nd silent cycle; the fault step (D cycles without a
  // reply) is silent cycle D + 1, and its damping frame is serviced in that same cycle.
  LONGS_EQUAL(static_cast<int>(Loop::D) + 1, cycles);
  DOUBLES_EQUAL(2.0, l.drive.setpoint().kd, 5.0 / 4095.0);
  DOUBLES_EQUAL(0.0, l.drive.setpoint().tau_ff, 24.0 / 4095.0);
  CHECK(l.drive.motor_mode());
  int damping = 0;
  while (l.drive.motor_mode() && damping < 100) {
    l.cycle(cmd);
    ++damping;
  }
  LONGS_EQUAL(static_cast<int>(Loop::K), damping);  // K-1 more damping cycles, then the disable frame
  for (int i = 0; i < 10; ++i) l.cycle(cmd);
  CHECK(l.sup.status().mode == RobotMode::kFaulted);
  LONGS_EQUAL(kFaultDeadline, l.sup.status().faults);

  // Back to life: nothing happens until recovery and enable are requested.
  l.drive.set_silent(false);
  for (int i = 0; i < 10; ++i) l.cycle(cmd);
  CHECK_FALSE(l.drive.motor_mode());
  CHECK(l.sup.request_recovery() == RequestStatus::kAccepted);
  for (int i = 0; i < 3; ++i) l.cycle(cmd);
  CHECK(l.sup.status().mode == RobotMode::kDisabled);
  CHECK(l.sup.request_enable() == RequestStatus::kAccepted);
  for (int i = 0; i < 5; ++i) l.cycle(cmd);
  CHECK(l.sup.status().mode == RobotMode::kRunning);
  CHECK(l.drive.motor_mode());
}

TEST(SimMitDrive, InjectedDriveFaultReachesSupervisor) {
  Loop l;
  JointCommand cmd;
  cmd.kd = 0.1f;
  l.sup.request_enable();
  for (int i = 0; i < 20; ++i) l.cycle(cmd);
  CHECK(l.sup.status().mode == RobotMode::kRunning);
  l.drive.set_fault(DriveFault::kOverTemperature);
  l.cycle(cmd);  // the drive reports it in this cycle's reply
  l.cycle(cmd);  // the driver reads it at the start of the next cycle -> damping
  CHECK(l.last_action == JointAction::kDamp);
  CHECK(l.driver.state().fault == DriveFault::kOverTemperature);
  LONGS_EQUAL(kFaultDriveError, l.sup.status().faults);
}
