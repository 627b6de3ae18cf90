// Family 5: unbounded by construction (P d = 0 exactly in long double before rounding,
// q'd < 0, d in the recession cone of the feasible set, a feasible point known), and the
// trap next to it: P *definite* with its smallest eigenvalue 1e-9..1e-12 relative along a
// recession direction of the feasible set and q pushing along it (bounded: must not be
// called unbounded; the optimum is known by the KKT construction).
#include <algorithm>
#include <cmath>

#include "gen_common.h"
#include "generator.h"

namespace hqpctl::qp_adv {
namespace {

/// Makes v a recession direction of row i: a v = 0 for two-sided rows and equalities,
/// a v <= 0 for upper-only rows, a v >= 0 for lower-only rows (by projection or reflection).
void fix_row(double* a, int n, const std::vector<LD>& v, const RowPlan& p) {
  LD t = 0;
  for (int j = 0; j < n; ++j) t += static_cast<LD>(a[j]) * v[j];
  LD f = 0;
  if (p.role == Role::kEquality || p.kind == Kind::kBoth)
    f = t;
  else if (p.kind == Kind::kUpperOnly && t > 0)
    f = 2 * t;
  else if (p.kind == Kind::kLowerOnly && t < 0)
    f = 2 * t;
  for (int j = 0; j < n; ++j) a[j] = static_cast<double>(a[j] - f * v[j]);
}

/// Spectrum for P = Q diag(lam) Q' with Q e1 = v: lam_1 = first, the others in [lo, hi]
/// (a fraction of them 0 when semidefinite).
LdMat spectrum_basis(const std::vector<LD>& v, Rng& rng) { return orthogonal_with_first_column(v, rng); }

}  // namespace

void gen_unbounded(Case& c, Rng& rng) {
  const double r = rng.unit();
  const int n = rng.integer(2, 40);
  c.n = n;
  c.m = rng.integer(0, 80);
  const std::vector<LD> v = random_direction(n, rng);
  const LdMat Q = spectrum_basis(v, rng);
  const bool trap = r >= 0.65;
  const bool lp = r < 0.3;
  std::vector<LD> lam(static_cast<size_t>(n));
  for (int k = 1; k < n; ++k) lam[k] = static_cast<LD>(rng.log_uniform(-2, 1));
  if (trap) {
    c.variant = "definite_tiny_eig_recession";
    lam[0] = lam[1 % n] * static_cast<LD>(rng.log_uniform(-12, -9));
    if (n == 1) lam[0] = static_cast<LD>(rng.log_uniform(-12, -9));
    // At least 1e-13 of the largest: below ~8 n eps relative (4e-14 at n = 22) the double P's
    // definiteness is not decidable (its rounding alone moves the eigenvalue by that much), and
    // core/qp's documented unbounded test (P d = 0 at 8 n eps) rightly accepts the direction.
    LD lmax = 0;
    for (int k = 1; k < n; ++k) lmax = std::max(lmax, lam[k]);
    lam[0] = std::max(lam[0], static_cast<LD>(1e-13) * lmax);
  } else {
    c.variant = lp ? "lp_unbounded" : "semidef_unbounded";
    lam[0] = 0;
    for (int k = 1; k < n; ++k) {
      if (lp || rng.chance(0.3)) lam[k] = 0;
    }
  }
  c.P = from_spectrum(Q, lam);
  if (lp) c.P.assign(static_cast<size_t>(n) * n, 0.0);
  c.A = gaussian_matrix(c.m, n, rng);
  const int meq = rng.integer(0, std::min(n - 1, c.m / 3));
  if (meq > 0 && !trap) c.variant += "_eq";
  std::vector<RowPlan> plan = plan_rows(c.m, meq, trap ? rng.integer(0, n - 1) : 0, rng);
  for (int i = 0; i < c.m; ++i) fix_row(row(c.A, n, i), n, v, plan[i]);
  std::vector<double> x = random_point(n, 1.0, rng);
  if (trap) {
    const LD T = rng.log_uniform(2, 8);
    for (int j = 0; j < n; ++j) x[j] = static_cast<double>(x[j] + T * v[j]);
  }
  set_gaps(plan, c.A, n, x, 1, rng, -2, 0);
  build_from_kkt(c, plan, x);
  if (!trap) {
    // q = g - (g'v + beta) v: q'v = -beta < 0 (|v| = 1).
    LD gv = 0, gg = 0;
    std::vector<LD> g(static_cast<size_t>(n));
    for (int j = 0; j < n; ++j) {
      g[j] = rng.normal();
      gv += g[j] * v[j];
      gg += g[j] * g[j];
    }
    const LD beta = static_cast<LD>(rng.uniform(0.1, 1.0)) * std::sqrt(gg);
    for (int j = 0; j < n; ++j) c.q[j] = static_cast<double>(g[j] - (gv + beta) * v[j]);
    c.truth = Truth::kUnbounded;
    c.direction.resize(static_cast<size_t>(n));
    for (int j = 0; j < n; ++j) c.direction[j] = static_cast<double>(v[j]);
    c.xstar.clear();
    c.ystar.clear();
  }
  permute_rows(c, rng);
}

}  // namespace hqpctl::qp_adv
