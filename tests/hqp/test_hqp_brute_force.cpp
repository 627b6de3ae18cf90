// Lexicographic optimality on tiny random stacks with inequalities (conflicting levels,
// duplicate/dependent rows, contradictory inequality pairs, two-sided rows, weights) against
// brute-force active-set enumeration (reference_hqp.cpp), which uses no QP solver at all.
#include <Eigen/Dense>
#include <cstdio>
#include <random>

#include "reference_hqp.h"
#include "solver_fixture.h"

#include <CppUTest/TestHarness.h>

using namespace hqpctl;
using namespace hqpctl::test;

TEST_GROUP(HqpBruteForce){};

TEST(HqpBruteForce, RandomTinyStacks) {
  std::mt19937 rng(2024);
  int cases = 0, slack_levels = 0, qp_levels = 0;
  double worst = 0.0;
  for (int trial = 0; trial < 400; ++trial) {
    RandomStackSpec spec;
    spec.n = std::uniform_int_distribution<int>(2, 5)(rng);
    spec.levels = std::uniform_int_distribution<int>(2, 4)(rng);
    spec.max_eq = 3;
    spec.max_in = 2;
    DenseStack d = random_stack(rng, spec);
    if (d.total_in() > 8) continue;  // 3^rows combinations
    const ReferenceResult ref = brute_force_hqp(d);
    CHECK_TRUE(ref.ok);
    const SolvedStack got = solve_dense(d);
    LONGS_EQUAL(static_cast<int>(hqp::Status::kOptimal), static_cast<int>(got.status));
    const double dv = max_scaled_diff(got.v2, ref.v2);
    const double dw = max_scaled_diff(got.w2, ref.w2);
    if (dv > 1e-7 || dw > 1e-7) {
      std::printf("trial %d n %d levels %d dv %g dw %g\n", trial, spec.n, spec.levels, dv, dw);
      for (size_t p = 0; p < got.v2.size(); ++p)
        std::printf("  level %zu: v2 %.12g (ref %.12g) w2 %.12g (ref %.12g) path %s polished %d\n", p,
                    got.v2[p], ref.v2[p], got.w2[p], ref.w2[p],
                    hqp::to_string(big_solver().level(static_cast<int>(p)).path), (int)big_solver().level(static_cast<int>(p)).polished);
    }
    CHECK(dv <= 1e-7);
    CHECK(dw <= 1e-7);
    worst = std::max(worst, std::max(dv, dw));
    for (int p = 0; p < big_solver().num_levels(); ++p) {
      const auto path = big_solver().level(p).path;
      if (path == hqp::LevelPath::kSlackQp) ++slack_levels;
      if (path == hqp::LevelPath::kFeasibilityQp || path == hqp::LevelPath::kSlackQp) ++qp_levels;
    }
    ++cases;
  }
  CHECK(cases > 200);
  CHECK(slack_levels > 50);  // the family really exercises infeasible levels
  CHECK(qp_levels > 100);
}

TEST(HqpBruteForce, WeightedModeIsOneWeightedLevel) {
  // The weighted mode must equal a single level whose rows carry weight lw^p: checked with the
  // brute force on that merged level (independent of the QP solver).
  std::mt19937 rng(99);
  for (int trial = 0; trial < 100; ++trial) {
    RandomStackSpec spec;
    spec.n = std::uniform_int_distribution<int>(2, 5)(rng);
    spec.levels = std::uniform_int_distribution<int>(2, 3)(rng);
    spec.max_eq = 3;
    spec.max_in = 2;
    const DenseStack d = random_stack(rng, spec);
    if (d.total_in() > 7) continue;
    DenseStack merged;
    merged.n = d.n;
    DenseLevel one = empty_level(d.n);
    double lw = 1.0;
    for (const DenseLevel& L : d.levels) {
      for (int i = 0; i < L.A.rows(); ++i) add_eq(one, L.A.row(i), L.b(i), lw * L.we(i));
      for (int i = 0; i < L.C.rows(); ++i) add_in(one, L.C.row(i), L.lo(i), L.hi(i), lw * L.wi(i));
      lw *= 0.1;
    }
    merged.levels = {one};
    const ReferenceResult ref = brute_force_hqp(merged);
    CHECK_TRUE(ref.ok);
    fresh_big_solver(hqp::Mode::kWeighted).options().level_weight = 0.1;
    to_stack(d, big_stack());
    const hqp::Status st = big_solver().solve(big_stack());
    LONGS_EQUAL(static_cast<int>(hqp::Status::kOptimal), static_cast<int>(st));
    Eigen::VectorXd x = Eigen::Map<const Eigen::VectorXd>(big_solver().x(), d.n);
    std::vector<double> v2, w2;
    dense_residuals(merged, x, v2, w2);
    const double got = v2[0] + w2[0];
    const double want = ref.v2[0] + ref.w2[0];
    DOUBLES_EQUAL(want, got, 1e-7 * (1.0 + want));
  }
}
