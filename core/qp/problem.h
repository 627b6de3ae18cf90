#pragma once
// QP data:  minimize 1/2 x'Px + q'x  subject to  l <= A x <= u.
// A row with l == u is an equality; a bound with |value| >= kInfinity (1e20) is infinite.
// ProblemView is the size-erased form the algorithm takes; Problem<T, NMax, MMax> is
// fixed-capacity storage (no heap) with runtime sizes n <= NMax, m <= MMax.
#include <cstddef>

namespace hqpctl::qp {

/// Bounds at or beyond this magnitude are infinite (qpOASES / Maros-Meszaros convention).
inline constexpr double kInfinity = 1e20;

template <typename T>
struct ProblemView {
  int n = 0;             ///< variables
  int m = 0;             ///< constraint rows (may be 0)
  const T* P = nullptr;  ///< n x n, row-major, P[i * ldp + j]; symmetric (both halves read)
  int ldp = 0;           ///< leading dimension of P (>= n)
  const T* q = nullptr;  ///< n
  const T* A = nullptr;  ///< m x n, row-major, A[i * lda + j] (may be null if m == 0)
  int lda = 0;           ///< leading dimension of A (>= n)
  const T* l = nullptr;  ///< m lower bounds (-kInfinity or below = none)
  const T* u = nullptr;  ///< m upper bounds (+kInfinity or above = none)
};

template <typename T, int NMax, int MMax>
class Problem {
  static_assert(NMax > 0 && MMax > 0, "capacity must be positive");

 public:
  using Scalar = T;
  static constexpr int kMaxVariables = NMax;
  static constexpr int kMaxRows = MMax;

  Problem() { resize(0, 0); }

  /// Sets the active sizes and clears the data (P = 0, q = 0, A = 0, l = -inf, u = +inf).
  /// Returns false (and changes nothing) if n or m is negative or above capacity.
  bool resize(int n, int m) {
    if (n < 0 || m < 0 || n > NMax || m > MMax) return false;
    n_ = n;
    m_ = m;
    for (int i = 0; i < NMax * NMax; ++i) P_[i] = T(0);
    for (int i = 0; i < NMax; ++i) q_[i] = T(0);
    for (int i = 0; i < MMax * NMax; ++i) A_[i] = T(0);
    for (int i = 0; i < MMax; ++i) {
      l_[i] = T(-kInfinity);
      u_[i] = T(kInfinity);
    }
    return true;
  }

  int n() const { return n_; }
  int m() const { return m_; }

  T& P(int i, int j) { return P_[i * NMax + j]; }
  T P(int i, int j) const { return P_[i * NMax + j]; }
  T& q(int i) { return q_[i]; }
  T q(int i) const { return q_[i]; }
  T& A(int i, int j) { return A_[i * NMax + j]; }
  T A(int i, int j) const { return A_[i * NMax + j]; }
  T& l(int i) { return l_[i]; }
  T l(int i) const { return l_[i]; }
  T& u(int i) { return u_[i]; }
  T u(int i) const { return u_[i]; }

  /// Raw row-major storage (leading dimension NMax) for bulk writes.
  T* P_data() { return P_; }
  T* q_data() { return q_; }
  T* A_data() { return A_; }
  T* l_data() { return l_; }
  T* u_data() { return u_; }

  ProblemView<T> view() const {
    ProblemView<T> v;
    v.n = n_;
    v.m = m_;
    v.P = P_;
    v.ldp = NMax;
    v.q = q_;
    v.A = A_;
    v.lda = NMax;
    v.l = l_;
    v.u = u_;
    return v;
  }

 private:
  int n_ = 0;
  int m_ = 0;
  T P_[NMax * NMax];
  T q_[NMax];
  T A_[MMax * NMax];
  T l_[MMax];
  T u_[MMax];
};

}  // namespace hqpctl::qp
