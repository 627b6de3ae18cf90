// Closed loop with MuJoCo as the plant (no CAN): the controller runs on core/model's
// quantities at 1 kHz, MuJoCo integrates the robot with MIT-mode drives applying
// tau = tau_ff + kp (q_des - q) + kd (qd_des - qd), clipped to the actuators' ctrlrange.
#include <cmath>
#include <cstdio>
#include <memory>

#include "core/model/robots/quadruped.h"
#include "core/wbc/model_adapter.h"
#include "core/wbc/reference_generator.h"
#include "core/wbc/wbc_controller.h"
#include "mujoco_quadruped.h"
#include "wbc_test_util.h"

// CppUTest last: its leak detector redefines new for the code that follows.
#include <CppUTest/TestHarness.h>

using namespace hqpctl::wbc;
using hqpctl::wbc::test::MujocoQuadruped;

namespace {

static const bool kPreloaded = MujocoQuadruped::preload(HQPCTL_QUADRUPED_XML);
using Adapter = ModelAdapter<double, hqpctl::model::robots::Quadruped>;

double tilt_deg(const WbcState<double>& s) {
  const Eigen::Quaterniond q(s.q(3), s.q(4), s.q(5), s.q(6));
  const double c = q.normalized().toRotationMatrix()(2, 2);  // body z . world z
  return std::acos(std::min(1.0, std::max(-1.0, c))) * 180.0 / M_PI;
}

struct Stats {
  double max_height_err = 0;    // |z - z_ref| [m]
  double max_xy_err = 0;        // horizontal base error [m]
  double max_tilt = 0;          // [deg] base z axis vs world z
  double max_orient_err = 0;    // [deg] angle between base orientation and its reference
  double max_torque_ratio = 0;  // |tau_ff| / tau_max
  int steps = 0;
  int failed = 0;    // steps with a status other than ok
  int degraded = 0;  // kLowerLevelNotOptimal
};

struct ClosedLoop {
  MujocoQuadruped sim{HQPCTL_QUADRUPED_XML};
  std::unique_ptr<Adapter> adapter = std::make_unique<Adapter>();
  WbcOptions<double> options;
  std::unique_ptr<WbcController<double>> wbc;
  ReferenceGenerator<double> gen;
  WbcModelQuantities<double> model;
  WbcReferences<double> refs;
  ContactSchedule<double> contacts;
  JointCommands<double> cmd;
  Stats stats;

  explicit ClosedLoop(const StackConfig& stack = StackConfig::default_stack()) {
    CHECK_TEXT(sim.ok(), sim.error().c_str());
    CHECK(sim.reset_keyframe("stand"));
    adapter->apply_limits(options);
    wbc = std::make_unique<WbcController<double>>(options, stack);
    const WbcState<double> s = sim.state();
    adapter->fill(s, model);
    gen.reset(0.0, s.q, model.foot_pos);
  }

  /// Runs n control periods of 1 ms (one MuJoCo step each).
  void run(int n) {
    for (int i = 0; i < n; ++i) {
      const WbcState<double> s = sim.state();
      const double t = sim.time();
      CHECK(adapter->fill(s, model) == WbcStatus::kOk);
      gen.update(t, refs, contacts);
      const WbcStatus st = wbc->step(model, s, refs, contacts, cmd);
      if (st == WbcStatus::kLowerLevelNotOptimal)
        ++stats.degraded;
      else if (st != WbcStatus::kOk)
        ++stats.failed;
      sim.step(cmd);
      const WbcState<double> after = sim.state();
      stats.max_height_err = std::max(stats.max_height_err, std::abs(after.q(2) - refs.base.position.z()));
      stats.max_xy_err = std::max(stats.max_xy_err, (after.q.head<2>() - refs.base.position.head<2>()).norm());
      stats.max_tilt = std::max(stats.max_tilt, tilt_deg(after));
      const Eigen::Quaterniond qa(after.q(3), after.q(4), after.q(5), after.q(6));
      stats.max_orient_err =
          std::max(stats.max_orient_err, qa.normalized().angularDistance(refs.base.orientation) * 180.0 / M_PI);
      for (int j = 0; j < kNumJoints; ++j)
        stats.max_torque_ratio = std::max(stats.max_torque_ratio, std::abs(cmd.joint[j].tau_ff) / options.tau_max(j));
      ++stats.steps;
    }
  }
  void print(const char* name) const {
    std::printf(
        "\n  %s: %d steps, max |dz| %.2f mm, max |dxy| %.2f mm, max tilt %.3f deg, max orientation error"
        " %.3f deg, max |tau|/limit %.2f, failed %d, degraded %d\n",
        name, stats.steps, 1e3 * stats.max_height_err, 1e3 * stats.max_xy_err, stats.max_tilt, stats.max_orient_err,
        stats.max_torque_ratio, stats.failed, stats.degraded);
  }
};

}  // namespace

TEST_GROUP(ClosedLoop){void setup() override{CHECK_TEXT(kPreloaded, "could not load " HQPCTL_QUADRUPED_XML);
}
}
;

TEST(ClosedLoop, StandsFiveSecondsWithinOneCentimetreAndOneDegree) {
  ClosedLoop c;
  c.run(5000);
  c.print("stand 5 s");
  LONGS_EQUAL(0, c.stats.failed);
  CHECK(c.stats.max_height_err < 0.01);
  CHECK(c.stats.max_tilt < 1.0);
  for (int k = 0; k < kNumFeet; ++k) CHECK(c.sim.foot_in_contact(k));
  // MuJoCo's contact forces carry the weight (the plant agrees with the controller's plan).
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const auto& f : c.sim.foot_contact_forces()) sum += f;
  DOUBLES_EQUAL(c.sim.total_mass() * 9.81, sum.z(), 0.02 * c.sim.total_mass() * 9.81);
}

TEST(ClosedLoop, StandsWithAnUnmodelledPayload) {
  // Model error: 1.5 kg on the trunk that core/model does not know about (11 % of the mass),
  // 5 cm off-centre. Feedback through the base task has to absorb it.
  ClosedLoop c;
  mjModel* m = c.sim.model();
  const int trunk = mj_name2id(m, mjOBJ_BODY, "trunk");
  const double m0 = m->body_mass[trunk];
  m->body_ipos[3 * trunk] = (m0 * m->body_ipos[3 * trunk] + 1.5 * 0.05) / (m0 + 1.5);
  m->body_mass[trunk] = m0 + 1.5;
  mj_forward(m, c.sim.data());
  c.run(5000);
  c.print("stand 5 s, +1.5 kg unmodelled payload");
  LONGS_EQUAL(0, c.stats.failed);
  CHECK(c.stats.max_height_err < 0.01);
  CHECK(c.stats.max_tilt < 1.0);
}

TEST(ClosedLoop, HeightAndOrientationChangesAreTracked) {
  ClosedLoop c;
  c.run(200);
  const Eigen::Quaterniond q(Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(0.08, Eigen::Vector3d::UnitX()));
  c.gen.move_base(c.sim.time(), 0.26, q, 1.0);
  c.run(1800);
  c.print("height 0.26 m, pitch 0.1 rad, roll 0.08 rad");
  LONGS_EQUAL(0, c.stats.failed);
  const WbcState<double> s = c.sim.state();
  DOUBLES_EQUAL(0.26, s.q(2), 0.005);
  const Eigen::Quaterniond now(s.q(3), s.q(4), s.q(5), s.q(6));
  CHECK(now.angularDistance(q) < 0.5 * M_PI / 180.0);
  CHECK(c.stats.max_height_err < 0.01);
  CHECK(c.stats.max_orient_err < 1.0);
}

TEST(ClosedLoop, LiftsOneFootAndHoldsOnThreeLegs) {
  ClosedLoop c;
  c.run(300);
  CHECK(c.gen.lift_foot(c.sim.time(), 0));  // FL
  // shift 1.0 s + unload 0.3 s + lift 0.5 s (+ 50 ms into the hold), then hold 1.2 s
  c.run(1850);
  LONGS_EQUAL(static_cast<int>(ReferenceGenerator<double>::Phase::kHold), static_cast<int>(c.gen.phase()));
  c.print("shift + unload + lift (2.15 s)");
  Stats before_hold = c.stats;
  c.stats = Stats{};
  const double z_ground = c.model.foot_pos[1].z();
  c.run(1200);
  c.print("three legs, hold 1.2 s");
  LONGS_EQUAL(0, before_hold.failed);
  LONGS_EQUAL(0, c.stats.failed);
  CHECK_FALSE(c.sim.foot_in_contact(0));
  for (int k = 1; k < kNumFeet; ++k) CHECK(c.sim.foot_in_contact(k));
  const double lifted = c.model.foot_pos[0].z() - z_ground;
  DOUBLES_EQUAL(c.gen.options().lift_height, lifted, 0.01);
  CHECK(c.stats.max_tilt < 3.0);
  CHECK(c.stats.max_height_err < 0.01);
  CHECK(c.stats.max_xy_err < 0.02);
  // ... and puts it back down on four feet.
  CHECK(c.gen.lower_foot(c.sim.time()));
  c.stats = Stats{};
  c.run(2000);
  c.print("lower + reload + shift back (2 s)");
  LONGS_EQUAL(static_cast<int>(ReferenceGenerator<double>::Phase::kStand), static_cast<int>(c.gen.phase()));
  for (int k = 0; k < kNumFeet; ++k) CHECK(c.sim.foot_in_contact(k));
  LONGS_EQUAL(0, c.stats.failed);
}

TEST(ClosedLoop, ReorderedStackStillStands) {
  StackConfig st;  // base pose above the feet ("CoM over interaction")
  st.add(0, TaskKind::kDynamics);
  st.add(0, TaskKind::kTorqueLimits);
  st.add(0, TaskKind::kFriction);
  st.add(1, TaskKind::kBasePosition);
  st.add(1, TaskKind::kBaseOrientation);
  st.add(2, TaskKind::kStanceFeet);
  st.add(2, TaskKind::kSwingFeet);
  st.add(3, TaskKind::kPosture);
  st.add(3, TaskKind::kRegularization, 1e-4f);
  ClosedLoop c(st);
  c.run(2000);
  c.print("reordered stack, stand 2 s");
  LONGS_EQUAL(0, c.stats.failed);
  CHECK(c.stats.max_height_err < 0.01);
  CHECK(c.stats.max_tilt < 1.0);
}

TEST(ClosedLoop, FloatControllerStandsAndLiftsAFoot) {
  // The Cortex-M4F configuration: core/model and the WBC in float, the plant in double.
  MujocoQuadruped sim(HQPCTL_QUADRUPED_XML);
  CHECK(sim.reset_keyframe("stand"));
  static ModelAdapter<float, hqpctl::model::robots::Quadruped> adapter;
  WbcOptions<float> opt;
  adapter.apply_limits(opt);
  static WbcController<float> wbc(opt);
  ReferenceGenerator<float> gen;
  WbcModelQuantities<float> m;
  WbcReferences<float> refs;
  ContactSchedule<float> contacts;
  JointCommands<float> cmdf;
  JointCommands<double> cmd;
  auto state_f = [&sim] {
    const WbcState<double> d = sim.state();
    WbcState<float> f;
    f.q = d.q.cast<float>();
    f.u = d.u.cast<float>();
    return f;
  };
  WbcState<float> s = state_f();
  adapter.fill(s, m);
  gen.reset(0.0f, s.q, m.foot_pos);
  double max_dz = 0;
  double max_tilt = 0;
  int failed = 0;
  for (int i = 0; i < 4000; ++i) {
    if (i == 500) CHECK(gen.lift_foot(static_cast<float>(sim.time()), 3));  // RR
    s = state_f();
    CHECK(adapter.fill(s, m) == WbcStatus::kOk);
    gen.update(static_cast<float>(sim.time()), refs, contacts);
    const WbcStatus st = wbc.step(m, s, refs, contacts, cmdf);
    if (st != WbcStatus::kOk && st != WbcStatus::kLowerLevelNotOptimal) ++failed;
    for (int j = 0; j < kNumJoints; ++j) cmd.joint[j] = cmdf.joint[j].cast<double>();
    sim.step(cmd);
    const WbcState<double> after = sim.state();
    max_dz = std::max(max_dz, std::abs(after.q(2) - static_cast<double>(refs.base.position.z())));
    max_tilt = std::max(max_tilt, tilt_deg(after));
  }
  std::printf("\n  float controller, stand 0.5 s + lift RR and hold: max |dz| %.2f mm, max tilt %.3f deg, failed %d\n",
              1e3 * max_dz, max_tilt, failed);
  LONGS_EQUAL(0, failed);
  LONGS_EQUAL(static_cast<int>(ReferenceGenerator<float>::Phase::kHold), static_cast<int>(gen.phase()));
  CHECK_FALSE(sim.foot_in_contact(3));
  CHECK(max_dz < 0.01);
  CHECK(max_tilt < 1.0);
}
