#pragma once
// Reproducible random QP family shared by tests/qp and host_sim/bench/qp_bench (header only,
// no heap): minimize 1/2 x'Px + q'x s.t. l <= A x <= u with
//   P = M'M / n + 0.1 I (positive definite, condition ~ 10^2..10^3),
//   m_eq equality rows and m_ineq inequality rows (a mix of two-sided and one-sided, a few
//   duplicated rows and bound pairs, as a whole-body controller produces), all consistent with
//   a known feasible point x0, and q pulling the optimum outside the feasible set so that
//   a realistic number of rows is active.
// Drift (step > 0): q and the bounds move slowly (sinusoids of ~1e-2 relative amplitude),
// P and A stay fixed, as in a 1 kHz control loop.
#include <cmath>
#include <cstdint>

#include "core/qp/problem.h"

namespace hqpctl::test {

/// xorshift64* generator: same numbers on every platform and compiler.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : s_(seed * 0x9E3779B97F4A7C15ULL + 1) {}
  std::uint64_t next() {
    s_ ^= s_ >> 12;
    s_ ^= s_ << 25;
    s_ ^= s_ >> 27;
    return s_ * 0x2545F4914F6CDD1DULL;
  }
  /// Uniform in [-1, 1).
  double uniform() { return static_cast<double>(next() >> 11) * (2.0 / 9007199254740992.0) - 1.0; }

 private:
  std::uint64_t s_;
};

/// Base data of one random problem (double, any capacity) plus its drift parameters.
template <int NMax, int MMax>
struct RandomQp {
  int n = 0, m_ineq = 0, m_eq = 0;
  double P[NMax * NMax];
  double q0[NMax];
  double A[MMax * NMax];
  double l0[MMax];
  double u0[MMax];
  double phase[MMax + NMax];

  void generate(std::uint64_t seed, int n_, int m_ineq_, int m_eq_) {
    Rng g(seed);
    n = n_;
    m_ineq = m_ineq_;
    m_eq = m_eq_;
    double M[NMax * NMax];
    for (int i = 0; i < n * n; ++i) M[i] = g.uniform();
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        double s = 0.0;
        for (int k = 0; k < n; ++k) s += M[k * n + i] * M[k * n + j];
        P[i * NMax + j] = s / n + (i == j ? 0.1 : 0.0);
      }
    }
    double x0[NMax];
    double xt[NMax];
    for (int i = 0; i < n; ++i) {
      x0[i] = 0.5 * g.uniform();
      xt[i] = x0[i] + 3.0 * g.uniform();
    }
    for (int i = 0; i < n; ++i) {
      double s = 0.0;
      for (int j = 0; j < n; ++j) s += P[i * NMax + j] * xt[j];
      q0[i] = -s;
    }
    const int m = m_eq + m_ineq;
    for (int r = 0; r < m; ++r) {
      double* a = A + r * NMax;
      const bool duplicate = r > m_eq && (r % 17) == 0;  // an exact copy of the previous row
      for (int j = 0; j < n; ++j) a[j] = duplicate ? a[j - NMax] : g.uniform();
      double s = 0.0;
      for (int j = 0; j < n; ++j) s += a[j] * x0[j];
      if (r < m_eq) {
        l0[r] = u0[r] = s;
      } else {
        const int kind = static_cast<int>(g.next() % 3);
        const double lo = s - 0.1 - std::fabs(g.uniform());
        const double hi = s + 0.1 + std::fabs(g.uniform());
        l0[r] = kind == 2 ? -qp::kInfinity : lo;
        u0[r] = kind == 1 ? qp::kInfinity : hi;
      }
    }
    for (int i = 0; i < m + n; ++i) phase[i] = 3.14159 * g.uniform();
  }

  /// Writes the problem at drift step `step` (step 0 = base data) into prob.
  template <typename T, int PN, int PM>
  void write(qp::Problem<T, PN, PM>& prob, int step, bool write_matrices = true) const {
    const int m = m_eq + m_ineq;
    if (write_matrices) {
      prob.resize(n, m);
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) prob.P(i, j) = static_cast<T>(P[i * NMax + j]);
      for (int r = 0; r < m; ++r)
        for (int j = 0; j < n; ++j) prob.A(r, j) = static_cast<T>(A[r * NMax + j]);
    }
    const double w = 0.01 * step;  // slow: one period every ~600 steps
    for (int i = 0; i < n; ++i) {
      prob.q(i) = static_cast<T>(q0[i] * (1.0 + 0.02 * std::sin(w + phase[m + i])));
    }
    for (int r = 0; r < m; ++r) {
      const double shift = 0.02 * std::sin(w + phase[r]);
      const double lo = l0[r] <= -qp::kInfinity ? -qp::kInfinity : l0[r] + shift;
      const double hi = u0[r] >= qp::kInfinity ? qp::kInfinity : u0[r] + shift;
      prob.l(r) = static_cast<T>(lo);
      prob.u(r) = static_cast<T>(hi);
    }
  }
};

}  // namespace hqpctl::test
