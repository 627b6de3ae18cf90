// Generator building blocks (see gen_common.h).
#include "gen_common.h"

#include <cfloat>
#include <cmath>

namespace hqpctl::qp_adv {
namespace {
LD labs(LD v) { return v < 0 ? -v : v; }
}  // namespace

LdMat random_orthogonal(int n, Rng& rng) {
  LdMat Q;
  Q.n = n;
  Q.v.assign(static_cast<size_t>(n) * n, 0);
  for (int i = 0; i < n; ++i) Q(i, i) = 1;
  std::vector<LD> v(static_cast<size_t>(n));
  for (int r = 0; r < n; ++r) {
    LD nn = 0;
    for (int i = 0; i < n; ++i) {
      v[i] = rng.normal();
      nn += v[i] * v[i];
    }
    if (nn == 0) continue;
    // Q <- Q (I - 2 v v' / v'v)
    for (int i = 0; i < n; ++i) {
      LD s = 0;
      for (int k = 0; k < n; ++k) s += Q(i, k) * v[k];
      const LD f = 2 * s / nn;
      for (int k = 0; k < n; ++k) Q(i, k) -= f * v[k];
    }
  }
  return Q;
}

std::vector<double> from_spectrum(const LdMat& Q, const std::vector<LD>& lambda) {
  const int n = Q.n;
  std::vector<double> P(static_cast<size_t>(n) * n);
  for (int i = 0; i < n; ++i) {
    for (int j = i; j < n; ++j) {
      LD s = 0;
      for (int k = 0; k < n; ++k) s += Q(i, k) * lambda[k] * Q(j, k);
      P[static_cast<size_t>(i) * n + j] = P[static_cast<size_t>(j) * n + i] = static_cast<double>(s);
    }
  }
  return P;
}

std::vector<LD> log_spectrum(int n, LD lmax, LD ratio) {
  std::vector<LD> l(static_cast<size_t>(n));
  for (int k = 0; k < n; ++k) {
    const LD t = n > 1 ? static_cast<LD>(k) / (n - 1) : 0;
    l[k] = lmax * std::pow(ratio, t);
  }
  return l;
}

std::vector<double> gaussian_matrix(int m, int n, Rng& rng) {
  std::vector<double> A(static_cast<size_t>(m) * n);
  for (auto& a : A) a = rng.normal();
  return A;
}

void append_identity_rows(std::vector<double>& A, int n, int* m) {
  A.resize(static_cast<size_t>(*m + n) * n, 0.0);
  for (int j = 0; j < n; ++j) {
    double* r = row(A, n, *m + j);
    for (int k = 0; k < n; ++k) r[k] = k == j ? 1.0 : 0.0;
  }
  *m += n;
}

std::vector<RowPlan> plan_rows(int m, int meq, int n_active, Rng& rng, LD yscale, double weak_frac) {
  std::vector<RowPlan> plan(static_cast<size_t>(m));
  std::vector<int> rest;
  for (int i = 0; i < m; ++i) {
    if (i < meq) {
      plan[i].role = Role::kEquality;
      plan[i].y = rng.sign() * rng.log_uniform(-2, 1) * yscale;
    } else {
      rest.push_back(i);
    }
  }
  for (size_t k = rest.size(); k > 1; --k) {  // Fisher-Yates
    const size_t j = static_cast<size_t>(rng.next() % k);
    std::swap(rest[k - 1], rest[j]);
  }
  for (size_t k = 0; k < rest.size(); ++k) {
    RowPlan& r = plan[rest[k]];
    const int kind = rng.integer(0, 9);
    r.kind = kind < 5 ? Kind::kBoth : (kind < 7 ? Kind::kLowerOnly : (kind < 9 ? Kind::kUpperOnly : Kind::kFree));
    if (static_cast<int>(k) < n_active) {
      const bool upper = r.kind == Kind::kUpperOnly || (r.kind != Kind::kLowerOnly && rng.chance(0.5));
      if (r.kind == Kind::kFree) r.kind = Kind::kBoth;
      r.role = upper ? Role::kUpper : Role::kLower;
      const LD mag = rng.chance(weak_frac) ? LD(0) : LD(rng.log_uniform(-2, 1)) * yscale;
      r.y = upper ? mag : -mag;
    }
  }
  return plan;
}

void set_gaps(std::vector<RowPlan>& plan, const std::vector<double>& A, int n, const std::vector<double>& xstar, LD xs,
              Rng& rng, double glo, double ghi) {
  for (size_t i = 0; i < plan.size(); ++i) {
    LD s = 0;
    for (int j = 0; j < n; ++j) s += labs(A[i * n + j]) * (labs(xstar[j]) + xs);
    plan[i].gap = s * rng.log_uniform(glo, ghi);
    if (plan[i].gap == 0) plan[i].gap = rng.log_uniform(glo, ghi);
  }
}

void build_from_kkt(Case& c, const std::vector<RowPlan>& plan, const std::vector<double>& xstar) {
  const int n = c.n, m = c.m;
  c.l.assign(static_cast<size_t>(m), -kInf);
  c.u.assign(static_cast<size_t>(m), kInf);
  std::vector<LD> g(static_cast<size_t>(n), 0);
  c.ystar.assign(static_cast<size_t>(m), 0.0);
  for (int i = 0; i < m; ++i) {
    LD s = 0;
    for (int j = 0; j < n; ++j) s += static_cast<LD>(c.A[static_cast<size_t>(i) * n + j]) * xstar[j];
    const RowPlan& r = plan[i];
    const bool lo = r.kind == Kind::kBoth || r.kind == Kind::kLowerOnly;
    const bool hi = r.kind == Kind::kBoth || r.kind == Kind::kUpperOnly;
    switch (r.role) {
      case Role::kEquality:
        c.l[i] = c.u[i] = static_cast<double>(s);
        break;
      case Role::kUpper:
        c.u[i] = static_cast<double>(s);
        if (lo) c.l[i] = static_cast<double>(s - r.gap);
        break;
      case Role::kLower:
        c.l[i] = static_cast<double>(s);
        if (hi) c.u[i] = static_cast<double>(s + r.gap);
        break;
      case Role::kInactive:
        if (lo) c.l[i] = static_cast<double>(s - r.gap);
        if (hi) c.u[i] = static_cast<double>(s + r.gap);
        break;
    }
    const double yi = r.role == Role::kInactive ? 0.0 : static_cast<double>(r.y);
    c.ystar[i] = yi;
    for (int j = 0; j < n; ++j) g[j] += static_cast<LD>(c.A[static_cast<size_t>(i) * n + j]) * yi;
  }
  c.q.assign(static_cast<size_t>(n), 0.0);
  for (int j = 0; j < n; ++j) {
    LD px = 0;
    for (int k = 0; k < n; ++k) px += static_cast<LD>(c.P[static_cast<size_t>(j) * n + k]) * xstar[k];
    c.q[j] = static_cast<double>(-px - g[j]);
  }
  c.xstar = xstar;
  c.x0 = xstar;
  c.truth = Truth::kOptimal;
}

void project_support(std::vector<double>& A, int n, const std::vector<int>& support, const std::vector<LD>& y) {
  LD yy = 0;
  for (int i : support) yy += y[i] * y[i];
  std::vector<LD> w(static_cast<size_t>(n), 0);
  for (int i : support) {
    for (int j = 0; j < n; ++j) w[j] += y[i] * static_cast<LD>(A[static_cast<size_t>(i) * n + j]);
  }
  for (int i : support) {
    for (int j = 0; j < n; ++j) {
      const LD a = A[static_cast<size_t>(i) * n + j];
      A[static_cast<size_t>(i) * n + j] = static_cast<double>(a - y[i] * w[j] / yy);
    }
  }
}

void build_farkas(Case& c, const std::vector<int>& support, const std::vector<double>& x0, LD eps, Rng& rng) {
  const int n = c.n, m = c.m;
  std::vector<LD> y(static_cast<size_t>(m), 0);
  for (int i : support) y[i] = rng.sign() * rng.log_uniform(-1, 1);
  project_support(c.A, n, support, y);
  c.l.assign(static_cast<size_t>(m), -kInf);
  c.u.assign(static_cast<size_t>(m), kInf);
  std::vector<bool> in_s(static_cast<size_t>(m), false);
  for (int i : support) in_s[i] = true;
  for (int i = 0; i < m; ++i) {
    LD s = 0, t = 0;
    for (int j = 0; j < n; ++j) {
      const LD v = static_cast<LD>(c.A[static_cast<size_t>(i) * n + j]) * x0[j];
      s += v;
      t += labs(v);
    }
    const LD range = (t + labs(s) + 1) * rng.log_uniform(-2, 0);
    const int kind = rng.integer(0, 2);  // 0: one-sided, 1: two-sided, 2: equality
    if (in_s[i]) {
      const LD delta = eps * (t + labs(s));
      const LD b = eps > 0 || kind != 2 ? (y[i] > 0 ? s - delta : s + delta) : s;
      if (y[i] > 0) {
        c.u[i] = static_cast<double>(b);
        if (kind == 2) c.l[i] = c.u[i];
        if (kind == 1) c.l[i] = static_cast<double>(b - range);
      } else {
        c.l[i] = static_cast<double>(b);
        if (kind == 2) c.u[i] = c.l[i];
        if (kind == 1) c.u[i] = static_cast<double>(b + range);
      }
    } else {
      if (kind != 0 || rng.chance(0.5)) c.l[i] = static_cast<double>(s - range);
      if (kind != 0 || !lower_finite(c.l[i])) c.u[i] = static_cast<double>(s + range);
      if (kind == 2 && rng.chance(0.3)) c.l[i] = c.u[i] = static_cast<double>(s);
    }
  }
  c.q.assign(static_cast<size_t>(n), 0.0);
  for (auto& v : c.q) v = rng.normal();
  if (eps > 0) {
    c.truth = Truth::kInfeasible;
    c.farkas.assign(static_cast<size_t>(m), 0.0);
    for (int i : support) c.farkas[i] = static_cast<double>(y[i]);
  } else {
    c.truth = Truth::kOptimal;
    c.x0 = x0;
  }
}

bool rescale(Case& c, const std::vector<LD>& D, const std::vector<LD>& S) {
  const int n = c.n, m = c.m;
  auto normal_or_zero = [](LD v) { return v == 0 || (labs(v) >= DBL_MIN && labs(v) <= DBL_MAX / 16); };
  for (int i = 0; i < m; ++i) {
    for (double b : {c.l[i], c.u[i]}) {
      if (std::isfinite(b) && labs(b) < kInf && (labs(S[i] * b) >= kInf / 10 || !normal_or_zero(S[i] * b)))
        return false;
    }
    for (int j = 0; j < n; ++j) {
      if (!normal_or_zero(S[i] * c.A[static_cast<size_t>(i) * n + j] * D[j])) return false;
    }
  }
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      if (!normal_or_zero(D[i] * c.P[static_cast<size_t>(i) * n + j] * D[j])) return false;
    }
  }
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      double& p = c.P[static_cast<size_t>(i) * n + j];
      p = static_cast<double>(D[i] * p * D[j]);
    }
    c.q[i] = static_cast<double>(D[i] * c.q[i]);
  }
  for (int i = 0; i < m; ++i) {
    for (int j = 0; j < n; ++j) {
      double& a = c.A[static_cast<size_t>(i) * n + j];
      a = static_cast<double>(S[i] * a * D[j]);
    }
    if (lower_finite(c.l[i])) c.l[i] = static_cast<double>(S[i] * c.l[i]);
    if (upper_finite(c.u[i])) c.u[i] = static_cast<double>(S[i] * c.u[i]);
  }
  auto div = [](std::vector<double>& v, const std::vector<LD>& s) {
    for (size_t i = 0; i < v.size(); ++i) v[i] = static_cast<double>(v[i] / s[i]);
  };
  div(c.x0, D);
  div(c.xstar, D);
  div(c.direction, D);
  div(c.ystar, S);
  div(c.farkas, S);
  return true;
}

}  // namespace hqpctl::qp_adv

namespace hqpctl::qp_adv {

void permute_rows(Case& c, Rng& rng) {
  const int m = c.m, n = c.n;
  std::vector<int> perm(static_cast<size_t>(m));
  for (int i = 0; i < m; ++i) perm[i] = i;
  for (int k = m; k > 1; --k) std::swap(perm[k - 1], perm[rng.next() % static_cast<std::uint64_t>(k)]);
  auto apply = [&](std::vector<double>& v, int width) {
    if (v.empty()) return;
    std::vector<double> w(v.size());
    for (int i = 0; i < m; ++i) {
      for (int j = 0; j < width; ++j)
        w[static_cast<size_t>(i) * width + j] = v[static_cast<size_t>(perm[i]) * width + j];
    }
    v.swap(w);
  };
  apply(c.A, n);
  apply(c.l, 1);
  apply(c.u, 1);
  apply(c.ystar, 1);
  apply(c.farkas, 1);
}

std::vector<double> random_definite(int n, LD lmax, LD cond, Rng& rng) {
  const LdMat Q = random_orthogonal(n, rng);
  return from_spectrum(Q, log_spectrum(n, lmax, 1 / cond));
}

std::vector<LD> random_direction(int n, Rng& rng) {
  std::vector<LD> v(static_cast<size_t>(n), 0);
  const int kind = rng.integer(0, 9);
  if (kind < 5) {
    for (auto& x : v) x = rng.normal();
  } else if (kind < 8) {
    const int nz = rng.integer(1, n < 3 ? n : 3);
    for (int k = 0; k < nz; ++k) v[rng.integer(0, n - 1)] = rng.normal();
  }
  LD nn = 0;
  for (LD x : v) nn += x * x;
  if (nn == 0) {
    v[rng.integer(0, n - 1)] = rng.sign();
    nn = 1;
  }
  const LD s = 1 / std::sqrt(nn);
  // Rounded to double: the vector the case stores is exactly the one P and A are built
  // around (a unit vector in long double rounds to -1 + 1 ulp, and a row projected against
  // that would keep a 1e-19 residue where an exact 0 belongs).
  for (auto& x : v) x = static_cast<LD>(static_cast<double>(x * s));
  return v;
}

LdMat orthogonal_with_first_column(const std::vector<LD>& v, Rng& rng) {
  const int n = static_cast<int>(v.size());
  LdMat R = random_orthogonal(n > 1 ? n - 1 : 1, rng);
  LdMat B;  // blockdiag(1, R)
  B.n = n;
  B.v.reserve(static_cast<size_t>(n) * n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) B.v.push_back(i == 0 || j == 0 ? LD(i == j ? 1 : 0) : R(i - 1, j - 1));
  }
  // H = I - 2 w w' / w'w with w = e1 - v maps e1 to v (identity if v == e1).
  std::vector<LD> w(v);
  for (auto& x : w) x = -x;
  w[0] += 1;
  LD ww = 0;
  for (LD x : w) ww += x * x;
  if (ww < 1e-30L) return B;
  LdMat Q = B;  // Q = H B
  for (int j = 0; j < n; ++j) {
    LD s = 0;
    for (int i = 0; i < n; ++i) s += w[i] * B(i, j);
    const LD f = 2 * s / ww;
    for (int i = 0; i < n; ++i) Q(i, j) = B(i, j) - f * w[i];
  }
  return Q;
}

std::vector<double> random_point(int n, double scale, Rng& rng) {
  std::vector<double> x(static_cast<size_t>(n));
  for (auto& v : x) v = scale * rng.normal();
  return x;
}

}  // namespace hqpctl::qp_adv
