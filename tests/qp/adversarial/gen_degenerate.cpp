// Family 7: Klee-Minty LPs (n up to 27; the classic form with coefficients 2^(i-j+1) and
// right-hand sides 5^i, and the epsilon form), Beale's cycling example (randomly permuted
// and scaled), degenerate vertices (more rows through x* than variables, some weakly
// active) for LPs and semidefinite QPs, duplicate and zero rows. The optimum and its
// multipliers are derived in the comments (the self-test checks them with the oracle).
#include <cmath>

#include "gen_common.h"
#include "generator.h"

namespace hqpctl::qp_adv {
namespace {

// Classic Klee-Minty, 0-based: rows i: sum_{j<i} 2^(i-j+1) x_j + x_i <= 5^(i+1), x >= 0,
// minimize -sum_j 2^(n-1-j) x_j. Optimum x* = 5^n e_{n-1}, value -5^n. Multipliers: row n-1
// (upper): 1; x_j >= 0 for j < n-1 (lower): -2^(n-1-j) (component j: -2^(n-1-j) + 2^(n-j)
// - 2^(n-1-j) = 0; component n-1: -1 + 1 = 0).
void klee_minty(Case& c, int n) {
  c.n = n;
  c.m = 2 * n;
  c.P.assign(static_cast<size_t>(n) * n, 0.0);
  c.A.assign(static_cast<size_t>(c.m) * n, 0.0);
  c.l.assign(static_cast<size_t>(c.m), -kInf);
  c.u.assign(static_cast<size_t>(c.m), kInf);
  c.q.resize(static_cast<size_t>(n));
  c.ystar.assign(static_cast<size_t>(c.m), 0.0);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < i; ++j) row(c.A, n, i)[j] = std::ldexp(1.0, i - j + 1);
    row(c.A, n, i)[i] = 1.0;
    c.u[i] = std::pow(5.0, i + 1);
    row(c.A, n, n + i)[i] = 1.0;
    c.l[n + i] = 0.0;
    c.q[i] = -std::ldexp(1.0, n - 1 - i);
    if (i < n - 1) c.ystar[n + i] = -std::ldexp(1.0, n - 1 - i);
  }
  c.ystar[n - 1] = 1.0;
  c.xstar.assign(static_cast<size_t>(n), 0.0);
  c.xstar[n - 1] = c.u[n - 1];
  c.x0 = c.xstar;
  c.truth = Truth::kOptimal;
}

// Epsilon form: 0 <= x_0 <= 1, eps x_{j-1} <= x_j <= 1 - eps x_{j-1}; minimize -x_{n-1}.
// Rows: 0: x_0 in [0, 1]; for j >= 1: L_j = x_j - eps x_{j-1} >= 0, U_j = x_j + eps x_{j-1}
// <= 1. Optimum x* = e_{n-1}; multipliers: U_{n-1}: 1; L_j (j = 1..n-2) and row 0 (lower):
// -eps^(n-1-j) (component n-1: -1 + 1 = 0; n-2: eps * 1 + y_{L,n-2} = 0; j < n-2:
// y_{L,j} - eps y_{L,j+1} = 0).
void klee_minty_eps(Case& c, int n, double eps) {
  c.n = n;
  c.m = 2 * n - 1;
  c.P.assign(static_cast<size_t>(n) * n, 0.0);
  c.A.assign(static_cast<size_t>(c.m) * n, 0.0);
  c.l.assign(static_cast<size_t>(c.m), -kInf);
  c.u.assign(static_cast<size_t>(c.m), kInf);
  c.q.assign(static_cast<size_t>(n), 0.0);
  c.q[n - 1] = -1.0;
  c.ystar.assign(static_cast<size_t>(c.m), 0.0);
  row(c.A, n, 0)[0] = 1.0;
  c.l[0] = 0.0;
  c.u[0] = 1.0;
  for (int j = 1; j < n; ++j) {
    double* L = row(c.A, n, 2 * j - 1);
    double* U = row(c.A, n, 2 * j);
    L[j] = 1.0;
    L[j - 1] = -eps;
    c.l[2 * j - 1] = 0.0;
    U[j] = 1.0;
    U[j - 1] = eps;
    c.u[2 * j] = 1.0;
  }
  // Multipliers (long double powers, rounded once).
  if (n == 1) {
    c.ystar[0] = 1.0;  // x_0 <= 1 active (row 0 upper)
  } else {
    c.ystar[2 * (n - 1)] = 1.0;
    for (int j = 1; j <= n - 2; ++j)
      c.ystar[2 * j - 1] = -static_cast<double>(std::pow(static_cast<LD>(eps), n - 1 - j));
    c.ystar[0] = -static_cast<double>(std::pow(static_cast<LD>(eps), n - 1));
  }
  c.xstar.assign(static_cast<size_t>(n), 0.0);
  c.xstar[n - 1] = 1.0;
  c.x0 = c.xstar;
  c.truth = Truth::kOptimal;
}

// Beale (1955): minimize -3/4 x4 + 20 x5 - 1/2 x6 + 6 x7 s.t.
//   1/4 x4 - 8 x5 - x6 + 9 x7 <= 0,  1/2 x4 - 12 x5 - 1/2 x6 + 3 x7 <= 0,  x6 <= 1,  x >= 0.
// Optimum x* = (1, 0, 1, 0), value -5/4; multipliers: row 2: 3/2, x6 <= 1: 5/4, x5 >= 0: -2,
// x7 >= 0: -21/2 (components: -3/4 + 3/4; 20 - 18 - 2; -1/2 - 3/4 + 5/4; 6 + 9/2 - 21/2).
void beale(Case& c) {
  const int n = 4;
  c.n = n;
  c.m = 7;
  c.P.assign(16, 0.0);
  c.q = {-0.75, 20.0, -0.5, 6.0};
  c.A = {0.25, -8, -1, 9, 0.5, -12, -0.5, 3, 0, 0, 1, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  c.l = {-kInf, -kInf, -kInf, 0, 0, 0, 0};
  c.u = {0, 0, 1, kInf, kInf, kInf, kInf};
  c.xstar = {1, 0, 1, 0};
  c.ystar = {0, 1.5, 1.25, 0, -2, 0, -10.5};
  c.x0 = c.xstar;
  c.truth = Truth::kOptimal;
}

/// Degenerate vertex: k rows through x* (k >= n + 1, random normals), multipliers nonzero on
/// at most n of them, box rows around x*, P zero or rank-deficient PSD.
void degenerate_vertex(Case& c, Rng& rng, bool qp) {
  const int n = rng.integer(2, 30);
  c.n = n;
  const int k = rng.integer(n + 1, std::min(3 * n, 100));
  const int extra = rng.integer(0, n);
  c.m = k + extra;
  c.A = gaussian_matrix(c.m, n, rng);
  for (int i = 1; i < k; ++i) {  // some exact duplicates and multiples among the vertex rows
    if (!rng.chance(0.1)) continue;
    const double f = rng.chance(0.5) ? 1.0 : rng.uniform(0.2, 5.0);
    for (int j = 0; j < n; ++j) row(c.A, n, i)[j] = f * row(c.A, n, i - 1)[j];
  }
  append_identity_rows(c.A, n, &c.m);
  if (qp) {
    const LdMat Q = random_orthogonal(n, rng);
    std::vector<LD> lam(static_cast<size_t>(n), 0);
    const int rank = rng.integer(1, n - 1 > 0 ? n - 1 : 1);
    for (int t = 0; t < rank; ++t) lam[t] = static_cast<LD>(rng.log_uniform(-2, 1));
    c.P = from_spectrum(Q, lam);
  } else {
    c.P.assign(static_cast<size_t>(n) * n, 0.0);
  }
  const std::vector<double> xstar = random_point(n, 1.0, rng);
  std::vector<RowPlan> plan(static_cast<size_t>(c.m));
  const int nonzero = rng.integer(1, n);
  for (int i = 0; i < c.m; ++i) {
    RowPlan& p = plan[i];
    p.kind = i < k + extra ? (rng.chance(0.5) ? Kind::kBoth : (rng.chance(0.5) ? Kind::kLowerOnly : Kind::kUpperOnly))
                           : Kind::kBoth;
    if (i < k) {
      const bool upper = p.kind == Kind::kUpperOnly || (p.kind == Kind::kBoth && rng.chance(0.5));
      p.role = upper ? Role::kUpper : Role::kLower;
      const LD mag = i < nonzero ? static_cast<LD>(rng.log_uniform(-1, 1)) : 0;
      p.y = upper ? mag : -mag;
    }
  }
  set_gaps(plan, c.A, n, xstar, 1, rng, -1, 0.5);
  build_from_kkt(c, plan, xstar);
}

/// LP with exact duplicate rows (some active) and zero rows (bounds containing 0).
void duplicates_and_zero_rows(Case& c, Rng& rng) {
  const int n = rng.integer(2, 20);
  c.n = n;
  c.m = rng.integer(n, 3 * n);
  c.A = gaussian_matrix(c.m, n, rng);
  for (int i = 1; i < c.m; ++i) {
    double* a = row(c.A, n, i);
    if (rng.chance(0.2)) {
      for (int j = 0; j < n; ++j) a[j] = row(c.A, n, i - 1)[j];
    } else if (rng.chance(0.1)) {
      for (int j = 0; j < n; ++j) a[j] = 0.0;
    }
  }
  append_identity_rows(c.A, n, &c.m);
  c.P.assign(static_cast<size_t>(n) * n, 0.0);
  const std::vector<double> xstar = random_point(n, 1.0, rng);
  std::vector<RowPlan> plan = plan_rows(c.m, 0, n, rng);
  for (int i = c.m - n; i < c.m; ++i) plan[i].kind = Kind::kBoth;
  set_gaps(plan, c.A, n, xstar, 1, rng, -1, 0);
  build_from_kkt(c, plan, xstar);
}

}  // namespace

void gen_degenerate_lp(Case& c, Rng& rng) {
  const double r = rng.unit();
  if (r < 0.35) {
    c.variant = "klee_minty";
    klee_minty(c, rng.integer(2, 27));
    return;
  }
  if (r < 0.55) {
    c.variant = "klee_minty_eps";
    klee_minty_eps(c, rng.integer(2, 27), rng.uniform(0.1, 0.45));
    return;
  }
  if (r < 0.65) {
    c.variant = "beale";
    beale(c);
    // Same LP in other coordinates: rows permuted, variables and rows scaled by 10^+-1.
    std::vector<LD> D(4), S(7);
    for (auto& d : D) d = std::pow(10.0L, static_cast<LD>(rng.uniform(-1, 1)));
    for (auto& s : S) s = std::pow(10.0L, static_cast<LD>(rng.uniform(-1, 1)));
    if (rng.chance(0.7)) rescale(c, D, S);
    permute_rows(c, rng);
    return;
  }
  if (r < 0.85) {
    c.variant = "degenerate_vertex_lp";
    degenerate_vertex(c, rng, false);
  } else if (r < 0.95) {
    c.variant = "degenerate_vertex_qp";
    degenerate_vertex(c, rng, true);
  } else {
    c.variant = "duplicate_zero_rows_lp";
    duplicates_and_zero_rows(c, rng);
  }
  permute_rows(c, rng);
}

}  // namespace hqpctl::qp_adv
