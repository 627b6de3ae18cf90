// hal/supervision: deadline miss -> damping -> disable in exactly the documented cycles, drive
// errors, bus-off, non-finite commands, robot-wide stop, recovery only on request.
#include <CppUTest/TestHarness.h>

#include "hal/supervision/supervisor.h"

using namespace hqpctl::hal;

namespace {
constexpr std::uint32_t D = 3, K = 5, R = 2;
SupervisorOptions opts() {
  SupervisorOptions o;
  o.reply_deadline_cycles = D;
  o.damping_cycles = K;
  o.disable_repeats = R;
  o.recovery_timeout_cycles = 10;
  return o;
}

struct Rig {
  Supervisor<4> sup{2, opts()};
  JointObservation obs[2];
  JointAction act[2] = {};
  void step(bool r0, bool r1) {
    obs[0].reply = r0;
    obs[1].reply = r1;
    sup.step(obs, act);
  }
  // Enable both, let them reply, end in kActive.
  void run_up() {
    CHECK(sup.request_enable() == RequestStatus::kAccepted);
    step(false, false);
    CHECK(act[0] == JointAction::kEnable && act[1] == JointAction::kEnable);
    step(true, true);
    CHECK(act[0] == JointAction::kCommand && act[1] == JointAction::kCommand);
    CHECK(sup.status().mode == RobotMode::kRunning);
  }
};
}  // namespace

TEST_GROUP(Supervisor){};

TEST(Supervisor, DeadlineMissDampsThenDisablesInDocumentedCycles) {
  Rig r;
  r.run_up();
  for (int i = 0; i < 10; ++i) {
    r.step(true, true);
    CHECK(r.act[0] == JointAction::kCommand);
  }
  // Joint 0 falls silent. D-1 more steps are still normal...
  for (std::uint32_t i = 1; i < D; ++i) {
    r.step(false, true);
    CHECK(r.act[0] == JointAction::kCommand);
    CHECK(r.sup.status().mode == RobotMode::kRunning);
  }
  // ...the D-th silent step is the fault step n: both joints damp from it on.
  const std::uint64_t n = r.sup.status().step + 1;
  for (std::uint32_t i = 0; i < K; ++i) {
    r.step(false, true);
    CHECK(r.act[0] == JointAction::kDamp);
    CHECK(r.act[1] == JointAction::kDamp);
    CHECK(r.sup.status().mode == RobotMode::kStopping);
  }
  for (std::uint32_t i = 0; i < R; ++i) {
    r.step(false, true);
    CHECK(r.act[0] == JointAction::kDisable);
    CHECK(r.act[1] == JointAction::kDisable);
  }
  r.step(false, true);
  CHECK(r.act[0] == JointAction::kNone && r.act[1] == JointAction::kNone);
  CHECK(r.sup.status().mode == RobotMode::kFaulted);
  CHECK(r.sup.joint(0).mode == JointMode::kFaulted);
  LONGS_EQUAL(kFaultDeadline, r.sup.joint(0).faults);
  LONGS_EQUAL(kFaultRobotStop, r.sup.joint(1).faults);
  LONGS_EQUAL(0, r.sup.status().first_faulted_joint);
  LONGS_EQUAL(kFaultDeadline, r.sup.status().first_fault);
  LONGS_EQUAL(n, r.sup.status().fault_step);
}

TEST(Supervisor, NoAutomaticRecoveryAndEnableRefusedWhileFaulted) {
  Rig r;
  r.run_up();
  r.obs[1].fault = DriveFault::kOverCurrent;
  r.step(true, true);
  CHECK(r.act[0] == JointAction::kDamp && r.act[1] == JointAction::kDamp);  // same cycle
  r.obs[1].fault = DriveFault::kNone;
  for (int i = 0; i < 50; ++i) r.step(true, true);  // healthy again, for a long time
  CHECK(r.sup.status().mode == RobotMode::kFaulted);
  CHECK(r.act[0] == JointAction::kNone && r.act[1] == JointAction::kNone);
  CHECK(r.sup.request_enable() == RequestStatus::kRejectedFaulted);
  LONGS_EQUAL(kFaultDriveError, r.sup.joint(1).faults);
}

TEST(Supervisor, RecoveryOnlyOnRequestAndOnlyWhenHealthy) {
  Rig r;
  r.run_up();
  r.obs[0].fault = DriveFault::kOverTemperature;
  r.step(true, true);
  for (std::uint32_t i = 0; i < K + R + 1; ++i) r.step(true, true);
  CHECK(r.sup.status().mode == RobotMode::kFaulted);
  // Still hot: recovery probes, then gives up after the timeout.
  CHECK(r.sup.request_recovery() == RequestStatus::kAccepted);
  CHECK(r.sup.status().mode == RobotMode::kRecovering);
  for (int i = 0; i < 10; ++i) {
    r.step(true, true);
    CHECK(r.act[0] == JointAction::kProbe);
  }
  r.step(true, true);
  CHECK(r.sup.joint(0).mode == JointMode::kFaulted);
  CHECK(r.sup.status().mode == RobotMode::kFaulted);
  // Cooled down: a second request succeeds after one fresh, fault-free reply.
  r.obs[0].fault = DriveFault::kNone;
  CHECK(r.sup.request_recovery() == RequestStatus::kAccepted);
  r.step(false, false);
  CHECK(r.act[0] == JointAction::kProbe);
  CHECK(r.sup.status().mode == RobotMode::kRecovering);
  r.step(true, true);
  CHECK(r.sup.status().mode == RobotMode::kDisabled);
  LONGS_EQUAL(kFaultNone, r.sup.status().faults);
  LONGS_EQUAL(-1, r.sup.status().first_faulted_joint);
  CHECK(r.sup.request_enable() == RequestStatus::kAccepted);
}

TEST(Supervisor, BusOffLinkDownAndNonFiniteCommandFault) {
  {
    Rig r;
    r.run_up();
    r.obs[0].bus = BusState::kBusOff;
    r.step(true, true);
    CHECK(r.act[0] == JointAction::kDamp && r.act[1] == JointAction::kDamp);
    CHECK(r.sup.joint(0).faults & kFaultBusOff);
  }
  {
    Rig r;
    r.run_up();
    r.obs[1].bus = BusState::kLinkDown;
    r.step(true, true);
    CHECK(r.sup.joint(1).faults & kFaultLinkDown);
  }
  {
    Rig r;
    r.run_up();
    r.obs[1].command_finite = false;
    r.step(true, true);
    CHECK(r.act[1] == JointAction::kDamp);
    LONGS_EQUAL(kFaultNonFiniteCommand, r.sup.joint(1).faults);
  }
  {
    Rig r;  // error-passive is degraded but not a fault
    r.run_up();
    r.obs[0].bus = BusState::kErrorPassive;
    r.step(true, true);
    CHECK(r.act[0] == JointAction::kCommand);
  }
}

TEST(Supervisor, EnableWithoutReplyTimesOut) {
  Rig r;
  CHECK(r.sup.request_enable() == RequestStatus::kAccepted);
  r.step(false, false);
  CHECK(r.act[0] == JointAction::kEnable);
  for (std::uint32_t i = 1; i < D; ++i) {
    r.step(false, true);
    CHECK(r.act[0] == JointAction::kDamp);  // harmless frames until the first reply
  }
  CHECK(r.sup.joint(1).mode == JointMode::kActive);
  r.step(false, true);  // D-th step without a reply for joint 0
  CHECK(r.sup.joint(0).faults & kFaultDeadline);
  CHECK(r.sup.joint(1).mode == JointMode::kDamping);
}

TEST(Supervisor, RequestedDisableEndsCleanly) {
  Rig r;
  r.run_up();
  CHECK(r.sup.request_disable() == RequestStatus::kAccepted);
  for (std::uint32_t i = 0; i < K; ++i) {
    r.step(true, true);
    CHECK(r.act[0] == JointAction::kDamp);
  }
  for (std::uint32_t i = 0; i < R; ++i) {
    r.step(true, true);
    CHECK(r.act[0] == JointAction::kDisable);
  }
  r.step(true, true);
  CHECK(r.sup.status().mode == RobotMode::kDisabled);
  LONGS_EQUAL(kFaultNone, r.sup.status().faults);
  CHECK(r.sup.request_recovery() == RequestStatus::kRejectedBusy);
  CHECK(r.sup.request_enable() == RequestStatus::kAccepted);
}
