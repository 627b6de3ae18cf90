// Brute-force reference on tiny problems (n <= 3, m <= 5): enumerate every assignment of the
// rows to {inactive, at lower, at upper} (3^m), solve each equality-constrained KKT system
// with Eigen's full-pivot LU (fixed size), keep the feasible candidates; the optimum is the
// smallest objective among them (every convex QP with a bounded feasible set has an optimal
// point whose active rows give a nonsingular KKT system). No feasible candidate <=> the solver
// must report infeasible. P is positive definite, rank-one or zero (LP), so the proximal path
// is exercised too. Box rows -5 <= x_i <= 5 keep every problem bounded.
#include <Eigen/Dense>
#include <cmath>
#include <cstdio>

#include "core/qp/qp_solver.h"
#include "random_qp.h"

// CppUTest last: its leak-detector macros must not see library headers.
#include <CppUTest/TestHarness.h>

namespace {

using hqpctl::qp::Status;
constexpr int kN = 3;
constexpr int kM = 6;
using Kkt = Eigen::Matrix<double, kN + kM, kN + kM>;
using Vec = Eigen::Matrix<double, kN + kM, 1>;

struct Brute {
  bool feasible = false;
  double best = 0;
};

Brute brute_force(const hqpctl::qp::Problem<double, kN, kM>& p) {
  const int n = p.n(), m = p.m();
  int combos = 1;
  for (int i = 0; i < m; ++i) combos *= 3;
  Brute b;
  for (int c = 0; c < combos; ++c) {
    int code = c;
    int side[kM];
    bool skip = false;
    for (int i = 0; i < m; ++i) {
      side[i] = code % 3;  // 0 inactive, 1 lower, 2 upper
      code /= 3;
      if (side[i] == 1 && p.l(i) <= -hqpctl::qp::kInfinity) skip = true;
      if (side[i] == 2 && p.u(i) >= hqpctl::qp::kInfinity) skip = true;
      if (side[i] == 2 && p.l(i) == p.u(i)) skip = true;  // same as lower
    }
    if (skip) continue;
    Kkt K = Kkt::Identity();
    Vec rhs = Vec::Zero();
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) K(i, j) = p.P(i, j);
      rhs(i) = -p.q(i);
    }
    for (int r = 0; r < m; ++r) {
      if (side[r] == 0) continue;
      for (int j = 0; j < n; ++j) {
        K(n + r, j) = p.A(r, j);
        K(j, n + r) = p.A(r, j);
      }
      K(n + r, n + r) = 0.0;
      rhs(n + r) = side[r] == 1 ? p.l(r) : p.u(r);
    }
    Eigen::FullPivLU<Kkt> lu(K);
    if (!lu.isInvertible()) continue;
    const Vec sol = lu.solve(rhs);
    bool feas = true;
    for (int r = 0; r < m && feas; ++r) {
      double s = 0;
      for (int j = 0; j < n; ++j) s += p.A(r, j) * sol(j);
      if (s < p.l(r) - 1e-9 * (1 + std::fabs(p.l(r))) || s > p.u(r) + 1e-9 * (1 + std::fabs(p.u(r)))) feas = false;
    }
    if (!feas) continue;
    double f = 0;
    for (int i = 0; i < n; ++i) {
      double v = 0;
      for (int j = 0; j < n; ++j) v += p.P(i, j) * sol(j);
      f += sol(i) * (0.5 * v + p.q(i));
    }
    if (!b.feasible || f < b.best) b.best = f;
    b.feasible = true;
  }
  return b;
}

hqpctl::qp::Problem<double, kN, kM> g_p;
hqpctl::qp::Solver<double, kN, kM> g_s;

}  // namespace

TEST_GROUP(QpBruteForce){};

TEST(QpBruteForce, TinyProblemsMatchEnumeration) {
  int optimal = 0, infeasible = 0, lp = 0;
  for (int seed = 0; seed < 400; ++seed) {
    hqpctl::test::Rng g(static_cast<std::uint64_t>(seed) + 4242);
    const int n = 1 + static_cast<int>(g.next() % 3);
    const int extra = 1 + static_cast<int>(g.next() % 3);
    const int m = n + extra;
    g_p.resize(n, m);
    const int kind = static_cast<int>(g.next() % 3);  // 0 PD, 1 rank one, 2 zero (LP)
    double v[kN];
    for (int i = 0; i < n; ++i) v[i] = g.uniform();
    double M[kN][kN];
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) M[i][j] = g.uniform();
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        double s = 0;
        if (kind == 0) {
          for (int k = 0; k < n; ++k) s += M[k][i] * M[k][j];
          s += i == j ? 0.05 : 0.0;
        } else if (kind == 1) {
          s = 2.0 * v[i] * v[j];
        }
        g_p.P(i, j) = s;
      }
      g_p.q(i) = 2.0 * g.uniform();
    }
    for (int i = 0; i < n; ++i) {  // box rows
      g_p.A(i, i) = 1.0;
      g_p.l(i) = -5.0;
      g_p.u(i) = 5.0;
    }
    for (int r = n; r < m; ++r) {
      for (int j = 0; j < n; ++j) g_p.A(r, j) = g.uniform();
      const double c = 2.0 * g.uniform();
      const int bk = static_cast<int>(g.next() % 4);
      if (bk == 0) {
        g_p.l(r) = g_p.u(r) = c;  // equality
      } else if (bk == 1) {
        g_p.l(r) = c;
      } else if (bk == 2) {
        g_p.u(r) = c;
      } else {
        g_p.l(r) = c - 0.3;
        g_p.u(r) = c + 0.3;
      }
    }
    const Brute ref = brute_force(g_p);
    g_s.reset();
    const Status st = g_s.solve(g_p);
    for (int i = 0; i < n; ++i) CHECK_TRUE(std::isfinite(g_s.x()[i]));
    if (!ref.feasible) {
      if (st != Status::kInfeasible)
        std::printf("seed %d: expected infeasible, got %s\n", seed, hqpctl::qp::to_string(st));
      LONGS_EQUAL(static_cast<int>(Status::kInfeasible), static_cast<int>(st));
      ++infeasible;
      continue;
    }
    if (st != Status::kOptimal) std::printf("seed %d kind %d: status %s\n", seed, kind, hqpctl::qp::to_string(st));
    LONGS_EQUAL(static_cast<int>(Status::kOptimal), static_cast<int>(st));
    const double tol = 1e-7 * (1.0 + std::fabs(ref.best));
    if (std::fabs(g_s.objective() - ref.best) > tol) {
      std::printf("seed %d kind %d: objective %.12g vs brute force %.12g\n", seed, kind, g_s.objective(), ref.best);
    }
    DOUBLES_EQUAL(ref.best, g_s.objective(), tol);
    ++optimal;
    lp += kind == 2;
  }
  // Both outcomes must actually occur, or half of the test is hollow.
  CHECK_TRUE(optimal > 100);
  CHECK_TRUE(infeasible > 10);
  CHECK_TRUE(lp > 30);
  std::printf("\n  brute force: %d optimal (%d LPs), %d infeasible\n", optimal, lp, infeasible);
}
