#pragma once
// Test-side reference for the distribution QP (5)-(7), written from the paper's equations and
// independent of core/qp and of wrench_distribution.cpp: the problem as one-sided rows
// g'F <= h plus equalities E F = e, a Lawson-Hanson NNLS for the KKT multipliers on the active
// set read off a candidate F, and the Lagrange dual value those multipliers give (weak duality:
// no feasible F has an objective below it). Heap (Eigen dynamic) is fine here.
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "core/wbc/balance/contact.h"

namespace balance_ref {

using Vec = Eigen::VectorXd;
using Mat = Eigen::MatrixXd;
using hqpctl::wbc::ContactKind;
using hqpctl::wbc::ContactSpec;

inline int dim(ContactKind k) { return k == ContactKind::kPoint ? 3 : k == ContactKind::kSurface ? 6 : 1; }
inline int fz_index(ContactKind k) { return k == ContactKind::kNormal ? 0 : 2; }

/// min 1/2 (F - Fd)' diag(w) (F - Fd)  s.t.  E F = e,  G F <= h   (half of (5)'s objective).
struct Problem {
  Vec w, fd;
  Mat E;
  Vec e;
  Mat G;
  Vec h;
  void add_le(const Vec& g, double b) {  // one row g'F <= b
    G.conservativeResize(G.rows() + 1, g.size());
    G.row(G.rows() - 1) = g.transpose();
    h.conservativeResize(h.size() + 1);
    h(h.size() - 1) = b;
  }
  double objective(const Vec& F) const { return 0.5 * (F - fd).cwiseProduct(w).dot(F - fd); }
};

/// The torsion coefficient as documented in contact.h (derived again here from the pyramid).
inline double torsion(const ContactSpec<double>& c) {
  if (c.mu_torsion >= 0) return c.mu_torsion;
  return c.mu *
         (std::max(std::fabs(c.px_min), std::fabs(c.px_max)) + std::max(std::fabs(c.py_min), std::fabs(c.py_max)));
}

/// Xi is (6+n) x m (column-major as the API takes it), rest may be empty.
inline Problem build(const std::vector<ContactSpec<double>>& cs, const std::vector<double>& act, const Mat& Xi,
                     const Vec& rest, const Vec& wrench_u, const Vec& tau_max) {
  const int m = static_cast<int>(Xi.cols());
  const int n = static_cast<int>(Xi.rows()) - 6;
  Problem p;
  p.w.resize(m);
  p.fd.resize(m);
  p.G.resize(0, m);
  Vec r = Vec::Zero(6 + n);
  if (rest.size()) r = rest;
  p.E = Xi.topRows(6);
  p.e = wrench_u - r.head(6);
  int o = 0;
  for (size_t k = 0; k < cs.size(); ++k) {
    const ContactSpec<double>& c = cs[k];
    const int d = dim(c.kind);
    for (int i = 0; i < d; ++i) {
      p.w(o + i) = c.weight[i];
      p.fd(o + i) = c.f_def[i];
    }
    const double a = act[k];
    auto unit = [&](int i, double s) {
      Vec g = Vec::Zero(m);
      g(o + i) = s;
      return g;
    };
    const int z = fz_index(c.kind);
    p.add_le(unit(z, 1), a * c.fz_max);    // f_z <= a fz_max
    p.add_le(unit(z, -1), -a * c.fz_min);  // f_z >= a fz_min
    if (c.kind != ContactKind::kNormal) {
      for (int t = 0; t < 2; ++t)
        for (double s : {1.0, -1.0}) {  // +-f_t <= mu f_z
          Vec g = unit(t, s);
          g(o + z) = -c.mu;
          p.add_le(g, 0);
        }
    }
    if (c.kind == ContactKind::kSurface) {
      // CoP p = (-tau_y / f_z, tau_x / f_z) in the box, multiplied by f_z >= 0.
      Vec g = unit(4, -1);
      g(o + z) = -c.px_max;
      p.add_le(g, 0);  // -tau_y <= px_max f_z
      g = unit(4, 1);
      g(o + z) = c.px_min;
      p.add_le(g, 0);  // -tau_y >= px_min f_z
      g = unit(3, 1);
      g(o + z) = -c.py_max;
      p.add_le(g, 0);  // tau_x <= py_max f_z
      g = unit(3, -1);
      g(o + z) = c.py_min;
      p.add_le(g, 0);  // tau_x >= py_min f_z
      const double mt = torsion(c);
      g = unit(5, 1);
      g(o + z) = -mt;
      p.add_le(g, 0);
      g = unit(5, -1);
      g(o + z) = -mt;
      p.add_le(g, 0);
    }
    o += d;
  }
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(tau_max(i))) continue;
    p.add_le(Xi.row(6 + i).transpose(), tau_max(i) - r(6 + i));
    p.add_le(-Xi.row(6 + i).transpose(), tau_max(i) + r(6 + i));
  }
  return p;
}

/// Lawson-Hanson NNLS: min |M z - d|, z >= 0.
inline Vec nnls(const Mat& M, const Vec& d, int max_outer = 0) {
  const int p = static_cast<int>(M.cols());
  if (max_outer <= 0) max_outer = 3 * p + 10;
  Vec z = Vec::Zero(p);
  std::vector<bool> passive(p, false);
  const double tol = 1e-13 * (M.cwiseAbs().maxCoeff() + 1e-300) * (d.cwiseAbs().maxCoeff() + 1e-300);
  auto solve_passive = [&](Vec& s) {
    std::vector<int> idx;
    for (int j = 0; j < p; ++j)
      if (passive[j]) idx.push_back(j);
    Mat Mp(M.rows(), static_cast<int>(idx.size()));
    for (size_t j = 0; j < idx.size(); ++j) Mp.col(static_cast<int>(j)) = M.col(idx[j]);
    const Vec sp = Mp.colPivHouseholderQr().solve(d);
    s = Vec::Zero(p);
    for (size_t j = 0; j < idx.size(); ++j) s(idx[j]) = sp(static_cast<int>(j));
  };
  for (int outer = 0; outer < max_outer; ++outer) {
    const Vec wv = M.transpose() * (d - M * z);
    int t = -1;
    double best = tol;
    for (int j = 0; j < p; ++j)
      if (!passive[j] && wv(j) > best) {
        best = wv(j);
        t = j;
      }
    if (t < 0) break;
    passive[t] = true;
    Vec s;
    for (int inner = 0; inner < 3 * p + 10; ++inner) {
      solve_passive(s);
      double alpha = 2;
      for (int j = 0; j < p; ++j)
        if (passive[j] && s(j) <= 0) alpha = std::min(alpha, z(j) / (z(j) - s(j)));
      if (alpha > 1) break;
      z += alpha * (s - z);
      for (int j = 0; j < p; ++j)
        if (passive[j] && z(j) <= 1e-300) {
          passive[j] = false;
          z(j) = 0;
        }
    }
    z = s;
    for (int j = 0; j < p; ++j)
      if (!passive[j]) z(j) = 0;
  }
  return z;
}

struct Certificate {
  double primal_rel = 0;  ///< max relative row violation
  double stationarity_rel = 0;
  double objective = 0;  ///< 1/2 (F - Fd)' W (F - Fd) at F
  double dual = 0;       ///< Lagrange dual value of the NNLS multipliers (a lower bound)
  double gap_rel = 0;    ///< (objective - dual) / scale
  int active = 0;
};

/// KKT certificate of a candidate F: primal residuals, multipliers on the rows active within
/// act_tol (relative) by NNLS, stationarity residual and duality gap.
inline Certificate certify(const Problem& p, const Vec& F, double act_tol = 1e-7) {
  Certificate c;
  const Vec gF = p.G * F;
  const Vec eF = p.E * F;
  std::vector<int> act;
  // Row scale: |bound| + sum |g_ij F_j| plus the rounding level of the answer's largest entry
  // (1e-7 |g_i|_1 max|F|: a bound of 0 is judged against 1e-15 max|F|, not against 0).
  const double fmax = F.cwiseAbs().maxCoeff();
  for (int i = 0; i < p.G.rows(); ++i) {
    const double scale = std::fabs(p.h(i)) + p.G.row(i).cwiseAbs().dot(F.cwiseAbs()) +
                         1e-7 * p.G.row(i).cwiseAbs().sum() * fmax + 1e-300;
    const double v = gF(i) - p.h(i);
    if (v > 0) c.primal_rel = std::max(c.primal_rel, v / scale);
    if (v >= -act_tol * scale) act.push_back(i);
  }
  for (int i = 0; i < p.E.rows(); ++i) {
    const double scale = std::fabs(p.e(i)) + p.E.row(i).cwiseAbs().dot(F.cwiseAbs()) +
                         1e-7 * p.E.row(i).cwiseAbs().sum() * fmax + 1e-300;
    c.primal_rel = std::max(c.primal_rel, std::fabs(eF(i) - p.e(i)) / scale);
  }
  c.active = static_cast<int>(act.size());
  // grad + E' lambda + G_act' y = 0, lambda = l1 - l2, y >= 0: NNLS on [E', -E', G_act'].
  const int ne = static_cast<int>(p.E.rows());
  const int na = static_cast<int>(act.size());
  Mat M(F.size(), 2 * ne + na);
  M.leftCols(ne) = p.E.transpose();
  M.middleCols(ne, ne) = -p.E.transpose();
  for (int j = 0; j < na; ++j) M.col(2 * ne + j) = p.G.row(act[j]).transpose();
  const Vec grad = p.w.cwiseProduct(F - p.fd);
  // Column scaling (natural units) so that NNLS's tolerance is not dominated by one row.
  Vec cs(M.cols());
  for (int j = 0; j < M.cols(); ++j) cs(j) = 1.0 / std::max(M.col(j).norm(), 1e-300);
  const Vec zs = nnls(M * cs.asDiagonal(), -grad);
  const Vec z = cs.cwiseProduct(zs);
  const Vec lambda = z.head(ne) - z.segment(ne, ne);
  Vec y = Vec::Zero(p.G.rows());
  for (int j = 0; j < na; ++j) y(act[j]) = z(2 * ne + j);
  const Vec wv = p.E.transpose() * lambda + p.G.transpose() * y;
  const Vec r = grad + wv;
  Vec sscale =
      grad.cwiseAbs() + p.E.transpose().cwiseAbs() * lambda.cwiseAbs() + p.G.transpose().cwiseAbs() * y.cwiseAbs();
  for (int i = 0; i < r.size(); ++i)
    c.stationarity_rel = std::max(c.stationarity_rel, std::fabs(r(i)) / (sscale(i) + 1e-300));
  c.objective = p.objective(F);
  const Vec winv = p.w.cwiseInverse();
  const double t1 = 0.5 * wv.cwiseProduct(winv).dot(wv);
  const double t2 = wv.dot(p.fd);
  const double t3 = lambda.dot(p.e);
  const double t4 = y.dot(p.h);
  c.dual = -t1 + t2 - t3 - t4;
  const double scale =
      std::max({std::fabs(c.objective), std::fabs(t1), std::fabs(t2), std::fabs(t3), std::fabs(t4), 1e-9});
  c.gap_rel = (c.objective - c.dual) / scale;
  return c;
}

}  // namespace balance_ref
