// Unit tests of the pieces that need no solver: SO(3) error, min-jerk profile, contact frame,
// friction and torque rows against their defining inequalities, stack configuration.
#include <cmath>
#include <random>

#include "core/wbc/min_jerk.h"
#include "core/wbc/so3.h"
#include "core/wbc/stack_config.h"
#include "core/wbc/tasks/tasks.h"

// CppUTest last: its leak detector redefines new for the code that follows.
#include <CppUTest/TestHarness.h>

using namespace hqpctl::wbc;

TEST_GROUP(So3){};

TEST(So3, LogMatchesAngleAxisAndTakesTheShortWay) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < 200; ++i) {
    Eigen::Vector3d axis(u(rng), u(rng), u(rng));
    axis.normalize();
    const double angle = 3.1 * std::abs(u(rng));  // up to just below pi
    Eigen::Quaterniond q(Eigen::AngleAxisd(angle, axis));
    if (i % 2) q.coeffs() = -q.coeffs();  // same rotation, other hemisphere
    const Eigen::Vector3d e = quaternion_log(q);
    CHECK((e - angle * axis).norm() < 1e-12);
  }
  // Near identity: no division blow-up, first-order correct.
  Eigen::Quaterniond tiny(Eigen::AngleAxisd(1e-9, Eigen::Vector3d::UnitY()));
  CHECK((quaternion_log(tiny) - Eigen::Vector3d(0, 1e-9, 0)).norm() < 1e-18);
}

TEST(So3, BodyErrorRotatesTowardsDesired) {
  // Current: identity; desired: 0.3 rad about world x, so the body error is +0.3 about x.
  const Eigen::Quaterniond cur = Eigen::Quaterniond::Identity();
  const Eigen::Quaterniond des(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()));
  CHECK((orientation_error_body(cur, des) - Eigen::Vector3d(0.3, 0, 0)).norm() < 1e-12);
  // Current yawed by 90 deg: a desired roll of the world x axis is a rotation about body -y.
  const Eigen::Quaterniond yaw(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()));
  const Eigen::Quaterniond des2 = Eigen::Quaterniond(Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitX())) * yaw;
  CHECK((orientation_error_body(yaw, des2) - Eigen::Vector3d(0, -0.2, 0)).norm() < 1e-12);
}

TEST_GROUP(MinJerk){};

TEST(MinJerk, EndpointsAndDerivativesByFiniteDifference) {
  const double T = 0.8;
  DOUBLES_EQUAL(0.0, min_jerk(0.0, T).s, 0);
  DOUBLES_EQUAL(1.0, min_jerk(T, T).s, 0);
  DOUBLES_EQUAL(0.5, min_jerk(T / 2, T).s, 1e-15);
  const double h = 1e-6;
  for (double t = 0.05; t < T; t += 0.1) {
    const auto a = min_jerk(t, T);
    DOUBLES_EQUAL((min_jerk(t + h, T).s - min_jerk(t - h, T).s) / (2 * h), a.sd, 1e-7);
    DOUBLES_EQUAL((min_jerk(t + h, T).sd - min_jerk(t - h, T).sd) / (2 * h), a.sdd, 1e-5);
  }
  CHECK(min_jerk(-1.0, T).sd == 0.0 && min_jerk(2.0, T).sdd == 0.0);
}

TEST_GROUP(ContactRows){};

TEST(ContactRows, FrameIsOrthonormalRightHanded) {
  const Eigen::Vector3d normals[] = {{0, 0, 1}, {0.1, -0.2, 1}, {1, 0, 0.01}, {0, 0, 0}};
  for (const auto& n : normals) {
    const Eigen::Matrix3d F = contact_frame<double>(n);
    CHECK((F.transpose() * F - Eigen::Matrix3d::Identity()).norm() < 1e-12);
    DOUBLES_EQUAL(1.0, F.determinant(), 1e-12);
    if (n.norm() > 0) CHECK((F.col(2) - n.normalized()).norm() < 1e-12);
  }
}

namespace {
struct Fixture {
  WbcModelQuantities<double> model;
  WbcState<double> state;
  WbcReferences<double> refs;
  ContactSchedule<double> contacts;
  WbcOptions<double> options;
  TaskInput<double> in;
  StackRows<double> rows;
  Fixture() {
    state.q(3) = 1;
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(-1, 1);
    for (int k = 0; k < kNumFeet; ++k)
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < kNv; ++c) model.J_foot[k](r, c) = u(rng);
    for (int i = 0; i < kNv; ++i) model.h(i) = 5 * u(rng);
    in.model = &model;
    in.state = &state;
    in.refs = &refs;
    in.contacts = &contacts;
    in.options = &options;
  }
};

bool rows_satisfied(const StackRows<double>& rows, int begin, int count, const Eigen::VectorXd& x) {
  for (int i = begin; i < begin + count; ++i) {
    const double cx = rows.C.row(i).head(x.size()).dot(x);
    if (cx < rows.lower(i) - 1e-12 || cx > rows.upper(i) + 1e-12) return false;
  }
  return true;
}
}  // namespace

TEST(ContactRows, FrictionRowsAreExactlyThePyramidAndNormalBounds) {
  Fixture fx;
  fx.contacts.stance = {true, false, true, true};
  fx.contacts.normal[2] = Eigen::Vector3d(0.2, 0.1, 1.0);
  fx.contacts.load_scale[3] = 0.5;
  layout_columns(fx.in);
  LONGS_EQUAL(kNv + 9, fx.in.nx);
  fx.rows.clear(fx.in.nx);
  LONGS_EQUAL(static_cast<int>(WbcStatus::kOk), static_cast<int>(write_friction(fx.in, 1.0, fx.rows)));
  LONGS_EQUAL(15, fx.rows.num_ineq);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  const double mu = fx.options.mu;
  int inside = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    Eigen::VectorXd x = Eigen::VectorXd::Zero(fx.in.nx);
    bool expect = true;
    for (int k : {0, 2, 3}) {
      const Eigen::Matrix3d F = contact_frame<double>(fx.contacts.normal[k]);
      const Eigen::Vector3d local(60 * u(rng), 60 * u(rng), 200 * u(rng) + 50);
      x.segment<3>(fx.in.force_col[k]) = F * local;  // world force from contact-frame components
      const double fmax = fx.options.f_max * fx.contacts.load_scale[k];
      expect = expect && std::abs(local.x()) <= mu * local.z() && std::abs(local.y()) <= mu * local.z() &&
               local.z() >= fx.options.f_min && local.z() <= fmax;
    }
    const bool got = rows_satisfied(fx.rows, 0, fx.rows.num_ineq, x);
    CHECK_EQUAL(expect, got);
    inside += got ? 1 : 0;
  }
  CHECK(inside > 50);  // the sampling hit both sides
}

TEST(ContactRows, TorqueRowsBoundTheInverseDynamicsTorque) {
  Fixture fx;
  fx.contacts.stance = {true, true, false, true};
  layout_columns(fx.in);
  fx.rows.clear(fx.in.nx);
  write_torque_limits(fx.in, 1.0, fx.rows);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < kNv; ++i)
    for (int j = 0; j < kNv; ++j) fx.model.M(i, j) = (i == j ? 2.0 : 0.0) + 0.1 * u(rng);
  fx.rows.clear(fx.in.nx);
  write_torque_limits(fx.in, 1.0, fx.rows);
  for (int trial = 0; trial < 500; ++trial) {
    Eigen::VectorXd x = Eigen::VectorXd::Zero(fx.in.nx);
    for (int i = 0; i < fx.in.nx; ++i) x(i) = (i < kNv ? 8.0 : 12.0) * u(rng);
    // tau = M_a u_dot + h_a - J_a^T f, computed independently of the rows
    Eigen::Matrix<double, kNumJoints, 1> tau =
        fx.model.M.bottomRows<kNumJoints>() * x.head<kNv>() + fx.model.h.tail<kNumJoints>();
    for (int k = 0; k < kNumFeet; ++k)
      if (fx.in.force_col[k] >= 0)
        tau -= fx.model.J_foot[k].rightCols<kNumJoints>().transpose() * x.segment<3>(fx.in.force_col[k]);
    const bool expect = (tau.array().abs() <= fx.options.tau_max.array()).all();
    CHECK_EQUAL(expect, rows_satisfied(fx.rows, 0, kNumJoints, x));
  }
}

TEST_GROUP(Stack){};

TEST(Stack, DefaultIsValidAndDuplicatesOrEmptyAreRejected) {
  StackConfig s = StackConfig::default_stack();
  CHECK(s.valid());
  LONGS_EQUAL(5, s.num_levels);
  StackConfig dup = s;
  CHECK(dup.add(1, TaskKind::kDynamics));
  CHECK_FALSE(dup.valid());
  StackConfig empty;
  CHECK_FALSE(empty.valid());
  StackConfig neg;
  neg.add(0, TaskKind::kDynamics, -1.0f);
  CHECK_FALSE(neg.valid());
  CHECK_FALSE(neg.add(kMaxLevels, TaskKind::kPosture));
}

TEST(Stack, AllTasksInOneLevelFitTheRowPool) {
  Fixture fx;
  layout_columns(fx.in);
  fx.rows.clear(fx.in.nx);
  for (int k = 0; k < kNumTaskKinds; ++k)
    LONGS_EQUAL(static_cast<int>(WbcStatus::kOk),
                static_cast<int>(write_task(static_cast<TaskKind>(k), fx.in, 1.0, fx.rows)));
  fx.rows.close_level();
  // 4 stance feet: 6 + 12 + 0 + 6 + 12 + 30 equalities, 12 + 20 inequalities
  LONGS_EQUAL(66, fx.rows.num_eq);
  LONGS_EQUAL(32, fx.rows.num_ineq);
}
