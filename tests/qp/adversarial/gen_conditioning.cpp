// Families 1 (ill-conditioned definite P, the issue's case) and 2 (LPs and semidefinite QPs,
// box-bounded, near-duplicate equalities). Every case is built by the KKT construction, so
// (x*, y*) is known and P is positive (semi)definite by construction.
#include <cmath>

#include "gen_common.h"
#include "generator.h"

namespace hqpctl::qp_adv {
namespace {

/// n biased towards small sizes: 2 + (hi - 2) u^2.
int small_biased(Rng& rng, int lo, int hi) {
  const double u = rng.unit();
  return lo + static_cast<int>((hi - lo) * u * u + 0.5);
}

/// Spectrum with condition 1/ratio: log-spaced, or clustered near lmax with 1..3 tiny values.
std::vector<LD> ill_spectrum(int n, LD lmax, LD ratio, Rng& rng) {
  if (rng.chance(0.5)) return log_spectrum(n, lmax, ratio);
  std::vector<LD> l(static_cast<size_t>(n));
  for (auto& v : l) v = lmax * static_cast<LD>(rng.uniform(0.1, 1.0));
  const int tiny = rng.integer(1, n < 3 ? n : 3);
  for (int k = 0; k < tiny; ++k)
    l[static_cast<size_t>(n - 1 - k)] = lmax * ratio * static_cast<LD>(rng.uniform(1.0, 10.0));
  return l;
}

/// Generic KKT-built problem on given P: m rows (Gaussian, a few exact duplicates), meq
/// equalities, nact active rows, x* = xstar.
void kkt_problem(Case& c, int m, int meq, int nact, const std::vector<double>& xstar, Rng& rng, bool duplicates) {
  c.m = m;
  c.A = gaussian_matrix(m, c.n, rng);
  if (duplicates) {
    for (int i = 1; i < m; ++i) {
      if (!rng.chance(0.08)) continue;
      const double f = rng.chance(0.5) ? 1.0 : rng.uniform(0.3, 3.0);
      for (int j = 0; j < c.n; ++j) row(c.A, c.n, i)[j] = f * row(c.A, c.n, i - 1)[j];
    }
  }
  std::vector<RowPlan> plan = plan_rows(m, meq, nact, rng);
  set_gaps(plan, c.A, c.n, xstar, 1, rng);
  build_from_kkt(c, plan, xstar);
  permute_rows(c, rng);
}

/// The issue's structure: tiny eigenvalues (lmin .. lmax log-spaced), two equality rows of
/// which the second is f times the first, an optimum with |x*| ~ 1e8 along the smallest
/// eigenvectors, plus m_extra inequality rows.
void tiny_eig_multiple_eq(Case& c, Rng& rng, int n, LD lmin, LD lmax, double f, int m_extra) {
  c.n = n;
  const LdMat Q = random_orthogonal(n, rng);
  c.P = from_spectrum(Q, log_spectrum(n, lmax, lmin / lmax));
  std::vector<double> xstar = random_point(n, 1.0, rng);
  std::vector<LD> big(static_cast<size_t>(n), 0);
  LD nb = 0;
  for (int k = n - 3; k < n; ++k) {
    const LD w = rng.normal();
    for (int i = 0; i < n; ++i) big[i] += w * Q(i, k);
  }
  for (LD v : big) nb = std::fmax(nb, std::fabs(v));
  for (int i = 0; i < n; ++i) xstar[i] += static_cast<double>(1e8L * big[i] / nb);
  c.m = 2 + m_extra;
  c.A = gaussian_matrix(c.m, n, rng);
  for (int j = 0; j < n; ++j) row(c.A, n, 1)[j] = f * row(c.A, n, 0)[j];
  std::vector<RowPlan> plan = plan_rows(c.m, 2, rng.integer(0, m_extra < n - 1 ? m_extra : n - 1), rng);
  set_gaps(plan, c.A, n, xstar, 1, rng, -3, 0);
  build_from_kkt(c, plan, xstar);
}

/// The issue's case as a user meets it: the second equality row and its right-hand side are
/// f times the first one, both rounded to double (a2 = fl(f a1), b2 = fl(f b1)); q random of
/// size 1e8 * lmin, so the unconstrained minimizer has |x| ~ 1e8. The optimum is not built;
/// the truth is "optimal" (P definite, and x0 = a1 b1 / |a1|^2 satisfies both rows to
/// rounding: a point feasible to 1e-12 relative).
void issue_rhs(Case& c, Rng& rng, int n, LD lmin, LD lmax, double f) {
  c.n = n;
  c.m = 2;
  const LdMat Q = random_orthogonal(n, rng);
  c.P = from_spectrum(Q, log_spectrum(n, lmax, lmin / lmax));
  c.A = gaussian_matrix(2, n, rng);
  for (int j = 0; j < n; ++j) row(c.A, n, 1)[j] = f * row(c.A, n, 0)[j];
  const double b1 = rng.normal();
  c.l = {b1, f * b1};
  c.u = c.l;
  c.q = random_point(n, static_cast<double>(1e8L * lmin), rng);
  LD aa = 0;
  for (int j = 0; j < n; ++j) aa += static_cast<LD>(c.A[j]) * c.A[j];
  c.x0.resize(static_cast<size_t>(n));
  for (int j = 0; j < n; ++j) c.x0[j] = static_cast<double>(c.A[j] * static_cast<LD>(b1) / aa);
  c.truth = Truth::kOptimal;
}

}  // namespace

void gen_ill_conditioned(Case& c, Rng& rng) {
  const double r = rng.unit();
  if (r < 0.08) {
    c.variant = "issue_n15";
    tiny_eig_multiple_eq(c, rng, 15, 6.6e-7L, 4.8L, 2.0572, 0);
    return;
  }
  if (r < 0.15) {
    c.variant = "issue_n15_rhs";
    issue_rhs(c, rng, 15, 6.6e-7L, 4.8L, 2.0572);
    return;
  }
  if (r < 0.35) {
    c.variant = "tiny_eig_multiple_eq";
    const int n = rng.integer(8, 30);
    const LD s = rng.log_uniform(-1, 1);
    const double f = rng.chance(0.5) ? 2.0572 : rng.uniform(0.3, 5.0);
    tiny_eig_multiple_eq(c, rng, n, 6.6e-7L * s, 4.8L * s, f, rng.integer(0, 2 * n));
    permute_rows(c, rng);
    return;
  }
  const bool large = r > 0.98;
  c.variant = large ? "cond_1e10_1e13_large" : (r < 0.8 ? "cond_1e10_1e13" : "cond_1e10_1e13_dup_rows");
  c.n = large ? rng.integer(70, 120) : small_biased(rng, 2, 60);
  const int m = large ? rng.integer(c.n, 300) : rng.integer(0, std::min(150, 3 * c.n));
  const int meq = rng.integer(0, std::min(c.n - 1, m / 4));
  const int nact = rng.integer(0, c.n - meq);
  const LD lmax = rng.log_uniform(-2, 3);
  const LD ratio = std::pow(10.0L, -static_cast<LD>(rng.uniform(10, 13)));
  const LdMat Q = random_orthogonal(c.n, rng);
  c.P = from_spectrum(Q, ill_spectrum(c.n, lmax, ratio, rng));
  kkt_problem(c, m, meq, nact, random_point(c.n, 1.0, rng), rng, r >= 0.8);
  c.large = large;
}

void gen_lp_semidefinite(Case& c, Rng& rng) {
  const double r = rng.unit();
  const bool large = r > 0.97;
  const bool lp = r < 0.5 || (large && rng.chance(0.5));
  const bool near_dup = rng.chance(0.6);
  c.variant = std::string(lp ? "lp_box" : "semidef_box") + (near_dup ? "_near_dup_eq" : "") + (large ? "_large" : "");
  const int n = large ? 60 : rng.integer(5, 30);
  c.n = n;
  if (lp) {
    c.P.assign(static_cast<size_t>(n) * n, 0.0);
  } else {
    const LdMat Q = random_orthogonal(n, rng);
    std::vector<LD> lam = log_spectrum(n, rng.log_uniform(-1, 2), rng.log_uniform(-6, 0));
    const int rank = rng.integer(1, n - 1);
    for (int k = rank; k < n; ++k) lam[k] = 0;
    c.P = from_spectrum(Q, lam);
  }
  // Rows: near-duplicate (or exact, or multiple) equality pairs first, general rows, box rows.
  const int pairs = near_dup ? rng.integer(1, 3) : 0;
  const int general = large ? 150 - n - 2 * pairs : rng.integer(2 * n, 3 * n);
  c.m = 2 * pairs + general;
  c.A = gaussian_matrix(c.m, n, rng);
  for (int p = 0; p < pairs; ++p) {
    const double* a1 = row(c.A, n, 2 * p);
    double* a2 = row(c.A, n, 2 * p + 1);
    const int kind = rng.integer(0, 2);  // 0 near duplicate, 1 exact duplicate, 2 multiple
    const double eta = rng.log_uniform(-15, -8);
    const double f = rng.uniform(0.3, 4.0);
    for (int j = 0; j < n; ++j) {
      a2[j] = kind == 0 ? a1[j] * (1.0 + eta * rng.normal()) : (kind == 1 ? a1[j] : f * a1[j]);
    }
  }
  append_identity_rows(c.A, n, &c.m);
  const std::vector<double> xstar = random_point(n, 2.0, rng);
  // Vertex-like optimum: equalities + active rows = n (an LP then has a unique-ish vertex).
  const int meq = 2 * pairs;
  const int nact = std::max(0, n - pairs) - rng.integer(0, 2);
  std::vector<RowPlan> plan = plan_rows(c.m, meq, std::max(0, nact), rng);
  for (int i = c.m - n; i < c.m; ++i) plan[i].kind = Kind::kBoth;  // box-bounded
  set_gaps(plan, c.A, n, xstar, 1, rng, -2, 0);
  build_from_kkt(c, plan, xstar);
  permute_rows(c, rng);
  c.large = large;
}

}  // namespace hqpctl::qp_adv
