#pragma once
// Independent KKT certificate for a QP result, computed in long double from the problem data
// (it does not reuse any solver quantity but x and y). Scaled residuals:
//   stationarity   max_i |(P x + q + A'y)_i| / (1 + |q_i| + sum_j |P_ij x_j| + sum_k |A_ki y_k|)
//                  (componentwise: a badly scaled variable cannot hide behind a large one)
//   primal         max bound violation of a_i x    / (1 + |bound|)           per row, max
//   dual           wrong-sign multiplier part      / (1 + |y|_inf)
//   complementarity |y_i| * gap to its bound        / ((1 + |y|_inf)(1 + |a_i x| + |bound|))
#include <cmath>

#include "core/qp/problem.h"

namespace hqpctl::test {

struct KktReport {
  long double stationarity = 0, primal = 0, dual = 0, complementarity = 0;
  bool finite = true;
  long double worst() const {
    long double w = stationarity;
    if (primal > w) w = primal;
    if (dual > w) w = dual;
    if (complementarity > w) w = complementarity;
    return w;
  }
};

template <typename T>
KktReport kkt_check(const qp::ProblemView<T>& p, const T* x, const T* y) {
  using LD = long double;
  KktReport r;
  const int n = p.n, m = p.m;
  for (int i = 0; i < n; ++i) r.finite = r.finite && std::isfinite(static_cast<double>(x[i]));
  for (int i = 0; i < m; ++i) r.finite = r.finite && std::isfinite(static_cast<double>(y[i]));
  if (!r.finite) return r;
  LD yn = 0;
  for (int i = 0; i < m; ++i) yn = std::fmax(yn, std::fabs(static_cast<LD>(y[i])));
  LD st = 0;
  for (int i = 0; i < n; ++i) {
    LD g = p.q[i], mag = 1 + std::fabs(static_cast<LD>(p.q[i]));
    for (int j = 0; j < n; ++j) {
      const LD t = static_cast<LD>(p.P[i * p.ldp + j]) * x[j];
      g += t;
      mag += std::fabs(t);
    }
    for (int k = 0; k < m; ++k) {
      const LD t = static_cast<LD>(p.A[k * p.lda + i]) * y[k];
      g += t;
      mag += std::fabs(t);
    }
    st = std::fmax(st, std::fabs(g) / mag);
  }
  r.stationarity = st;
  for (int k = 0; k < m; ++k) {
    LD s = 0;
    for (int j = 0; j < n; ++j) s += static_cast<LD>(p.A[k * p.lda + j]) * x[j];
    const LD l = p.l[k], u = p.u[k], yk = y[k];
    const bool lf = l > -qp::kInfinity, uf = u < qp::kInfinity;
    if (lf) r.primal = std::fmax(r.primal, (l - s) / (1 + std::fabs(l)));
    if (uf) r.primal = std::fmax(r.primal, (s - u) / (1 + std::fabs(u)));
    if (yk > 0) {
      if (!uf)
        r.dual = std::fmax(r.dual, yk / (1 + yn));
      else
        r.complementarity =
            std::fmax(r.complementarity, yk * std::fabs(s - u) / ((1 + yn) * (1 + std::fabs(s) + std::fabs(u))));
    } else if (yk < 0) {
      if (!lf)
        r.dual = std::fmax(r.dual, -yk / (1 + yn));
      else
        r.complementarity =
            std::fmax(r.complementarity, -yk * std::fabs(s - l) / ((1 + yn) * (1 + std::fabs(s) + std::fabs(l))));
    }
  }
  return r;
}

}  // namespace hqpctl::test
