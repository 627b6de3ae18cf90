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

namespace {
// Unoptimized / sanitizer builds (host-debug) run a quarter of the cases: same families, the
// brute force is 50x slower there.
#if defined(__OPTIMIZE__) && !defined(__SANITIZE_ADDRESS__)
constexpr int kScale = 4;
#else
constexpr int kScale = 1;
#endif
}  // namespace

TEST(HqpBruteForce, RandomTinyStacks) {
  std::mt19937 rng(2024);
  int cases = 0, slack_levels = 0, qp_levels = 0;
  double worst = 0.0;
  for (int trial = 0; trial < 100 * kScale; ++trial) {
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
        std::printf("  level %zu: v2 %.12g (ref %.12g) w2 %.12g (ref %.12g) path %s polished %d\n", p, got.v2[p],
                    ref.v2[p], got.w2[p], ref.w2[p], hqp::to_string(big_solver().level(static_cast<int>(p)).path),
                    (int)big_solver().level(static_cast<int>(p)).polished);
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
  CHECK(cases > 50 * kScale);
  CHECK(slack_levels > 12 * kScale);  // the family really exercises infeasible levels
  CHECK(qp_levels > 25 * kScale);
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

TEST(HqpBruteForce, EdgeCaseStacks) {
  // Zero rows, zero-weight rows, empty levels, lo == hi inequality rows (soft equalities),
  // inequality-only levels, a single variable: all against the brute force.
  std::mt19937 rng(4711);
  std::normal_distribution<double> N(0.0, 1.0);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  int cases = 0;
  for (int trial = 0; trial < 375 * kScale; ++trial) {
    const int n = std::uniform_int_distribution<int>(1, 4)(rng);
    const int levels = std::uniform_int_distribution<int>(1, 4)(rng);
    DenseStack d;
    d.n = n;
    int rows_in = 0;
    for (int p = 0; p < levels; ++p) {
      DenseLevel L = empty_level(n);
      const int me = std::uniform_int_distribution<int>(0, 2)(rng);
      const int mi = std::uniform_int_distribution<int>(0, 2)(rng);
      for (int i = 0; i < me; ++i) {
        Eigen::RowVectorXd a(n);
        for (int j = 0; j < n; ++j) a(j) = U(rng) < 0.2 ? 0.0 : N(rng);
        if (U(rng) < 0.1) a.setZero();
        add_eq(L, a, N(rng), U(rng) < 0.1 ? 0.0 : 1.0);
      }
      for (int i = 0; i < mi && rows_in < 7; ++i, ++rows_in) {
        Eigen::RowVectorXd c(n);
        for (int j = 0; j < n; ++j) c(j) = N(rng);
        if (U(rng) < 0.1) c.setZero();
        const double t = N(rng);
        const double kind = U(rng);
        if (kind < 0.2)
          add_in(L, c, t, t);  // soft equality as an inequality
        else if (kind < 0.5)
          add_in(L, c, t - 0.5, t + 0.5);
        else if (kind < 0.75)
          add_in(L, c, -1e20, t);
        else
          add_in(L, c, t, 1e20);
      }
      d.levels.push_back(L);
    }
    const ReferenceResult ref = brute_force_hqp(d);
    CHECK_TRUE(ref.ok);
    const SolvedStack got = solve_dense(d);
    LONGS_EQUAL(static_cast<int>(hqp::Status::kOptimal), static_cast<int>(got.status));
    const double dv = max_scaled_diff(got.v2, ref.v2);
    const double dw = max_scaled_diff(got.w2, ref.w2);
    if (dv > 1e-7 || dw > 1e-7) {
      std::printf("edge trial %d n %d levels %d dv %g dw %g\n", trial, n, levels, dv, dw);
      for (size_t p = 0; p < d.levels.size(); ++p) {
        const DenseLevel& L = d.levels[p];
        for (int i = 0; i < L.A.rows(); ++i) {
          std::printf("  L%zu eq: [", p);
          for (int j = 0; j < n; ++j) std::printf(" %.4g", L.A(i, j));
          std::printf(" ] = %.4g (w %.3g)\n", L.b(i), L.we(i));
        }
        for (int i = 0; i < L.C.rows(); ++i) {
          std::printf("  L%zu in: %.4g <= [", p, L.lo(i));
          for (int j = 0; j < n; ++j) std::printf(" %.4g", L.C(i, j));
          std::printf(" ] <= %.4g\n", L.hi(i));
        }
      }
      std::printf("  x:");
      for (int j = 0; j < n; ++j) std::printf(" %.6g", got.x(j));
      std::printf("  ref x:");
      for (int j = 0; j < n; ++j) std::printf(" %.6g", ref.x(j));
      std::printf("\n");
      for (size_t p = 0; p < got.v2.size(); ++p)
        std::printf("  level %zu: v2 %.12g (ref %.12g) w2 %.12g (ref %.12g) path %s\n", p, got.v2[p], ref.v2[p],
                    got.w2[p], ref.w2[p], hqp::to_string(big_solver().level(static_cast<int>(p)).path));
    }
    CHECK(dv <= 1e-7);
    CHECK(dw <= 1e-7);
    ++cases;
  }
  CHECK(cases == 375 * kScale);
}
