#include "reference_hqp.h"

#include <cmath>
#include <limits>

namespace hqpctl::test {

namespace {

// Orthonormal basis of null(E) and a particular solution of E x = f from a full SVD.
bool solve_constraints(const Eigen::MatrixXd& E, const Eigen::VectorXd& f, int n, Eigen::VectorXd& x0,
                       Eigen::MatrixXd& N, double tol) {
  if (E.rows() == 0) {
    x0 = Eigen::VectorXd::Zero(n);
    N = Eigen::MatrixXd::Identity(n, n);
    return true;
  }
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(E, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::VectorXd& sv = svd.singularValues();
  int r = 0;
  for (int i = 0; i < sv.size(); ++i)
    if (sv(i) > 1e-9 * std::max(1e-300, E.norm())) ++r;
  const Eigen::MatrixXd& U = svd.matrixU();
  const Eigen::MatrixXd& V = svd.matrixV();
  Eigen::VectorXd c = U.leftCols(r).transpose() * f;
  for (int i = 0; i < r; ++i) c(i) /= sv(i);
  x0 = V.leftCols(r) * c;
  N = V.rightCols(n - r);
  const double res = (E * x0 - f).norm();
  return res <= tol * (1.0 + f.norm()) * 1e3;
}

}  // namespace

bool equality_constrained_ls(const Eigen::MatrixXd& G, const Eigen::VectorXd& h, const Eigen::MatrixXd& E,
                             const Eigen::VectorXd& f, Eigen::VectorXd& x, double tol) {
  const int n = static_cast<int>(G.cols());
  Eigen::VectorXd x0;
  Eigen::MatrixXd N;
  if (!solve_constraints(E, f, n, x0, N, tol)) return false;
  if (N.cols() == 0 || G.rows() == 0) {
    x = x0;
    return true;
  }
  const Eigen::MatrixXd GN = G * N;
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(GN, Eigen::ComputeThinU | Eigen::ComputeThinV);
  // truncated pseudo-inverse by hand (relative threshold 1e-9, as the solver's rank test)
  const Eigen::VectorXd& sv = svd.singularValues();
  Eigen::VectorXd c = svd.matrixU().transpose() * (h - G * x0);
  for (int i = 0; i < sv.size(); ++i) c(i) = sv(i) > 1e-9 * std::max(1e-300, G.norm()) ? c(i) / sv(i) : 0.0;
  const Eigen::VectorXd u = svd.matrixV() * c;
  x = x0 + N * u;
  return true;
}

ReferenceResult brute_force_hqp(const DenseStack& d) {
  ReferenceResult out;
  const int n = d.n;
  const int L = static_cast<int>(d.levels.size());
  out.v2.assign(L, 0.0);
  out.w2.assign(L, 0.0);
  // Constraints accumulated from solved levels.
  Eigen::MatrixXd Eh(0, n);  // A_j x = t_j
  Eigen::VectorXd fh(0);
  Eigen::MatrixXd Ch(0, n);  // lo' <= C_j x <= hi'
  Eigen::VectorXd loh(0), hih(0);
  Eigen::VectorXd xlast = Eigen::VectorXd::Zero(n);
  for (int p = 0; p < L; ++p) {
    const DenseLevel& lev = d.levels[p];
    const int mc = static_cast<int>(lev.C.rows());
    const int mh = static_cast<int>(Ch.rows());
    const int total = mc + mh;
    long combos = 1;
    for (int i = 0; i < total; ++i) combos *= 3;
    double best = std::numeric_limits<double>::infinity();
    Eigen::VectorXd best_x;
    std::vector<int> state(total);
    for (long c = 0; c < combos; ++c) {
      long cc = c;
      bool skip = false;
      for (int i = 0; i < total; ++i) {
        state[i] = static_cast<int>(cc % 3);  // 0 inside/inactive, 1 lower, 2 upper
        cc /= 3;
        const double lo = i < mc ? lev.lo(i) : loh(i - mc);
        const double hi = i < mc ? lev.hi(i) : hih(i - mc);
        if ((state[i] == 1 && lo <= -1e20) || (state[i] == 2 && hi >= 1e20)) skip = true;
      }
      if (skip) continue;
      // objective rows
      std::vector<Eigen::RowVectorXd> grows;
      std::vector<double> hv;
      for (int i = 0; i < lev.A.rows(); ++i) {
        const double s = std::sqrt(lev.we(i));
        grows.push_back(s * lev.A.row(i));
        hv.push_back(s * lev.b(i));
      }
      std::vector<Eigen::RowVectorXd> erows;
      std::vector<double> fv;
      for (int i = 0; i < Eh.rows(); ++i) {
        erows.push_back(Eh.row(i));
        fv.push_back(fh(i));
      }
      for (int i = 0; i < total; ++i) {
        if (state[i] == 0) continue;
        if (i < mc) {
          const double s = std::sqrt(lev.wi(i));
          grows.push_back(s * lev.C.row(i));
          hv.push_back(s * (state[i] == 1 ? lev.lo(i) : lev.hi(i)));
        } else {
          erows.push_back(Ch.row(i - mc));
          fv.push_back(state[i] == 1 ? loh(i - mc) : hih(i - mc));
        }
      }
      Eigen::MatrixXd G(grows.size(), n), E(erows.size(), n);
      Eigen::VectorXd h(hv.size()), f(fv.size());
      for (size_t i = 0; i < grows.size(); ++i) {
        G.row(i) = grows[i];
        h(i) = hv[i];
      }
      for (size_t i = 0; i < erows.size(); ++i) {
        E.row(i) = erows[i];
        f(i) = fv[i];
      }
      Eigen::VectorXd x;
      if (!equality_constrained_ls(G, h, E, f, x)) continue;
      // consistency of the guessed states
      bool ok = true;
      const double tol = 1e-9;
      for (int i = 0; i < total && ok; ++i) {
        const Eigen::RowVectorXd crow = i < mc ? Eigen::RowVectorXd(lev.C.row(i)) : Eigen::RowVectorXd(Ch.row(i - mc));
        const double lo = i < mc ? lev.lo(i) : loh(i - mc);
        const double hi = i < mc ? lev.hi(i) : hih(i - mc);
        const double g = crow.dot(x);
        const double tl = tol * (1.0 + std::fabs(lo)), th = tol * (1.0 + std::fabs(hi));
        if (i < mc) {
          if (state[i] == 0) ok = (lo <= -1e20 || g >= lo - tl) && (hi >= 1e20 || g <= hi + th);
          if (state[i] == 1) ok = g <= lo + tl;
          if (state[i] == 2) ok = g >= hi - th;
        } else {
          ok = (lo <= -1e20 || g >= lo - tl) && (hi >= 1e20 || g <= hi + th);
        }
      }
      if (!ok) continue;
      double obj = 0.0;
      for (int i = 0; i < lev.A.rows(); ++i) {
        const double r = lev.A.row(i).dot(x) - lev.b(i);
        obj += lev.we(i) * r * r;
      }
      for (int i = 0; i < mc; ++i) {
        const double g = lev.C.row(i).dot(x);
        double v = 0.0;
        if (lev.hi(i) < 1e20 && g > lev.hi(i)) v = g - lev.hi(i);
        if (lev.lo(i) > -1e20 && g < lev.lo(i)) v = g - lev.lo(i);
        obj += lev.wi(i) * v * v;
      }
      if (obj < best) {
        best = obj;
        best_x = x;
      }
    }
    if (!std::isfinite(best)) return out;  // should not happen: the previous x is feasible
    xlast = best_x;
    double v2 = 0.0, w2 = 0.0;
    for (int i = 0; i < lev.A.rows(); ++i) {
      const double r = lev.A.row(i).dot(xlast) - lev.b(i);
      v2 += lev.we(i) * r * r;
    }
    // impose this level's optimal residuals on the lower levels (rows of weight 0 do not
    // count in their level, so they constrain nothing)
    for (int i = 0; i < lev.A.rows(); ++i) {
      if (!(lev.we(i) > 0.0)) continue;
      Eh.conservativeResize(Eh.rows() + 1, Eigen::NoChange);
      Eh.row(Eh.rows() - 1) = lev.A.row(i);
      fh.conservativeResize(fh.size() + 1);
      fh(fh.size() - 1) = lev.A.row(i).dot(xlast);
    }
    for (int i = 0; i < mc; ++i) {
      const double g = lev.C.row(i).dot(xlast);
      double lo = lev.lo(i), hi = lev.hi(i);
      double v = 0.0;
      if (hi < 1e20 && g > hi) v = g - hi;
      if (lo > -1e20 && g < lo) v = g - lo;
      w2 += lev.wi(i) * v * v;
      if (v > 0) hi = g;
      if (v < 0) lo = g;
      Ch.conservativeResize(Ch.rows() + 1, Eigen::NoChange);
      Ch.row(Ch.rows() - 1) = lev.C.row(i);
      loh.conservativeResize(loh.size() + 1);
      hih.conservativeResize(hih.size() + 1);
      loh(loh.size() - 1) = lo;
      hih(hih.size() - 1) = hi;
    }
    out.v2[p] = v2;
    out.w2[p] = w2;
  }
  out.x = xlast;
  out.ok = true;
  return out;
}

}  // namespace hqpctl::test
