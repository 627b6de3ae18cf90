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

namespace {
// Min-jerk fraction from its polynomial (the reference of these tests, written out here).
double mj(double t, double T) {
  if (t <= 0.0) return 0.0;
  if (t >= T) return 1.0;
  const double x = t / T;
  return x * x * x * (10.0 - 15.0 * x + 6.0 * x * x);
}

// Runs gen from t0 to t1 (1 ms steps), checking on every step that each reference is
// continuous and that the lifted foot is a stance foot only on its ground position. f(t, r, c)
// sees every step.
template <class F>
void run_checked(Gen& gen, double t0, double t1, double ground_z, F f) {
  WbcReferences<double> prev;
  ContactSchedule<double> prev_c;
  const double dt = 1e-3;
  const int n = static_cast<int>(std::lround((t1 - t0) / dt));
  for (int i = 0; i <= n; ++i) {
    const double t = t0 + i * dt;
    WbcReferences<double> r;
    ContactSchedule<double> c;
    gen.update(t, r, c);
    if (i > 0) {
      CHECK((r.base.position - prev.base.position).norm() < 1e-3);
      CHECK((r.base.velocity - prev.base.velocity).norm() < 1e-2);
      for (int k = 0; k < kNumFeet; ++k) {
        CHECK((r.feet[k].position - prev.feet[k].position).norm() < 1e-3);
        CHECK((r.feet[k].velocity - prev.feet[k].velocity).norm() < 1e-2);
        CHECK(std::abs(c.load_scale[k] - prev_c.load_scale[k]) < 0.02);
      }
    }
    for (int k = 0; k < kNumFeet; ++k) {
      if (c.stance[k]) CHECK(std::abs(r.feet[k].position.z() - ground_z) < 1e-12);
      if (r.feet[k].position.z() > ground_z + 1e-12) CHECK_FALSE(c.stance[k]);
    }
    f(t, r, c);
    prev = r;
    prev_c = c;
  }
}
}  // namespace

TEST(ReferenceGenerator, ThreeLegsRequestedDuringTheRiseStillReachesTheStandHeight) {
  // As the controller starts: captured crouched (0.20 m), rise to 0.30 m over 1 s; three legs
  // requested at 0.5 s, half-way up.
  Gen gen;
  Eigen::Matrix<double, kNq, 1> q;
  std::array<Eigen::Vector3d, kNumFeet> feet;
  stand_pose(q, feet);
  q(2) = 0.20;
  gen.reset(0.0, q, feet);
  gen.move_base(0.0, 0.30, Eigen::Quaterniond::Identity(), 1.0);
  const double dx = -0.22 / 3, dy = -0.16 / 3;  // centroid of FR, RL, RR from the centre
  double unload_from = -1.0;
  bool requested = false;
  run_checked(gen, 0.0, 4.0, 0.02, [&](double t, const WbcReferences<double>& r, const ContactSchedule<double>& c) {
    if (!requested && t >= 0.5 - 1e-9) {
      CHECK(gen.lift_foot(t, 0));
      requested = true;
    }
    // Height: the rise's own profile, request or not.
    DOUBLES_EQUAL(0.20 + 0.10 * mj(t, 1.0), r.base.position.z(), 1e-12);
    // Horizontal: the shift from the request on.
    DOUBLES_EQUAL(dx * mj(t - 0.5, 1.0), r.base.position.x(), 1e-12);
    DOUBLES_EQUAL(dy * mj(t - 0.5, 1.0), r.base.position.y(), 1e-12);
    if (unload_from < 0 && gen.phase() == Gen::Phase::kUnload) unload_from = t;
    if (t < 1.5 - 1e-9) CHECK(c.stance[0] && c.load_scale[0] == 1.0);
  });
  DOUBLES_EQUAL(1.5, unload_from, 1e-9);  // shift done (the rise ended at 1.0)
  LONGS_EQUAL(static_cast<int>(Gen::Phase::kHold), static_cast<int>(gen.phase()));
}

TEST(ReferenceGenerator, TheFootIsUnloadedOnlyOnceTheRiseHasEnded) {
  Gen gen;
  Eigen::Matrix<double, kNq, 1> q;
  std::array<Eigen::Vector3d, kNumFeet> feet;
  stand_pose(q, feet);
  q(2) = 0.20;
  gen.reset(0.0, q, feet);
  gen.move_base(0.0, 0.30, Eigen::Quaterniond::Identity(), 2.0);  // slower than the shift
  CHECK(gen.lift_foot(0.2, 0));
  double unload_from = -1.0;
  run_checked(gen, 0.2, 4.0, 0.02, [&](double t, const WbcReferences<double>& r, const ContactSchedule<double>& c) {
    DOUBLES_EQUAL(0.20 + 0.10 * mj(t, 2.0), r.base.position.z(), 1e-12);
    if (unload_from < 0 && gen.phase() == Gen::Phase::kUnload) unload_from = t;
    if (t < 2.0 - 1e-9) CHECK(c.stance[0] && c.load_scale[0] == 1.0);
  });
  DOUBLES_EQUAL(2.0, unload_from, 1e-9);
}

TEST(ReferenceGenerator, BackToFourLegsFromEveryLiftPhaseLowersTheFootBeforeItBearsLoad) {
  // Shift 0..1 s, unload 1..1.3, lift 1.3..1.8, hold from 1.8 (defaults).
  struct Case {
    double request_at;
    Gen::Phase phase;
    double max_foot_z;  // how high the foot got: it never leaves the ground before the lift
  };
  const Case cases[] = {{0.5, Gen::Phase::kShift, 0.02},
                        {1.15, Gen::Phase::kUnload, 0.02},
                        {1.55, Gen::Phase::kLift, 0.08},
                        {2.2, Gen::Phase::kHold, 0.08}};
  for (const Case& k : cases) {
    Gen gen;
    Eigen::Matrix<double, kNq, 1> q;
    std::array<Eigen::Vector3d, kNumFeet> feet;
    stand_pose(q, feet);
    gen.reset(0.0, q, feet);
    CHECK_FALSE(gen.lower_foot(0.0));  // nothing lifted
    CHECK(gen.lift_foot(0.0, 0));
    bool requested = false, held_after = false;
    double max_z = 0.0;
    run_checked(gen, 0.0, 8.0, 0.02, [&](double t, const WbcReferences<double>& r, const ContactSchedule<double>&) {
      if (!requested && t >= k.request_at - 1e-9) {
        LONGS_EQUAL(static_cast<int>(k.phase), static_cast<int>(gen.phase()));
        CHECK(gen.lower_foot(t));
        CHECK(gen.lower_foot(t));          // asking again changes nothing
        CHECK_FALSE(gen.lift_foot(t, 1));  // busy
        requested = true;
      } else if (requested && gen.phase() == Gen::Phase::kHold && k.phase != Gen::Phase::kHold) {
        held_after = true;
      }
      max_z = std::max(max_z, r.feet[0].position.z());
    });
    CHECK_FALSE(held_after);  // the reversal does not stop in the hold
    DOUBLES_EQUAL(k.max_foot_z, max_z, 1e-12);
    // Back on four feet where it started.
    LONGS_EQUAL(static_cast<int>(Gen::Phase::kStand), static_cast<int>(gen.phase()));
    LONGS_EQUAL(-1, gen.lifted_foot());
    WbcReferences<double> r;
    ContactSchedule<double> c;
    gen.update(8.0, r, c);
    CHECK((r.base.position - q.head<3>()).norm() < 1e-12);
    for (int f = 0; f < kNumFeet; ++f) CHECK(c.stance[f] && c.load_scale[f] == 1.0);
    CHECK((r.feet[0].position - feet[0]).norm() < 1e-12);
    CHECK(gen.lift_foot(8.0, 1));  // free again
  }
}
