// Warm start on drifting sequences (q and bounds move slowly, P and A fixed, as in the 1 kHz
// loop): every warm solution must equal the cold one (objective within 1e-9 relative and KKT
// certificate), and warm must need fewer active-set iterations than cold in total.
#include <cmath>
#include <cstdio>

#include "core/qp/qp_solver.h"
#include "kkt_check.h"
#include "random_qp.h"

// CppUTest last: its leak-detector macros must not see library headers.
#include <CppUTest/TestHarness.h>

namespace {

using hqpctl::qp::Matrices;
using hqpctl::qp::Status;
constexpr int kN = 30;
constexpr int kM = 66;
hqpctl::test::RandomQp<kN, kM> g_gen;
hqpctl::qp::Problem<double, kN, kM> g_p;
hqpctl::qp::Solver<double, kN, kM> g_warm;
hqpctl::qp::Solver<double, kN, kM> g_cold;

struct Totals {
  long warm_iters = 0, cold_iters = 0;
};

Totals run_sequence(std::uint64_t seed, int n, int mi, int me, int steps, Matrices hint) {
  Totals t;
  g_gen.generate(seed, n, mi, me);
  g_gen.write(g_p, 0);
  g_warm.reset();
  for (int s = 0; s < steps; ++s) {
    g_gen.write(g_p, s, s == 0);
    const Status sw = g_warm.solve(g_p, s == 0 ? Matrices::kChanged : hint);
    g_cold.reset();
    const Status sc = g_cold.solve(g_p);
    LONGS_EQUAL(static_cast<int>(Status::kOptimal), static_cast<int>(sc));
    LONGS_EQUAL(static_cast<int>(Status::kOptimal), static_cast<int>(sw));
    const double fc = g_cold.objective();
    DOUBLES_EQUAL(fc, g_warm.objective(), 1e-9 * (1.0 + std::fabs(fc)));
    const auto rep = hqpctl::test::kkt_check(g_p.view(), g_warm.x(), g_warm.y());
    CHECK_TRUE(rep.finite);
    CHECK_TRUE(rep.worst() <= 1e-9L);
    if (s > 0) {
      t.warm_iters += g_warm.iterations();
      t.cold_iters += g_cold.iterations();
    }
  }
  return t;
}

}  // namespace

TEST_GROUP(QpWarmStart){};

TEST(QpWarmStart, ReusedFactorizationFewerIterationsSameSolution) {
  Totals all;
  for (int k = 0; k < 4; ++k) {
    const Totals t = run_sequence(50 + static_cast<std::uint64_t>(k), 30, 60, 6, 150, Matrices::kUnchanged);
    all.warm_iters += t.warm_iters;
    all.cold_iters += t.cold_iters;
  }
  std::printf("\n  warm (reuse): %ld iterations vs cold %ld\n", all.warm_iters, all.cold_iters);
  CHECK_TRUE(all.warm_iters * 5 < all.cold_iters);  // at least 5x fewer
}

TEST(QpWarmStart, RefactoredWorkingSetFewerIterationsSameSolution) {
  const Totals t = run_sequence(77, 20, 40, 4, 150, Matrices::kChanged);
  std::printf("\n  warm (refactor + re-add): %ld iterations vs cold %ld\n", t.warm_iters, t.cold_iters);
  CHECK_TRUE(t.warm_iters * 5 < t.cold_iters);
}

// Large steps (bounds jump) still give the cold answer: rows leave and enter the working set.
TEST(QpWarmStart, LargeJumpsStayCorrect) {
  g_gen.generate(99, 25, 50, 5);
  g_warm.reset();
  for (int s = 0; s < 60; ++s) {
    g_gen.write(g_p, 40 * s, s == 0);  // 40x the normal drift per step
    const Status sw = g_warm.solve(g_p, s == 0 ? Matrices::kChanged : Matrices::kUnchanged);
    g_cold.reset();
    g_cold.solve(g_p);
    LONGS_EQUAL(static_cast<int>(Status::kOptimal), static_cast<int>(sw));
    DOUBLES_EQUAL(g_cold.objective(), g_warm.objective(), 1e-9 * (1.0 + std::fabs(g_cold.objective())));
  }
}

// A bound of a working-set row becomes infinite, and an inequality becomes an equality.
TEST(QpWarmStart, BoundsChangeKind) {
  g_gen.generate(123, 10, 20, 2);
  g_gen.write(g_p, 0);
  g_warm.reset();
  LONGS_EQUAL(static_cast<int>(Status::kOptimal), static_cast<int>(g_warm.solve(g_p)));
  for (int r = 0; r < g_p.m(); ++r) {
    const auto a = g_warm.active_set()[r];
    if (a == hqpctl::qp::ActiveState::kLower) g_p.l(r) = -hqpctl::qp::kInfinity;
    if (a == hqpctl::qp::ActiveState::kUpper) g_p.u(r) = hqpctl::qp::kInfinity;
  }
  g_p.l(5) = g_p.u(5) =
      0.5 * (g_p.l(5) > -1e19 ? g_p.l(5) : g_p.u(5) - 1.0) + 0.5 * (g_p.u(5) < 1e19 ? g_p.u(5) : g_p.l(5) + 1.0);
  const Status sw = g_warm.solve(g_p, Matrices::kUnchanged);
  g_cold.reset();
  const Status sc = g_cold.solve(g_p);
  LONGS_EQUAL(static_cast<int>(sc), static_cast<int>(sw));
  DOUBLES_EQUAL(g_cold.objective(), g_warm.objective(), 1e-9 * (1.0 + std::fabs(g_cold.objective())));
}

// Explicit warm start on a fresh solver, from another solver's active set.
TEST(QpWarmStart, ExplicitWorkingSet) {
  g_gen.generate(321, 30, 60, 6);
  g_gen.write(g_p, 0);
  g_cold.reset();
  g_cold.solve(g_p);
  const int cold_iters = g_cold.iterations();
  g_warm.reset();
  g_warm.set_working_set(g_cold.active_set(), g_p.m());
  LONGS_EQUAL(static_cast<int>(Status::kOptimal), static_cast<int>(g_warm.solve(g_p)));
  DOUBLES_EQUAL(g_cold.objective(), g_warm.objective(), 1e-9 * (1.0 + std::fabs(g_cold.objective())));
  CHECK_TRUE(g_warm.iterations() * 5 < cold_iters);
  // From a primal point: rows active at the cold solution.
  g_warm.reset();
  g_warm.set_working_set_from_point(g_p.view(), g_cold.x(), 1e-9);
  LONGS_EQUAL(static_cast<int>(Status::kOptimal), static_cast<int>(g_warm.solve(g_p)));
  DOUBLES_EQUAL(g_cold.objective(), g_warm.objective(), 1e-9 * (1.0 + std::fabs(g_cold.objective())));
  CHECK_TRUE(g_warm.iterations() * 5 < cold_iters);
}

// LP-like problems (proximal mode) warm-start too: an LP with drifting costs.
TEST(QpWarmStart, ProximalModeDriftingLp) {
  static hqpctl::qp::Problem<double, 4, 8> p;
  static hqpctl::qp::Solver<double, 4, 8> warm;
  static hqpctl::qp::Solver<double, 4, 8> cold;
  p.resize(3, 7);
  for (int j = 0; j < 3; ++j) {
    p.A(j, j) = 1.0;
    p.l(j) = -1.0;
    p.u(j) = 2.0;
  }
  const double rows[4][3] = {{1, 1, 1}, {1, -1, 0}, {0, 1, -1}, {1, 2, 3}};
  for (int r = 0; r < 4; ++r) {
    for (int j = 0; j < 3; ++j) p.A(3 + r, j) = rows[r][j];
    p.u(3 + r) = 2.0 + 0.5 * r;
  }
  long wi = 0, ci = 0;
  for (int s = 0; s < 100; ++s) {
    for (int j = 0; j < 3; ++j) p.q(j) = std::sin(0.05 * s + j) - 0.3;
    const Status sw = warm.solve(p, s == 0 ? Matrices::kChanged : Matrices::kUnchanged);
    cold.reset();
    const Status sc = cold.solve(p);
    LONGS_EQUAL(static_cast<int>(Status::kOptimal), static_cast<int>(sc));
    LONGS_EQUAL(static_cast<int>(Status::kOptimal), static_cast<int>(sw));
    DOUBLES_EQUAL(cold.objective(), warm.objective(), 1e-7 * (1.0 + std::fabs(cold.objective())));
    if (s > 0) {
      wi += warm.iterations();
      ci += cold.iterations();
    }
  }
  std::printf("\n  LP warm: %ld iterations vs cold %ld\n", wi, ci);
  CHECK_TRUE(wi < ci);
}
