#include "hqp_certificate.h"

#include <cmath>
#include <limits>
#include <vector>

namespace hqpctl::test {

namespace {

using LD = long double;

LD dot_ld(const Eigen::RowVectorXd& a, const Eigen::VectorXd& x) {
  LD s = 0.0L;
  for (int j = 0; j < x.size(); ++j) s += static_cast<LD>(a(j)) * static_cast<LD>(x(j));
  return s;
}

LD absdot_ld(const Eigen::RowVectorXd& a, const Eigen::VectorXd& x) {
  LD s = 0.0L;
  for (int j = 0; j < x.size(); ++j) s += std::fabs(static_cast<LD>(a(j)) * static_cast<LD>(x(j)));
  return s;
}

bool finite_hi(double hi) { return hi < 1e20; }
bool finite_lo(double lo) { return lo > -1e20; }

// Signed distance of g to [lo, hi]: > 0 above hi, < 0 below lo.
LD violation(LD g, double lo, double hi) {
  if (finite_hi(hi) && g > hi) return g - hi;
  if (finite_lo(lo) && g < lo) return g - lo;
  return 0.0L;
}

// min |g + G z|_2 with z_j >= 0 where constrained[j], free otherwise (Lawson-Hanson, free
// variables always passive; least squares on the passive columns by a complete orthogonal
// decomposition, minimum norm when they are dependent). Returns the iterate with the smallest
// residual seen (dependent columns can make the textbook loop cycle; it is capped).
Eigen::VectorXd nnls(const Eigen::MatrixXd& G, const Eigen::VectorXd& g, const std::vector<bool>& constrained) {
  const int nc = static_cast<int>(G.cols());
  Eigen::VectorXd z = Eigen::VectorXd::Zero(nc);
  if (nc == 0) return z;
  std::vector<bool> passive(nc);
  for (int j = 0; j < nc; ++j) passive[j] = !constrained[j];
  auto solve_passive = [&](Eigen::VectorXd& s) {
    std::vector<int> idx;
    for (int j = 0; j < nc; ++j)
      if (passive[j]) idx.push_back(j);
    s = Eigen::VectorXd::Zero(nc);
    if (idx.empty()) return;
    Eigen::MatrixXd Gp(G.rows(), static_cast<int>(idx.size()));
    for (size_t c = 0; c < idx.size(); ++c) Gp.col(static_cast<int>(c)) = G.col(idx[c]);
    // the threshold must be set before compute(): the rank it decides shapes the factor
    Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod(Gp.rows(), Gp.cols());
    cod.setThreshold(1e-13);
    cod.compute(Gp);
    const Eigen::VectorXd sp = cod.solve(-g);
    for (size_t c = 0; c < idx.size(); ++c) s(idx[c]) = sp(static_cast<int>(c));
  };
  Eigen::VectorXd s;
  solve_passive(s);
  z = s;
  Eigen::VectorXd best = z;
  double best_res = (g + G * z).norm();
  const double gscale = g.norm() + 1e-300;
  for (int outer = 0; outer < 3 * nc + 10; ++outer) {
    const Eigen::VectorXd res = g + G * z;
    const Eigen::VectorXd w = -(G.transpose() * res);
    int jmax = -1;
    double wmax = 0.0;
    for (int j = 0; j < nc; ++j) {
      if (passive[j]) continue;
      const double thr = 1e-14 * G.col(j).norm() * (res.norm() + gscale);
      if (w(j) > thr && w(j) > wmax) {
        wmax = w(j);
        jmax = j;
      }
    }
    if (jmax < 0) break;
    passive[jmax] = true;
    for (int inner = 0; inner < nc + 2; ++inner) {
      solve_passive(s);
      bool feasible = true;
      for (int j = 0; j < nc; ++j)
        if (passive[j] && constrained[j] && s(j) <= 0.0) feasible = false;
      if (feasible) {
        z = s;
        break;
      }
      double alpha = 1.0;
      for (int j = 0; j < nc; ++j) {
        if (!(passive[j] && constrained[j] && s(j) <= 0.0)) continue;
        const double den = z(j) - s(j);
        if (den > 0.0) alpha = std::min(alpha, z(j) / den);
      }
      z += alpha * (s - z);
      for (int j = 0; j < nc; ++j) {
        if (passive[j] && constrained[j] && z(j) <= 1e-300) {
          passive[j] = false;
          z(j) = 0.0;
        }
      }
    }
    const double r = (g + G * z).norm();
    if (r < best_res) {
      best_res = r;
      best = z;
    }
  }
  return best;
}

}  // namespace

double max_relative_violation(const DenseStack& d, const Eigen::VectorXd& x, int p) {
  const DenseLevel& L = d.levels[static_cast<size_t>(p)];
  double worst = 0.0;
  for (int i = 0; i < L.C.rows(); ++i) {
    const LD v = violation(dot_ld(L.C.row(i), x), L.lo(i), L.hi(i));
    if (v == 0.0L) continue;
    const double bound = v > 0.0L ? L.hi(i) : L.lo(i);
    worst = std::max(worst, static_cast<double>(std::fabs(v) / (1.0L + std::fabs(bound))));
  }
  return worst;
}

void long_double_residuals(const DenseStack& d, const Eigen::VectorXd& x, std::vector<double>& v2,
                           std::vector<double>& w2, std::vector<double>& err) {
  const size_t L = d.levels.size();
  v2.assign(L, 0.0);
  w2.assign(L, 0.0);
  err.assign(L, 0.0);
  const LD eps = std::numeric_limits<double>::epsilon();
  for (size_t p = 0; p < L; ++p) {
    const DenseLevel& lev = d.levels[p];
    LD sv = 0.0L, sw = 0.0L, e = 0.0L;
    for (int i = 0; i < lev.A.rows(); ++i) {
      const LD r = dot_ld(lev.A.row(i), x) - lev.b(i);
      const LD size = absdot_ld(lev.A.row(i), x) + std::fabs(static_cast<LD>(lev.b(i)));
      sv += lev.we(i) * r * r;
      e += lev.we(i) * (size * size + std::fabs(r) * size);
    }
    for (int i = 0; i < lev.C.rows(); ++i) {
      const LD g = dot_ld(lev.C.row(i), x);
      const LD v = violation(g, lev.lo(i), lev.hi(i));
      // a row met in long double may be violated at rounding level in double: every row counts
      LD bound = 0.0L;
      if (finite_hi(lev.hi(i))) bound = std::fabs(static_cast<LD>(lev.hi(i)));
      if (finite_lo(lev.lo(i))) bound = std::max(bound, std::fabs(static_cast<LD>(lev.lo(i))));
      const LD size = absdot_ld(lev.C.row(i), x) + bound;
      sw += lev.wi(i) * v * v;
      e += lev.wi(i) * (size * size + std::fabs(v) * size);
    }
    v2[p] = static_cast<double>(sv);
    w2[p] = static_cast<double>(sw);
    err[p] = static_cast<double>(8.0L * eps * e * static_cast<LD>(x.size() + 2));
  }
}

namespace {

// One evaluation of the certificate. Rows of level p within the solver's feasibility band of a
// bound (|C_i x - bound| <= band (1 + |bound|) + 1e-13 |c||x|):
//   kExact: as they are; kDropBand: met (their bound moved onto x: no gradient term);
//   kBoundedBand: their bound moved by at most the band either way, so their term
//   wi v' c_i has v' between 0 and |v| + band: a column with a bounded multiplier.
enum class BandMode { kExact, kDropBand, kBoundedBand };
LevelCertificate certify(const DenseStack& d, const Eigen::VectorXd& x, int p, const CertificateOptions& opt,
                         BandMode mode) {
  LevelCertificate out;
  const int n = d.n;
  std::vector<LD> grad(static_cast<size_t>(n), 0.0L), scale(static_cast<size_t>(n), 0.0L);
  const DenseLevel& lev = d.levels[static_cast<size_t>(p)];
  for (int i = 0; i < lev.A.rows(); ++i) {
    const LD w = lev.we(i);
    if (w == 0.0L) continue;
    const LD r = dot_ld(lev.A.row(i), x) - lev.b(i);
    const LD size = absdot_ld(lev.A.row(i), x) + std::fabs(static_cast<LD>(lev.b(i)));
    for (int k = 0; k < n; ++k) {
      grad[k] += w * r * lev.A(i, k);
      scale[k] += w * std::fabs(static_cast<LD>(lev.A(i, k))) * size;
    }
  }
  // Columns of the normal cone of S_{p-1} at x (and, kBoundedBand, of level p's band rows).
  std::vector<Eigen::VectorXd> cols;
  std::vector<bool> constrained;
  std::vector<double> upper;  // multiplier limit (of the column as given), inf = none
  const double inf = std::numeric_limits<double>::infinity();
  for (int i = 0; i < lev.C.rows(); ++i) {
    const LD g = dot_ld(lev.C.row(i), x);
    const LD v = violation(g, lev.lo(i), lev.hi(i));
    const LD ax = absdot_ld(lev.C.row(i), x);
    bool in_band = false;
    for (int side = 0; side < 2 && mode != BandMode::kExact; ++side) {
      const double b = side == 0 ? lev.hi(i) : lev.lo(i);
      if (side == 0 ? !finite_hi(b) : !finite_lo(b)) continue;
      const LD tb = opt.band * (1.0L + std::fabs(static_cast<LD>(b))) + 1e-13L * (ax + std::fabs(static_cast<LD>(b)));
      if (std::fabs(g - b) > tb) continue;
      in_band = true;
      if (mode == BandMode::kBoundedBand) {
        cols.push_back(side == 0 ? Eigen::VectorXd(lev.C.row(i).transpose())
                                 : Eigen::VectorXd(-lev.C.row(i).transpose()));
        constrained.push_back(true);
        upper.push_back(static_cast<double>(lev.wi(i) * (std::fabs(v) + tb)));
      }
    }
    if (v == 0.0L || in_band) continue;
    const double bound = v > 0.0L ? lev.hi(i) : lev.lo(i);
    const LD size = ax + std::fabs(static_cast<LD>(bound));
    for (int k = 0; k < n; ++k) {
      grad[k] += lev.wi(i) * v * lev.C(i, k);
      scale[k] += lev.wi(i) * std::fabs(static_cast<LD>(lev.C(i, k))) * size;
    }
  }
  for (int q = 0; q < p; ++q) {
    const DenseLevel& h = d.levels[static_cast<size_t>(q)];
    for (int i = 0; i < h.A.rows(); ++i) {
      if (!(h.we(i) > 0.0)) continue;  // a zero-weight row does not count in its level
      cols.push_back(h.A.row(i).transpose());
      constrained.push_back(false);
      upper.push_back(inf);
      ++out.equalities;
    }
    for (int i = 0; i < h.C.rows(); ++i) {
      const LD g = dot_ld(h.C.row(i), x);
      const LD size = absdot_ld(h.C.row(i), x);
      const LD v = violation(g, h.lo(i), h.hi(i));
      const double bound = v > 0.0L ? h.hi(i) : h.lo(i);
      // the solver's rule (slack_fix_tolerance): a slack above fixed (1 + |bound|) makes the
      // row an equality for the levels below
      if (v != 0.0L && std::fabs(v) > opt.fixed * (1.0L + std::fabs(bound))) {
        cols.push_back(h.C.row(i).transpose());  // w* != 0: C_i x = C_i x* below its level
        constrained.push_back(false);
        upper.push_back(inf);
        ++out.equalities;
        continue;
      }
      if (finite_hi(h.hi(i)) && g >= h.hi(i) - opt.active * (1.0L + std::fabs(h.hi(i)) + size)) {
        cols.push_back(h.C.row(i).transpose());
        constrained.push_back(true);
        upper.push_back(inf);
        ++out.active;
      }
      if (finite_lo(h.lo(i)) && g <= h.lo(i) + opt.active * (1.0L + std::fabs(h.lo(i)) + size)) {
        cols.push_back(-h.C.row(i).transpose());
        constrained.push_back(true);
        upper.push_back(inf);
        ++out.active;
      }
    }
  }
  // Unit columns (the cone is the same): the rank decisions of the least squares must not
  // depend on the rows' scales, as the solver's are relative per row.
  std::vector<bool> keep_constrained;
  std::vector<Eigen::VectorXd> unit;
  std::vector<double> unit_upper;
  for (size_t c = 0; c < cols.size(); ++c) {
    const double nrm = cols[c].norm();
    if (!(nrm > 0.0) || !std::isfinite(nrm)) continue;
    unit.push_back(cols[c] / nrm);
    keep_constrained.push_back(constrained[c]);
    unit_upper.push_back(upper[c] * nrm);
  }
  constrained = keep_constrained;
  const int nc = static_cast<int>(unit.size());
  Eigen::MatrixXd G(n, nc);
  for (int c = 0; c < nc; ++c) G.col(c) = unit[static_cast<size_t>(c)];
  Eigen::VectorXd gd(n);
  for (int k = 0; k < n; ++k) gd(k) = static_cast<double>(grad[k]);
  // relative stationarity of the multipliers z (long double)
  auto relative = [&](const Eigen::VectorXd& z) {
    LD rmax = 0.0L, smax = 0.0L;
    for (int k = 0; k < n; ++k) {
      LD r = grad[k];
      LD sc = scale[k];
      for (int c = 0; c < nc; ++c) {
        const LD t = static_cast<LD>(G(k, c)) * static_cast<LD>(z(c));
        r += t;
        sc += std::fabs(t);
      }
      rmax = std::max(rmax, std::fabs(r));
      smax = std::max(smax, sc);
    }
    for (int c = 0; c < nc; ++c)  // a bounded multiplier beyond its limit: that part is residual
      if (z(c) > unit_upper[static_cast<size_t>(c)])
        rmax = std::max(rmax, static_cast<LD>(z(c) - unit_upper[static_cast<size_t>(c)]));
    if (!std::isfinite(static_cast<double>(rmax)) || !std::isfinite(static_cast<double>(smax)))
      return std::numeric_limits<double>::infinity();
    return smax > 0.0L ? static_cast<double>(rmax / smax) : 0.0;
  };
  out.stationarity = relative(nnls(G, gd, constrained));
  // Lawson-Hanson can stall on dependent columns: when it leaves a residual, every support of
  // the sign-constrained columns is tried (free columns always in; at most 2^14 least squares)
  int ncon = 0;
  for (int c = 0; c < nc; ++c) ncon += constrained[static_cast<size_t>(c)] ? 1 : 0;
  if (out.stationarity > 1e-10 && ncon <= 14) {
    std::vector<int> con;
    for (int c = 0; c < nc; ++c)
      if (constrained[static_cast<size_t>(c)]) con.push_back(c);
    for (long mask = 0; mask < (1L << ncon); ++mask) {
      std::vector<int> idx;
      for (int c = 0; c < nc; ++c)
        if (!constrained[static_cast<size_t>(c)]) idx.push_back(c);
      for (int b = 0; b < ncon; ++b)
        if (mask & (1L << b)) idx.push_back(con[static_cast<size_t>(b)]);
      Eigen::VectorXd z = Eigen::VectorXd::Zero(nc);
      if (!idx.empty()) {
        Eigen::MatrixXd Gp(n, static_cast<int>(idx.size()));
        for (size_t c = 0; c < idx.size(); ++c) Gp.col(static_cast<int>(c)) = G.col(idx[c]);
        Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod(Gp.rows(), Gp.cols());
        cod.setThreshold(1e-13);
        cod.compute(Gp);
        const Eigen::VectorXd sp = cod.solve(-gd);
        bool ok = true;
        for (size_t c = 0; c < idx.size(); ++c) {
          z(idx[c]) = sp(static_cast<int>(c));
          if (constrained[static_cast<size_t>(idx[c])] && z(idx[c]) < 0.0) ok = false;
        }
        if (!ok) continue;
      }
      out.stationarity = std::min(out.stationarity, relative(z));
      if (out.stationarity <= 1e-12) break;
    }
  }
  return out;
}

}  // namespace

LevelCertificate certify_level(const DenseStack& d, const Eigen::VectorXd& x, int p, const CertificateOptions& opt) {
  LevelCertificate best = certify(d, x, p, opt, BandMode::kExact);
  for (BandMode m : {BandMode::kDropBand, BandMode::kBoundedBand}) {
    if (best.stationarity <= 1e-12) break;
    const LevelCertificate c = certify(d, x, p, opt, m);
    if (c.stationarity < best.stationarity) best = c;
  }
  return best;
}

}  // namespace hqpctl::test
