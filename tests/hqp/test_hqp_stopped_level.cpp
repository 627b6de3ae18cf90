// A level whose QP stops early (iteration cap) must not break the levels above it.
//
// Stack: level 1 = a box |x_j| <= 1 and two "friction" rows x0 + x1 <= 1.2, x2 - x3 <= 0.5
// (hard rows, all met at x = 0: closed form); level 2 = the target x = (3, -2, 2.5, 4), which
// the box forbids (full rank, so no feasibility QP: straight to the slack QP, whose rows are
// level 1's). With max_qp_iterations = 1 the dual active-set QP stops after adding one row:
// its iterate sits outside the box. Taking that iterate as x (and widening level 1's bounds to
// fit it) leaves level 1 violated while level 1 reports "optimal" — what the controller reads
// as "dynamics, torque limits and friction still hold". The reference is the brute force of
// reference_hqp.cpp (no QP solver): level 1's optimal violation is 0.
#include <Eigen/Dense>
#include <cstdio>

#include "reference_hqp.h"
#include "solver_fixture.h"

#include <CppUTest/TestHarness.h>

using namespace hqpctl;
using namespace hqpctl::test;

namespace {

DenseStack box_and_far_target() {
  DenseStack d;
  d.n = 4;
  DenseLevel hard = empty_level(4), task = empty_level(4);
  for (int j = 0; j < 4; ++j) {
    Eigen::RowVectorXd e = Eigen::RowVectorXd::Zero(4);
    e(j) = 1.0;
    add_in(hard, e, -1.0, 1.0);
  }
  Eigen::RowVectorXd f1(4), f2(4);
  f1 << 1, 1, 0, 0;
  f2 << 0, 0, 1, -1;
  add_in(hard, f1, -1e20, 1.2);
  add_in(hard, f2, -1e20, 0.5);
  const double target[4] = {3.0, -2.0, 2.5, 4.0};
  for (int j = 0; j < 4; ++j) {
    Eigen::RowVectorXd e = Eigen::RowVectorXd::Zero(4);
    e(j) = 1.0;
    add_eq(task, e, target[j]);
  }
  d.levels = {hard, task};
  return d;
}

// Largest violation of level 0's rows at x, relative to 1 + |bound|.
double level0_violation(const DenseStack& d, const Eigen::VectorXd& x) {
  const DenseLevel& L = d.levels[0];
  double worst = 0.0;
  for (int i = 0; i < L.C.rows(); ++i) {
    const double g = L.C.row(i).dot(x);
    if (L.hi(i) < 1e20) worst = std::max(worst, (g - L.hi(i)) / (1.0 + std::fabs(L.hi(i))));
    if (L.lo(i) > -1e20) worst = std::max(worst, (L.lo(i) - g) / (1.0 + std::fabs(L.lo(i))));
  }
  return worst;
}

}  // namespace

TEST_GROUP(HqpStoppedLevel){};

TEST(HqpStoppedLevel, IterationCapOnALowLevelKeepsTheFirstLevel) {
  const DenseStack d = box_and_far_target();
  const ReferenceResult ref = brute_force_hqp(d);
  CHECK_TRUE(ref.ok);
  DOUBLES_EQUAL(0.0, ref.w2[0], 1e-12);  // level 1 can be met exactly
  to_stack(d, big_stack());
  for (int cap = 1; cap <= 6; ++cap) {
    BigSolver& solver = fresh_big_solver();
    solver.options().max_qp_iterations = cap;
    const hqp::Status st = solver.solve(big_stack());
    const Eigen::VectorXd x = Eigen::Map<const Eigen::VectorXd>(solver.x(), d.n);
    const double viol = level0_violation(d, x);
    std::printf(
        "\n[stopped level] cap %d: status %s, level 1 %s (w2 %.3g, max rel. violation "
        "%.3g), level 2 %s path %s qp %s\n",
        cap, hqp::to_string(st), hqp::to_string(solver.level(0).status), solver.level(0).ineq_violation_sq, viol,
        hqp::to_string(solver.level(1).status), hqp::to_string(solver.level(1).path),
        qp::to_string(solver.level(1).qp_status));
    // The first level reports optimal, so its rows must hold (its optimum violates nothing).
    LONGS_EQUAL(static_cast<int>(hqp::Status::kOptimal), static_cast<int>(solver.level(0).status));
    CHECK(viol <= 1e-8);
    DOUBLES_EQUAL(ref.w2[0], solver.level(0).ineq_violation_sq, 1e-14);
    if (st == hqp::Status::kOptimal) {
      DOUBLES_EQUAL(ref.v2[1], solver.level(1).eq_residual_sq, 1e-7 * (1.0 + ref.v2[1]));
    } else {
      // a stopped level is reported as such, by the level and by the whole stack
      CHECK(solver.level(1).status != hqp::Status::kOptimal);
      LONGS_EQUAL(static_cast<int>(solver.level(1).status), static_cast<int>(st));
    }
  }
}
