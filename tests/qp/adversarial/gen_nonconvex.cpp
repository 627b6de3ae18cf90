// Family 6: indefinite P. "Convex on the equalities": P = Q [B11 B12; B12' B22] Q' with the
// equality rows spanning the first k columns of Q, B11 negative definite (P indefinite) and
// B22 positive definite (or zero): the objective is convex on the affine set the equalities
// define, so the KKT point built there is the global optimum. "Nonconvex": B22 (or P itself,
// without equalities) has a clearly negative eigenvalue (1e-5..1 relative); its eigenvector d
// satisfies A_eq d = 0 and d'P d < 0.
#include <cmath>

#include "gen_common.h"
#include "generator.h"

namespace hqpctl::qp_adv {
namespace {

/// Symmetric k x k block with eigenvalues lam (random orthogonal basis).
LdMat block(const std::vector<LD>& lam, Rng& rng, std::vector<LD>* first_eigvec) {
  const int k = static_cast<int>(lam.size());
  const LdMat U = random_orthogonal(k, rng);
  LdMat B;
  B.n = k;
  B.v.assign(static_cast<size_t>(k) * k, 0);
  for (int i = 0; i < k; ++i) {
    for (int j = 0; j < k; ++j) {
      LD s = 0;
      for (int t = 0; t < k; ++t) s += U(i, t) * lam[t] * U(j, t);
      B(i, j) = s;
    }
  }
  if (first_eigvec) {
    first_eigvec->resize(static_cast<size_t>(k));
    for (int i = 0; i < k; ++i) (*first_eigvec)[i] = U(i, 0);
  }
  return B;
}

std::vector<LD> spectrum(int k, LD lo_exp, LD hi_exp, Rng& rng) {
  std::vector<LD> l(static_cast<size_t>(k));
  for (auto& v : l) v = static_cast<LD>(rng.log_uniform(static_cast<double>(lo_exp), static_cast<double>(hi_exp)));
  return l;
}

}  // namespace

void gen_nonconvex(Case& c, Rng& rng) {
  const double r = rng.unit();
  const int n = rng.integer(3, 40);
  c.n = n;
  const bool with_eq = r < 0.75;
  const int k = with_eq ? rng.integer(1, n - 1) : 0;  // equalities
  const int nz = n - k;                               // null-space dimension
  const bool convex = r < 0.45;
  const bool zero_b22 = convex && r >= 0.35;
  c.variant = convex ? (zero_b22 ? "indefinite_lp_on_eq" : "indefinite_convex_on_eq")
                     : (with_eq ? "nonconvex_on_eq" : "nonconvex");
  const LdMat Q = random_orthogonal(n, rng);
  // B in the Q basis: B11 (k x k) negative definite, B22 (nz x nz), B12 random.
  std::vector<LD> e22 = spectrum(nz, -1, 1, rng);
  LD lmax = 0;
  for (LD v : e22) lmax = std::fmax(lmax, v);
  if (zero_b22) e22.assign(static_cast<size_t>(nz), 0);
  if (!convex) e22[0] = -lmax * static_cast<LD>(rng.log_uniform(-5, 0));
  std::vector<LD> d22;
  const LdMat B22 = block(e22, rng, &d22);
  std::vector<LD> e11 = spectrum(k, -1, 1, rng);
  for (auto& v : e11) v = -v;
  const LdMat B11 = block(e11, rng, nullptr);
  LdMat B;
  B.n = n;
  B.v.assign(static_cast<size_t>(n) * n, 0);
  for (int i = 0; i < k; ++i) {
    for (int j = 0; j < k; ++j) B(i, j) = B11(i, j);
    for (int j = k; j < n; ++j) B(i, j) = B(j, i) = static_cast<LD>(0.3 * rng.normal());
  }
  for (int i = 0; i < nz; ++i) {
    for (int j = 0; j < nz; ++j) B(k + i, k + j) = B22(i, j);
  }
  c.P.assign(static_cast<size_t>(n) * n, 0.0);
  for (int i = 0; i < n; ++i) {
    for (int j = i; j < n; ++j) {
      LD s = 0;
      for (int a = 0; a < n; ++a) {
        LD t = 0;
        for (int b = 0; b < n; ++b) t += B(a, b) * Q(j, b);
        s += Q(i, a) * t;
      }
      c.P[static_cast<size_t>(i) * n + j] = c.P[static_cast<size_t>(j) * n + i] = static_cast<double>(s);
    }
  }
  // Rows: k equalities spanning Q's first k columns, then inequalities (a box when nonconvex
  // half the time, so that the problem is bounded).
  const int mi = rng.integer(0, 2 * n);
  c.m = k + mi;
  c.A = gaussian_matrix(c.m, n, rng);
  for (int i = 0; i < k; ++i) {
    std::vector<LD> w(static_cast<size_t>(k));
    for (auto& v : w) v = rng.normal();
    for (int j = 0; j < n; ++j) {
      LD s = 0;
      for (int t = 0; t < k; ++t) s += w[t] * Q(j, t);
      row(c.A, n, i)[j] = static_cast<double>(s);
    }
  }
  const bool box = !convex && rng.chance(0.5);
  if (box) append_identity_rows(c.A, n, &c.m);
  const std::vector<double> xstar = random_point(n, 1.0, rng);
  std::vector<RowPlan> plan = plan_rows(c.m, k, convex ? rng.integer(0, nz) : 0, rng);
  if (box) {
    for (int i = c.m - n; i < c.m; ++i) plan[i].kind = Kind::kBoth;
  }
  set_gaps(plan, c.A, n, xstar, 1, rng, -2, 0);
  build_from_kkt(c, plan, xstar);
  if (!convex) {
    c.truth = Truth::kNonconvex;
    c.direction.assign(static_cast<size_t>(n), 0.0);
    for (int j = 0; j < n; ++j) {
      LD s = 0;
      for (int i = 0; i < nz; ++i) s += Q(j, k + i) * d22[i];
      c.direction[j] = static_cast<double>(s);
    }
    c.xstar.clear();
    c.ystar.clear();
    c.q = random_point(n, 1.0, rng);  // x* (kept as the feasible point x0) is no KKT point
    if (box) c.variant += "_box";
  }
  permute_rows(c, rng);
}

}  // namespace hqpctl::qp_adv
