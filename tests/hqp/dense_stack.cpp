#include "dense_stack.h"

#include <cmath>

namespace hqpctl::test {

int DenseStack::total_in() const {
  int s = 0;
  for (const auto& L : levels) s += static_cast<int>(L.C.rows());
  return s;
}
int DenseStack::total_eq() const {
  int s = 0;
  for (const auto& L : levels) s += static_cast<int>(L.A.rows());
  return s;
}

DenseLevel empty_level(int n) {
  DenseLevel L;
  L.A.resize(0, n);
  L.C.resize(0, n);
  return L;
}

namespace {
void append_row(Eigen::MatrixXd& M, const Eigen::RowVectorXd& r) {
  M.conservativeResize(M.rows() + 1, Eigen::NoChange);
  M.row(M.rows() - 1) = r;
}
void append(Eigen::VectorXd& v, double a) {
  v.conservativeResize(v.size() + 1);
  v(v.size() - 1) = a;
}
}  // namespace

void add_eq(DenseLevel& L, const Eigen::RowVectorXd& a, double b, double w) {
  append_row(L.A, a);
  append(L.b, b);
  append(L.we, w);
}

void add_in(DenseLevel& L, const Eigen::RowVectorXd& c, double lo, double hi, double w) {
  append_row(L.C, c);
  append(L.lo, lo);
  append(L.hi, hi);
  append(L.wi, w);
}

void dense_residuals(const DenseStack& d, const Eigen::VectorXd& x, std::vector<double>& v2, std::vector<double>& w2) {
  v2.assign(d.levels.size(), 0.0);
  w2.assign(d.levels.size(), 0.0);
  for (size_t p = 0; p < d.levels.size(); ++p) {
    const DenseLevel& L = d.levels[p];
    for (int i = 0; i < L.A.rows(); ++i) {
      const double r = L.A.row(i).dot(x) - L.b(i);
      v2[p] += L.we(i) * r * r;
    }
    for (int i = 0; i < L.C.rows(); ++i) {
      const double g = L.C.row(i).dot(x);
      double v = 0.0;
      if (L.hi(i) < 1e20 && g > L.hi(i)) v = g - L.hi(i);
      if (L.lo(i) > -1e20 && g < L.lo(i)) v = g - L.lo(i);
      w2[p] += L.wi(i) * v * v;
    }
  }
}

DenseStack random_stack(std::mt19937& rng, const RandomStackSpec& spec) {
  std::normal_distribution<double> N(0.0, 1.0);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  auto rint = [&](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); };
  auto randrow = [&](int n) {
    Eigen::RowVectorXd r(n);
    for (int j = 0; j < n; ++j) r(j) = N(rng);
    return r;
  };
  DenseStack d;
  d.n = spec.n;
  const int n = spec.n;
  Eigen::VectorXd x0(n);  // a point the feasible boxes are built around
  for (int j = 0; j < n; ++j) x0(j) = N(rng);
  std::vector<Eigen::RowVectorXd> earlier;  // all rows so far, for dependent rows
  const int infeasible_level = spec.infeasible ? rint(0, spec.levels - 1) : -1;
  for (int p = 0; p < spec.levels; ++p) {
    DenseLevel L = empty_level(n);
    const int me = rint(0, spec.max_eq);
    for (int i = 0; i < me; ++i) {
      Eigen::RowVectorXd a = randrow(n);
      double b = 2.0 * N(rng);  // random targets: levels conflict
      const double kind = U(rng);
      if (spec.rank_deficient && !earlier.empty() && kind < 0.25) {
        // duplicate (possibly scaled) of an earlier row, with its own (conflicting) target
        a = earlier[rint(0, static_cast<int>(earlier.size()) - 1)] * (U(rng) < 0.5 ? 1.0 : -2.0);
      } else if (spec.rank_deficient && earlier.size() >= 2 && kind < 0.45) {
        a.setZero();
        const int cnt = rint(2, std::min<int>(3, static_cast<int>(earlier.size())));
        for (int c = 0; c < cnt; ++c) a += N(rng) * earlier[rint(0, static_cast<int>(earlier.size()) - 1)];
        if (a.norm() < 1e-3) a = randrow(n);
        if (U(rng) < 0.5) b = a.dot(x0);  // consistent combination
      }
      const double w = spec.weights && U(rng) < 0.3 ? 0.1 + 3.0 * U(rng) : 1.0;
      add_eq(L, a, b, w);
      earlier.push_back(a);
    }
    const int mi = rint(0, spec.max_in);
    for (int i = 0; i < mi; ++i) {
      Eigen::RowVectorXd c = randrow(n);
      const double g = c.dot(x0);
      double lo = -1e20, hi = 1e20;
      const double kind = U(rng);
      if (spec.two_sided && kind < 0.35) {
        lo = g - 0.2 - U(rng);
        hi = g + 0.2 + U(rng);
      } else if (kind < 0.7) {
        hi = g + 0.3 * U(rng);
      } else {
        lo = g - 0.3 * U(rng);
      }
      const double w = spec.weights && U(rng) < 0.3 ? 0.2 + 2.0 * U(rng) : 1.0;
      add_in(L, c, lo, hi, w);
    }
    if (p == infeasible_level && L.C.rows() + 2 <= spec.max_in + 2) {
      // a contradictory pair: c x >= t + gap and c x <= t
      Eigen::RowVectorXd c = randrow(n);
      const double t = N(rng);
      add_in(L, c, t + 0.5 + U(rng), 1e20);
      const double sc = U(rng) < 0.5 ? 1.0 : 2.0;
      add_in(L, c * sc, -1e20, sc * t);
    }
    d.levels.push_back(L);
  }
  return d;
}

}  // namespace hqpctl::test
