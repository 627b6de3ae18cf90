// ReferenceGenerator: phase sequence of a foot lift, continuity of every reference across phase
// changes (no jumps in position or velocity), the load ramp, and base moves reaching their goal
// with velocities that are the derivatives of the positions (finite differences).
#include <cmath>

#include "core/wbc/reference_generator.h"
#include "core/wbc/so3.h"

// CppUTest last: its leak detector redefines new for the code that follows.
#include <CppUTest/TestHarness.h>

using namespace hqpctl::wbc;
using Gen = ReferenceGenerator<double>;

namespace {

void stand_pose(Eigen::Matrix<double, kNq, 1>& q, std::array<Eigen::Vector3d, kNumFeet>& feet) {
  q.setZero();
  q(2) = 0.3;
  q(3) = 1.0;
  const double x[4] = {0.22, 0.22, -0.22, -0.22};
  const double y[4] = {0.16, -0.16, 0.16, -0.16};
  for (int k = 0; k < kNumFeet; ++k) feet[k] = Eigen::Vector3d(x[k], y[k], 0.02);
}

}  // namespace

TEST_GROUP(ReferenceGenerator){};

TEST(ReferenceGenerator, LiftSequenceIsContinuousAndUnloadsBeforeLifting) {
  Gen gen;
  Eigen::Matrix<double, kNq, 1> q;
  std::array<Eigen::Vector3d, kNumFeet> feet;
  stand_pose(q, feet);
  gen.reset(0.0, q, feet);
  CHECK(gen.lift_foot(0.0, 0));
  CHECK_FALSE(gen.lift_foot(0.0, 1));  // busy
  const double dt = 1e-3;
  WbcReferences<double> prev;
  ContactSchedule<double> prev_c;
  bool lowered = false;
  bool saw_swing = false;
  double min_scale_in_stance = 1.0;
  Eigen::Vector3d max_shift = Eigen::Vector3d::Zero();
  for (int i = 0; i <= 7000; ++i) {
    const double t = i * dt;
    if (!lowered && gen.phase() == Gen::Phase::kHold && t > 2.5) lowered = gen.lower_foot(t);
    WbcReferences<double> r;
    ContactSchedule<double> c;
    gen.update(t, r, c);
    if (i > 0) {
      // position steps bounded by velocity * dt (+ curvature), velocities continuous
      CHECK((r.base.position - prev.base.position).norm() < 1e-3);
      CHECK((r.base.velocity - prev.base.velocity).norm() < 1e-2);
      CHECK((r.feet[0].position - prev.feet[0].position).norm() < 1e-3);
      CHECK((r.feet[0].velocity - prev.feet[0].velocity).norm() < 1e-2);
      CHECK(std::abs(c.load_scale[0] - prev_c.load_scale[0]) < 0.02);
    }
    if (!c.stance[0]) {
      saw_swing = true;
      DOUBLES_EQUAL(0.0, c.load_scale[0], 0);
      // the foot only leaves the ground once fully unloaded
      CHECK(prev_c.load_scale[0] < 1e-5 || !prev_c.stance[0]);  // 1e-5 * f_max: a 3 mN step
    } else {
      min_scale_in_stance = std::min(min_scale_in_stance, c.load_scale[0]);
      CHECK(std::abs(r.feet[0].position.z() - 0.02) < 1e-12);  // on the ground while in stance
    }
    for (int k = 1; k < kNumFeet; ++k) CHECK(c.stance[k] && c.load_scale[k] == 1.0);
    const Eigen::Vector3d shift = r.base.position - q.head<3>();
    if (shift.norm() > max_shift.norm()) max_shift = shift;
    prev = r;
    prev_c = c;
  }
  CHECK(saw_swing && lowered);
  LONGS_EQUAL(static_cast<int>(Gen::Phase::kStand), static_cast<int>(gen.phase()));
  DOUBLES_EQUAL(0.0, min_scale_in_stance, 1e-12);
  // the base went to the centroid of FR, RL, RR: (-0.22/3, -0.16/3) relative to the centre
  DOUBLES_EQUAL(-0.22 / 3, max_shift.x(), 1e-9);
  DOUBLES_EQUAL(-0.16 / 3, max_shift.y(), 1e-9);
  // and came back
  CHECK((prev.base.position - q.head<3>()).norm() < 1e-12);
}

TEST(ReferenceGenerator, BaseMoveReachesGoalWithConsistentDerivatives) {
  Gen gen;
  Eigen::Matrix<double, kNq, 1> q;
  std::array<Eigen::Vector3d, kNumFeet> feet;
  stand_pose(q, feet);
  gen.reset(0.0, q, feet);
  const Eigen::Quaterniond goal(Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 1, 0).normalized()));
  gen.move_base(0.5, 0.25, goal, 1.2);
  WbcReferences<double> a, b, c;
  ContactSchedule<double> cs;
  const double h = 1e-5;
  for (double t : {0.6, 1.0, 1.4}) {
    gen.update(t - h, a, cs);
    gen.update(t, b, cs);
    gen.update(t + h, c, cs);
    CHECK(((c.base.position - a.base.position) / (2 * h) - b.base.velocity).norm() < 1e-6);
    CHECK(((c.base.velocity - a.base.velocity) / (2 * h) - b.base.acceleration).norm() < 1e-4);
    // world angular velocity: log(R(t+h) R(t-h)^T) / 2h
    const Eigen::Vector3d w = quaternion_log(c.base.orientation * a.base.orientation.conjugate()) / (2 * h);
    CHECK((w - b.base.angular_velocity).norm() < 1e-6);
    CHECK(((c.base.angular_velocity - a.base.angular_velocity) / (2 * h) - b.base.angular_acceleration).norm() < 1e-4);
  }
  gen.update(2.0, b, cs);
  DOUBLES_EQUAL(0.25, b.base.position.z(), 1e-12);
  CHECK(b.base.orientation.angularDistance(goal) < 1e-9);
  CHECK(b.base.velocity.norm() == 0.0 && b.base.angular_velocity.norm() == 0.0);
}
