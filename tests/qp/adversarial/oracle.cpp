// Independent long-double oracle: equilibration, KKT measures, certificate checks (see
// oracle.h for the definitions and README.md for why these tolerances).
#include "oracle.h"

#include <cmath>
#include <limits>
#include <utility>

namespace hqpctl::qp_adv {
namespace {

LD lmax(LD a, LD b) { return a > b ? a : b; }
LD labs(LD v) { return v < 0 ? -v : v; }
bool lfinite(LD v) { return std::isfinite(v); }
LD inf_ld() { return std::numeric_limits<LD>::infinity(); }

LD Pij(const ProblemRef& p, int i, int j) { return p.P ? static_cast<LD>(p.P[static_cast<long>(i) * p.n + j]) : LD(0); }
LD Aij(const ProblemRef& p, int i, int j) { return p.A[static_cast<long>(i) * p.n + j]; }

/// a / b with 0 / 0 = 0 and a / 0 = inf for a > 0.
LD ratio(LD a, LD b) {
  if (a == 0) return 0;
  if (b <= 0) return inf_ld();
  return a / b;
}

/// Column and row maxima of the data against the equilibration (the floors' weights).
struct Weights {
  std::vector<LD> colP;  ///< max_k |P_jk| d_k
  std::vector<LD> colA;  ///< max_i |A_ij| e_i
  std::vector<LD> rowA;  ///< max_j |A_ij| d_j
};

Weights weights(const ProblemRef& p, const Equilibration& eq) {
  Weights w;
  w.colP.assign(static_cast<size_t>(p.n), 0);
  w.colA.assign(static_cast<size_t>(p.n), 0);
  w.rowA.assign(static_cast<size_t>(p.m), 0);
  for (int j = 0; j < p.n; ++j) {
    for (int k = 0; k < p.n; ++k) w.colP[j] = lmax(w.colP[j], labs(Pij(p, j, k)) * eq.d[k]);
  }
  for (int i = 0; i < p.m; ++i) {
    for (int j = 0; j < p.n; ++j) {
      const LD a = labs(Aij(p, i, j));
      w.colA[j] = lmax(w.colA[j], a * eq.e[i]);
      w.rowA[i] = lmax(w.rowA[i], a * eq.d[j]);
    }
  }
  return w;
}

LD scaled_norm(const double* v, const std::vector<LD>& s, int k) {
  LD z = 0;
  for (int i = 0; i < k; ++i) z = lmax(z, labs(static_cast<LD>(v[i])) / s[i]);
  return z;
}

bool all_finite(const double* v, int k) {
  for (int i = 0; i < k; ++i) {
    if (!std::isfinite(v[i])) return false;
  }
  return true;
}

/// Row activity s = a_i x and sum_j |a_ij x_j|.
void row_activity(const ProblemRef& p, int i, const double* x, LD* s, LD* t) {
  LD a = 0, b = 0;
  for (int j = 0; j < p.n; ++j) {
    const LD v = Aij(p, i, j) * static_cast<LD>(x[j]);
    a += v;
    b += labs(v);
  }
  *s = a;
  *t = b;
}

void stationarity(const ProblemRef& p, const Weights& w, LD Z, LD Y, const double* x, const double* y, KktMeasures* k) {
  std::vector<LD> g(static_cast<size_t>(p.n)), S(static_cast<size_t>(p.n));
  for (int j = 0; j < p.n; ++j) {
    LD a = p.q[j], b = labs(static_cast<LD>(p.q[j]));
    for (int c = 0; c < p.n; ++c) {
      const LD v = Pij(p, j, c) * static_cast<LD>(x[c]);
      a += v;
      b += labs(v);
    }
    g[j] = a;
    S[j] = b + Z * w.colP[j] + Y * w.colA[j];
  }
  for (int i = 0; i < p.m; ++i) {
    const LD yi = y[i];
    if (yi == 0) continue;
    for (int j = 0; j < p.n; ++j) {
      const LD v = Aij(p, i, j) * yi;
      g[j] += v;
      S[j] += labs(v);
    }
  }
  for (int j = 0; j < p.n; ++j) {
    const LD r = ratio(labs(g[j]), S[j]);
    if (r > k->stationarity) k->stationarity = r;
  }
}

}  // namespace

ProblemRef ref_of(const Case& c) {
  ProblemRef r;
  r.n = c.n;
  r.m = c.m;
  r.P = c.P.data();
  r.q = c.q.data();
  r.A = c.A.data();
  r.l = c.l.data();
  r.u = c.u.data();
  return r;
}

Equilibration equilibrate(const ProblemRef& p, int sweeps) {
  Equilibration eq;
  eq.d.assign(static_cast<size_t>(p.n), 1);
  eq.e.assign(static_cast<size_t>(p.m), 1);
  std::vector<LD> cn(static_cast<size_t>(p.n)), rn(static_cast<size_t>(p.m));
  for (int s = 0; s < sweeps; ++s) {
    for (auto& v : cn) v = 0;
    for (auto& v : rn) v = 0;
    for (int j = 0; j < p.n; ++j) {
      for (int k = 0; k < p.n; ++k) {
        const LD v = labs(eq.d[j] * Pij(p, j, k) * eq.d[k]);
        if (lfinite(v)) cn[j] = lmax(cn[j], v);
      }
    }
    for (int i = 0; i < p.m; ++i) {
      for (int j = 0; j < p.n; ++j) {
        const LD v = labs(eq.e[i] * Aij(p, i, j) * eq.d[j]);
        if (!lfinite(v)) continue;
        cn[j] = lmax(cn[j], v);
        rn[i] = lmax(rn[i], v);
      }
    }
    for (int j = 0; j < p.n; ++j) {
      if (cn[j] > 0) eq.d[j] /= std::sqrt(cn[j]);
    }
    for (int i = 0; i < p.m; ++i) {
      if (rn[i] > 0) eq.e[i] /= std::sqrt(rn[i]);
    }
  }
  return eq;
}

Tolerances tolerances(int n, int m) {
  const LD gamma = static_cast<LD>(n + m + 2) * std::ldexp(LD(1), -53);
  Tolerances t;
  t.stationarity = LD(1e-9) + gamma;     // Options::stationarity_tol
  t.primal = LD(1e-9) + gamma;           // Options::primal_tol
  t.dual = LD(1e-9) + gamma;             // sign errors, same relative level
  t.complementarity = LD(1e-9) + gamma;  // same relative level
  t.certificate = LD(1e-9) + gamma;
  t.feasible_point = LD(1e-12);  // 1000x below primal_tol: unambiguous
  return t;
}

KktMeasures kkt_measures(const ProblemRef& p, const Equilibration& eq, const double* x, const double* y) {
  KktMeasures k;
  if (!all_finite(x, p.n) || !all_finite(y, p.m)) {
    k.finite = false;
    k.stationarity = k.primal = k.dual = k.complementarity = inf_ld();
    return k;
  }
  const Weights w = weights(p, eq);
  const LD Z = scaled_norm(x, eq.d, p.n);
  const LD Y = scaled_norm(y, eq.e, p.m);
  // Objective identically zero (P = 0, q = 0: a feasibility problem): every feasible point is
  // optimal with y = 0, and the multipliers a solver returns are rounding noise that no
  // relative measure can judge (there is no objective scale); only primal feasibility counts.
  bool zero_objective = true;
  for (int j = 0; j < p.n && zero_objective; ++j) {
    zero_objective = p.q[j] == 0;
    for (int c = 0; c < p.n && zero_objective; ++c) zero_objective = Pij(p, j, c) == 0;
  }
  if (!zero_objective) stationarity(p, w, Z, Y, x, y, &k);
  LD worst = 0;
  for (int i = 0; i < p.m; ++i) {
    LD s = 0, t = 0;
    row_activity(p, i, x, &s, &t);
    const LD floor = Z * w.rowA[i];
    const LD l = p.l[i], u = p.u[i];
    const bool lf = lower_finite(p.l[i]), uf = upper_finite(p.u[i]);
    if (lf && l - s > 0) k.primal = lmax(k.primal, ratio(l - s, t + labs(l) + floor));
    if (uf && s - u > 0) k.primal = lmax(k.primal, ratio(s - u, t + labs(u) + floor));
    const LD yi = y[i];
    if (yi == 0 || zero_objective) continue;
    const LD rel_y = Y > 0 ? (labs(yi) / eq.e[i]) / Y : 0;
    const bool acts_up = yi > 0;
    if ((acts_up && !uf) || (!acts_up && !lf)) {
      k.dual = lmax(k.dual, rel_y);
      continue;
    }
    const LD b = acts_up ? u : l;
    const LD c = rel_y * ratio(labs(s - b), t + labs(b) + floor);
    if (c > worst) {
      worst = c;
      k.worst_row = i;
    }
    k.complementarity = lmax(k.complementarity, c);
  }
  return k;
}

const char* kkt_failure(const KktMeasures& k, const Tolerances& t) {
  if (!k.finite) return "non-finite x or y";
  if (k.primal > t.primal) return "primal";
  if (k.stationarity > t.stationarity) return "stationarity";
  if (k.dual > t.dual) return "dual sign";
  if (k.complementarity > t.complementarity) return "complementarity";
  return nullptr;
}

LD max_relative_violation(const ProblemRef& p, const double* x) {
  if (!all_finite(x, p.n)) return inf_ld();
  LD worst = 0;
  for (int i = 0; i < p.m; ++i) {
    LD s = 0, t = 0;
    row_activity(p, i, x, &s, &t);
    const LD l = p.l[i], u = p.u[i];
    if (lower_finite(p.l[i]) && l - s > 0) worst = lmax(worst, ratio(l - s, t + labs(l)));
    if (upper_finite(p.u[i]) && s - u > 0) worst = lmax(worst, ratio(s - u, t + labs(u)));
  }
  return worst;
}

LD objective(const ProblemRef& p, const double* x) {
  LD f = 0;
  for (int j = 0; j < p.n; ++j) {
    LD px = 0;
    for (int k = 0; k < p.n; ++k) px += Pij(p, j, k) * static_cast<LD>(x[k]);
    f += static_cast<LD>(x[j]) * (LD(0.5) * px + static_cast<LD>(p.q[j]));
  }
  return f;
}

std::vector<LD> symmetric_eigenvalues(std::vector<LD> M, int n) {
  auto at = [&](int i, int j) -> LD& { return M[static_cast<size_t>(i) * n + j]; };
  LD total = 0;
  for (LD v : M) total += v * v;
  for (int sweep = 0; sweep < 60; ++sweep) {
    LD off = 0;
    for (int i = 0; i < n; ++i) {
      for (int j = i + 1; j < n; ++j) off += at(i, j) * at(i, j);
    }
    if (off <= 1e-36L * total || off == 0) break;
    for (int p = 0; p < n; ++p) {
      for (int q = p + 1; q < n; ++q) {
        const LD apq = at(p, q);
        if (apq == 0) continue;
        // Rotation that zeroes (p, q): tan = t from theta = (a_qq - a_pp) / (2 a_pq).
        const LD theta = (at(q, q) - at(p, p)) / (2 * apq);
        const LD t = (theta >= 0 ? 1 : -1) / (labs(theta) + std::sqrt(theta * theta + 1));
        const LD c = 1 / std::sqrt(t * t + 1), s = t * c;
        for (int k = 0; k < n; ++k) {
          const LD akp = at(k, p), akq = at(k, q);
          at(k, p) = c * akp - s * akq;
          at(k, q) = s * akp + c * akq;
        }
        for (int k = 0; k < n; ++k) {
          const LD apk = at(p, k), aqk = at(q, k);
          at(p, k) = c * apk - s * aqk;
          at(q, k) = s * apk + c * aqk;
        }
      }
    }
  }
  std::vector<LD> ev(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) ev[i] = at(i, i);
  for (int i = 1; i < n; ++i) {  // insertion sort, ascending
    for (int j = i; j > 0 && ev[j] < ev[j - 1]; --j) std::swap(ev[j], ev[j - 1]);
  }
  return ev;
}

namespace {

/// v minus its projection on the orthonormal vectors in B (twice, for orthogonality).
void orthogonalize(std::vector<LD>& v, const std::vector<std::vector<LD>>& B) {
  for (int pass = 0; pass < 2; ++pass) {
    for (const auto& b : B) {
      LD d = 0;
      for (size_t j = 0; j < v.size(); ++j) d += b[j] * v[j];
      for (size_t j = 0; j < v.size(); ++j) v[j] -= d * b[j];
    }
  }
}

LD norm2(const std::vector<LD>& v) {
  LD s = 0;
  for (LD x : v) s += x * x;
  return std::sqrt(s);
}

}  // namespace

LD reduced_hessian_min_eigenvalue(const ProblemRef& p, const std::uint8_t* in_w) {
  const int n = p.n;
  std::vector<std::vector<LD>> span, null;
  for (int i = 0; i < p.m; ++i) {
    if (!(p.l[i] == p.u[i] || (in_w && in_w[i]))) continue;
    std::vector<LD> a(static_cast<size_t>(n));
    for (int j = 0; j < n; ++j) a[j] = Aij(p, i, j);
    const LD a0 = norm2(a);
    orthogonalize(a, span);
    const LD a1 = norm2(a);
    if (a0 == 0 || a1 <= 1e-10L * a0) continue;
    for (auto& x : a) x /= a1;
    span.push_back(std::move(a));
  }
  for (int k = 0; k < n && static_cast<int>(span.size() + null.size()) < n; ++k) {
    std::vector<LD> e(static_cast<size_t>(n), 0);
    e[k] = 1;
    orthogonalize(e, span);
    orthogonalize(e, null);
    const LD nn = norm2(e);
    if (nn < 1e-3L) continue;
    for (auto& x : e) x /= nn;
    null.push_back(std::move(e));
  }
  const int r = static_cast<int>(null.size());
  if (r == 0) return std::numeric_limits<LD>::infinity();
  LD pmax = 0;
  std::vector<LD> H(static_cast<size_t>(r) * r, 0);
  std::vector<LD> pz(static_cast<size_t>(n));
  for (int b = 0; b < r; ++b) {
    for (int i = 0; i < n; ++i) {
      LD s2 = 0;
      for (int j = 0; j < n; ++j) {
        s2 += Pij(p, i, j) * null[b][j];
        pmax = lmax(pmax, labs(Pij(p, i, j)));
      }
      pz[i] = s2;
    }
    for (int a = 0; a < r; ++a) {
      LD s2 = 0;
      for (int i = 0; i < n; ++i) s2 += null[a][i] * pz[i];
      H[static_cast<size_t>(a) * r + b] = s2;
    }
  }
  for (int a = 0; a < r; ++a) {  // exact symmetry for the Jacobi sweeps
    for (int b = a + 1; b < r; ++b) {
      const LD v = (H[static_cast<size_t>(a) * r + b] + H[static_cast<size_t>(b) * r + a]) / 2;
      H[static_cast<size_t>(a) * r + b] = H[static_cast<size_t>(b) * r + a] = v;
    }
  }
  if (pmax == 0) return 0;
  return symmetric_eigenvalues(H, r).front() / pmax;
}

// ---- certificates ----------------------------------------------------------------------

CertificateCheck check_farkas(const ProblemRef& p, const Equilibration& eq, const double* y, LD tol) {
  CertificateCheck c;
  if (y == nullptr) return c.why = "no vector", c;
  if (!all_finite(y, p.m)) return c.why = "non-finite entry", c;
  const LD Y = scaled_norm(y, eq.e, p.m);
  if (Y == 0) return c.why = "zero vector", c;
  LD gap = 0, bsum = 0;
  for (int i = 0; i < p.m; ++i) {
    const LD yi = y[i];
    if (yi > 0 && !upper_finite(p.u[i])) return c.why = "y_i > 0 on an infinite upper bound", c;
    if (yi < 0 && !lower_finite(p.l[i])) return c.why = "y_i < 0 on an infinite lower bound", c;
    const LD b = yi > 0 ? static_cast<LD>(p.u[i]) : (yi < 0 ? static_cast<LD>(p.l[i]) : LD(0));
    gap -= yi * b;  // -(u_i y_i+ - l_i y_i-)
    bsum += labs(yi * b);
  }
  const Weights w = weights(p, eq);
  for (int j = 0; j < p.n; ++j) {
    LD r = 0, s = 0;
    for (int i = 0; i < p.m; ++i) {
      const LD v = Aij(p, i, j) * static_cast<LD>(y[i]);
      r += v;
      s += labs(v);
    }
    c.residual = lmax(c.residual, ratio(labs(r), s + Y * w.colA[j]));
  }
  c.margin = ratio(gap, bsum);
  if (c.residual > tol) return c.why = "|A'y| not ~0", c;
  if (!(gap > 0) || !(gap > tol * bsum)) return c.why = "bound gap not negative beyond tolerance", c;
  c.ok = true;
  return c;
}

namespace {

/// Largest relative |a_i d| over rows that must hold a_i d = 0 (want_zero), or the recession
/// cone violation a_i d > 0 for finite u_i, a_i d < 0 for finite l_i.
LD row_direction_violation(const ProblemRef& p, const Weights& w, LD Zd, const double* d, int i, bool want_zero) {
  LD t = 0, s = 0;
  row_activity(p, i, d, &t, &s);
  const LD scale = s + Zd * w.rowA[i];
  if (want_zero) return ratio(labs(t), scale);
  LD v = 0;
  if (upper_finite(p.u[i]) && t > 0) v = lmax(v, ratio(t, scale));
  if (lower_finite(p.l[i]) && t < 0) v = lmax(v, ratio(-t, scale));
  return v;
}

}  // namespace

CertificateCheck check_unbounded(const ProblemRef& p, const Equilibration& eq, const double* d, LD tol) {
  CertificateCheck c;
  if (d == nullptr) return c.why = "no vector", c;
  if (!all_finite(d, p.n)) return c.why = "non-finite entry", c;
  const LD Zd = scaled_norm(d, eq.d, p.n);
  if (Zd == 0) return c.why = "zero vector", c;
  const Weights w = weights(p, eq);
  LD qd = 0, qs = 0;
  for (int j = 0; j < p.n; ++j) {
    LD r = 0, s = 0;
    for (int k = 0; k < p.n; ++k) {
      const LD v = Pij(p, j, k) * static_cast<LD>(d[k]);
      r += v;
      s += labs(v);
    }
    c.residual = lmax(c.residual, ratio(labs(r), s + Zd * w.colP[j]));
    const LD v = static_cast<LD>(p.q[j]) * static_cast<LD>(d[j]);
    qd += v;
    qs += labs(v);
  }
  if (c.residual > tol) return c.why = "|P d| not ~0", c;
  for (int i = 0; i < p.m; ++i) {
    c.residual = lmax(c.residual, row_direction_violation(p, w, Zd, d, i, false));
  }
  c.margin = ratio(-qd, qs);
  if (c.residual > tol) return c.why = "A d outside the recession cone", c;
  if (!(qd < 0) || !(c.margin > tol)) return c.why = "q'd not negative beyond tolerance", c;
  c.ok = true;
  return c;
}

CertificateCheck check_nonconvex(const ProblemRef& p, const Equilibration& eq, const double* d,
                                 const std::uint8_t* in_w, LD tol) {
  CertificateCheck c;
  if (d == nullptr) return c.why = "no vector", c;
  if (!all_finite(d, p.n)) return c.why = "non-finite entry", c;
  const LD Zd = scaled_norm(d, eq.d, p.n);
  if (Zd == 0) return c.why = "zero vector", c;
  const Weights w = weights(p, eq);
  LD curv = 0, scale = 0;
  for (int j = 0; j < p.n; ++j) {
    for (int k = 0; k < p.n; ++k) {
      const LD v = static_cast<LD>(d[j]) * Pij(p, j, k) * static_cast<LD>(d[k]);
      curv += v;
      scale += labs(v);
    }
  }
  for (int i = 0; i < p.m; ++i) {
    const bool eq_row = p.l[i] == p.u[i];
    if (eq_row || (in_w && in_w[i])) {
      c.residual = lmax(c.residual, row_direction_violation(p, w, Zd, d, i, true));
    }
  }
  c.margin = ratio(-curv, scale);
  if (c.residual > tol) return c.why = "A_W d not ~0", c;
  if (!(curv < 0) || !(c.margin > tol)) return c.why = "d'Pd not negative beyond tolerance", c;
  c.ok = true;
  return c;
}

}  // namespace hqpctl::qp_adv
