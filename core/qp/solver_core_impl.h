// Goldfarb-Idnani dual active-set QP (Math. Programming 27, 1983), size-erased, no heap.
//
// Notation. Working set W: k rows, each used as one signed inequality n_j'x >= b_j with
// n_j = sign * a_row, b_j = sign * bound (sign +1: lower bound l, -1: upper bound u).
// Factor: J = L^-T Q with P = L L' (or P + rho I), so J'PJ = I, and J'N = [R; 0] with R upper
// triangular k x k. J1 = first k columns of J, J2 = the rest (a P-orthonormal basis of the
// null space of N'). The iterate (x, u) always solves the equality-constrained problem on W
// with u_j >= 0 for inequality members (dual feasible); each step adds the most violated row
// (full step) or drops a blocking member (partial step); the dual objective never decreases.
//
// Storage: J and R column-major with leading dimension n_max; during factorization R's
// storage holds L row-major. A is read row-major from the problem view.
//
// The definitions of SolverCore<T>, included by solver_core.cpp (the baseline copy and the
// explicit instantiations) and, on x86-64 hosts, by solver_core_avx2.cpp (the AVX2 copy of the
// algorithm members, I = 1). Nothing else includes this file.
#pragma once
#include "core/qp/solver_core.h"

#include "core/linalg/kernels.h"

#include <cmath>
#include <cstring>
#include <limits>

namespace hqpctl::qp {
namespace {

using linalg::axpy;
using linalg::dot;
using linalg::fast_hypot;

template <typename T>
inline T tabs(T v) {
  return v < T(0) ? -v : v;
}

template <typename T>
inline bool finite(T v) {
  return std::isfinite(v);
}

template <typename T>
inline T tmax(T a, T b) {
  return a > b ? a : b;
}

/// Smallest tolerances a scalar can honour (an Options value below them is raised).
template <typename T>
struct Floor;
template <>
struct Floor<double> {
  static constexpr double primal = 1e-13;
  static constexpr double dual = 1e-15;
  static constexpr double dep = 1e-13;
  static constexpr double stat = 1e-14;
  static constexpr double pivot = 1e-14;
  static constexpr double rho = 1e-12;
  static constexpr double r_tiny = 1e-14;
};
template <>
struct Floor<float> {
  static constexpr double primal = 1e-5;
  static constexpr double dual = 1e-6;
  static constexpr double dep = 1e-5;
  static constexpr double stat = 1e-5;
  static constexpr double pivot = 1e-4;
  static constexpr double rho = 1e-3;
  static constexpr double r_tiny = 1e-6;
};

inline double dmax(double a, double b) { return a > b ? a : b; }

template <typename T>
inline bool lower_finite(T l) {
  return l > T(-kInfinity);
}
template <typename T>
inline bool upper_finite(T u) {
  return u < T(kInfinity);
}

}  // namespace

// ------------------------------------------------------------------------------------------
// Input validation
// ------------------------------------------------------------------------------------------
template <typename T>
Status SolverCore<T>::validate(const ProblemView<T>& p) const {
  if (p.n <= 0 || p.n > w_.n_max || p.m < 0 || p.m > w_.m_max) return Status::kInvalidInput;
  if (p.P == nullptr || p.q == nullptr || p.ldp < p.n) return Status::kInvalidInput;
  if (p.m > 0 && (p.A == nullptr || p.l == nullptr || p.u == nullptr || p.lda < p.n)) {
    return Status::kInvalidInput;
  }
  for (int i = 0; i < p.n; ++i) {
    if (!finite(p.q[i])) return Status::kInvalidInput;
  }
  for (int i = 0; i < p.m; ++i) {
    const T l = p.l[i];
    const T u = p.u[i];
    if (std::isnan(l) || std::isnan(u)) return Status::kInvalidInput;
    if (l >= T(kInfinity) || u <= T(-kInfinity)) return Status::kInvalidInput;  // empty row
    if (l > u) return Status::kInvalidInput;
  }
  return Status::kOptimal;
}

// Finiteness of P: the sum of (P_ij - P_ij) is 0 exactly when every entry is finite (Inf - Inf
// and NaN give NaN), a branch-free reduction. Called only when factorize() fails: a Cholesky
// of P (+ D) that succeeds proves P finite (a NaN or Inf entry reaches a pivot of its row as
// NaN or -Inf, and every pivot test rejects those), so a valid P is never read twice.
template <typename T>
bool SolverCore<T>::p_finite(const ProblemView<T>& p) const {
  for (int i = 0; i < p.n; ++i) {
    const T* row = p.P + static_cast<long>(i) * p.ldp;
    T z0 = T(0), z1 = T(0);
    int j = 0;
    for (; j + 2 <= p.n; j += 2) {
      z0 += row[j] - row[j];
      z1 += row[j + 1] - row[j + 1];
    }
    for (; j < p.n; ++j) z0 += row[j] - row[j];
    if (!(z0 + z1 == T(0))) return false;
  }
  return true;
}

// Finiteness of A, fused with the row norms |a_i|_2 (both read every entry once; a separate
// entry-by-entry test cost as much as the norms): a finite sum of squares proves the row
// finite; only a non-finite one (a NaN/Inf entry, or squares overflowing above ~1e154) is
// looked at entry by entry, and a finite row whose squares overflow gets the scaled norm.
// (P's finiteness: see p_finite.)
template <typename T>
template <int I>
Status SolverCore<T>::check_matrices_and_row_norms(const ProblemView<T>& p) {
  for (int i = 0; i < p.m; ++i) {
    const T* a = p.A + static_cast<long>(i) * p.lda;
    const T ss = dot(a, a, p.n);
    if (finite(ss)) {
      w_.row_norm[i] = std::sqrt(ss);
      continue;
    }
    for (int j = 0; j < p.n; ++j) {
      if (!finite(a[j])) return Status::kInvalidInput;
    }
    w_.row_norm[i] = linalg::scaled_norm2(a, p.n);
  }
  return Status::kOptimal;
}

// ------------------------------------------------------------------------------------------
// Factorization: P (+ rho I) = L L', J = L^-T. Chooses direct or proximal mode.
// ------------------------------------------------------------------------------------------
template <typename T>
template <int I>
Status SolverCore<T>::factorize(const ProblemView<T>& p, const Options& opt, const Tols& t,
                                int prox_level) {
  const int n = p.n;
  const int ld = w_.n_max;
  T* L = w_.R;  // row-major lower triangle: L(i, j) = L[i * ld + j], j <= i
  T scale_p = T(0);
  for (int i = 0; i < n; ++i) scale_p = tmax(scale_p, tabs(p.P[static_cast<long>(i) * p.ldp + i]));

  // Cholesky of sym(P) + diag(shift). A pivot must exceed rel * (P_jj + shift_j) (column j is
  // not numerically dependent on the earlier ones; relative to its own diagonal, so a
  // diagonally badly scaled but well-conditioned P still counts as definite) and abs_j.
  // Diagonal P (the identity Hessians of the HQP's feasibility QPs, bound-only problems): the
  // factor is diagonal too, so the O(n^3) Cholesky and inverse reduce to O(n) with the same
  // pivot tests. Bit-identical to the general path (which would only subtract and divide zeros).
  bool diag_p = true;
  for (int i = 0; i < n && diag_p; ++i) {
    const T* Pi = p.P + static_cast<long>(i) * p.ldp;
    for (int j = 0; j < n; ++j) {
      if (j != i && Pi[j] != T(0)) {
        diag_p = false;
        break;
      }
    }
  }
  auto cholesky = [&](const T* shift, T rel, T abs_min, T abs_rel_shift) -> bool {
    if (diag_p) {
      for (int j = 0; j < n; ++j) {
        const T sh = shift != nullptr ? shift[j] : T(0);
        const T v = p.P[static_cast<long>(j) * p.ldp + j] + sh;
        if (!(v > abs_min) || !(v > rel * v) || !(v > abs_rel_shift * sh)) return false;
        L[static_cast<long>(j) * ld + j] = std::sqrt(v);
      }
      return true;
    }
    // symmetrized entry (P is read as (P + P') / 2)
    auto sym = [&](int i, int j) {
      return T(0.5) * (p.P[static_cast<long>(i) * p.ldp + j] + p.P[static_cast<long>(j) * p.ldp + i]);
    };
    for (int j = 0; j < n; ++j) {
      T* Lj = L + static_cast<long>(j) * ld;
      const T sh = shift != nullptr ? shift[j] : T(0);
      const T diag = sym(j, j) + sh;
      const T piv = diag - dot(Lj, Lj, j);
      if (!(piv > abs_min) || !(piv > rel * diag) || !(piv > abs_rel_shift * sh)) return false;
      Lj[j] = std::sqrt(piv);
      const T inv_ljj = T(1) / Lj[j];  // a multiply per entry below
      int i = j + 1;
      for (; i + 1 < n; i += 2) {  // two rows per pass over L_j (the dots are short)
        T* Li = L + static_cast<long>(i) * ld;
        T* Li1 = Li + ld;
        T s0, s1;
        linalg::dot_two(Li, Li1, Lj, j, s0, s1);
        Li[j] = (sym(i, j) - s0) * inv_ljj;
        Li1[j] = (sym(i + 1, j) - s1) * inv_ljj;
      }
      if (i < n) {
        T* Li = L + static_cast<long>(i) * ld;
        Li[j] = (sym(i, j) - dot(Li, Lj, j)) * inv_ljj;
      }
    }
    return true;
  };

  bool direct = false;
  if (!opt.force_proximal && prox_level == 0 && scale_p > T(0)) {
    const T rel = t.pivot_rel;
    direct = cholesky(nullptr, rel, T(Floor<T>::pivot) * scale_p, T(0));
  }
  if (direct) {
    prox_ = false;
  } else {
    // Proximal weights D = rho * diag(max(P_jj, ...)): uniform rho in Jacobi-scaled variables,
    // so a variable with small curvature converges as fast as one with large curvature.
    // Columns with (numerically) zero curvature, P_jj < 1e-10 max(1, max P_ii), get the
    // uniform weight rho * max(1, max P_ii) (LP-like variables: large prox steps, finite
    // termination of the proximal method on polyhedral problems).
    // prox_level > 1: the proximal loop stalled on a fixed working set; each level divides
    // rho by 100 (down to the scalar's floor), see solve().
    double rho_d = dmax(opt.prox_rho, Floor<T>::rho);
    for (int lv = 1; lv < prox_level; ++lv) rho_d = dmax(rho_d * 1e-2, Floor<T>::rho);
    const T rho = T(rho_d);
    const T big = tmax(scale_p, T(1));
    for (int j = 0; j < n; ++j) {
      const T pjj = p.P[static_cast<long>(j) * p.ldp + j];
      w_.prox_d[j] = rho * (!uniform_prox_ && pjj >= T(1e-10) * big ? pjj : big);
    }
    // PSD P: every pivot of P + D is >= the matching d_j (D^-1/2 (P + D) D^-1/2 = I + PSD has
    // pivots >= 1); a pivot below d_j / 2 proves P has a clearly negative direction.
    if (!cholesky(w_.prox_d, T(0), T(0), T(0.5))) {
      factor_valid_ = false;
      return Status::kNonconvex;
    }
    prox_ = true;
  }
  // J = L^-T, column by column: L' J_j = e_j (upper-triangular back substitution, using
  // rows of L, which are contiguous). The n reciprocals of diag(L) are formed once: a division
  // per entry sat in the substitution's dependency chain (n^2/2 of them).
  T* inv_diag = w_.tmp;
  for (int j = 0; j < n; ++j) inv_diag[j] = T(1) / L[static_cast<long>(j) * ld + j];
  // Column j: y(j) = 1 / L_jj sets y(0..j-1) = -y(j) L(j, 0..j-1) (no zeroing pass), then the
  // substitution two rows of L at a time (one pass over y per two).
  // J is upper triangular: its lower part is zeroed once, in one block (columns 0..n-1 are
  // contiguous with stride ld), instead of a short fill per column.
  std::memset(w_.J, 0, sizeof(T) * static_cast<size_t>(ld) * static_cast<size_t>(n));
  for (int j = 0; j < n; ++j) {
    T* y = w_.J + static_cast<long>(j) * ld;
    const T yj = inv_diag[j];
    y[j] = yj;
    if (diag_p) continue;
    const T* Lj = L + static_cast<long>(j) * ld;
    for (int i = 0; i < j; ++i) y[i] = -yj * Lj[i];
    int pp = j - 1;
    for (; pp >= 1; pp -= 2) {
      const T* Lp = L + static_cast<long>(pp) * ld;
      const T* Lq = Lp - ld;
      y[pp] *= inv_diag[pp];
      y[pp - 1] = (y[pp - 1] - y[pp] * Lp[pp - 1]) * inv_diag[pp - 1];
      linalg::axpy2(-y[pp], Lp, -y[pp - 1], Lq, y, pp - 1);
    }
    if (pp == 0) y[0] *= inv_diag[0];
  }
  factor_valid_ = true;
  return Status::kOptimal;
}

// ------------------------------------------------------------------------------------------
// Working-set updates (Givens rotations)
// ------------------------------------------------------------------------------------------
template <typename T>
T SolverCore<T>::bound_of(const ProblemView<T>& p, int row, int sign) const {
  return sign > 0 ? p.l[row] : -p.u[row];
}

template <typename T>
template <int I>
void SolverCore<T>::normal_times_J(const ProblemView<T>& p, int row, int sign) {
  const int n = p.n;
  const int ld = w_.n_max;
  const T* a = p.A + static_cast<long>(row) * p.lda;
  const T sg = sign > 0 ? T(1) : T(-1);
  for (int j = 0; j < n; ++j) w_.d[j] = sg * dot(w_.J + static_cast<long>(j) * ld, a, n);
}

// One Householder reflection of columns k..n-1 of J makes d(k+1..n-1) = 0 and d(k) >= 0
// (J stays P-orthonormal, J1 and R are untouched). Afterwards the primal step direction
// J2 d2 is simply d(k) * J(:, k). Only columns with d(j) != 0 are touched: after a drop, d2
// has two nonzeros and this costs O(n). Returns d(k) = |d2|.
template <typename T>
template <int I>
T SolverCore<T>::collapse_d2() {
  const int n = n_;
  const int k = k_;
  const int ld = w_.n_max;
  T* d = w_.d;
  if (k >= n) return T(0);
  // one pass over d(k..n-1): its norm, its nonzeros after d(k) (after an add all, after a
  // drop two), and the copy into v
  T* v = w_.tmp;
  T nrm2 = d[k] * d[k];
  int nnz = 0;
  for (int j = k + 1; j < n; ++j) {
    const T dj = d[j];
    nrm2 += dj * dj;
    nnz += dj != T(0) ? 1 : 0;
    v[j] = dj;
  }
  if (nnz > 0 && nrm2 > T(0)) {
    const T nrm = std::sqrt(nrm2);
    const T alpha = d[k] >= T(0) ? nrm : -nrm;  // v = d2 + alpha e1: no cancellation
    T* wv = w_.z;
    v[k] = d[k] + alpha;
    const T vtv = v[k] * v[k] + (nrm2 - d[k] * d[k]);
    const T beta = T(2) / vtv;
    auto col = [&](int j) { return w_.J + static_cast<long>(j) * ld; };
    if (nnz == n - k - 1) {  // v[k] != 0: |v[k]| >= nrm > 0
      // dense v (the common case): consecutive column pairs, no zero tests
      int j = k;
      const T* c0 = col(j);
      if (((n - k) & 1) != 0) {  // wv is set by the first column(s), not zeroed first
        for (int i = 0; i < n; ++i) wv[i] = v[j] * c0[i];
        ++j;
      } else {
        const T* c1 = col(j + 1);
        for (int i = 0; i < n; ++i) wv[i] = v[j] * c0[i] + v[j + 1] * c1[i];
        j += 2;
      }
      for (; j < n; j += 2) linalg::axpy2(v[j], col(j), v[j + 1], col(j + 1), wv, n);
      j = k;
      if (((n - k) & 1) != 0) {
        axpy(-beta * v[j], wv, col(j), n);
        ++j;
      }
      for (; j < n; j += 2) linalg::axpy_two(-beta * v[j], -beta * v[j + 1], wv, col(j), col(j + 1), n);
    } else {
      for (int i = 0; i < n; ++i) wv[i] = T(0);
      int pend = -1;  // nonzero columns in pairs: one pass over wv per two columns
      for (int j = k; j < n; ++j) {
        if (v[j] == T(0)) continue;
        if (pend < 0) {
          pend = j;
          continue;
        }
        linalg::axpy2(v[pend], col(pend), v[j], col(j), wv, n);
        pend = -1;
      }
      if (pend >= 0) axpy(v[pend], col(pend), wv, n);
      pend = -1;  // the update, also in pairs of columns (one pass over wv per two)
      for (int j = k; j < n; ++j) {
        if (v[j] == T(0)) continue;
        if (pend < 0) {
          pend = j;
          continue;
        }
        linalg::axpy_two(-beta * v[pend], -beta * v[j], wv, col(pend), col(j), n);
        pend = -1;
      }
      if (pend >= 0) axpy(-beta * v[pend], wv, col(pend), n);
    }
    d[k] = -alpha;
    for (int j = k + 1; j < n; ++j) d[j] = T(0);
  }
  if (d[k] < T(0)) {  // keep diag(R) positive
    d[k] = -d[k];
    T* ck = w_.J + static_cast<long>(k) * ld;
    for (int i = 0; i < n; ++i) ck[i] = -ck[i];
  }
  return d[k];
}

// Appends a row after collapse_d2(): R's new column is d(0..k).
template <typename T>
template <int I>
bool SolverCore<T>::add_to_working_set(int row, int sign, bool eq) {
  if (k_ >= n_) return false;
  T* Rk = w_.R + static_cast<long>(k_) * w_.n_max;
  for (int i = 0; i <= k_; ++i) Rk[i] = w_.d[i];
  w_.rinv[k_] = T(1) / Rk[k_];
  w_.ws_row[k_] = row;
  w_.ws_sign[k_] = static_cast<std::int8_t>(sign);
  w_.ws_eq[k_] = eq ? 1 : 0;
  w_.ws_pos[row] = k_;
  ++k_;
  return true;
}

template <typename T>
template <int I>
void SolverCore<T>::drop_from_working_set(int pos) {
  const int n = n_;
  const int ld = w_.n_max;
  T* R = w_.R;
  w_.ws_pos[w_.ws_row[pos]] = -1;
  // Remove column pos: shift the later columns (and members) left.
  for (int j = pos; j < k_ - 1; ++j) {
    T* dst = R + static_cast<long>(j) * ld;
    const T* src = R + static_cast<long>(j + 1) * ld;
    for (int i = 0; i <= j + 1; ++i) dst[i] = src[i];
    w_.ws_row[j] = w_.ws_row[j + 1];
    w_.ws_sign[j] = w_.ws_sign[j + 1];
    w_.ws_eq[j] = w_.ws_eq[j + 1];
    w_.u[j] = w_.u[j + 1];
    w_.ws_pos[w_.ws_row[j]] = j;
  }
  // R is now upper Hessenberg in columns pos..k-2: rotate rows (j, j+1) back to triangular,
  // applying the same rotation to columns j, j+1 of J.
  for (int j = pos; j < k_ - 1; ++j) {
    T* Rj = R + static_cast<long>(j) * ld;
    const T a = Rj[j];
    const T b = Rj[j + 1];
    if (b == T(0)) continue;
    const T h = fast_hypot(a, b);
    const T c = a / h;
    const T s = b / h;
    Rj[j] = h;
    Rj[j + 1] = T(0);
    for (int col = j + 1; col < k_ - 1; ++col) {
      T* Rc = R + static_cast<long>(col) * ld;
      const T x0 = Rc[j];
      const T x1 = Rc[j + 1];
      Rc[j] = c * x0 + s * x1;
      Rc[j + 1] = c * x1 - s * x0;
    }
    T* c0 = w_.J + static_cast<long>(j) * ld;
    T* c1 = w_.J + static_cast<long>(j + 1) * ld;
    for (int i = 0; i < n; ++i) {
      const T x0 = c0[i];
      const T x1 = c1[i];
      c0[i] = c * x0 + s * x1;
      c1[i] = c * x1 - s * x0;
    }
    // keep d = J' n_p of a row being added valid through the drop (J' rotated the same way)
    const T d0 = w_.d[j];
    const T d1 = w_.d[j + 1];
    w_.d[j] = c * d0 + s * d1;
    w_.d[j + 1] = c * d1 - s * d0;
  }
  --k_;
  // diagonal entries pos..k-1 moved (shift and rotations): refresh their reciprocals
  // (independent divisions, off the substitutions' dependency chains)
  for (int j = pos; j < k_; ++j) w_.rinv[j] = T(1) / R[static_cast<long>(j) * ld + j];
}

// x = J1 R^-T b - J2 J2' q,  u = R^-1 (R^-T b + J1' q): the minimizer with W active.
template <typename T>
template <int I>
void SolverCore<T>::recompute_primal_dual(const ProblemView<T>& p, const T* q_eff) {
  const int n = n_;
  const int k = k_;
  const int ld = w_.n_max;
  T* c = w_.tmp;
  T* v = w_.r;
  for (int j = 0; j < n; ++j) c[j] = dot(w_.J + static_cast<long>(j) * ld, q_eff, n);
  for (int i = 0; i < k; ++i) {  // R' v = b (forward substitution, columns of R contiguous)
    const T* Ri = w_.R + static_cast<long>(i) * ld;
    const T b = bound_of(p, w_.ws_row[i], w_.ws_sign[i]);
    v[i] = (b - dot(Ri, v, i)) * w_.rinv[i];
  }
  T* x = w_.x;
  for (int i = 0; i < n; ++i) x[i] = T(0);
  for (int j = 0; j < k; ++j) axpy(v[j], w_.J + static_cast<long>(j) * ld, x, n);
  for (int j = k; j < n; ++j) axpy(-c[j], w_.J + static_cast<long>(j) * ld, x, n);
  T* u = w_.u;
  for (int i = 0; i < k; ++i) u[i] = v[i] + c[i];
  for (int j = k - 1; j >= 0; --j) {  // R u = v + c1 (column-oriented back substitution)
    const T* Rj = w_.R + static_cast<long>(j) * ld;
    u[j] *= w_.rinv[j];
    axpy(-u[j], Rj, u, j);
  }
}

template <typename T>
template <int I>
bool SolverCore<T>::drop_negative_multipliers(const ProblemView<T>& p, const T* q_eff, T tol) {
  bool dropped = false;
  // Each round drops the most negative inequality multiplier and recomputes: at most k rounds.
  for (;;) {
    T umax = T(0);
    for (int j = 0; j < k_; ++j) umax = tmax(umax, tabs(w_.u[j]));
    const T thr = -tol * (T(1) + umax);
    int worst = -1;
    T wv = thr;
    for (int j = 0; j < k_; ++j) {
      if (!w_.ws_eq[j] && w_.u[j] < wv) {
        wv = w_.u[j];
        worst = j;
      }
    }
    if (worst < 0) break;
    drop_from_working_set<I>(worst);
    ++iterations_;  // a working-set change like any other (bounded by k per call)
    recompute_primal_dual<I>(p, q_eff);
    dropped = true;
  }
  for (int j = 0; j < k_; ++j) {
    if (!w_.ws_eq[j] && w_.u[j] < T(0)) w_.u[j] = T(0);
  }
  return dropped;
}

// ------------------------------------------------------------------------------------------
// The dual active-set iterations from a dual-feasible (x, u, W).
// ------------------------------------------------------------------------------------------
template <typename T>
template <int I>
Status SolverCore<T>::run_active_set(const ProblemView<T>& p, const T* q_eff, const Tols& t,
                                     int budget) {
  (void)q_eff;
  const int n = n_;
  const int m = m_;
  const int ld = w_.n_max;
  T* x = w_.x;
  T* s = w_.s;
  T* d = w_.d;
  T* r = w_.r;
  T* u = w_.u;
  const T inf = T(kInfinity);
  const T ratio_slack = T(1) + T(8) * std::numeric_limits<T>::epsilon();
  s_fresh_ = false;
  // Equality rows never leave W and each is taken at most once per call (added, or marked
  // redundant / tolerated): the scan for the next one resumes where the last one stopped.
  int eq_scan = 0;
  // Partial pricing: a full pass keeps its kCand most violated rows (by score) besides the
  // one it adds; the next selections re-test only those (one exact dot product each) and add
  // the most violated still violated, until none is left; only then a full pass again. Any
  // violated row is a valid Goldfarb-Idnani step (the dual objective still rises strictly);
  // the full pass, O(mn), was the largest cost of an iteration. Optimality is declared only
  // by a full pass that finds nothing.
  constexpr int kCand = 2;
  int cand[kCand];
  int ncand = 0;
  for (;;) {
    // --- select the row to add -----------------------------------------------------------
    // Rounding level of a slack: a'x carries an error of ~eps |a| |x|; far from the origin
    // (a proximal step on an LP column can be ~|q| / rho) that exceeds any fixed tolerance.
    T noise = T(0);
    {
      const T xn = std::sqrt(dot(x, x, n));
      noise = T(16) * std::numeric_limits<T>::epsilon() * xn;
    }
    int pr = -1;
    int sign = 0;
    for (int i = eq_scan; i < m; ++i) {  // equality rows first (as quadprog)
      if (w_.ws_pos[i] == -1 && p.l[i] == p.u[i] && w_.row_norm[i] > T(0)) {
        pr = i;
        // only this row's slack is needed (a cold start adds all equalities this way, without
        // the O(mn) pass over every row)
        s[i] = dot(p.A + static_cast<long>(i) * p.lda, x, n);
        sign = s[i] > p.l[i] ? -1 : 1;
        break;
      }
    }
    eq_scan = pr >= 0 ? pr + 1 : m;  // none left outside W: no more scans in this call
    if (pr < 0 && ncand > 0) {
      T best = T(0);
      int bi = -1;
      for (int c = 0; c < ncand; ++c) {
        const int i = cand[c];
        if (w_.ws_pos[i] != -1) continue;  // added meanwhile, or marked redundant/tolerated
        const T si = dot(p.A + static_cast<long>(i) * p.lda, x, n);
        s[i] = si;
        const T nrm = w_.row_norm[i];
        const T l = p.l[i];
        const T uu = p.u[i];
        if (lower_finite(l)) {
          const T v = l - si;
          if (v > best * nrm && v > t.primal * (T(1) + tabs(l)) + noise * nrm) {
            best = v / nrm;
            pr = i;
            sign = 1;
            bi = c;
          }
        }
        if (upper_finite(uu)) {
          const T v = si - uu;
          if (v > best * nrm && v > t.primal * (T(1) + tabs(uu)) + noise * nrm) {
            best = v / nrm;
            pr = i;
            sign = -1;
            bi = c;
          }
        }
      }
      if (bi >= 0) {
        cand[bi] = cand[--ncand];  // taken; the others stay candidates
      } else {
        ncand = 0;  // none still violated: a full pass
      }
    }
    if (pr < 0) {
      // candidates of this pass: the violated rows with the largest scores, other than pr
      T cscore[kCand];
      ncand = 0;
      T cmin = T(0);  // smallest score kept (valid when ncand == kCand)
      auto keep = [&](int i, T score) {
        if (ncand < kCand) {
          cand[ncand] = i;
          cscore[ncand++] = score;
        } else if (score > cmin) {
          int w = 0;
          for (int c = 1; c < kCand; ++c) w = cscore[c] < cscore[w] ? c : w;
          cand[w] = i;
          cscore[w] = score;
        } else {
          return;
        }
        if (ncand == kCand) {
          cmin = cscore[0];
          for (int c = 1; c < kCand; ++c) cmin = cscore[c] < cmin ? cscore[c] : cmin;
        }
      };
      // Slacks of the rows outside W only (members sit on their bound; finalize() fills them
      // in), and not for free rows: this product is the largest cost of an iteration. Each
      // row is tested as soon as its slack is known (one pass over the row data); the score
      // v / |a| is only divided out when it can beat the best so far.
      T best = T(0);
      for (int i = 0; i < m; ++i) {
        const int pos = w_.ws_pos[i];
        if (pos >= 0) continue;
        const T l = p.l[i];
        const T uu = p.u[i];
        const bool lf = lower_finite(l);
        const bool uf = upper_finite(uu);
        if (!lf && !uf) continue;
        const T si = dot(p.A + static_cast<long>(i) * p.lda, x, n);
        s[i] = si;
        const T nrm = w_.row_norm[i];
        if (pos == -3 || nrm == T(0)) continue;
        // a row below the lowest kept candidate (once there are kCand) cannot matter
        const T floor_score = ncand < kCand ? T(0) : cmin;
        int side = 0;
        T v = T(0);
        if (lf && l - si > floor_score * nrm && l - si > t.primal * (T(1) + tabs(l)) + noise * nrm) {
          side = 1;
          v = l - si;
        } else if (uf && si - uu > floor_score * nrm && si - uu > t.primal * (T(1) + tabs(uu)) + noise * nrm) {
          side = -1;
          v = si - uu;
        }
        if (side != 0) {
          const T score = v / nrm;
          if (score > best) {
            if (pr >= 0) keep(pr, best);
            best = score;
            pr = i;
            sign = side;
          } else {
            keep(i, score);
          }
        }
      }
    }
    if (pr < 0) {
      s_fresh_ = true;
      return Status::kOptimal;
    }

    const bool eq = p.l[pr] == p.u[pr];
    const T b = bound_of(p, pr, sign);
    T sv = (sign > 0 ? s[pr] : -s[pr]) - b;  // <= 0: violation of n'x >= b
    T up = T(0);                              // multiplier being built for row pr
    const T norm_p = w_.row_norm[pr];
    // --- add it, dropping blocking members on the way (partial steps) ----------------------
    normal_times_J<I>(p, pr, sign);  // d = J' n_p; kept valid through drops (rotated along)
    for (;;) {
      T nd = T(0);
      T nd2 = T(0);
      for (int j = 0; j < k_; ++j) nd += d[j] * d[j];
      for (int j = k_; j < n; ++j) nd2 += d[j] * d[j];
      nd += nd2;
      const bool dependent = nd2 <= t.dep * t.dep * nd;
      if (eq && dependent && tabs(sv) <= t.primal * (T(1) + tabs(b)) + noise * norm_p) {
        w_.ws_pos[pr] = -2;  // redundant equality (implied by W); re-checked as a normal row
        break;
      }
      // r = R^-1 d1: the active normals' combination that reproduces n_p.
      for (int j = 0; j < k_; ++j) r[j] = d[j];
      for (int j = k_ - 1; j >= 0; --j) {
        const T* Rj = w_.R + static_cast<long>(j) * ld;
        r[j] *= w_.rinv[j];
        axpy(-r[j], Rj, r, j);
      }
      T t1 = inf;
      int drop = -1;
      for (int j = 0; j < k_; ++j) {
        if (w_.ws_eq[j]) continue;
        const int row = w_.ws_row[j];
        if (r[j] * w_.row_norm[row] > t.r_tiny * norm_p) {
          // u/r can only be <= t1 if u <= t1 r up to rounding: divide only then
          if (!(u[j] <= t1 * r[j] * ratio_slack)) continue;
          const T ratio = u[j] / r[j];
          // ties: the smaller row index leaves (a Bland-like rule against cycling)
          if (ratio < t1 || (ratio == t1 && drop >= 0 && row < w_.ws_row[drop])) {
            t1 = ratio;
            drop = j;
          }
        }
      }
      const T t2 = dependent ? inf : -sv / nd2;
      if (drop < 0 && dependent) {
        // A row implied by the working set, violated, nothing can leave: infeasible, unless
        // the violation is at the rounding level of an over-determined (e.g. many consistent
        // equalities through one point) but ill-conditioned system: then the row is
        // tolerated for this solve (kkt.primal reports what is left, <= 1e-6 relative).
        if (tabs(sv) <= t.primal_loose * (T(1) + tabs(b)) + noise * norm_p) {
          w_.ws_pos[pr] = -3;
          break;
        }
        return Status::kInfeasible;
      }
      if (iterations_ >= budget) return Status::kMaxIterations;
      ++iterations_;
      // Nothing blocks (drop < 0): the full step, however long. t1 = inf is only the finite
      // sentinel kInfinity, which a huge t2 (a row with a tiny but independent J'n, e.g. a
      // projected row at rounding level) exceeds; the partial step would then drop member -1.
      const bool full = !dependent && (drop < 0 || t2 <= t1);
      const T step = full ? t2 : t1;
      if (!dependent) {
        const T dk = collapse_d2<I>();  // J2 d2 = dk * J(:, k)
        axpy(step * dk, w_.J + static_cast<long>(k_) * ld, x, n);
        sv += step * nd2;
      }
      for (int j = 0; j < k_; ++j) {
        u[j] -= step * r[j];
        if (!w_.ws_eq[j] && u[j] < T(0)) u[j] = T(0);
      }
      up += step;
      if (full) {
        add_to_working_set<I>(pr, sign, eq);
        u[k_ - 1] = up;
        break;
      }
      u[drop] = T(0);
      drop_from_working_set<I>(drop);
    }
  }
}

// ------------------------------------------------------------------------------------------
// Unboundedness certificate: P d ~ 0, q'd < 0, A d inside the recession cone of the bounds.
// ------------------------------------------------------------------------------------------
template <typename T>
bool SolverCore<T>::unbounded_direction(const ProblemView<T>& p, const T* dir, const Tols& t) const {
  (void)t;
  const int n = p.n;
  const T dn = std::sqrt(dot(dir, dir, n));
  if (!(dn > T(0))) return false;
  const T tol = T(1e-8);
  T qn = T(0);
  T scale_p = T(0);
  for (int i = 0; i < n; ++i) {
    qn = tmax(qn, tabs(p.q[i]));
    scale_p = tmax(scale_p, tabs(p.P[static_cast<long>(i) * p.ldp + i]));
  }
  const T qd = dot(p.q, dir, n) / dn;
  if (!(qd < -tol * qn)) return false;
  for (int i = 0; i < n; ++i) {
    const T pd = dot(p.P + static_cast<long>(i) * p.ldp, dir, n) / dn;
    if (tabs(pd) > tol * scale_p) return false;
  }
  for (int i = 0; i < p.m; ++i) {
    const T ad = dot(p.A + static_cast<long>(i) * p.lda, dir, n) / dn;
    const T lim = tol * w_.row_norm[i];
    if (lower_finite(p.l[i]) && ad < -lim) return false;
    if (upper_finite(p.u[i]) && ad > lim) return false;
  }
  return true;
}

// ------------------------------------------------------------------------------------------
// Results
// ------------------------------------------------------------------------------------------
template <typename T>
void SolverCore<T>::write_zero_result(int n, int m, Status st) {
  n = n < 0 ? 0 : (n > w_.n_max ? w_.n_max : n);
  m = m < 0 ? 0 : (m > w_.m_max ? w_.m_max : m);
  n_ = n;
  m_ = m;
  for (int i = 0; i < n; ++i) w_.x_out[i] = T(0);
  for (int i = 0; i < m; ++i) {
    w_.y[i] = T(0);
    w_.active[i] = ActiveState::kInactive;
  }
  objective_ = T(0);
  kkt_ = KktResiduals<T>{};
  status_ = st;
}

// The certificate of an incrementally updated x is as good as a recomputed one would be:
// stationarity at the rounding level of its terms (16 (n + k) eps relative: the incremental
// updates add a few eps per step), complementarity within 4 eps of its own terms'
// size (|y_j| (|a_j| |x| + |b_j|); tighter, because the members' slacks are what drifts), and
// no bound violated beyond primal_tol. Otherwise solve() refines. Calibrated on the random
// family (refines 1% of the runs that took steps) and on an ill-conditioned family
// (variables scaled 10^+-1, P with a 1e-6 ridge: complementarity 10x above the always-refined
// answer in 21 of 1,662 solves, all below 1e-10 relative to the objective; 16 (n + k) eps
// there would have allowed 343).
// (Only a deferred run asks, so the scales of the y terms are formed here, not in finalize.)
template <typename T>
bool SolverCore<T>::certificate_tight(const ProblemView<T>& p, const Tols& t) const {
  if (!(kkt_.primal <= t.primal)) return false;
  T yscale = T(0);  // max |y_j| |a_j|: the size of A'y's terms
  T cscale = T(0);  // max |y_j| (|a_j| |x| + |b_j|): the size of complementarity's terms
  const T xnorm = std::sqrt(dot(w_.x_out, w_.x_out, p.n));
  for (int j = 0; j < k_; ++j) {
    const int row = w_.ws_row[j];
    const T yr = tabs(w_.y[row]);
    yscale = tmax(yscale, yr * w_.row_norm[row]);
    cscale = tmax(cscale, yr * (w_.row_norm[row] * xnorm + tabs(bound_of(p, row, w_.ws_sign[j]))));
  }
  const T eps = std::numeric_limits<T>::epsilon();
  return kkt_.stationarity <= T(16) * T(n_ + k_) * eps * (T(1) + gscale_ + yscale * T(k_)) &&
         kkt_.complementarity <= T(4) * eps * (T(1) + cscale);
}

template <typename T>
template <int I>
void SolverCore<T>::finalize(const ProblemView<T>& p, Status st) {
  const int n = p.n;
  const int m = p.m;
  const T* x = w_.x;
  for (int i = 0; i < n; ++i) w_.x_out[i] = x[i];
  for (int i = 0; i < m; ++i) {
    w_.y[i] = T(0);
    w_.active[i] = p.l[i] == p.u[i] ? ActiveState::kEquality : ActiveState::kInactive;
  }
  for (int j = 0; j < k_; ++j) {
    const int row = w_.ws_row[j];
    w_.y[row] = w_.ws_sign[j] > 0 ? -w_.u[j] : w_.u[j];
    if (!w_.ws_eq[j] && p.l[row] != p.u[row]) {
      w_.active[row] = w_.ws_sign[j] > 0 ? ActiveState::kLower : ActiveState::kUpper;
    }
  }
  // Residuals of the original problem: g = P x + q + A'y (rows of P as given; x'Px, hence
  // the objective, is the same for P and (P + P')/2), then the bounds.
  T* g = w_.tmp;
  T obj = T(0);
  T gscale = T(0);  // magnitude of the terms of g (certificate_tight's reference)
  for (int i = 0; i < n; ++i) {
    const T v = dot(p.P + static_cast<long>(i) * p.ldp, x, n);
    obj += x[i] * (T(0.5) * v + p.q[i]);
    g[i] = v + p.q[i];
    gscale = tmax(gscale, tabs(v) + tabs(p.q[i]));
  }
  if (s_fresh_) {
    // run_active_set() computed A x for every row outside W that has a bound; the members
    // remain (free rows, never in W and without a bound, enter no residual)
    for (int j = 0; j < k_; ++j) {
      const int row = w_.ws_row[j];
      w_.s[row] = dot(p.A + static_cast<long>(row) * p.lda, x, n);
    }
  } else {
    for (int i = 0; i < m; ++i) w_.s[i] = dot(p.A + static_cast<long>(i) * p.lda, x, n);
  }
  for (int j = 0; j < k_; ++j) {
    const int row = w_.ws_row[j];
    axpy(w_.y[row], p.A + static_cast<long>(row) * p.lda, g, n);
  }
  gscale_ = gscale;
  KktResiduals<T> kkt;
  for (int i = 0; i < n; ++i) kkt.stationarity = tmax(kkt.stationarity, tabs(g[i]));
  for (int i = 0; i < m; ++i) {
    const bool lf = lower_finite(p.l[i]);
    const bool uf = upper_finite(p.u[i]);
    if (!lf && !uf) continue;  // a free row is never in W (y = 0): no residual, s not needed
    const T si = w_.s[i];
    const T vlo = lf ? p.l[i] - si : T(0);  // selects (see run_active_set)
    const T vhi = uf ? si - p.u[i] : T(0);
    kkt.primal = tmax(kkt.primal, tmax(vlo, vhi));
  }
  // Dual feasibility and complementarity: only working-set rows have y != 0 (the others were
  // set to 0 above), so this loop runs over W instead of branching on y's sign for every row.
  for (int j = 0; j < k_; ++j) {
    const int i = w_.ws_row[j];
    const T si = w_.s[i];
    const T yi = w_.y[i];
    if (yi > T(0)) {
      if (!upper_finite(p.u[i])) kkt.dual = tmax(kkt.dual, yi);
      else kkt.complementarity = tmax(kkt.complementarity, yi * tabs(si - p.u[i]));
    } else if (yi < T(0)) {
      if (!lower_finite(p.l[i])) kkt.dual = tmax(kkt.dual, -yi);
      else kkt.complementarity = tmax(kkt.complementarity, -yi * tabs(si - p.l[i]));
    }
  }
  n_ = n;
  m_ = m;
  objective_ = obj;
  kkt_ = kkt;
  status_ = st;
  bool ok = finite(obj) && finite(kkt.stationarity) && finite(kkt.primal);
  for (int i = 0; ok && i < n; ++i) ok = finite(w_.x_out[i]);
  for (int j = 0; ok && j < k_; ++j) ok = finite(w_.u[j]);  // y is 0 outside W
  if (!ok) {
    const int it = iterations_;
    write_zero_result(n, m, Status::kNumericalError);
    iterations_ = it;
    factor_valid_ = false;
    k_ = 0;
    have_x_ = false;
  }
}

// Re-adds the first old_k members of the ws_row / ws_sign list after a fresh factorization
// (in order; rows now dependent, zero or with an infinite bound on that side are skipped).
// In place: the member written at position k_ <= idx never overwrites an unread entry.
template <typename T>
template <int I>
void SolverCore<T>::readd_working_set(const ProblemView<T>& p, int old_k, const Tols& t) {
  const int n = p.n;
  const int m = p.m;
  k_ = 0;
  for (int i = 0; i < m; ++i) w_.ws_pos[i] = -1;
  for (int idx = 0; idx < old_k && k_ < n; ++idx) {
    const int row = w_.ws_row[idx];
    const int sign = w_.ws_sign[idx];
    if (row < 0 || row >= m || w_.ws_pos[row] != -1 || w_.row_norm[row] == T(0)) continue;
    if (!(sign > 0 ? lower_finite(p.l[row]) : upper_finite(p.u[row]))) continue;
    normal_times_J<I>(p, row, sign);
    T nd = T(0);
    T nd2 = T(0);
    for (int j = 0; j < n; ++j) (j < k_ ? nd : nd2) += w_.d[j] * w_.d[j];
    if (nd2 <= t.dep * t.dep * (nd + nd2)) continue;
    collapse_d2<I>();
    add_to_working_set<I>(row, sign, p.l[row] == p.u[row]);
  }
}

// ------------------------------------------------------------------------------------------
// solve
// ------------------------------------------------------------------------------------------
template <typename T>
template <int I>
Status SolverCore<T>::solve_impl(const ProblemView<T>& p, const Options& opt, Matrices matrices) {
  iterations_ = 0;
  s_fresh_ = false;
  prox_iterations_ = 0;
  const bool reuse = opt.warm_start && !pending_ws_ && matrices == Matrices::kUnchanged &&
                     factor_valid_ && p.n == n_ && p.m == m_;
  Status valid = validate(p);
  if (valid == Status::kOptimal && !reuse) valid = check_matrices_and_row_norms<I>(p);
  if (valid != Status::kOptimal) {
    factor_valid_ = false;
    k_ = 0;
    have_x_ = false;
    pending_ws_ = false;
    write_zero_result(p.n, p.m, Status::kInvalidInput);
    return status_;
  }
  // Tolerances in T, derived from the (double) Options. For float they are derived only when
  // the Options changed: on an M4F (no double FPU) each derivation is ~10 soft-double helper
  // calls; the Options' bytes are compared instead, which needs no floating point. For
  // double the derivation is cheaper than the comparison.
  const bool derive = sizeof(T) >= sizeof(double) || !tols_set_ ||
                      std::memcmp(&opt, &tols_for_, sizeof(Options)) != 0;
  if (derive) {
    tols_.primal = T(dmax(opt.primal_tol, Floor<T>::primal));
    tols_.primal_loose = T(dmax(1e3 * opt.primal_tol, 1e3 * Floor<T>::primal));
    tols_.dual = T(dmax(opt.dual_tol, Floor<T>::dual));
    tols_.dep = T(dmax(opt.dependence_tol, Floor<T>::dep));
    tols_.stat = T(dmax(opt.stationarity_tol, Floor<T>::stat));
    tols_.r_tiny = T(Floor<T>::r_tiny);
    tols_.pivot_rel = T(dmax(opt.singular_pivot_tol, Floor<T>::pivot));
    if (sizeof(T) < sizeof(double)) std::memcpy(&tols_for_, &opt, sizeof(Options));
    tols_set_ = true;
  }
  const Tols& t = tols_;
  const int n = p.n;
  const int m = p.m;
  const int budget = opt.max_iterations > 0 ? opt.max_iterations : 4 * (n + m) + 50;
  const bool start_from_x = have_x_ && opt.warm_start && n == n_;

  for (int i = 0; i < m; ++i) w_.ws_pos[i] = -1;
  if (reuse) {
    for (int j = 0; j < k_; ++j) w_.ws_pos[w_.ws_row[j]] = j;
    // Bounds moved: a member whose bound became infinite leaves; equality flags follow l == u.
    for (int j = k_ - 1; j >= 0; --j) {
      const int row = w_.ws_row[j];
      const bool eq = p.l[row] == p.u[row];
      const bool fin = w_.ws_sign[j] > 0 ? lower_finite(p.l[row]) : upper_finite(p.u[row]);
      if (!fin) {
        drop_from_working_set<I>(j);
      } else {
        w_.ws_eq[j] = eq ? 1 : 0;
      }
    }
  } else {
    const int old_k = (opt.warm_start || pending_ws_) ? k_ : 0;
    n_ = n;
    m_ = m;
    const Status fs = factorize<I>(p, opt, t, 0);
    k_ = 0;
    pending_ws_ = false;
    if (fs != Status::kOptimal) {
      factor_valid_ = false;
      have_x_ = false;
      write_zero_result(n, m, p_finite(p) ? fs : Status::kInvalidInput);
      return status_;
    }
    readd_working_set<I>(p, old_k, t);
  }
  n_ = n;
  m_ = m;

  // Zero rows: feasible iff 0 is within the bounds.
  for (int i = 0; i < m; ++i) {
    if (w_.row_norm[i] == T(0) &&
        (p.l[i] > t.primal * (T(1) + tabs(p.l[i])) || p.u[i] < -t.primal * (T(1) + tabs(p.u[i])))) {
      for (int j = 0; j < n; ++j) w_.x[j] = T(0);
      k_ = 0;
      have_x_ = false;
      finalize<I>(p, Status::kInfeasible);
      return status_;
    }
  }

  Status st = Status::kOptimal;
  // One subproblem: (x, u) from the working set, then the active-set iterations. x is then
  // updated incrementally (x += t z), which accumulates rounding when the path is long or
  // starts far away (a proximal step on an LP column is ~|q| / rho); so if any step was taken,
  // x and u are recomputed from the final factorization once (numerically stable: the two
  // parts of x are P-orthogonal) and the selection re-checked.
  // In direct mode an optimal run defers that refinement to after finalize(): the KKT
  // certificate finalize computes anyway shows whether the incremental x carries a visible
  // error (certificate_tight); only then is the refinement done (and finalize repeated). It
  // was 7% of a cold solve at (12, 24, 6), almost always without effect.
  bool deferred = false;
  auto subproblem = [&](const T* qv, bool may_defer) -> Status {
    recompute_primal_dual<I>(p, qv);
    drop_negative_multipliers<I>(p, qv, t.dual);
    const int it0 = iterations_;
    Status r = run_active_set<I>(p, qv, t, budget);
    if (r == Status::kOptimal && iterations_ > it0 && may_defer) {
      deferred = true;
      return r;
    }
    // (also before believing "infeasible": the violated row may be satisfied by an accurate x)
    if ((r == Status::kOptimal || r == Status::kInfeasible) && iterations_ > it0) {
      recompute_primal_dual<I>(p, qv);
      drop_negative_multipliers<I>(p, qv, t.dual);
      r = run_active_set<I>(p, qv, t, budget);
    }
    return r;
  };
  if (!prox_) {
    st = subproblem(p.q, true);
  } else {
    T* xc = w_.x_prox;
    T* qe = w_.q_eff;
    for (int i = 0; i < n; ++i) xc[i] = start_from_x ? w_.x_out[i] : T(0);
    const int max_outer = opt.max_prox_iterations > 0 ? opt.max_prox_iterations : 1;
    st = Status::kMaxIterations;
    int stable = 0;     // outer iterations in a row without a working-set change
    int level = 1;      // current proximal weight level (rho / 100^(level-1))
    bool can_refine = true;
    for (int outer = 0; outer < max_outer; ++outer) {
      ++prox_iterations_;
      const int it_before = iterations_;
      for (int i = 0; i < n; ++i) qe[i] = p.q[i] - w_.prox_d[i] * xc[i];
      const Status inner = subproblem(qe, false);
      if (inner != Status::kOptimal) {
        st = inner;
        break;
      }
      // The original problem's stationarity residual is D (x - x_c). Componentwise test: each
      // |d_i (x_i - x_c,i)| against the size of the terms of its row of P x + q + A'y, so a
      // variable of small scale is not hidden behind a large one.
      T* mag = w_.z;
      for (int i = 0; i < n; ++i) {
        const T* Pi = p.P + static_cast<long>(i) * p.ldp;
        T a = tabs(p.q[i]);
        for (int j = 0; j < n; ++j) a += tabs(Pi[j] * w_.x[j]);
        mag[i] = a;
      }
      for (int j = 0; j < k_; ++j) {
        const T* a = p.A + static_cast<long>(w_.ws_row[j]) * p.lda;
        const T uj = tabs(w_.u[j]);
        for (int i = 0; i < n; ++i) mag[i] += tabs(a[i]) * uj;
      }
      // Normwise floor 1e-4 below the componentwise level: a variable whose row has (almost)
      // no terms (q_i = 0, no active row touches it) only carries rounding noise.
      T mag_max = T(0);
      for (int i = 0; i < n; ++i) mag_max = tmax(mag_max, mag[i]);
      const T floor = T(1e-4) * t.stat * mag_max;
      bool converged = true;
      for (int i = 0; i < n && converged; ++i) {
        // + d_i (|x_i| + |x_c,i|): the prox term's own size, so that rounding noise in x
        // (eps |x_i|) can never block convergence; it passes once x_i has settled to ~9 digits.
        const T di = w_.prox_d[i];
        const T r = di * tabs(w_.x[i] - xc[i]);
        converged = r <= t.stat * (mag[i] + di * (tabs(w_.x[i]) + tabs(xc[i]))) + floor;
      }
      if (converged) {
        st = Status::kOptimal;
        break;
      }
      for (int i = 0; i < n; ++i) w_.z[i] = w_.x[i] - xc[i];
      if (unbounded_direction(p, w_.z, t)) {
        st = Status::kUnbounded;
        break;
      }
      // Stalled on a fixed working set (slow linear convergence along directions of small
      // curvature): divide the proximal weights by 100 and refactor (at most 3 times,
      // O(n^3 + k n^2) each). If the smaller weights lose definiteness to rounding, go back.
      stable = iterations_ == it_before ? stable + 1 : 0;
      if (stable >= 3 && can_refine && level < 4) {
        const int keep = k_;
        if (factorize<I>(p, opt, t, level + 1) == Status::kOptimal) {
          ++level;
        } else {
          can_refine = false;
          factorize<I>(p, opt, t, level);
        }
        readd_working_set<I>(p, keep, t);
        stable = 0;
      }
      for (int i = 0; i < n; ++i) xc[i] = w_.x[i];
    }
  }
  have_x_ = true;
  finalize<I>(p, st);
  if (deferred && status_ == Status::kOptimal && !certificate_tight(p, t)) {
    recompute_primal_dual<I>(p, p.q);
    drop_negative_multipliers<I>(p, p.q, t.dual);
    st = run_active_set<I>(p, p.q, t, budget);
    finalize<I>(p, st);
  }
  // Safety net for the proximal mode. Jacobi-scaled weights make small-scale variables
  // converge fast, but they raise the condition of P + D by up to max P_jj / min P_jj: a
  // weakly curved column coupled to strongly curved ones (or an almost LP-like column with a
  // large gradient) then costs the subproblem its accuracy, and the stop test, which trusts
  // D (x_k+1 - x_k) as the residual, cannot see it. So the ORIGINAL problem's certificate is
  // checked after a fresh factorization: if stationarity or complementarity exceeds
  // 1e-8 (1 + |q|_max + |P|_max), solve again from cold with uniform weights (better conditioned, LP-friendly) and keep that
  // answer if its certificate is better; otherwise solve once more the first way (a rare
  // case: three solves).
  if (!reuse && prox_ && status_ == Status::kOptimal && !uniform_prox_ && !solve_jacobi_again_) {
    T pmax = T(0);
    T qn = T(0);
    for (int i = 0; i < n; ++i) {
      qn = tmax(qn, tabs(p.q[i]));
      const T* Pi = p.P + static_cast<long>(i) * p.ldp;
      for (int j = 0; j < n; ++j) pmax = tmax(pmax, tabs(Pi[j]));
    }
    const T lim = T(1e-8) * (T(1) + qn + pmax);
    const T first = tmax(kkt_.stationarity, kkt_.complementarity);
    if (!(first <= lim)) {
      const int it_first = iterations_;
      const int prox_first = prox_iterations_;
      auto fresh = [&]() {
        k_ = 0;
        factor_valid_ = false;
        have_x_ = false;
        pending_ws_ = false;
      };
      uniform_prox_ = true;
      fresh();
      solve(p, opt, Matrices::kChanged);
      uniform_prox_ = false;  // the next fresh factorization tries Jacobi weights again
      const bool better = status_ == Status::kOptimal && tmax(kkt_.stationarity, kkt_.complementarity) < first;
      int it_total = it_first + iterations_;
      int prox_total = prox_first + prox_iterations_;
      if (!better) {
        fresh();
        // Jacobi weights again: same answer as the first solve (deterministic).
        solve_jacobi_again_ = true;
        solve(p, opt, Matrices::kChanged);
        solve_jacobi_again_ = false;
        it_total += iterations_;
        prox_total += prox_iterations_;
      }
      iterations_ = it_total;
      prox_iterations_ = prox_total;
    }
  }
  return status_;
}

template <typename T>
SolverCore<T>::SolverCore(const Workspace<T>& ws) : w_(ws) {}

template <typename T>
void SolverCore<T>::reset() {
  k_ = 0;
  factor_valid_ = false;
  have_x_ = false;
  pending_ws_ = false;
}

template <typename T>
void SolverCore<T>::set_working_set(const ActiveState* active, int m) {
  int k = 0;
  for (int i = 0; active != nullptr && i < m && k < w_.n_max; ++i) {
    if (active[i] == ActiveState::kInactive) continue;
    w_.ws_row[k] = i;
    w_.ws_sign[k] = static_cast<std::int8_t>(active[i] == ActiveState::kUpper ? -1 : 1);
    w_.ws_eq[k] = active[i] == ActiveState::kEquality ? 1 : 0;
    ++k;
  }
  k_ = k;
  pending_ws_ = true;
  factor_valid_ = false;
}

template <typename T>
void SolverCore<T>::set_working_set_from_point(const ProblemView<T>& p, const T* x, T tol) {
  if (validate(p) != Status::kOptimal || x == nullptr) {
    reset();
    return;
  }
  int k = 0;
  for (int i = 0; i < p.m && k < w_.n_max; ++i) {
    const T si = dot(p.A + static_cast<long>(i) * p.lda, x, p.n);
    int sign = 0;
    if (lower_finite(p.l[i]) && tabs(si - p.l[i]) <= tol * (T(1) + tabs(p.l[i]))) sign = 1;
    else if (upper_finite(p.u[i]) && tabs(si - p.u[i]) <= tol * (T(1) + tabs(p.u[i]))) sign = -1;
    if (sign == 0) continue;
    w_.ws_row[k] = i;
    w_.ws_sign[k] = static_cast<std::int8_t>(sign);
    w_.ws_eq[k] = p.l[i] == p.u[i] ? 1 : 0;
    ++k;
  }
  k_ = k;
  pending_ws_ = true;
  factor_valid_ = false;
  for (int i = 0; i < p.n; ++i) w_.x_out[i] = finite(x[i]) ? x[i] : T(0);
  n_ = p.n;
  have_x_ = true;
}

template <typename T>
ResultView<T> SolverCore<T>::result() const {
  ResultView<T> r;
  r.status = status_;
  r.n = n_;
  r.m = m_;
  r.iterations = iterations_;
  r.prox_iterations = prox_iterations_;
  r.objective = objective_;
  r.kkt = kkt_;
  r.x = w_.x_out;
  r.y = w_.y;
  r.active = w_.active;
  return r;
}

}  // namespace hqpctl::qp

