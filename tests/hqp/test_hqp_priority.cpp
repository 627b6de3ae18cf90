// The priority property: changing or adding a LOWER level never changes a higher level's
// residuals (|v|^2, |w|^2), on random stacks with inequalities, rank deficiency and
// infeasible levels; and warm-started re-solves give the same answer as cold ones.
#include <Eigen/Dense>
#include <random>

#include "solver_fixture.h"

#include <CppUTest/TestHarness.h>

using namespace hqpctl;
using namespace hqpctl::test;

TEST_GROUP(HqpPriority){};

TEST(HqpPriority, LowerLevelsNeverChangeHigherResiduals) {
  std::mt19937 rng(5);
  std::normal_distribution<double> N(0.0, 1.0);
  int checked = 0;
  for (int trial = 0; trial < 200; ++trial) {
    RandomStackSpec spec;
    spec.n = std::uniform_int_distribution<int>(6, 30)(rng);
    spec.levels = std::uniform_int_distribution<int>(2, 5)(rng);
    spec.max_eq = std::max(2, spec.n / 4);
    spec.max_in = std::max(2, spec.n / 5);
    DenseStack d = random_stack(rng, spec);
    if (d.total_in() > 44 || d.total_eq() > 100) continue;
    const SolvedStack base = solve_dense(d);
    LONGS_EQUAL(static_cast<int>(hqp::Status::kOptimal), static_cast<int>(base.status));
    // (a) replace the lowest level by a random one; (b) append a random new lowest level
    DenseStack changed = d;
    DenseStack added = d;
    RandomStackSpec one = spec;
    one.levels = 1;
    DenseStack extra = random_stack(rng, one);
    changed.levels.back() = extra.levels[0];
    if (static_cast<int>(added.levels.size()) < 6) added.levels.push_back(random_stack(rng, one).levels[0]);
    for (const DenseStack* v : {&changed, &added}) {
      if (v->total_in() > 48 || v->total_eq() > 120) continue;
      const SolvedStack other = solve_dense(*v);
      LONGS_EQUAL(static_cast<int>(hqp::Status::kOptimal), static_cast<int>(other.status));
      const size_t unchanged = v == &changed ? d.levels.size() - 1 : d.levels.size();
      for (size_t p = 0; p < unchanged; ++p) {
        DOUBLES_EQUAL(base.v2[p], other.v2[p], 1e-7 * (1.0 + base.v2[p]));
        DOUBLES_EQUAL(base.w2[p], other.w2[p], 1e-7 * (1.0 + base.w2[p]));
      }
      ++checked;
    }
  }
  CHECK(checked > 300);
}

TEST(HqpPriority, WarmStartedSequenceMatchesColdSolves) {
  // A drifting stack solved in order with warm start (one solver, working sets kept per
  // level) against cold solves of the same data: same residuals.
  std::mt19937 rng(77);
  RandomStackSpec spec;
  spec.n = 20;
  spec.levels = 4;
  spec.max_eq = 6;
  spec.max_in = 6;
  const DenseStack d0 = random_stack(rng, spec);
  std::normal_distribution<double> N(0.0, 1.0);
  DenseStack drift = d0;
  for (DenseLevel& L : drift.levels) {
    for (int i = 0; i < L.b.size(); ++i) L.b(i) = N(rng);
    for (int i = 0; i < L.lo.size(); ++i) {
      L.lo(i) = L.lo(i) > -1e20 ? 0.3 * N(rng) : L.lo(i);
      L.hi(i) = L.hi(i) < 1e20 ? 0.3 * N(rng) : L.hi(i);
    }
  }
  fresh_big_solver();
  int warm_iters = 0, cold_iters = 0;
  for (int step = 0; step < 100; ++step) {
    DenseStack d = d0;
    const double t = 0.01 * step;
    for (size_t p = 0; p < d.levels.size(); ++p) {
      DenseLevel& L = d.levels[p];
      L.b += t * drift.levels[p].b;
      for (int i = 0; i < L.lo.size(); ++i) {
        if (L.lo(i) > -1e20) L.lo(i) += t * drift.levels[p].lo(i);
        if (L.hi(i) < 1e20) L.hi(i) += t * drift.levels[p].hi(i);
        if (L.lo(i) > L.hi(i)) L.hi(i) = L.lo(i);
      }
    }
    const SolvedStack warm = solve_dense(d, hqp::Mode::kHierarchical, /*fresh=*/false);
    warm_iters += big_solver().total_iterations();
    const SolvedStack cold = solve_dense(d, hqp::Mode::kHierarchical, /*fresh=*/true);
    cold_iters += big_solver().total_iterations();
    LONGS_EQUAL(static_cast<int>(hqp::Status::kOptimal), static_cast<int>(warm.status));
    CHECK(max_scaled_diff(warm.v2, cold.v2) <= 1e-7);
    CHECK(max_scaled_diff(warm.w2, cold.w2) <= 1e-7);
  }
  CHECK(warm_iters <= cold_iters);
}
