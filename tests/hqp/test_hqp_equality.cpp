// Equality-only stacks (conflicting levels, duplicate and dependent rows, weights), 6-40
// variables, 2-6 levels: hierarchical mode and the closed-form null-space projection mode
// against an independent SVD cascade (reference_hqp.cpp: each level a least-squares problem in
// the original variables with every higher level's optimal residuals as explicit equalities).
#include <Eigen/Dense>
#include <random>

#include "reference_hqp.h"
#include "solver_fixture.h"

#include <CppUTest/TestHarness.h>

using namespace hqpctl;
using namespace hqpctl::test;

TEST_GROUP(HqpEquality){};

TEST(HqpEquality, RandomStacksMatchSvdCascade) {
  std::mt19937 rng(11);
  int cases = 0, deficient = 0;
  for (int trial = 0; trial < 300; ++trial) {
    RandomStackSpec spec;
    spec.n = std::uniform_int_distribution<int>(6, 40)(rng);
    spec.levels = std::uniform_int_distribution<int>(2, 6)(rng);
    spec.max_eq = std::max(2, spec.n / 3);
    spec.max_in = 0;
    spec.infeasible = false;
    const DenseStack d = random_stack(rng, spec);
    const ReferenceResult ref = brute_force_hqp(d);
    CHECK_TRUE(ref.ok);
    for (hqp::Mode mode : {hqp::Mode::kHierarchical, hqp::Mode::kNullspaceProjection}) {
      const SolvedStack got = solve_dense(d, mode);
      LONGS_EQUAL(static_cast<int>(hqp::Status::kOptimal), static_cast<int>(got.status));
      const double diff = max_scaled_diff(got.v2, ref.v2);
      if (diff > 1e-7) {
        printf("trial %d n %d levels %d diff %g\n", trial, spec.n, spec.levels, diff);
      }
      CHECK(diff <= 1e-7);
    }
    for (int p = 0; p < big_solver().num_levels(); ++p)
      if (big_solver().level(p).rank_deficient) ++deficient;
    ++cases;
  }
  CHECK(deficient > 50);  // the family really exercises dependent rows
}

TEST(HqpEquality, TwoConflictingPositionTasks) {
  // level 1: x1 + x2 = 1 ; level 2: x1 = 2, x2 = 2 (conflicts with level 1)
  // On x1 + x2 = 1 the closest point to (2, 2) is (0.5, 0.5): |v2|^2 = 2 * 1.5^2 = 4.5.
  DenseStack d;
  d.n = 2;
  DenseLevel l1 = empty_level(2), l2 = empty_level(2);
  add_eq(l1, Eigen::RowVector2d(1, 1), 1.0);
  add_eq(l2, Eigen::RowVector2d(1, 0), 2.0);
  add_eq(l2, Eigen::RowVector2d(0, 1), 2.0);
  d.levels = {l1, l2};
  for (hqp::Mode mode : {hqp::Mode::kHierarchical, hqp::Mode::kNullspaceProjection}) {
    const SolvedStack got = solve_dense(d, mode);
    DOUBLES_EQUAL(0.5, got.x(0), 1e-14);
    DOUBLES_EQUAL(0.5, got.x(1), 1e-14);
    DOUBLES_EQUAL(0.0, got.v2[0], 1e-28);
    DOUBLES_EQUAL(4.5, got.v2[1], 1e-13);
  }
}

TEST(HqpEquality, RankDeficientLevelAndNoFreedomLeft) {
  // level 1: x1 + x2 = 2 and its double 2x1 + 2x2 = 4 (dependent, consistent): rank 1.
  // level 2: x1 - x2 = 0, x1 = 3. On x = (1 + t, 1 - t): (2t)^2 + (t - 2)^2, min at t = 0.4:
  //          x = (1.4, 0.6), |v2|^2 = 0.64 + 2.56 = 3.2; rank 1 of 2 rows: deficient.
  // level 3: x2 = 7: no freedom left, |v3|^2 = 6.4^2 = 40.96.
  DenseStack d;
  d.n = 2;
  DenseLevel l1 = empty_level(2), l2 = empty_level(2), l3 = empty_level(2);
  add_eq(l1, Eigen::RowVector2d(1, 1), 2.0);
  add_eq(l1, Eigen::RowVector2d(2, 2), 4.0);
  add_eq(l2, Eigen::RowVector2d(1, -1), 0.0);
  add_eq(l2, Eigen::RowVector2d(1, 0), 3.0);
  add_eq(l3, Eigen::RowVector2d(0, 1), 7.0);
  d.levels = {l1, l2, l3};
  const SolvedStack got = solve_dense(d);
  DOUBLES_EQUAL(1.4, got.x(0), 1e-14);
  DOUBLES_EQUAL(0.6, got.x(1), 1e-14);
  DOUBLES_EQUAL(3.2, got.v2[1], 1e-13);
  DOUBLES_EQUAL(40.96, got.v2[2], 1e-12);
  const auto& s = big_solver();
  LONGS_EQUAL(1, s.level(0).rank);
  CHECK_TRUE(s.level(0).rank_deficient);
  LONGS_EQUAL(1, s.level(1).rank);
  CHECK_TRUE(s.level(1).rank_deficient);
  LONGS_EQUAL(0, s.level(1).nullspace_dim);
  LONGS_EQUAL(static_cast<int>(hqp::LevelPath::kSkipped), static_cast<int>(s.level(2).path));
}
