// Robustness beyond the bundled set: 600 random convex problems of the kinds that break dense
// solvers: P = B'B of rank r < n (including r = 0, an LP), variables scaled by 10^[-3, 3]
// (P, q and A columns scaled alike, so the conditioning is wildly diagonal), box bounds on
// every variable (bounded), random one- and two-sided rows, equalities and duplicate rows.
// Every problem is feasible by construction (x0 satisfies all rows). Check: status optimal and
// the independent KKT certificate (kkt_check.h) below 1e-7 scaled. At the solution of a
// convex QP the KKT conditions are sufficient, so this certifies optimality.
#include <cmath>
#include <cstdio>

#include "core/qp/qp_solver.h"
#include "kkt_check.h"
#include "random_qp.h"

// CppUTest last: its leak-detector macros must not see library headers.
#include <CppUTest/TestHarness.h>

namespace {
using hqpctl::qp::Status;
constexpr int kN = 24;
constexpr int kM = 64;
hqpctl::qp::Problem<double, kN, kM> g_p;
hqpctl::qp::Solver<double, kN, kM> g_s;

void make(std::uint64_t seed) {
  hqpctl::test::Rng g(seed);
  const int n = 2 + static_cast<int>(g.next() % (kN - 1));
  const int rank = static_cast<int>(g.next() % static_cast<std::uint64_t>(n));  // 0 .. n-1
  const int mr = static_cast<int>(g.next() % static_cast<std::uint64_t>(kM - n));
  const int m = n + mr;
  g_p.resize(n, m);
  double scale[kN];
  const bool scaled = (g.next() % 2) == 0;
  for (int j = 0; j < n; ++j) scale[j] = scaled ? std::pow(10.0, 3.0 * g.uniform()) : 1.0;
  double B[kN][kN];
  for (int r = 0; r < rank; ++r)
    for (int j = 0; j < n; ++j) B[r][j] = g.uniform();
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      double s = 0;
      for (int r = 0; r < rank; ++r) s += B[r][i] * B[r][j];
      g_p.P(i, j) = s * scale[i] * scale[j];
    }
    g_p.q(i) = g.uniform() * scale[i];
  }
  double x0[kN];
  for (int j = 0; j < n; ++j) x0[j] = g.uniform() / scale[j];
  for (int j = 0; j < n; ++j) {  // box (in the scaled variable)
    g_p.A(j, j) = scale[j];
    g_p.l(j) = -2.0;
    g_p.u(j) = 2.0;
  }
  for (int r = n; r < m; ++r) {
    const bool dup = r > n && (g.next() % 8) == 0;
    for (int j = 0; j < n; ++j) g_p.A(r, j) = dup ? g_p.A(r - 1, j) : g.uniform() * scale[j];
    double s = 0;
    for (int j = 0; j < n; ++j) s += g_p.A(r, j) * x0[j];
    const int kind = static_cast<int>(g.next() % 4);
    if (kind == 0) {
      g_p.l(r) = g_p.u(r) = s;
    } else if (kind == 1) {
      g_p.l(r) = s - std::fabs(g.uniform());
    } else if (kind == 2) {
      g_p.u(r) = s + std::fabs(g.uniform());
    } else {
      g_p.l(r) = s - std::fabs(g.uniform());
      g_p.u(r) = s + std::fabs(g.uniform());
    }
  }
}
}  // namespace

TEST_GROUP(QpSemidefiniteRandom){};

TEST(QpSemidefiniteRandom, RankDeficientAndBadlyScaled600) {
  long double worst = 0;
  int prox = 0;
  for (int k = 0; k < 600; ++k) {
    make(31337 + static_cast<std::uint64_t>(k));
    g_s.reset();
    const Status st = g_s.solve(g_p);
    const auto rep = hqpctl::test::kkt_check(g_p.view(), g_s.x(), g_s.y());
    if (st != Status::kOptimal || rep.worst() > 1e-7L) {
      std::printf("problem %d (n=%d m=%d): %s, iters %d prox %d, st %.2Le pr %.2Le du %.2Le co %.2Le\n", k, g_p.n(),
                  g_p.m(), hqpctl::qp::to_string(st), g_s.iterations(), g_s.result().prox_iterations, rep.stationarity,
                  rep.primal, rep.dual, rep.complementarity);
    }
    LONGS_EQUAL(static_cast<int>(Status::kOptimal), static_cast<int>(st));
    CHECK_TRUE(rep.finite);
    CHECK_TRUE(rep.worst() <= 1e-7L);
    if (rep.worst() > worst) worst = rep.worst();
    prox += g_s.result().prox_iterations > 0;
  }
  CHECK_TRUE(prox > 400);  // most of them must take the proximal path
  std::printf("\n  semidefinite/scaled: worst scaled KKT residual %.2Le, %d of 600 proximal\n", worst, prox);
}
