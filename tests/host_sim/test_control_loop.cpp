// The firmware control step on the host: start-up handshake, supervision reactions and zero
// heap use per cycle, with the simulated robot on the other end of a loopback bus.

#include <cmath>
#include <memory>
#include <vector>

#include "alloc_counter.h"
#include "core/model/robots/quadruped.h"
#include "firmware/control_loop/control_loop.h"
#include "firmware/control_loop/joint_feedback_limits.h"
#include "firmware/control_loop/stand_controller.h"
#include "firmware/control_loop/wbc_stand_controller.h"
#include "hal/can/loopback_bus.h"
#include "hal/mit/mit_joint_driver.h"
#include "host_sim/sim/lockstep.h"
#include "host_sim/sim/sim_robot.h"

// CppUTest last: its leak detector redefines new for the code that follows (Eigen placement new).
#include <CppUTest/TestHarness.h>
// after TestHarness.h (it needs SimpleString)
#include <CppUTest/MemoryLeakWarningPlugin.h>

using namespace hqpctl;

namespace {

// The loop's configuration as on the robot: feedback limits from the robot description and each
// joint's drive ranges.
template <typename Scalar>
firmware::ControlLoopOptions<Scalar> loop_options() {
  firmware::ControlLoopOptions<Scalar> o;
  for (int j = 0; j < 12; ++j) {
    o.joint_limits[static_cast<std::size_t>(j)] =
        firmware::joint_feedback_limits<model::robots::Quadruped>(j, sim::limits_for_joint(j));
  }
  return o;
}

// A controller that holds the posture, but can be told to misbehave.
class ScriptedController final : public firmware::Controller<double> {
 public:
  void start(const firmware::RobotState<double>& s) override {
    q0 = s.q;
    ++starts;
  }
  void step(const firmware::RobotState<double>&, firmware::Mode, firmware::ControllerOutput<double>& out) override {
    ++steps;
    out.status = steps == fail_at ? firmware::ControllerStatus::solver_failed : firmware::ControllerStatus::ok;
    for (std::size_t j = 0; j < 12; ++j) {
      firmware::JointSetpoint<double>& s = out.setpoints[j];
      s = firmware::JointSetpoint<double>{};
      s.q_des = q0[j];
      s.kp = 60.0;
      s.kd = 1.5;
      if (steps == nan_at && j == 4) out.setpoints[j].tau_ff = std::nan("");
    }
  }
  const char* name() const override { return "scripted"; }
  std::array<double, 12> q0{};
  int starts = 0, steps = 0, fail_at = -1, nan_at = -1;
};

// The robot side's bus with a faulty drive on it: `random_joint`'s replies carry random
// positions inside the joint's range, alternating between its lower and upper quarters (so no
// single value is out of range, and every one is far from the last); `spoof_joint` gets a
// second, plausible reply after each of its own (last one wins at the driver).
class FaultyDriveBus final : public hal::CanBus {
 public:
  explicit FaultyDriveBus(hal::CanBus& inner) : inner_(inner) {}
  hal::TxStatus send(const hal::CanFrame& f) override {
    if (drop_imu && f.id >= firmware::kDefaultImuBaseId && f.id < firmware::kDefaultImuBaseId + firmware::kImuFrames)
      return hal::TxStatus::kOk;  // lost on the wire
    const int j = (f.id == 0 && f.len >= 6) ? static_cast<int>(f.data[0]) - 1 : -1;
    if (j >= 0 && j == random_joint) {
      hal::MitReply r;
      hal::decode_mit_reply(sim::limits_for_joint(j), f.data[0], f, r);
      const auto& jd = model::robots::Quadruped::kJoints[j];
      const double quarter = (jd.upper - jd.lower) / 4.0;
      lcg_ = lcg_ * 1664525u + 1013904223u;
      const double u = static_cast<double>(lcg_ >> 8) / 16777216.0;  // [0, 1)
      r.q = static_cast<float>(high_ ? jd.upper - u * quarter : jd.lower + u * quarter);
      high_ = !high_;
      hal::CanFrame g;
      hal::encode_mit_reply(sim::limits_for_joint(j), 0, r, f.len == 8, g);
      return inner_.send(g);
    }
    const hal::TxStatus s = inner_.send(f);
    if (j >= 0 && j == spoof_joint) {
      hal::CanFrame g = f;
      g.data[2] = static_cast<std::uint8_t>(g.data[2] ^ 0x10u);  // q moved by 16 codes (6 mrad)
      inner_.send(g);
    }
    return s;
  }
  hal::RxStatus receive(hal::CanFrame& out, std::uint32_t timeout_us) override {
    return inner_.receive(out, timeout_us);
  }
  hal::BusState state() const override { return inner_.state(); }
  hal::BusCounters counters() const override { return inner_.counters(); }
  int random_joint = -1;
  int spoof_joint = -1;
  bool drop_imu = false;

 private:
  hal::CanBus& inner_;
  std::uint32_t lcg_ = 7u;
  bool high_ = false;
};

struct Rig {
  sim::MujocoPlant plant;
  hal::LoopbackHub hub;
  hal::LoopbackBus<256> ctrl_port{hub};
  hal::LoopbackBus<256> robot_port{hub};
  FaultyDriveBus robot_side{robot_port};
  sim::LockstepControllerBus bus{ctrl_port, 1000};
  std::vector<hal::MitJointDriver> drivers;
  hal::JointDriver* ptrs[12] = {};
  firmware::CanImuReceiver<double> imu;
  ScriptedController ctrl;
  std::unique_ptr<firmware::ControlLoop<double>> loop;
  std::unique_ptr<sim::SimRobot> robot;
  bool imu_silent = false;

  explicit Rig(firmware::Controller<double>* controller = nullptr,
               const firmware::ControlLoopOptions<double>& options = loop_options<double>()) {
    plant.load(HQPCTL_QUADRUPED_MJCF);
    std::vector<double> q;
    plant.keyframe_joints("stand", &q);
    plant.reset(q.data());
    drivers.reserve(12);
    for (int j = 0; j < 12; ++j) {
      hal::MitDriverConfig c;
      c.motor_id = static_cast<std::uint8_t>(j + 1);
      c.limits = sim::limits_for_joint(j);
      drivers.emplace_back(bus, c);
    }
    for (int j = 0; j < 12; ++j) ptrs[j] = &drivers[static_cast<std::size_t>(j)];
    loop = std::make_unique<firmware::ControlLoop<double>>(bus, ptrs, controller ? *controller : ctrl, imu, options);
    robot = std::make_unique<sim::SimRobot>(plant, sim::SimRobotOptions{});
    bus.start();
  }
  const firmware::CycleReport<double>& cycle(firmware::Mode mode = firmware::Mode::stand) {
    const auto& r = loop->step(mode);
    bus.end_cycle();
    robot->serve_cycle(robot_side, 1000);
    return r;
  }
};

}  // namespace

// libmujoco's C++ parser allocates through the global operator new that CppUTest's leak
// detector replaces, and frees some of it in ways the detector does not see, so it reports
// "leaks" valgrind does not find (README: valgrind shows all heap blocks freed). The
// detector is off around these tests; zero-allocation claims use the malloc counter instead.
TEST_GROUP(ControlLoop){void setup() override{MemoryLeakWarningPlugin::saveAndDisableNewDeleteOverloads();
}
void teardown() override { MemoryLeakWarningPlugin::restoreNewDeleteOverloads(); }
}
;

TEST(ControlLoop, EnablesEveryDriveThenRunsTheController) {
  Rig rig;
  const auto& r0 = rig.cycle();
  LONGS_EQUAL(static_cast<int>(firmware::LoopPhase::enabling), static_cast<int>(r0.phase));
  for (int j = 0; j < 12; ++j) CHECK_TRUE(rig.robot->drive(j).motor_mode());  // enable frames arrived
  LONGS_EQUAL(0, rig.ctrl.steps);
  const auto& r1 = rig.cycle();  // replies + IMU read: every joint active (damping this cycle)
  LONGS_EQUAL(static_cast<int>(firmware::LoopPhase::running), static_cast<int>(r1.phase));
  LONGS_EQUAL(19, r1.frames_read);  // 12 replies + 7 IMU frames (STEP_DONE is the lockstep's)
  LONGS_EQUAL(0, rig.ctrl.starts);
  rig.cycle();  // the controller starts from the measured state in the first running cycle
  LONGS_EQUAL(1, rig.ctrl.starts);
  LONGS_EQUAL(1, rig.ctrl.steps);
  for (int k = 0; k < 100; ++k) rig.cycle();
  LONGS_EQUAL(0u, rig.loop->report().faults);
  DOUBLES_EQUAL(60.0, rig.robot->drive(3).setpoint().kp, 500.0 / 4095);  // the controller's gains reach the drive
}

TEST(ControlLoop, ASilentDriveStopsTheRobotWithinTheDeadline) {
  Rig rig;
  for (int k = 0; k < 50; ++k) rig.cycle();
  rig.robot->set_drive_silent(7, true);  // robot cycle 50 gets no answer from joint 7
  int damping_at = -1;
  for (int k = 50; k < 400; ++k) {
    const auto& r = rig.cycle();
    if (damping_at < 0 && r.phase == firmware::LoopPhase::damping) damping_at = k;
  }
  // Last reply read in cycle 50 (answer to cycle 49); deadline 3 cycles → damping from 53.
  LONGS_EQUAL(53, damping_at);
  CHECK_TRUE((rig.loop->report().faults & hal::kFaultDeadline) != 0);
  LONGS_EQUAL(7, rig.loop->report().faulted_joint);
  // After K = 200 damping cycles and R = 3 disable frames: every drive out of motor mode.
  LONGS_EQUAL(static_cast<int>(firmware::LoopPhase::disabled), static_cast<int>(rig.loop->report().phase));
  for (int j = 0; j < 12; ++j) {
    if (j != 7) CHECK_FALSE(rig.robot->drive(j).motor_mode());
  }
}

// A base sample that is late but inside imu_deadline_cycles (3): the loop holds the last
// command (before, it sent one millisecond of damping with zero torque); the third missing
// sample stops the robot.
TEST(ControlLoop, ALateImuSampleHoldsTheLastCommandUntilTheDeadline) {
  Rig rig;
  for (int k = 0; k < 100; ++k) rig.cycle();
  const int steps = rig.ctrl.steps;
  rig.robot_side.drop_imu = true;  // robot cycle 100 sends no IMU set
  rig.cycle();                     // loop cycle 100 reads cycle 99's set: fresh
  rig.robot_side.drop_imu = false;
  const auto& r = rig.cycle();  // loop cycle 101: no new sample
  CHECK_TRUE(r.command_held);
  LONGS_EQUAL(steps + 1, rig.ctrl.steps);  // the controller did not run on the stale sample
  LONGS_EQUAL(0u, r.faults);
  LONGS_EQUAL(static_cast<int>(firmware::LoopPhase::running), static_cast<int>(r.phase));
  DOUBLES_EQUAL(60.0, rig.robot->drive(3).setpoint().kp, 500.0 / 4095);  // not damping
  CHECK_FALSE(rig.cycle().command_held);  // the next sample arrived: the controller runs again
  LONGS_EQUAL(steps + 2, rig.ctrl.steps);

  // Three samples lost: cycles 1 and 2 hold, the third is the deadline.
  rig.robot_side.drop_imu = true;
  int held = 0, damping_at = -1;
  for (int k = 0; k < 6; ++k) {
    const auto& c = rig.cycle();
    held += c.command_held ? 1 : 0;
    if (damping_at < 0 && c.phase == firmware::LoopPhase::damping) damping_at = k;
  }
  LONGS_EQUAL(2, held);
  LONGS_EQUAL(3, damping_at);  // cycle 0 still reads the last set sent before the drop
  CHECK_TRUE((rig.loop->report().faults & firmware::kLoopFaultImu) != 0);
}

TEST(ControlLoop, ADriveReportingRandomPositionsStopsTheRobotInTheThirdCycle) {
  Rig rig;
  for (int k = 0; k < 300; ++k) rig.cycle();
  const double height_before = rig.plant.base().position[2];
  rig.robot_side.random_joint = 5;  // FR knee: robot cycle 300 answers with a random position
  int damping_at = -1;
  double height_at_damping = 0.0;
  for (int k = 300; k < 400; ++k) {
    const auto& r = rig.cycle();
    if (damping_at < 0 && r.phase == firmware::LoopPhase::damping) {
      damping_at = k;
      height_at_damping = rig.plant.base().position[2];
    }
  }
  // Read from cycle 301 on; every value is a jump (the knee stands at -1.59 rad: the quarters
  // [-2.7, -2.15] and [-1.05, -0.5] are >= 0.54 rad from it, more than the 0.354 rad three
  // cycles allow): damping in the 3rd implausible cycle, 303.
  LONGS_EQUAL(303, damping_at);
  LONGS_EQUAL(5, rig.loop->report().faulted_joint);
  LONGS_EQUAL(hal::kFaultFeedbackJump | hal::kFaultRobotStop, rig.loop->report().faults);
  LONGS_EQUAL(3, rig.loop->supervisor().joint(5).feedback.counts[static_cast<int>(hal::FeedbackCheck::kJump)]);
  DOUBLES_EQUAL(height_before, height_at_damping, 0.002);  // stopped before the base moved
}

TEST(ControlLoop, ASpoofedSecondReplyStopsTheRobotInTheThirdCycle) {
  Rig rig;
  for (int k = 0; k < 300; ++k) rig.cycle();
  rig.robot_side.spoof_joint = 2;  // FL knee
  int damping_at = -1;
  for (int k = 300; k < 400; ++k) {
    const auto& r = rig.cycle();
    if (damping_at < 0 && r.phase == firmware::LoopPhase::damping) damping_at = k;
  }
  LONGS_EQUAL(303, damping_at);
  LONGS_EQUAL(2, rig.loop->report().faulted_joint);
  LONGS_EQUAL(hal::kFaultFeedbackDuplicate | hal::kFaultRobotStop, rig.loop->report().faults);
}

TEST(ControlLoop, WithoutFeedbackLimitsNothingIsEnabled) {
  Rig rig(nullptr, firmware::ControlLoopOptions<double>{});
  CHECK(rig.loop->config_status() == hal::SupervisorConfigStatus::kBadLimits);
  for (int k = 0; k < 20; ++k) {
    const auto& r = rig.cycle();
    LONGS_EQUAL(static_cast<int>(firmware::LoopPhase::disabled), static_cast<int>(r.phase));
    LONGS_EQUAL(firmware::kLoopFaultConfig, r.faults);
  }
  for (int j = 0; j < 12; ++j) CHECK_FALSE(rig.robot->drive(j).motor_mode());
  LONGS_EQUAL(0, rig.ctrl.starts);
}

TEST(ControlLoop, SolverFailureAndNaNCommandsEndInDamping) {
  {
    Rig rig;
    rig.ctrl.fail_at = 30;
    for (int k = 0; k < 40; ++k) rig.cycle();
    LONGS_EQUAL(static_cast<int>(firmware::LoopPhase::damping), static_cast<int>(rig.loop->report().phase));
    CHECK_TRUE((rig.loop->report().faults & firmware::kLoopFaultController) != 0);
    for (int j = 0; j < 12; ++j) {
      DOUBLES_EQUAL(0.0, rig.robot->drive(j).setpoint().kp, 0.0);
      DOUBLES_EQUAL(1.0, rig.robot->drive(j).setpoint().kd, 5.0 / 4095);
    }
  }
  {
    Rig rig;
    rig.ctrl.nan_at = 30;
    for (int k = 0; k < 40; ++k) rig.cycle();
    CHECK_TRUE((rig.loop->report().faults & hal::kFaultNonFiniteCommand) != 0);
    LONGS_EQUAL(static_cast<int>(firmware::LoopPhase::damping), static_cast<int>(rig.loop->report().phase));
    for (int j = 0; j < 12; ++j) CHECK_TRUE(std::isfinite(rig.robot->drive(j).setpoint().tau_ff));
  }
}

TEST(ControlLoop, StepAllocatesNothing) {
  Rig rig;
  for (int k = 0; k < 20; ++k) rig.cycle();
  hqpctl::test::AllocationCounter counter;
  std::int64_t in_loop = 0;
  for (int k = 0; k < 200; ++k) {
    counter.reset();
    rig.loop->step(firmware::Mode::stand);
    in_loop += counter.allocations();
    rig.bus.end_cycle();
    rig.robot->serve_cycle(rig.robot_side, 1000);
  }
  LONGS_EQUAL(0, in_loop);
  LONGS_EQUAL(static_cast<int>(firmware::LoopPhase::running), static_cast<int>(rig.loop->report().phase));
}

TEST(ControlLoop, StepWithTheWholeBodyControllerAllocatesNothing) {
  sim::MujocoPlant p;
  p.load(HQPCTL_QUADRUPED_MJCF);
  std::vector<double> stand;
  p.keyframe_joints("stand", &stand);
  firmware::WbcStandOptions<double> o;
  for (std::size_t j = 0; j < 12; ++j) o.stand_q[j] = stand[j];
  auto wbc = std::make_unique<firmware::WbcStandController<double>>(
      o);  // large (core/wbc/README.md, Memory): not on the stack
  Rig rig(wbc.get());
  for (int k = 0; k < 20; ++k) rig.cycle();
  hqpctl::test::AllocationCounter counter;
  std::int64_t in_loop = 0;
  for (int k = 0; k < 300; ++k) {
    counter.reset();
    rig.loop->step(k >= 100 ? firmware::Mode::three_legs : firmware::Mode::stand);  // contact switch too
    in_loop += counter.allocations();
    rig.bus.end_cycle();
    rig.robot->serve_cycle(rig.robot_side, 1000);
  }
  LONGS_EQUAL(0, in_loop);
  LONGS_EQUAL(static_cast<int>(firmware::LoopPhase::running), static_cast<int>(rig.loop->report().phase));
  CHECK_TRUE(wbc->last_status() == hqpctl::wbc::WbcStatus::kOk ||
             wbc->last_status() == hqpctl::wbc::WbcStatus::kLowerLevelNotOptimal);
}

TEST(ControlLoop, WholeBodyControllerPutsTheFootBackWhenFourLegsAreRequestedAgain) {
  sim::MujocoPlant p;
  p.load(HQPCTL_QUADRUPED_MJCF);
  std::vector<double> stand;
  p.keyframe_joints("stand", &stand);
  firmware::WbcStandOptions<double> o;
  for (std::size_t j = 0; j < 12; ++j) o.stand_q[j] = stand[j];
  auto wbc = std::make_unique<firmware::WbcStandController<double>>(o);
  Rig rig(wbc.get());
  const double mg = rig.plant.total_mass() * 9.81;
  // Three legs from 0.1 s: shift 1 s, unload 0.3 s, lift 0.5 s: held from ~1.9 s.
  for (int k = 0; k < 3000; ++k) rig.cycle(k >= 100 ? firmware::Mode::three_legs : firmware::Mode::stand);
  DOUBLES_EQUAL(0.0, rig.plant.leg_contact_force(0)[2], 0.0);  // FL in the air
  // Four legs again: lower 0.5 s, reload 0.3 s, shift back 1 s.
  for (int k = 3000; k < 6000; ++k) {
    rig.cycle(firmware::Mode::stand);
    if (k == 3200) DOUBLES_EQUAL(0.0, rig.plant.leg_contact_force(0)[2], 0.0);  // still coming down
  }
  LONGS_EQUAL(0u, rig.loop->report().faults);
  LONGS_EQUAL(static_cast<int>(firmware::LoopPhase::running), static_cast<int>(rig.loop->report().phase));
  double fz = 0.0;
  for (int l = 0; l < 4; ++l) fz += rig.plant.leg_contact_force(l)[2];
  DOUBLES_EQUAL(mg, fz, 0.03 * mg);
  CHECK(rig.plant.leg_contact_force(0)[2] > 0.15 * mg);  // FL carries its share again
  DOUBLES_EQUAL(0.30, rig.plant.base().position[2], 0.005);
}

namespace {
// The Cortex-M4F build runs the loop in float: the same rig with Scalar = float.
template <class Ctrl>
double float_loop_final_height(Ctrl& controller, int cycles, std::uint32_t* faults) {
  sim::MujocoPlant plant;
  plant.load(HQPCTL_QUADRUPED_MJCF);
  std::vector<double> q;
  plant.keyframe_joints("stand", &q);
  plant.reset(q.data());
  hal::LoopbackHub hub;
  hal::LoopbackBus<256> ctrl_port{hub}, robot_port{hub};
  sim::LockstepControllerBus bus{ctrl_port, 1000};
  std::vector<hal::MitJointDriver> drivers;
  drivers.reserve(12);
  hal::JointDriver* ptrs[12] = {};
  for (int j = 0; j < 12; ++j) {
    hal::MitDriverConfig c;
    c.motor_id = static_cast<std::uint8_t>(j + 1);
    c.limits = sim::limits_for_joint(j);
    drivers.emplace_back(bus, c);
  }
  for (int j = 0; j < 12; ++j) ptrs[j] = &drivers[static_cast<std::size_t>(j)];
  firmware::CanImuReceiver<float> imu;
  firmware::ControlLoop<float> loop(bus, ptrs, controller, imu, loop_options<float>());
  sim::SimRobot robot(plant, sim::SimRobotOptions{});
  bus.start();
  for (int k = 0; k < cycles; ++k) {
    loop.step(firmware::Mode::stand);
    bus.end_cycle();
    robot.serve_cycle(robot_port, 1000);
  }
  *faults = loop.report().faults;
  return plant.base().position[2];
}
}  // namespace

TEST(ControlLoop, FloatBuildStandsWithBothControllers) {
  sim::MujocoPlant p;
  p.load(HQPCTL_QUADRUPED_MJCF);
  std::vector<double> stand;
  p.keyframe_joints("stand", &stand);
  firmware::StandControllerOptions<float> po;
  firmware::WbcStandOptions<float> wo;
  for (std::size_t j = 0; j < 12; ++j) {
    po.stand_q[j] = static_cast<float>(stand[j]);
    wo.stand_q[j] = static_cast<float>(stand[j]);
  }
  std::uint32_t faults = 0;
  firmware::StandController<float> pd(po);
  DOUBLES_EQUAL(0.30, float_loop_final_height(pd, 1500, &faults), 0.015);
  LONGS_EQUAL(0u, faults);
  auto wbc = std::make_unique<firmware::WbcStandController<float>>(wo);
  DOUBLES_EQUAL(0.30, float_loop_final_height(*wbc, 1500, &faults), 0.003);
  LONGS_EQUAL(0u, faults);
}
