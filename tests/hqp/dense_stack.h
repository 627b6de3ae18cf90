#pragma once
// Host-side (heap) description of a stack for tests: the same data goes to hqp::Stack and to
// the independent references.
#include <Eigen/Dense>
#include <random>
#include <vector>

#include "core/hqp/stack.h"

namespace hqpctl::test {

struct DenseLevel {
  Eigen::MatrixXd A;  // equality rows
  Eigen::VectorXd b;
  Eigen::VectorXd we;  // equality row weights
  Eigen::MatrixXd C;   // inequality rows lo <= C x <= hi
  Eigen::VectorXd lo, hi;
  Eigen::VectorXd wi;  // slack weights
};

struct DenseStack {
  int n = 0;
  std::vector<DenseLevel> levels;
  int total_in() const;
  int total_eq() const;
};

/// Empty level with n columns.
DenseLevel empty_level(int n);
void add_eq(DenseLevel& L, const Eigen::RowVectorXd& a, double b, double w = 1.0);
void add_in(DenseLevel& L, const Eigen::RowVectorXd& c, double lo, double hi, double w = 1.0);

template <typename T, int NX, int NL, int ME, int MI>
bool to_stack(const DenseStack& d, hqp::Stack<T, NX, NL, ME, MI>& s) {
  if (!s.reset(d.n)) return false;
  for (const DenseLevel& L : d.levels) {
    if (s.add_level() < 0) return false;
    for (int i = 0; i < L.A.rows(); ++i) {
      T* a = s.add_equality(T(L.b(i)), T(L.we(i)));
      if (a == nullptr) return false;
      for (int j = 0; j < d.n; ++j) a[j] = T(L.A(i, j));
    }
    for (int i = 0; i < L.C.rows(); ++i) {
      T* c = s.add_inequality(T(L.lo(i)), T(L.hi(i)), T(L.wi(i)));
      if (c == nullptr) return false;
      for (int j = 0; j < d.n; ++j) c[j] = T(L.C(i, j));
    }
  }
  return true;
}

template <typename T, int NX, int NL, int ME, int MI>
DenseStack from_stack(const hqp::Stack<T, NX, NL, ME, MI>& s) {
  DenseStack d;
  d.n = s.nx();
  const hqp::StackView<T> v = s.view();
  for (int p = 0; p < v.num_levels; ++p) {
    DenseLevel L = empty_level(d.n);
    for (int i = v.eq_begin[p]; i < v.eq_begin[p + 1]; ++i) {
      Eigen::RowVectorXd a(d.n);
      for (int j = 0; j < d.n; ++j) a(j) = double(v.A[i * v.lda + j]);
      add_eq(L, a, double(v.b[i]), double(v.eq_weight[i]));
    }
    for (int i = v.in_begin[p]; i < v.in_begin[p + 1]; ++i) {
      Eigen::RowVectorXd c(d.n);
      for (int j = 0; j < d.n; ++j) c(j) = double(v.C[i * v.ldc + j]);
      add_in(L, c, double(v.lo[i]), double(v.hi[i]), double(v.in_weight[i]));
    }
    d.levels.push_back(L);
  }
  return d;
}

/// Per-level |v|^2 and |w|^2 of x (weighted, as the solver reports them).
void dense_residuals(const DenseStack& d, const Eigen::VectorXd& x, std::vector<double>& v2, std::vector<double>& w2);

struct RandomStackSpec {
  int n = 6;
  int levels = 3;
  int max_eq = 4;              // per level
  int max_in = 3;              // per level
  bool rank_deficient = true;  // duplicate rows and combinations of earlier rows
  bool infeasible = true;      // contradictory inequality pairs at some level
  bool two_sided = true;
  bool weights = true;
};

/// A random stack of these kinds: conflicting levels (random targets),
/// duplicate and dependent rows, infeasible inequality pairs, feasible boxes around a point.
DenseStack random_stack(std::mt19937& rng, const RandomStackSpec& spec);

}  // namespace hqpctl::test
