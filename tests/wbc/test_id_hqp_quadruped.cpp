// The quadruped on the generic inverse-dynamics HQP (core/wbc/id_hqp, quadruped_setup.h: 4 point
// contacts, swing feet, base pose, posture, regularization) in MuJoCo, with the criteria of the
// quadruped controller's closed-loop tests (test_wbc_closed_loop.cpp): stand 5 s (height within
// 1 cm, tilt within 1 deg, all feet in contact, MuJoCo's contact forces carry m g within 2 %),
// an unmodelled 1.5 kg payload, height + orientation moves, lift one foot / hold on three legs /
// put it back. References and the contact schedule come from core/wbc's ReferenceGenerator; the
// contact activation is the schedule's load_scale for a stance foot and 0 for a swing foot.
#include <cmath>
#include <cstdio>
#include <memory>

#include "core/model/robots/quadruped.h"
#include "core/wbc/id_hqp/quadruped_setup.h"
#include "core/wbc/model_adapter.h"
#include "core/wbc/reference_generator.h"
#include "mujoco_quadruped.h"

#include <CppUTest/TestHarness.h>

using namespace hqpctl::wbc;
using namespace hqpctl::wbc::id_hqp;
using hqpctl::wbc::test::MujocoQuadruped;

namespace {

// Unoptimized / sanitizer builds (host-debug) are several times slower: each test runs 0.1 s of
// standing only (memory and UB checks); the criteria are asserted in optimized builds.
#if defined(__OPTIMIZE__) && !defined(__SANITIZE_ADDRESS__)
constexpr bool kFullLength = true;
#else
constexpr bool kFullLength = false;
#endif

static const bool kPreloaded = MujocoQuadruped::preload(HQPCTL_QUADRUPED_XML);
using Adapter = ModelAdapter<double, hqpctl::model::robots::Quadruped>;
using Controller = QuadrupedIdHqp<double>;

double tilt_deg(const WbcState<double>& s) {
  const Eigen::Quaterniond q(s.q(3), s.q(4), s.q(5), s.q(6));
  const double c = q.normalized().toRotationMatrix()(2, 2);
  return std::acos(std::min(1.0, std::max(-1.0, c))) * 180.0 / M_PI;
}

struct Stats {
  double max_height_err = 0;
  double max_xy_err = 0;
  double max_tilt = 0;
  double max_orient_err = 0;
  int steps = 0;
  int failed = 0;
  int degraded = 0;
};

struct ClosedLoop {
  MujocoQuadruped sim{HQPCTL_QUADRUPED_XML};
  std::unique_ptr<Adapter> adapter = std::make_unique<Adapter>();
  std::unique_ptr<Controller> ctrl = std::make_unique<Controller>();
  ReferenceGenerator<double> gen;
  WbcModelQuantities<double> model;
  WbcReferences<double> refs;
  ContactSchedule<double> contacts;
  Controller::CommandsType out;
  JointCommands<double> cmd;
  Stats stats;

  ClosedLoop() {
    CHECK_TEXT(sim.ok(), sim.error().c_str());
    CHECK(sim.reset_keyframe("stand"));
    CHECK(configure_quadruped(*ctrl) == IdHqpStatus::kOk);
    const WbcState<double> s = sim.state();
    adapter->fill(s, model);
    gen.reset(0.0, s.q, model.foot_pos);
  }

  /// References and schedule -> the generic controller's task references and activations.
  void apply_references() {
    for (int k = 0; k < kNumFeet; ++k) {
      ctrl->set_activation(k, contacts.stance[k] ? contacts.load_scale[k] : 0.0);
      ctrl->task(k).active = !contacts.stance[k];
      TaskReference<double>& f = ctrl->reference(k);
      f.position = refs.feet[k].position;
      f.velocity = refs.feet[k].velocity;
      f.acceleration = refs.feet[k].acceleration;
    }
    TaskReference<double>& b = ctrl->reference(static_cast<int>(QuadrupedTask::kBase));
    b.position = refs.base.position;
    b.velocity = refs.base.velocity;
    b.acceleration = refs.base.acceleration;
    b.orientation = refs.base.orientation;
    b.angular_velocity = refs.base.angular_velocity;
    b.angular_acceleration = refs.base.angular_acceleration;
    ctrl->posture_reference() = refs.joint_position;
  }

  void run(int n) {
    for (int i = 0; i < n; ++i) {
      const WbcState<double> s = sim.state();
      CHECK(adapter->fill(s, model) == WbcStatus::kOk);  // foot positions for the generator
      gen.update(sim.time(), refs, contacts);
      apply_references();
      const IdHqpStatus st = ctrl->step(s.q, s.u, out);
      if (st == IdHqpStatus::kLowerLevelNotOptimal)
        ++stats.degraded;
      else if (st != IdHqpStatus::kOk)
        ++stats.failed;
      for (int j = 0; j < kNumJoints; ++j) cmd.joint[j] = out.joint[j];
      sim.step(cmd);
      const WbcState<double> after = sim.state();
      stats.max_height_err = std::max(stats.max_height_err, std::abs(after.q(2) - refs.base.position.z()));
      stats.max_xy_err = std::max(stats.max_xy_err, (after.q.head<2>() - refs.base.position.head<2>()).norm());
      stats.max_tilt = std::max(stats.max_tilt, tilt_deg(after));
      const Eigen::Quaterniond qa(after.q(3), after.q(4), after.q(5), after.q(6));
      stats.max_orient_err =
          std::max(stats.max_orient_err, qa.normalized().angularDistance(refs.base.orientation) * 180.0 / M_PI);
      ++stats.steps;
    }
  }
  void print(const char* name) const {
    std::printf(
        "\n  id-hqp quadruped, %s: %d steps, max |dz| %.2f mm, max |dxy| %.2f mm, max tilt %.3f deg, "
        "max orientation error %.3f deg, failed %d, degraded %d\n",
        name, stats.steps, 1e3 * stats.max_height_err, 1e3 * stats.max_xy_err, stats.max_tilt, stats.max_orient_err,
        stats.failed, stats.degraded);
  }
};

}  // namespace

TEST_GROUP(IdHqpQuadruped){void setup() override{CHECK_TEXT(kPreloaded, "could not load " HQPCTL_QUADRUPED_XML);
}
}
;

/// The short sanitizer-build run: true when the caller should stop.
static bool short_run() {
  if (kFullLength) return false;
  ClosedLoop c;
  c.run(100);
  LONGS_EQUAL(0, c.stats.failed);
  return true;
}

TEST(IdHqpQuadruped, StandsFiveSecondsWithinOneCentimetreAndOneDegree) {
  if (short_run()) return;
  ClosedLoop c;
  c.run(5000);
  c.print("stand 5 s");
  LONGS_EQUAL(0, c.stats.failed);
  CHECK(c.stats.max_height_err < 0.01);
  CHECK(c.stats.max_tilt < 1.0);
  for (int k = 0; k < kNumFeet; ++k) CHECK(c.sim.foot_in_contact(k));
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const auto& f : c.sim.foot_contact_forces()) sum += f;
  DOUBLES_EQUAL(c.sim.total_mass() * 9.81, sum.z(), 0.02 * c.sim.total_mass() * 9.81);
}

TEST(IdHqpQuadruped, StandsWithAnUnmodelledPayload) {
  // Model error: 1.5 kg on the trunk that core/model does not know about (11 % of the mass),
  // 5 cm off-centre, as in test_wbc_closed_loop.
  if (short_run()) return;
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

TEST(IdHqpQuadruped, HeightAndOrientationChangesAreTracked) {
  if (short_run()) return;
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

TEST(IdHqpQuadruped, LiftsOneFootAndHoldsOnThreeLegs) {
  if (short_run()) return;
  ClosedLoop c;
  c.run(300);
  CHECK(c.gen.lift_foot(c.sim.time(), 0));  // FL
  c.run(1850);
  LONGS_EQUAL(static_cast<int>(ReferenceGenerator<double>::Phase::kHold), static_cast<int>(c.gen.phase()));
  c.print("shift + unload + lift (2.15 s)");
  const Stats before_hold = c.stats;
  c.stats = Stats{};
  const double z_ground = c.model.foot_pos[1].z();
  c.run(1200);
  c.print("three legs, hold 1.2 s");
  LONGS_EQUAL(0, before_hold.failed);
  LONGS_EQUAL(0, c.stats.failed);
  CHECK_FALSE(c.sim.foot_in_contact(0));
  for (int k = 1; k < kNumFeet; ++k) CHECK(c.sim.foot_in_contact(k));
  DOUBLES_EQUAL(c.gen.options().lift_height, c.model.foot_pos[0].z() - z_ground, 0.01);
  CHECK(c.stats.max_tilt < 3.0);
  CHECK(c.stats.max_height_err < 0.01);
  CHECK(c.stats.max_xy_err < 0.02);
  CHECK(c.gen.lower_foot(c.sim.time()));
  c.stats = Stats{};
  c.run(2000);
  c.print("lower + reload + shift back (2 s)");
  LONGS_EQUAL(static_cast<int>(ReferenceGenerator<double>::Phase::kStand), static_cast<int>(c.gen.phase()));
  for (int k = 0; k < kNumFeet; ++k) CHECK(c.sim.foot_in_contact(k));
  LONGS_EQUAL(0, c.stats.failed);
}
