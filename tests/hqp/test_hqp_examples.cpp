// Hand-checkable examples (numbers worked out in the comments) and input validation.
#include <Eigen/Dense>
#include <cmath>
#include <limits>

#include "solver_fixture.h"

#include <CppUTest/TestHarness.h>

using namespace hqpctl;
using namespace hqpctl::test;

TEST_GROUP(HqpExamples){};

TEST(HqpExamples, EndEffectorTaskUnderJointLimits) {
  // Velocity IK of a planar 2-link arm: level 1 joint-rate limits |qd_i| <= 1, level 2 the
  // end-effector task J qd = xd with J = [1 1; 0 1], xd = (3, 0.5).
  // Unconstrained: qd = (2.5, 0.5) violates qd1 <= 1. With the limits, f = (q1 + q2 - 3)^2 +
  // (q2 - 0.5)^2; df/dq1 < 0 on the box so q1 = 1, then (q2 - 2)^2 + (q2 - 0.5)^2 is minimal
  // at q2 = 1.25 -> clipped to 1: qd = (1, 1), |v2|^2 = 1 + 0.25 = 1.25, limits met.
  DenseStack d;
  d.n = 2;
  DenseLevel lim = empty_level(2), task = empty_level(2);
  add_in(lim, Eigen::RowVector2d(1, 0), -1, 1);
  add_in(lim, Eigen::RowVector2d(0, 1), -1, 1);
  add_eq(task, Eigen::RowVector2d(1, 1), 3.0);
  add_eq(task, Eigen::RowVector2d(0, 1), 0.5);
  d.levels = {lim, task};
  const SolvedStack got = solve_dense(d);
  LONGS_EQUAL(static_cast<int>(hqp::Status::kOptimal), static_cast<int>(got.status));
  DOUBLES_EQUAL(1.0, got.x(0), 1e-9);
  DOUBLES_EQUAL(1.0, got.x(1), 1e-9);
  DOUBLES_EQUAL(0.0, got.w2[0], 1e-16);
  DOUBLES_EQUAL(1.25, got.v2[1], 1e-9);
  // The weighted approach (limits soft, weight 1 vs 1e-3) violates the limits instead.
  const SolvedStack wgt = solve_dense(d, hqp::Mode::kWeighted);
  CHECK(wgt.w2[0] > 1e-6);
}

TEST(HqpExamples, InfeasibleInequalitiesAtTheTopLevel) {
  // level 1: x1 >= 2 and x1 <= 1 (contradictory): min (x1 - 2)^2 + (x1 - 1)^2 -> x1 = 1.5,
  // |w1|^2 = 0.25 + 0.25 = 0.5. Every optimum has x1 = 1.5, so level 2 (x1 = 5, x2 = 3) can
  // only fix x2: x = (1.5, 3), |v2|^2 = 3.5^2 = 12.25.
  DenseStack d;
  d.n = 2;
  DenseLevel l1 = empty_level(2), l2 = empty_level(2);
  add_in(l1, Eigen::RowVector2d(1, 0), 2, 1e20);
  add_in(l1, Eigen::RowVector2d(1, 0), -1e20, 1);
  add_eq(l2, Eigen::RowVector2d(1, 0), 5.0);
  add_eq(l2, Eigen::RowVector2d(0, 1), 3.0);
  d.levels = {l1, l2};
  const SolvedStack got = solve_dense(d);
  LONGS_EQUAL(static_cast<int>(hqp::Status::kOptimal), static_cast<int>(got.status));
  DOUBLES_EQUAL(1.5, got.x(0), 1e-9);
  DOUBLES_EQUAL(3.0, got.x(1), 1e-9);
  DOUBLES_EQUAL(0.5, got.w2[0], 1e-9);
  DOUBLES_EQUAL(12.25, got.v2[1], 1e-8);
  LONGS_EQUAL(static_cast<int>(hqp::LevelPath::kSlackQp), static_cast<int>(big_solver().level(0).path));
  LONGS_EQUAL(2, big_solver().level(0).fixed_rows);
}

TEST(HqpExamples, EqualityAndInequalityConflictInOneLevel) {
  // One level: x = 2 (equality) and x <= 0 (inequality), same priority: min (x-2)^2 + w^2 with
  // x - 0 <= w -> x = 1, |v|^2 = 1, |w|^2 = 1. Level 2: x = -5 has no freedom left
  // (the violated row became an equality): |v2|^2 = 36.
  DenseStack d;
  d.n = 1;
  DenseLevel l1 = empty_level(1), l2 = empty_level(1);
  Eigen::RowVectorXd one(1);
  one << 1.0;
  add_eq(l1, one, 2.0);
  add_in(l1, one, -1e20, 0.0);
  add_eq(l2, one, -5.0);
  d.levels = {l1, l2};
  const SolvedStack got = solve_dense(d);
  DOUBLES_EQUAL(1.0, got.x(0), 1e-9);
  DOUBLES_EQUAL(1.0, got.v2[0], 1e-9);
  DOUBLES_EQUAL(1.0, got.w2[0], 1e-9);
  DOUBLES_EQUAL(36.0, got.v2[1], 1e-8);
}

TEST(HqpExamples, LowerLevelRespectsHigherInequality) {
  // level 1: x1 + x2 <= 1 (feasible at 0), level 2: x1 = 2, x2 = 2.
  // Projection of (2, 2) on the half-plane: (0.5, 0.5), |v2|^2 = 4.5, |w1|^2 = 0.
  DenseStack d;
  d.n = 2;
  DenseLevel l1 = empty_level(2), l2 = empty_level(2);
  add_in(l1, Eigen::RowVector2d(1, 1), -1e20, 1.0);
  add_eq(l2, Eigen::RowVector2d(1, 0), 2.0);
  add_eq(l2, Eigen::RowVector2d(0, 1), 2.0);
  d.levels = {l1, l2};
  const SolvedStack got = solve_dense(d);
  DOUBLES_EQUAL(0.5, got.x(0), 1e-9);
  DOUBLES_EQUAL(0.5, got.x(1), 1e-9);
  DOUBLES_EQUAL(0.0, got.w2[0], 1e-16);
  DOUBLES_EQUAL(4.5, got.v2[1], 1e-8);
}

TEST(HqpExamples, InvalidInputGivesStatusAndFiniteX) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  auto one_level = [](double a, double b, double lo, double hi) {
    DenseStack d;
    d.n = 2;
    DenseLevel l = empty_level(2);
    add_eq(l, Eigen::RowVector2d(a, 1), b);
    add_in(l, Eigen::RowVector2d(1, 1), lo, hi);
    d.levels = {l};
    return d;
  };
  const DenseStack bad[] = {one_level(nan, 1, -1, 1),  one_level(1, inf, -1, 1),    one_level(1, 1, 2, 1),
                            one_level(1, 1, nan, 1),   one_level(1, 1, 1e20, 1e20), one_level(1e300, 1, -1, 1),
                            one_level(1, 1e160, -1, 1)};
  for (const DenseStack& d : bad) {
    const SolvedStack got = solve_dense(d);
    LONGS_EQUAL(static_cast<int>(hqp::Status::kInvalidInput), static_cast<int>(got.status));
    CHECK_TRUE(std::isfinite(got.x(0)) && std::isfinite(got.x(1)));
  }
  // negative weight
  DenseStack d = one_level(1, 1, -1, 1);
  d.levels[0].we(0) = -1.0;
  LONGS_EQUAL(static_cast<int>(hqp::Status::kInvalidInput), static_cast<int>(solve_dense(d).status));
  // too many variables for the capacity
  hqp::Stack<double, 4, 2, 4, 4> small;
  CHECK_FALSE(small.reset(5));
  hqp::StackView<double> v = small.view();
  v.nx = 5;
  static hqp::HqpSolver<double, 4, 2, 4, 4> solver;
  LONGS_EQUAL(static_cast<int>(hqp::Status::kInvalidInput), static_cast<int>(solver.solve(v)));
}

TEST(HqpExamples, NullspaceModeReportsIgnoredInequalities) {
  DenseStack d;
  d.n = 1;
  DenseLevel l1 = empty_level(1);
  Eigen::RowVectorXd one(1);
  one << 1.0;
  add_eq(l1, one, 2.0);
  add_in(l1, one, -1e20, 0.0);
  d.levels = {l1};
  const SolvedStack got = solve_dense(d, hqp::Mode::kNullspaceProjection);
  LONGS_EQUAL(static_cast<int>(hqp::Status::kInequalitiesIgnored), static_cast<int>(got.status));
  DOUBLES_EQUAL(2.0, got.x(0), 1e-14);
  DOUBLES_EQUAL(4.0, got.w2[0], 1e-13);
}
