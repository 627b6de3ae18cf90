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

#if defined(__AVX2__)
#include <immintrin.h>
#endif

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

template <typename T>
inline T tmin(T a, T b) {
  return a < b ? a : b;
}

/// Smallest tolerances a scalar can honour (an Options value below them is raised).
template <typename T>
struct Floor;
template <>
struct Floor<double> {
  static constexpr double primal = 1e-13;
  static constexpr double dual = 1e-15;
  static constexpr double cert = 1e-14;
  static constexpr double noise = 64;  ///< rounding allowance: noise n eps (see noise_eps)
  static constexpr double select = 1;  ///< cap on the selection's bound tolerance (none)
  static constexpr double dep = 1e-13;
  static constexpr double stat = 1e-14;
  static constexpr double pivot = 1e-14;
  static constexpr double rho = 1e-12;
  static constexpr double r_tiny = 1e-14;
  /// A Farkas certificate must exclude every x up to reach times the rows' own scale (the
  /// gap above reach * primal relative): see farkas_certificate.
  static constexpr double reach = 1e4;
};
template <>
struct Floor<float> {
  // relative residuals: a float sum of n terms carries up to n eps = 1.2e-5 at n = 100
  static constexpr double primal = 1e-4;
  static constexpr double dual = 1e-6;
  static constexpr double cert = 1e-5;
  static constexpr double noise = 4;
  static constexpr double select = 1e-5;  ///< the selection stays at float's resolution
  static constexpr double dep = 1e-5;
  static constexpr double stat = 1e-4;
  static constexpr double pivot = 1e-4;
  static constexpr double rho = 1e-3;
  static constexpr double r_tiny = 1e-6;
  static constexpr double reach = 100;  ///< float's primal tolerance (1e-4) allows no more
};

inline double dmax(double a, double b) { return a > b ? a : b; }

// Dot products of the algorithm members. The copy I = 1 (solver_core_avx2.cpp, -mavx2) runs
// linalg::dot's four accumulators as the four lanes of one vector register: the same products
// and the same additions in the same order (lane j sums the elements i = j mod 4, the tail
// goes to lane 0, then (s0 + s1) + (s2 + s3)), hence the same bits as the baseline copy; GCC
// does not form this from the scalar loop itself, and the products are most of a warm solve.
#if defined(__AVX2__)
// lanes 0 .. r-1 of four (1 <= r <= 3): the mask of a loop's last r elements
inline __m256i tail_mask(int r) { return _mm256_cmpgt_epi64(_mm256_set1_epi64x(r), _mm256_set_epi64x(3, 2, 1, 0)); }
inline double simd_dot(const double* a, const double* b, int n, bool absolute) {
  __m256d acc = _mm256_setzero_pd();
  const __m256d sign = _mm256_set1_pd(-0.0);
  int i = 0;
  for (; i + 4 <= n; i += 4) {
    __m256d pr = _mm256_mul_pd(_mm256_loadu_pd(a + i), _mm256_loadu_pd(b + i));
    if (absolute) pr = _mm256_andnot_pd(sign, pr);
    acc = _mm256_add_pd(acc, pr);
  }
  const __m128d lo = _mm256_castpd256_pd128(acc);
  const __m128d hi = _mm256_extractf128_pd(acc, 1);
  double s0 = _mm_cvtsd_f64(lo);
  if (i < n) {
    // the last one to three products (masked loads: absent lanes are +0), added to s0 in
    // order; adding +0 leaves s0 unchanged (s0 starts at +0 and a sum that is zero is +0)
    const __m256i mask = tail_mask(n - i);
    __m256d pr = _mm256_mul_pd(_mm256_maskload_pd(a + i, mask), _mm256_maskload_pd(b + i, mask));
    if (absolute) pr = _mm256_andnot_pd(sign, pr);
    const __m128d t01 = _mm256_castpd256_pd128(pr);
    s0 += _mm_cvtsd_f64(t01);
    s0 += _mm_cvtsd_f64(_mm_unpackhi_pd(t01, t01));
    s0 += _mm_cvtsd_f64(_mm256_extractf128_pd(pr, 1));
  }
  // [s0 + s1, s2 + s3], then their sum: (s0 + s1) + (s2 + s3)
  const __m128d pair = _mm_hadd_pd(_mm_move_sd(lo, _mm_set_sd(s0)), hi);
  return _mm_cvtsd_f64(_mm_add_sd(pair, _mm_unpackhi_pd(pair, pair)));
}
inline float simd_dot(const float* a, const float* b, int n, bool absolute) {
  __m128 acc = _mm_setzero_ps();
  const __m128 sign = _mm_set1_ps(-0.0f);
  int i = 0;
  for (; i + 4 <= n; i += 4) {
    __m128 pr = _mm_mul_ps(_mm_loadu_ps(a + i), _mm_loadu_ps(b + i));
    if (absolute) pr = _mm_andnot_ps(sign, pr);
    acc = _mm_add_ps(acc, pr);
  }
  alignas(16) float s[4];
  _mm_store_ps(s, acc);
  for (; i < n; ++i) s[0] += absolute ? std::fabs(a[i] * b[i]) : a[i] * b[i];
  return (s[0] + s[1]) + (s[2] + s[3]);
}
// x += c v and xi += |c| |v| (recompute_x's column update), four elements per instruction.
inline void simd_axpy_abs(double c, const double* v, double* x, double* xi, int n) {
  const __m256d vc = _mm256_set1_pd(c);
  const __m256d va = _mm256_set1_pd(std::fabs(c));
  const __m256d sign = _mm256_set1_pd(-0.0);
  int i = 0;
  for (; i + 4 <= n; i += 4) {
    const __m256d vv = _mm256_loadu_pd(v + i);
    _mm256_storeu_pd(x + i, _mm256_add_pd(_mm256_loadu_pd(x + i), _mm256_mul_pd(vc, vv)));
    _mm256_storeu_pd(xi + i, _mm256_add_pd(_mm256_loadu_pd(xi + i), _mm256_mul_pd(va, _mm256_andnot_pd(sign, vv))));
  }
  if (i < n) {  // the last one to three elements: masked loads and stores of the same lanes
    const __m256i mask = tail_mask(n - i);
    const __m256d vv = _mm256_maskload_pd(v + i, mask);
    _mm256_maskstore_pd(x + i, mask, _mm256_add_pd(_mm256_maskload_pd(x + i, mask), _mm256_mul_pd(vc, vv)));
    _mm256_maskstore_pd(xi + i, mask,
                        _mm256_add_pd(_mm256_maskload_pd(xi + i, mask), _mm256_mul_pd(va, _mm256_andnot_pd(sign, vv))));
  }
}
// y += alpha x, elementwise as linalg::axpy (the same bits), masked tail.
inline void simd_axpy(double alpha, const double* x, double* y, int n) {
  const __m256d va = _mm256_set1_pd(alpha);
  int i = 0;
  for (; i + 4 <= n; i += 4) {
    _mm256_storeu_pd(y + i, _mm256_add_pd(_mm256_loadu_pd(y + i), _mm256_mul_pd(va, _mm256_loadu_pd(x + i))));
  }
  if (i < n) {
    const __m256i mask = tail_mask(n - i);
    _mm256_maskstore_pd(
        y + i, mask,
        _mm256_add_pd(_mm256_maskload_pd(y + i, mask), _mm256_mul_pd(va, _mm256_maskload_pd(x + i, mask))));
  }
}
#endif

template <int I, typename T>
inline void vaxpy(T alpha, const T* __restrict x, T* __restrict y, int n) {
#if defined(__AVX2__)
  if constexpr (I == 1 && sizeof(T) == sizeof(double)) {
    simd_axpy(alpha, x, y, n);
    return;
  }
#endif
  axpy(alpha, x, y, n);
}

template <int I, typename T>
inline void axpy_abs(T c, const T* __restrict v, T* __restrict x, T* __restrict xi, int n) {
#if defined(__AVX2__)
  if constexpr (I == 1 && sizeof(T) == sizeof(double)) {
    simd_axpy_abs(c, v, x, xi, n);
    return;
  }
#endif
  const T ac = c < T(0) ? -c : c;
  for (int i = 0; i < n; ++i) {
    x[i] += c * v[i];
    xi[i] += ac * (v[i] < T(0) ? -v[i] : v[i]);
  }
}

template <int I, typename T>
inline T vdot(const T* a, const T* b, int n) {
#if defined(__AVX2__)
  if constexpr (I == 1) return simd_dot(a, b, n, false);
#endif
  return dot(a, b, n);
}

/// sum_i |a_i b_i| (linalg::abs_dot), the same way.
template <int I, typename T>
inline T vabs_dot(const T* a, const T* b, int n) {
#if defined(__AVX2__)
  if constexpr (I == 1) return simd_dot(a, b, n, true);
#endif
  return linalg::abs_dot(a, b, n);
}

template <typename T>
inline bool lower_finite(T l) {
  return l > T(-kInfinity);
}
template <typename T>
inline bool upper_finite(T u) {
  return u < T(kInfinity);
}

// ws_pos of a row outside the working set: kOutside, or kImplied — dependent on the working
// set and consistent with it within the primal tolerance (its bound is implied by W's), so it
// is not selected again until a member leaves (drop_from_working_set resets the marks).
constexpr int kOutside = -1;
constexpr int kImplied = -3;

}  // namespace

// ------------------------------------------------------------------------------------------
// Input validation
// ------------------------------------------------------------------------------------------
template <typename T>
Status SolverCore<T>::validate(const ProblemView<T>& p) {
  if (p.n <= 0 || p.n > w_.n_max || p.m < 0 || p.m > w_.m_max) return Status::kInvalidInput;
  if (p.P == nullptr || p.q == nullptr || p.ldp < p.n) return Status::kInvalidInput;
  if (p.m > 0 && (p.A == nullptr || p.l == nullptr || p.u == nullptr || p.lda < p.n)) {
    return Status::kInvalidInput;
  }
  for (int i = 0; i < p.n; ++i) {
    if (!finite(p.q[i])) return Status::kInvalidInput;
  }
  int n_eq = 0;  // (run_active_set: no equality scan when all of them are members)
  for (int i = 0; i < p.m; ++i) {
    const T l = p.l[i];
    const T u = p.u[i];
    // l <= u is false for a NaN on either side; l = +inf or u = -inf is an empty row
    if (!(l <= u) || l >= T(kInfinity) || u <= T(-kInfinity)) return Status::kInvalidInput;
    n_eq += l == u ? 1 : 0;
  }
  n_eq_rows_ = n_eq;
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
  n_zero_rows_ = 0;
  for (int i = 0; i < p.m; ++i) {
    const T* a = p.A + static_cast<long>(i) * p.lda;
    int nz = 0;
    int col = -1;
    for (int j = 0; j < p.n; ++j) {
      if (a[j] != T(0)) {
        ++nz;
        col = j;
      }
    }
    w_.unit_col[i] = nz == 1 ? col : -1;
    const T ss = vdot<I>(a, a, p.n);
    if (finite(ss)) {
      w_.row_norm[i] = std::sqrt(ss);
      n_zero_rows_ += ss == T(0) ? 1 : 0;
      continue;
    }
    for (int j = 0; j < p.n; ++j) {
      if (!finite(a[j])) return Status::kInvalidInput;
    }
    w_.row_norm[i] = linalg::scaled_norm2(a, p.n);
  }
  return Status::kOptimal;
}

// Natural units of the variables (dv) and rows (er): Ruiz's equilibration of
// K = [P A'; A 0] (each variable's and row's largest entry of D K D brought to ~1; at most 8
// sweeps, each halving the spread of the scales' exponents: 1e+-11 ends within a factor 1.1;
// fewer when a sweep moves no scale by more than 10%). They
// set the proximal weights of columns without curvature, the scale of an infeasibility
// certificate's excluded region, and the finalize floors (the rounding of a component whose
// terms all vanish at the solution is judged against the solution's size in these units), so
// all of those follow a diagonal scaling of variables and rows. Formed lazily, once per P and A
// (kUnchanged solves reuse them): O(sweeps (n^2 + m n)). Also amax_i = max_j |a_ij| dv_j,
// pmax_j = max_k |P_jk| dv_k, acol_j = max_i |a_ij| er_i, the floors' per-entry scales.
template <typename T>
void SolverCore<T>::ensure_scales(const ProblemView<T>& p) {
  if (scales_valid_) return;
  scales_valid_ = true;
  const int n = p.n;
  const int m = p.m;
  T* dv = w_.dv;
  T* er = w_.er;
  T* cmax = w_.acol;  // per variable during the sweeps: max(max_i |a_ij| er_i, max_k |P_jk| dv_k)
  for (int j = 0; j < n; ++j) dv[j] = T(1);
  for (int i = 0; i < m; ++i) er[i] = T(1);
  // any finite magnitude is scaled (rows of 1e150 are data, not kInfinity's "no bound")
  auto inv_sqrt = [](T c) { return c > T(0) && c <= std::numeric_limits<T>::max() ? T(1) / std::sqrt(c) : T(1); };
  // Up to 8 sweeps; stops early once a sweep moves no scale by more than 10% (the floors are
  // order-of-magnitude quantities; a well-scaled problem then costs one or two sweeps).
  for (int sweep = 0; sweep < 8; ++sweep) {
    for (int j = 0; j < n; ++j) cmax[j] = T(0);
    for (int i = 0; i < m; ++i) {
      const T* a = p.A + static_cast<long>(i) * p.lda;
      T rmax = T(0);
      for (int j = 0; j < n; ++j) {
        const T v = tabs(a[j]);
        rmax = tmax(rmax, v * dv[j]);
        cmax[j] = tmax(cmax[j], v * er[i]);
      }
      w_.amax[i] = er[i] * rmax;
    }
    for (int j = 0; j < n; ++j) {
      const T* Pj = p.P + static_cast<long>(j) * p.ldp;
      T c = cmax[j];
      for (int k = 0; k < n; ++k) c = tmax(c, tabs(Pj[k]) * dv[k]);
      cmax[j] = c * dv[j];
    }
    T moved = T(0);  // largest |f - 1| of this sweep's factors
    for (int i = 0; i < m; ++i) {
      const T f = inv_sqrt(w_.amax[i]);
      er[i] *= f;
      moved = tmax(moved, tabs(f - T(1)));
    }
    for (int j = 0; j < n; ++j) {
      const T f = inv_sqrt(cmax[j]);
      dv[j] *= f;
      moved = tmax(moved, tabs(f - T(1)));
    }
    if (moved <= T(0.1)) break;
  }
  for (int j = 0; j < n; ++j) w_.acol[j] = T(0);
  for (int i = 0; i < m; ++i) {
    const T* a = p.A + static_cast<long>(i) * p.lda;
    T rmax = T(0);
    for (int j = 0; j < n; ++j) {
      const T v = tabs(a[j]);
      rmax = tmax(rmax, v * dv[j]);
      w_.acol[j] = tmax(w_.acol[j], v * er[i]);
    }
    w_.amax[i] = rmax;
  }
  for (int j = 0; j < n; ++j) {
    const T* Pj = p.P + static_cast<long>(j) * p.ldp;
    T c = T(0);
    for (int k = 0; k < n; ++k) c = tmax(c, tabs(Pj[k]) * dv[k]);
    w_.pmax[j] = c;
  }
}

// Z = max_k |v_k| / dv_k: the size of a vector of the variables' space in natural units.
template <typename T>
T SolverCore<T>::natural_size(const T* v, int n) const {
  T z = T(0);
  for (int k = 0; k < n; ++k) z = tmax(z, tabs(v[k]) / w_.dv[k]);
  return z;
}

// ------------------------------------------------------------------------------------------
// Factorization: P (+ rho I) = L L', J = L^-T. Chooses direct or proximal mode.
// ------------------------------------------------------------------------------------------
template <typename T>
template <int I>
Status SolverCore<T>::factorize(const ProblemView<T>& p, const Options& opt, const Tols& t, int prox_level) {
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
    if (diag_p && aug_mu_ == T(0)) {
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
      T v = T(0.5) * (p.P[static_cast<long>(i) * p.ldp + j] + p.P[static_cast<long>(j) * p.ldp + i]);
      if (aug_mu_ != T(0)) {  // + mu A_E'A_E (equality_augmentation)
        for (int e = 0; e < p.m; ++e) {
          if (p.l[e] == p.u[e])
            v += aug_mu_ * p.A[static_cast<long>(e) * p.lda + i] * p.A[static_cast<long>(e) * p.lda + j];
        }
      }
      return v;
    };
    for (int j = 0; j < n; ++j) {
      T* Lj = L + static_cast<long>(j) * ld;
      const T sh = shift != nullptr ? shift[j] : T(0);
      const T diag = sym(j, j) + sh;
      const T piv = diag - vdot<I>(Lj, Lj, j);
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
        Li[j] = (sym(i, j) - vdot<I>(Li, Lj, j)) * inv_ljj;
      }
    }
    return true;
  };

  bool direct = false;
  if (!opt.force_proximal && prox_level == 0 && scale_p > T(0)) {
    const T rel = t.pivot_rel;
    direct = cholesky(nullptr, rel, T(0), T(0));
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
    ensure_scales(p);
    // A column's curvature counts when P_jj dv_j^2 >= 1e-10 (in its natural units); the
    // others (and all, with uniform_prox_) get the weight rho / dv_j^2: uniform in natural units.
    auto weights = [&](double r) {
      const T rho = T(r);
      for (int j = 0; j < n; ++j) {
        const T pjj = p.P[static_cast<long>(j) * p.ldp + j];
        const T unit = T(1) / (w_.dv[j] * w_.dv[j]);
        w_.prox_d[j] = rho * (!uniform_prox_ && pjj >= T(1e-10) * unit ? pjj : unit);
      }
    };
    // PSD P: every pivot of P + D is >= the matching d_j (D^-1/2 (P + D) D^-1/2 = I + PSD has
    // pivots >= 1); a pivot below d_j / 2 proves P has a clearly negative direction.
    bool ok = false;
    if (!convexified_) {
      weights(rho_d);
      ok = cholesky(w_.prox_d, T(0), T(0), T(0.5));
    }
    if (!ok && !convexified_ && prox_level == 0 && !opt.force_proximal && equality_augmentation(p, t, cholesky)) {
      // P is not PSD but P + mu A_E'A_E is definite: convex on the equalities' affine set, and
      // the same problem there (the added term and its gradient vanish on it): direct mode.
      prox_ = false;
      diag_p = false;
    } else {
      if (!ok && !convexify(p, t, rho_d, weights, cholesky)) {
        factor_valid_ = false;
        return Status::kNonconvex;
      }
      prox_ = true;
    }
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

// P is not positive semidefinite. If the equality rows E make P + mu A_E'A_E definite (Finsler:
// P is then definite on their null space), the QP with P~ = P + mu A_E'A_E and
// q~ = q - mu A_E'b_E is the same problem on the equalities' affine set — the added term
// mu/2 |A_E x - b_E|^2 and its gradient vanish there — and has the same x and y: solved in
// direct mode, exactly. mu = 100^k max|P_ij| / max_e |a_e|^2 for k = 0..3 (the smallest
// that works: a larger one only worsens the conditioning). Returns false when no equality
// rows exist or none of the mu makes P~ definite.
template <typename T>
template <typename Cholesky>
bool SolverCore<T>::equality_augmentation(const ProblemView<T>& p, const Tols& t, Cholesky& cholesky) {
  const int n = p.n;
  T pm = T(0);
  for (int i = 0; i < n; ++i) {
    const T* Pi = p.P + static_cast<long>(i) * p.ldp;
    for (int j = 0; j < n; ++j) pm = tmax(pm, tabs(Pi[j]));
  }
  T am = T(0);
  int ne = 0;
  for (int e = 0; e < p.m; ++e) {
    if (p.l[e] != p.u[e] || w_.row_norm[e] == T(0)) continue;
    ++ne;
    am = tmax(am, w_.row_norm[e] * w_.row_norm[e]);
  }
  if (ne == 0 || !(pm > T(0)) || !(am > T(0))) return false;
  T mu = pm / am;
  for (int k = 0; k < 4; ++k, mu *= T(100)) {
    aug_mu_ = mu;
    if (cholesky(nullptr, t.pivot_rel, T(0), T(0))) return true;
  }
  aug_mu_ = T(0);
  return false;
}

// P is not positive semidefinite: proximal weights large enough that P + D is definite, so
// every proximal subproblem is a strictly convex QP and the outer iterations descend to a KKT
// point of the nonconvex problem (a proximal point method for a weakly convex objective);
// run_proximal then decides on the reduced Hessian there. The weights grow by 100 per try
// (at most kMaxBoost times, to rho P_jj ~ P_jj), then Gershgorin's bound (diagonal dominance:
// definite whatever P). Fails only for a non-finite P.
template <typename T>
template <typename Weights, typename Cholesky>
bool SolverCore<T>::convexify(const ProblemView<T>& p, const Tols& t, double rho_d, Weights& weights,
                              Cholesky& cholesky) {
  constexpr int kMaxBoost = 3;
  const int n = p.n;
  if (!convexified_) boost_ = 1;
  convexified_ = true;
  for (;;) {
    if (boost_ <= kMaxBoost) {
      double r = rho_d;
      for (int b = 0; b < boost_; ++b) r *= 100.0;
      weights(r);
    } else {
      weights(rho_d);
      for (int j = 0; j < n; ++j) {
        const T* Pj = p.P + static_cast<long>(j) * p.ldp;
        T off = T(0);
        for (int c = 0; c < n; ++c) {
          if (c != j) off += tabs(T(0.5) * (Pj[c] + p.P[static_cast<long>(c) * p.ldp + j]));
        }
        w_.prox_d[j] = tmax(w_.prox_d[j], off - Pj[j] + w_.prox_d[j]);
      }
    }
    if (cholesky(w_.prox_d, t.pivot_rel, T(0), T(0))) return true;
    if (boost_ > kMaxBoost) return false;
    ++boost_;
  }
}

// ------------------------------------------------------------------------------------------
// Working-set updates (Givens rotations)
// ------------------------------------------------------------------------------------------
template <typename T>
T SolverCore<T>::bound_of(const ProblemView<T>& p, int row, int sign) const {
  return sign > 0 ? p.l[row] : -p.u[row];
}

// a_i'v: O(1) for a bound row (the same value: the other products are exact zeros).
template <typename T>
template <int I>
T SolverCore<T>::row_dot(const ProblemView<T>& p, int row, const T* v) const {
  const T* a = p.A + static_cast<long>(row) * p.lda;
  const int c = w_.unit_col[row];
  return c >= 0 ? a[c] * v[c] : vdot<I>(a, v, p.n);
}

template <typename T>
template <int I>
void SolverCore<T>::normal_times_J(const ProblemView<T>& p, int row, int sign) {
  const int n = p.n;
  const int ld = w_.n_max;
  const T* a = p.A + static_cast<long>(row) * p.lda;
  const T sg = sign > 0 ? T(1) : T(-1);
  const int c = w_.unit_col[row];
  if (c >= 0) {  // J'(alpha e_c): row c of J, O(n)
    const T ac = sg * a[c];
    for (int j = 0; j < n; ++j) w_.d[j] = ac * w_.J[static_cast<long>(j) * ld + c];
    return;
  }
  for (int j = 0; j < n; ++j) w_.d[j] = sg * vdot<I>(w_.J + static_cast<long>(j) * ld, a, n);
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
  // a row implied by the old W need not be implied by the smaller one
  if (n_implied_ > 0) {
    for (int i = 0; i < m_; ++i) {
      if (w_.ws_pos[i] == kImplied) w_.ws_pos[i] = kOutside;
    }
    n_implied_ = 0;
    implied_reset_ = true;
  }
}

// x = J1 R^-T b - J2 J2' q,  u = R^-1 (R^-T b + J1' q): the minimizer with W active.
template <typename T>
template <int I>
void SolverCore<T>::recompute_primal_dual(const ProblemView<T>& p, const T* q_eff, bool with_x) {
  const int n = n_;
  const int k = k_;
  const int ld = w_.n_max;
  T* c = w_.tmp;
  T* v = w_.r;
  // c = J'q_eff: all n entries for x, the first k for u alone
  const int nc = with_x ? n : k;
  for (int j = 0; j < nc; ++j) c[j] = vdot<I>(w_.J + static_cast<long>(j) * ld, q_eff, n);
  for (int i = 0; i < k; ++i) {  // R' v = b (forward substitution, columns of R contiguous)
    const T* Ri = w_.R + static_cast<long>(i) * ld;
    const T b = bound_of(p, w_.ws_row[i], w_.ws_sign[i]);
    v[i] = (b - vdot<I>(Ri, v, i)) * w_.rinv[i];
  }
  if (with_x) recompute_x<I>(v, c);
  T* u = w_.u;
  for (int i = 0; i < k; ++i) u[i] = v[i] + c[i];
  for (int j = k - 1; j >= 0; --j) {  // R u = v + c1 (column-oriented back substitution)
    const T* Rj = w_.R + static_cast<long>(j) * ld;
    u[j] *= w_.rinv[j];
    vaxpy<I>(-u[j], Rj, u, j);
  }
}

// x = J1 v - J2 c2 and its rounding scale xi (recompute_primal_dual's v = R^-T b, c = J'q_eff).
template <typename T>
template <int I>
void SolverCore<T>::recompute_x(const T* v, const T* c) {
  const int n = n_;
  const int k = k_;
  const int ld = w_.n_max;
  T* x = w_.x;
  T* xi = w_.xi;  // the magnitudes summed into x (its rounding scale, see run_active_set)
  for (int i = 0; i < n; ++i) x[i] = T(0);
  for (int i = 0; i < n; ++i) xi[i] = T(0);
  for (int j = 0; j < n; ++j) {  // one pass over column j for both (the same sums as two)
    axpy_abs<I>(j < k ? v[j] : -c[j], w_.J + static_cast<long>(j) * ld, x, xi, n);
  }
}

// One step of iterative refinement of the equality-constrained problem on W: the residuals
// r1 = H x + q_eff - N u (H = P, or P + D in proximal mode) and r2 = b_W - N'x, and the
// correction (dx, du) solving H dx - N du = -r1, N'dx = r2 from the same factor (the map of
// recompute_primal_dual with q_eff = r1, b = r2). A fresh solve from the factor repeats its
// rounding; a correction from the residual removes most of it (Skeel), which is what a
// component with small terms next to large ones needs (relative residuals, README).
template <typename T>
template <int I>
void SolverCore<T>::refine_kkt(const ProblemView<T>& p, const T* q_eff) {
  const int n = n_;
  const int k = k_;
  const int ld = w_.n_max;
  T* x = w_.x;
  T* u = w_.u;
  T* r1 = w_.z;
  T* c = w_.tmp;
  T* v = w_.r;
  T* dx = w_.d;
  for (int i = 0; i < n; ++i) {
    r1[i] = vdot<I>(p.P + static_cast<long>(i) * p.ldp, x, n) + q_eff[i] + (prox_ ? w_.prox_d[i] * x[i] : T(0));
  }
  if (aug_mu_ != T(0)) {  // P~ x = P x + mu A_E'(A_E x) (equality_augmentation; q_eff is q~)
    for (int e = 0; e < p.m; ++e) {
      if (p.l[e] != p.u[e]) continue;
      const T* a = p.A + static_cast<long>(e) * p.lda;
      axpy(aug_mu_ * vdot<I>(a, x, n), a, r1, n);
    }
  }
  for (int j = 0; j < k; ++j) {
    const T* a = p.A + static_cast<long>(w_.ws_row[j]) * p.lda;
    const T sg = w_.ws_sign[j] > 0 ? T(1) : T(-1);
    axpy(-sg * u[j], a, r1, n);
    v[j] = bound_of(p, w_.ws_row[j], w_.ws_sign[j]) - sg * dot(a, x, n);  // r2, overwritten below
  }
  for (int j = 0; j < n; ++j) c[j] = vdot<I>(w_.J + static_cast<long>(j) * ld, r1, n);
  for (int i = 0; i < k; ++i) {  // R' v = r2 in place (forward substitution)
    const T* Ri = w_.R + static_cast<long>(i) * ld;
    v[i] = (v[i] - vdot<I>(Ri, v, i)) * w_.rinv[i];
  }
  for (int i = 0; i < n; ++i) dx[i] = T(0);
  for (int j = 0; j < n; ++j) {  // dx, and the magnitudes summed into it (xi, as in recompute)
    const T cj = j < k ? v[j] : -c[j];
    const T* Jj = w_.J + static_cast<long>(j) * ld;
    axpy(cj, Jj, dx, n);
    const T ac = tabs(cj);
    for (int i = 0; i < n; ++i) w_.xi[i] += ac * tabs(Jj[i]);
  }
  for (int i = 0; i < n; ++i) x[i] += dx[i];
  for (int i = 0; i < k; ++i) v[i] += c[i];
  for (int j = k - 1; j >= 0; --j) {  // R du = v + c1 in place
    const T* Rj = w_.R + static_cast<long>(j) * ld;
    v[j] *= w_.rinv[j];
    axpy(-v[j], Rj, v, j);
  }
  for (int j = 0; j < k; ++j) {
    u[j] += v[j];
    if (!w_.ws_eq[j] && u[j] < T(0)) u[j] = T(0);
  }
  s_fresh_ = false;
}

template <typename T>
template <int I>
bool SolverCore<T>::drop_negative_multipliers(const ProblemView<T>& p, const T* q_eff, T tol) {
  bool dropped = false;
  // Each round drops the most negative inequality multiplier and recomputes: at most k rounds.
  // "Negative" relative to the multipliers' own size (tol max |u|): an absolute threshold
  // would keep, and then clip to 0, multipliers of a problem whose multipliers are all small,
  // which breaks the working set's stationarity by as much as they are.
  for (;;) {
    T umax = T(0);
    for (int j = 0; j < k_; ++j) umax = tmax(umax, tabs(w_.u[j]));
    const T thr = -tol * umax;
    int worst = -1;
    T wv = thr;
    for (int j = 0; j < k_; ++j) {
      if (!w_.ws_eq[j] && w_.u[j] < wv) {
        wv = w_.u[j];
        worst = j;
      }
    }
    // a working-set change like any other, inside the one budget (the active-set loop that
    // follows then reports kMaxIterations)
    if (worst < 0 || iterations_ >= budget_) break;
    drop_from_working_set<I>(worst);
    ++iterations_;
    recompute_primal_dual<I>(p, q_eff, false);  // the next round needs u only
    dropped = true;
  }
  if (dropped) recompute_primal_dual<I>(p, q_eff);  // x (and u again) for the final set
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
Status SolverCore<T>::run_active_set(const ProblemView<T>& p, const T* q_eff, const Tols& t, int budget) {
  (void)q_eff;
  const int n = n_;
  const int m = m_;
  T* x = w_.x;
  T* s = w_.s;
  s_fresh_ = false;
  implied_reset_ = false;
  // Equality rows never leave W and each is taken at most once per call (added, or marked
  // implied): the scan for the next one resumes where the last one stopped (from the start
  // again when a drop cleared the implied marks).
  // (When every equality row is a member, as in a warm start, there is nothing to scan.)
  int eq_members = 0;
  for (int j = 0; j < k_; ++j) eq_members += p.l[w_.ws_row[j]] == p.u[w_.ws_row[j]] ? 1 : 0;
  int eq_scan = eq_members == n_eq_rows_ ? m : 0;
  // Partial pricing: a full pass keeps its kCand most violated rows (by score) besides the
  // one it adds; the next selections re-test only those (one exact dot product each) and add
  // the most violated still violated, until none is left; only then a full pass again. Any
  // violated row is a valid Goldfarb-Idnani step (the dual objective still rises strictly);
  // the full pass, O(mn), was the largest cost of an iteration. Optimality is declared only
  // by a full pass that finds nothing.
  constexpr int kCand = 2;
  int cand[kCand];
  int ncand = 0;
  // Violation test: v > primal |b| + c n eps sum_j |a_j| (|x_j| + xi_j) — beyond the bound's
  // tolerance and beyond the rounding of a'x: of its evaluation (c n eps times the size of its
  // terms) and of x itself (xi: the magnitudes summed into each x_j since its last recompute,
  // so a bound x_j >= 0 met at x_j = -1e-18 after cancellation is not violated). Invariant
  // under scaling of a row and of the variables, and stricter than the promise (finalize:
  // primal (|b| + sum_j |a_j x_j|) + the same floor), which the answer therefore meets; NOT
  // relative to the terms of a'x at the promise's level: an iterate far away (a proximal step
  // on an LP column) would then satisfy its subproblem only loosely and the outer iterations
  // would crawl. sum_j |a_j| (|x_j| + xi_j) <= |a| (|x| + |xi|) brackets the test, so the sums
  // are formed only for a row inside the bracket.
  // (The evaluation-rounding factor is 16 eps, not c n eps: a dot product's error is rarely
  // near its worst case, and in float c n eps would exceed the tolerance.)
  T xn = T(0);
  const T neps = T(16) * std::numeric_limits<T>::epsilon();
  const T sp = tmin(t.primal, T(Floor<T>::select));
  auto violated = [&](const T* a, T nrm, T v, T b) -> bool {
    const T bb = sp * tabs(b);
    if (!(v > bb)) return false;
    if (v > bb + neps * nrm * xn) return true;
    return v > bb + neps * (vabs_dot<I>(a, x, n) + vabs_dot<I>(a, w_.xi, n));
  };
  for (;;) {
    if (implied_reset_) {
      eq_scan = 0;
      implied_reset_ = false;
    }
    // --- select the row to add -----------------------------------------------------------
    xn = std::sqrt(vdot<I>(x, x, n)) + std::sqrt(vdot<I>(w_.xi, w_.xi, n));
    int pr = -1;
    int sign = 0;
    for (int i = eq_scan; i < m; ++i) {  // equality rows first (as quadprog)
      if (w_.ws_pos[i] == kOutside && p.l[i] == p.u[i] && w_.row_norm[i] > T(0)) {
        pr = i;
        // only this row's slack is needed (a cold start adds all equalities this way, without
        // the O(mn) pass over every row)
        s[i] = row_dot<I>(p, i, x);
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
        if (w_.ws_pos[i] != kOutside) continue;  // added meanwhile, or marked implied
        const T* a = p.A + static_cast<long>(i) * p.lda;
        const T si = row_dot<I>(p, i, x);
        s[i] = si;
        const T nrm = w_.row_norm[i];
        const T l = p.l[i];
        const T uu = p.u[i];
        if (lower_finite(l)) {
          const T v = l - si;
          if (v > best * nrm && violated(a, nrm, v, l)) {
            best = v / nrm;
            pr = i;
            sign = 1;
            bi = c;
          }
        }
        if (upper_finite(uu)) {
          const T v = si - uu;
          if (v > best * nrm && violated(a, nrm, v, uu)) {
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
    if (pr < 0) pr = full_pricing_pass<I>(p, violated, cand, ncand, sign);
    if (pr < 0) {
      s_fresh_ = true;
      return Status::kOptimal;
    }
    const Status st = add_row<I>(p, t, pr, sign, budget);
    if (st != Status::kOptimal) return st;
  }
}

// One pass over every row outside W: slacks (kept for finalize), the most violated row by
// score v / |a| (returned, with its side in sign; -1 if none), and the kCand next ones as
// candidates for the following selections.
template <typename T>
template <int I, typename Violated>
int SolverCore<T>::full_pricing_pass(const ProblemView<T>& p, Violated& violated, int* cand, int& ncand, int& sign) {
  constexpr int kCand = 2;
  const int m = m_;
  const T* x = w_.x;
  T* s = w_.s;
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
  int pr = -1;
  T best = T(0);
  for (int i = 0; i < m; ++i) {
    const int pos = w_.ws_pos[i];
    if (pos >= 0) continue;
    const T l = p.l[i];
    const T uu = p.u[i];
    const bool lf = lower_finite(l);
    const bool uf = upper_finite(uu);
    if (!lf && !uf) continue;
    const T* a = p.A + static_cast<long>(i) * p.lda;
    const T si = row_dot<I>(p, i, x);
    s[i] = si;
    const T nrm = w_.row_norm[i];
    if (pos == kImplied || nrm == T(0)) continue;
    // a row below the lowest kept candidate (once there are kCand) cannot matter
    const T floor_score = ncand < kCand ? T(0) : cmin;
    int side = 0;
    T v = T(0);
    if (lf && l - si > floor_score * nrm && violated(a, nrm, l - si, l)) {
      side = 1;
      v = l - si;
    } else if (uf && si - uu > floor_score * nrm && violated(a, nrm, si - uu, uu)) {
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
  return pr;
}

// Adds row pr (side sign) to W, dropping blocking members on the way (partial steps). A row
// that turns out dependent on W is decided from the data, not from x: with n_p = N r, every x
// on W's affine set has n_p'x = sum_j r_j b_j, so the gap b_p - sum_j r_j b_j says whether the
// row is implied (gap within the primal tolerance of its terms: marked kImplied), or violated
// by every such x — then a member with r_j > 0 leaves (a partial step), or, with none, the
// rows {p} + W form a Farkas certificate, checked before kInfeasible is returned.
// Returns kOptimal to continue the iterations.
template <typename T>
template <int I>
Status SolverCore<T>::add_row(const ProblemView<T>& p, const Tols& t, int pr, int sign, int budget) {
  const int n = n_;
  const int ld = w_.n_max;
  T* x = w_.x;
  T* d = w_.d;
  T* r = w_.r;
  T* u = w_.u;
  const T inf = std::numeric_limits<T>::infinity();  // (blocking_member: why not kInfinity)
  const bool eq = p.l[pr] == p.u[pr];
  T b = bound_of(p, pr, sign);
  T sv = (sign > 0 ? w_.s[pr] : -w_.s[pr]) - b;  // <= 0 (up to rounding): violation of n'x >= b
  T up = T(0);                                   // multiplier being built for row pr
  const T norm_p = w_.row_norm[pr];
  normal_times_J<I>(p, pr, sign);  // d = J' n_p; kept valid through drops (rotated along)
  for (;;) {
    T nd = T(0);
    T nd2 = T(0);
    for (int j = 0; j < k_; ++j) nd += d[j] * d[j];
    for (int j = k_; j < n; ++j) nd2 += d[j] * d[j];
    nd += nd2;
    const bool dependent = nd2 <= t.dep * t.dep * nd;
    // r = R^-1 d1: the active normals' combination that reproduces n_p.
    for (int j = 0; j < k_; ++j) r[j] = d[j];
    for (int j = k_ - 1; j >= 0; --j) {
      const T* Rj = w_.R + static_cast<long>(j) * ld;
      r[j] *= w_.rinv[j];
      axpy(-r[j], Rj, r, j);
    }
    if (dependent) {
      T gap = b;
      T gsc = tabs(b);
      for (int j = 0; j < k_; ++j) {
        const T tj = r[j] * bound_of(p, w_.ws_row[j], w_.ws_sign[j]);
        gap -= tj;
        gsc += tabs(tj);
      }
      if (eq && gap < T(0)) {  // an equality may be taken from either side: the violated one
        sign = -sign;
        b = -b;
        sv = -sv;
        gap = -gap;
        for (int j = 0; j < n; ++j) d[j] = -d[j];
        for (int j = 0; j < k_; ++j) r[j] = -r[j];
      }
      // Implied when the gap is within the primal promise's tolerance for row p at x
      // (gap_scale), so that every point of W's affine set meets the row as finalize
      // measures it; sum_j |r_j b_j| counts only at its rounding level: two near-duplicate
      // members give r_j ~ +-1e8 that cancel, and primal * sum_j |r_j b_j| would then excuse a
      // violation of 0.25 on a row of size 4.
      // The gap is known only up to the representation error e = n_p - N r: r off by dr
      // (N dr = -e) moves sum_j r_j b_j by e'x_W for a point x_W of W's affine set, so a gap
      // within primal |terms| + sum_c |e_c x_c| is consistent (duplicate rows with r_j =
      // 1 + 5e-13 have a "gap" of 1e-9 relative that is only that error).
      if (!(gap > t.primal * gap_scale(p, pr, b, gsc)) || !(gap > representation_error<I>(p, pr, sign))) {
        w_.ws_pos[pr] = kImplied;
        ++n_implied_;
        return Status::kOptimal;
      }
    }
    T t1 = inf;
    const int drop = blocking_member(t, norm_p, t1);
    if (drop < 0 && dependent) {
      // dependent, violated beyond the tolerance by every point of W, nothing can leave:
      // infeasible if {p} + W form a certificate that excludes every point of sensible size;
      // otherwise the gap is within what the representation n_p = N r resolves (duplicate
      // rows, r off by rounding): the row counts as implied, and finalize's check of x judges
      // whether the answer meets it (optimal) or not (inaccurate).
      if (farkas_certificate<I>(p, pr, sign, t)) return Status::kInfeasible;
      w_.ws_pos[pr] = kImplied;
      ++n_implied_;
      return Status::kOptimal;
    }
    if (iterations_ >= budget) return Status::kMaxIterations;
    ++iterations_;
    // (sv <= 0 in exact arithmetic; a step is never taken backwards)
    const T t2 = dependent ? inf : tmax(T(0), -sv / nd2);
    // Nothing blocks (drop < 0): the full step, however long (t2 may exceed any finite
    // sentinel: a row with a tiny but independent J'n, e.g. a projected row at rounding level).
    const bool full = !dependent && (drop < 0 || t2 <= t1);
    const T step = full ? t2 : t1;
    if (!dependent) {
      const T dk = collapse_d2<I>();  // J2 d2 = dk * J(:, k)
      const T* Jk = w_.J + static_cast<long>(k_) * ld;
      axpy(step * dk, Jk, x, n);
      const T as = tabs(step * dk);
      for (int i = 0; i < n; ++i) w_.xi[i] += as * tabs(Jk[i]);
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
      return Status::kOptimal;
    }
    u[drop] = T(0);
    drop_from_working_set<I>(drop);
  }
}

// The scale of a dependent row's gap (add_row): the smaller of the primal promise's terms of
// row pr at x, |b_p| + sum_j |a_pj x_j|, and gsc = |b_p| + sum_j |r_j b_j|, plus gsc at its
// rounding level (c n eps / primal of it: the computed gap's own rounding, in units of primal).
// The smaller, because each alone can be too large: gsc when near-duplicate members give
// r_j ~ +-1e8 that cancel, the row's terms at x when x is a far intermediate iterate of the
// dual method (|x| ~ 1e10 before the last rows are added).
template <typename T>
T SolverCore<T>::gap_scale(const ProblemView<T>& p, int pr, T b, T gsc) const {
  const T own = tabs(b) + linalg::abs_dot(p.A + static_cast<long>(pr) * p.lda, w_.x, n_);
  return tmin(own, gsc) + noise_eps(n_) / tols_.primal * gsc;
}

// add_row's ratio test: the inequality member that blocks the step first (smallest u_j / r_j
// over r_j > 0 beyond r_tiny; ties to the smaller row index, a Bland-like rule against
// cycling), its ratio in t1; -1 and t1 = IEEE infinity when none blocks. The "nothing blocks"
// value is infinity, not kInfinity (1e20): the multipliers of rows scaled by 1e-83 are ~1e83,
// and a finite sentinel would hide every such member (then a dependent row looks unblocked
// and its "certificate" does not cancel). A step t changes every multiplier by t r_j: one that
// would overflow them (garbage multipliers of ~1e295 from a warm start at +-1e300) counts as
// not blocking (t1 is the smallest ratio: none is below the cap then); checked only beyond
// 1e20.
template <typename T>
int SolverCore<T>::blocking_member(const Tols& t, T norm_p, T& t1) const {
  const T* r = w_.r;
  const T* u = w_.u;
  const T inf = std::numeric_limits<T>::infinity();
  const T ratio_slack = T(1) + T(8) * std::numeric_limits<T>::epsilon();
  t1 = inf;
  int drop = -1;
  for (int j = 0; j < k_; ++j) {
    if (w_.ws_eq[j]) continue;
    const int row = w_.ws_row[j];
    if (r[j] * w_.row_norm[row] > t.r_tiny * norm_p) {
      // u/r can only be <= t1 if u <= t1 r up to rounding: divide only then
      if (!(u[j] <= t1 * r[j] * ratio_slack)) continue;
      const T ratio = u[j] / r[j];
      if (ratio < t1 || (ratio == t1 && drop >= 0 && row < w_.ws_row[drop])) {
        t1 = ratio;
        drop = j;
      }
    }
  }
  if (drop >= 0 && t1 > T(kInfinity)) {
    T rmax = T(1);
    for (int j = 0; j < k_; ++j) rmax = tmax(rmax, tabs(r[j]));
    if (!(t1 <= std::numeric_limits<T>::max() / (T(4) * rmax))) {
      drop = -1;
      t1 = inf;
    }
  }
  return drop;
}

// sum_c |e_c x_c| for e = n_p - N r (r = w_.r, the k_ members): the uncertainty of the gap
// of a dependent row (add_row). O(k n), formed only for dependent rows.
template <typename T>
template <int I>
T SolverCore<T>::representation_error(const ProblemView<T>& p, int pr, int sign) {
  const int n = n_;
  T* e = w_.z;
  const T* ap = p.A + static_cast<long>(pr) * p.lda;
  const T sp = sign > 0 ? T(1) : T(-1);
  for (int c = 0; c < n; ++c) e[c] = sp * ap[c];
  for (int j = 0; j < k_; ++j) {
    const T sg = w_.ws_sign[j] > 0 ? T(1) : T(-1);
    axpy(-w_.r[j] * sg, p.A + static_cast<long>(w_.ws_row[j]) * p.lda, e, n);
  }
  return vabs_dot<I>(e, w_.x, n);
}

// The Farkas certificate of "row pr (side sign) is violated by every point of W's affine set
// and no member can leave": y_pr = -sign, y_row(j) = r_j sign_j (r_j <= 0 for inequality
// members; the tiny positive ones the ratio test ignored count as 0). Then
// sum_i y_i a_i = -(n_p - N r) ~ 0 and sum_i y_i beta_i = -(b_p - sum_j r_j b_j) < 0, with
// beta_i the bound y_i acts on (u_i for y_i > 0, l_i for y_i < 0). Checked in the solver's
// scalar: |A'y|_inf <= cert * max_c sum_i |y_i a_ic| and the bound gap > primal * sum_i |y_i beta_i|.
template <typename T>
template <int I>
bool SolverCore<T>::farkas_certificate(const ProblemView<T>& p, int pr, int sign, const Tols& t) {
  const int n = n_;
  ensure_scales(p);
  T* res = w_.z;
  T* mag = w_.tmp;
  const T* ap = p.A + static_cast<long>(pr) * p.lda;
  const T yp = sign > 0 ? T(-1) : T(1);
  for (int c = 0; c < n; ++c) {
    res[c] = yp * ap[c];
    mag[c] = tabs(ap[c]);
  }
  T fb = yp * (sign > 0 ? p.l[pr] : p.u[pr]);  // sum_i y_i beta_i
  T fsc = tabs(fb);
  for (int j = 0; j < k_; ++j) {
    const T rj = w_.r[j];
    if (!w_.ws_eq[j] && rj > T(0)) continue;
    const int row = w_.ws_row[j];
    const T yj = rj * T(w_.ws_sign[j]);
    if (yj == T(0)) continue;
    const T* a = p.A + static_cast<long>(row) * p.lda;
    axpy(yj, a, res, n);
    const T ay = tabs(yj);
    for (int c = 0; c < n; ++c) mag[c] += ay * tabs(a[c]);
    const T beta = yj > T(0) ? p.u[row] : p.l[row];
    fb += yj * beta;
    fsc += tabs(yj * beta);
  }
  // In natural units (|x_c| <= Z dv_c), any x meeting the rows of y within the primal
  // tolerance satisfies (A'y)'x >= gap - primal (fsc + Z m1) with m1 = sum_c mag_c dv_c, so
  // the certificate excludes every such x with Z < X = (gap - primal fsc) / (r1 + primal m1),
  // r1 = sum_c |(A'y)_c| dv_c. Accepted when X is at least 1e4 (float: 100) times the rows' own scale
  // fsc / m1 (|b| / |a| in natural units): a relative gap above ~1e-5 with A'y small. (100
  // times let a gap of 1.3e-7 relative through on an LP whose optimum is 1e6 natural units
  // out, the units not equilibrating variables scaled by 1e±11.)
  // Also componentwise in natural units: |(A'y)_c| dv_c <= cert mag_c dv_c + c n eps max_c'
  // mag_c' dv_c' for every column (mag_c = sum_i |y_i a_ic|). A column whose terms are tiny
  // (a variable scaled by 1e11 that the natural units do not fully equilibrate) is invisible
  // in the max and in r1, and a certificate that does not cancel it only excludes points with
  // small x_c: the optimum may have x_c = 1e11. The rounding term keeps columns whose only
  // entries are rounding residue (1e-17 beside O(1) terms) from vetoing a true certificate.
  T rmax = T(0);
  T mmax = T(0);
  T r1 = T(0);
  T m1 = T(0);
  T mdmax = T(0);
  for (int c = 0; c < n; ++c) {
    rmax = tmax(rmax, tabs(res[c]));
    mmax = tmax(mmax, mag[c]);
    r1 += tabs(res[c]) * w_.dv[c];
    m1 += mag[c] * w_.dv[c];
    mdmax = tmax(mdmax, mag[c] * w_.dv[c]);
  }
  const T round = noise_eps(n) * mdmax;
  bool componentwise = true;
  for (int c = 0; componentwise && c < n; ++c)
    componentwise = tabs(res[c]) * w_.dv[c] <= t.cert * mag[c] * w_.dv[c] + round;
  const T gap = -fb - t.primal * fsc;
  const bool ok = gap > T(0) && rmax <= t.cert * mmax && componentwise &&
                  gap * m1 >= T(Floor<T>::reach) * fsc * (r1 + t.primal * m1);
  if (ok) {
    infeas_row_ = pr;
    infeas_sign_ = sign;
  }
  return ok;
}

// After finalize(kInfeasible): y becomes the certificate found by farkas_certificate (or the
// zero row's unit vector), the form ResultView::farkas documents.
template <typename T>
void SolverCore<T>::write_farkas(const ProblemView<T>& p) {
  for (int i = 0; i < p.m; ++i) w_.y[i] = T(0);
  if (infeas_row_ < 0 || infeas_row_ >= p.m) return;
  w_.y[infeas_row_] = infeas_sign_ > 0 ? T(-1) : T(1);
  for (int j = 0; j < k_; ++j) {
    const T rj = w_.r[j];
    if (!w_.ws_eq[j] && rj > T(0)) continue;
    w_.y[w_.ws_row[j]] = rj * T(w_.ws_sign[j]);
  }
}

// ------------------------------------------------------------------------------------------
// Unboundedness certificate: P d ~ 0, q'd < 0, A d inside the recession cone of the bounds.
// ------------------------------------------------------------------------------------------
// A direction d certifies unboundedness when, at the rounding level (8 n eps) of its own terms
// plus d's size in natural units (Z_d = max_k |d_k| / dv_k times max_k |P_ik| dv_k, or
// max_j |a_ij| dv_j: a component of P d or A d whose terms all vanish, as a row of P that
// meets d only in its rounding-level components, is judged against d's size, not against that
// rounding), P d = 0, q'd < 0, and A d lies in the recession cone of the finite bounds: then
// x + t d stays feasible and the objective falls linearly without bound. Rounding level, not
// a looser tolerance: a definite P with a tiny eigenvalue (1e-12 relative) has a finite
// minimizer, however far. Needs the natural units (proximal mode: formed by factorize).
template <typename T>
bool SolverCore<T>::unbounded_direction(const ProblemView<T>& p, const T* dir) const {
  const int n = p.n;
  const T lev = T(8) * T(n) * std::numeric_limits<T>::epsilon();
  T dmax_abs = T(0);
  for (int i = 0; i < n; ++i) dmax_abs = tmax(dmax_abs, tabs(dir[i]));
  if (!(dmax_abs > T(0))) return false;
  const T qd = dot(p.q, dir, n);
  if (!(qd < -lev * linalg::abs_dot(p.q, dir, n))) return false;
  const T zd = natural_size(dir, n);
  for (int i = 0; i < n; ++i) {
    const T* Pi = p.P + static_cast<long>(i) * p.ldp;
    const T pd = dot(Pi, dir, n);
    if (tabs(pd) > lev * (linalg::abs_dot(Pi, dir, n) + zd * w_.pmax[i])) return false;
  }
  for (int i = 0; i < p.m; ++i) {
    const T* a = p.A + static_cast<long>(i) * p.lda;
    const T ad = dot(a, dir, n);
    const T lim = lev * (linalg::abs_dot(a, dir, n) + zd * w_.amax[i]);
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
  // the objective, is the same for P and (P + P')/2), then the bounds. tmp = P x, z = A'y
  // (kept apart: their sizes are the relative residual's reference).
  T* px = w_.tmp;
  T* aty = w_.z;
  T obj = T(0);
  T gscale = T(0);  // magnitude of the terms of g (certificate_tight's reference)
  for (int i = 0; i < n; ++i) {
    const T v = vdot<I>(p.P + static_cast<long>(i) * p.ldp, x, n);
    px[i] = v;
    aty[i] = T(0);
    obj += x[i] * (T(0.5) * v + p.q[i]);
    gscale = tmax(gscale, tabs(v) + tabs(p.q[i]));
  }
  if (s_fresh_) {
    // run_active_set() computed A x for every row outside W that has a bound; the members
    // remain (free rows, never in W and without a bound, enter no residual)
    for (int j = 0; j < k_; ++j) {
      const int row = w_.ws_row[j];
      w_.s[row] = vdot<I>(p.A + static_cast<long>(row) * p.lda, x, n);
    }
  } else {
    for (int i = 0; i < m; ++i) w_.s[i] = vdot<I>(p.A + static_cast<long>(i) * p.lda, x, n);
  }
  for (int j = 0; j < k_; ++j) {
    const int row = w_.ws_row[j];
    vaxpy<I>(w_.y[row], p.A + static_cast<long>(row) * p.lda, aty, n);
  }
  gscale_ = gscale;
  KktResiduals<T> kkt;
  for (int i = 0; i < n; ++i) kkt.stationarity = tmax(kkt.stationarity, tabs(px[i] + p.q[i] + aty[i]));
  // kkt.primal: formed by relative_residuals' pass over the rows (one pass for both)
  // Dual feasibility and complementarity: only working-set rows have y != 0 (the others were
  // set to 0 above), so this loop runs over W instead of branching on y's sign for every row.
  for (int j = 0; j < k_; ++j) {
    const int i = w_.ws_row[j];
    const T si = w_.s[i];
    const T yi = w_.y[i];
    if (yi > T(0)) {
      if (!upper_finite(p.u[i]))
        kkt.dual = tmax(kkt.dual, yi);
      else
        kkt.complementarity = tmax(kkt.complementarity, yi * tabs(si - p.u[i]));
    } else if (yi < T(0)) {
      if (!lower_finite(p.l[i]))
        kkt.dual = tmax(kkt.dual, -yi);
      else
        kkt.complementarity = tmax(kkt.complementarity, -yi * tabs(si - p.l[i]));
    }
  }
  n_ = n;
  m_ = m;
  objective_ = obj;
  kkt_ = kkt;
  status_ = st;
  relative_residuals<I>(p, px, aty);
  bool ok = finite(obj) && finite(kkt.stationarity) && finite(kkt_.primal);
  for (int i = 0; ok && i < n; ++i) ok = finite(w_.x_out[i]);
  for (int j = 0; ok && j < k_; ++j) ok = finite(w_.u[j]);  // y is 0 outside W
  if (!ok) {
    const int it = iterations_;
    write_zero_result(n, m, Status::kNumericalError);
    iterations_ = it;
    factor_valid_ = false;
    k_ = 0;
    have_x_ = false;
    return;
  }
  if (st == Status::kInfeasible) write_farkas(p);
}

// The relative residuals the status promises (kkt_.rel_*), from finalize's P x (px), A'y
// (aty) and slacks. Each ratio is first formed with a cheap denominator that is a lower bound
// of the exact one (|P x|_i + |q_i| + |A'y|_i <= |q_i| + sum_j |P_ij x_j| + sum_k |A_ki y_k|;
// |a_i x| <= sum_j |a_ij x_j|), so it bounds the exact ratio from above; only where that
// bound exceeds the tolerance is the exact denominator formed (O(n) per entry, rare).
template <typename T>
template <int I>
void SolverCore<T>::relative_residuals(const ProblemView<T>& p, const T* px, const T* aty) {
  const int n = p.n;
  const T* x = w_.x;
  const Tols& t = tols_;
  auto ratio = [](T num, T den) { return num == T(0) ? T(0) : (den > T(0) ? num / den : T(kInfinity)); };
  // stationarity and rows: beyond their rounding level (grad_floor, row floor), relative to
  // the size of their terms
  const T neps = noise_eps(n);
  bool eta_ready = false;
  T zx = T(0);
  T yz = T(0);
  T st = T(0);
  for (int i = 0; i < n; ++i) {
    const T g = tabs(px[i] + p.q[i] + aty[i]);
    T rel = ratio(g, tabs(px[i]) + tabs(p.q[i]) + tabs(aty[i]));
    if (rel > t.stat) {
      T den = tabs(p.q[i]) + vabs_dot<I>(p.P + static_cast<long>(i) * p.ldp, x, n);
      for (int j = 0; j < k_; ++j) {
        const int row = w_.ws_row[j];
        den += tabs(p.A[static_cast<long>(row) * p.lda + i] * w_.y[row]);
      }
      // the exact terms with the evaluation's own rounding only (the floor below is at least
      // that): enough for most components, without the natural units
      rel = ratio(tmax(T(0), g - neps * den), den);
      if (rel <= t.stat) {
        st = tmax(st, rel);
        continue;
      }
      if (!eta_ready) {
        multiplier_noise();
        ensure_scales(p);
        zx = natural_size(x, n);
        yz = multiplier_size(p, zx);
        eta_ready = true;
      }
      const T nat = zx * w_.pmax[i] + yz * w_.acol[i];  // the component's natural size
      const T fl = neps * den + tmin(neps * (grad_floor(p, i) + nat), tmax(T(0.5) * t.stat, neps) * nat);
      rel = ratio(tmax(T(0), g - fl), den);
    }
    st = tmax(st, rel);
  }
  auto row_ratio = [&](int i, T dist, T bound) {
    T rel = ratio(dist, tabs(bound) + tabs(w_.s[i]));
    if (rel > t.primal) {
      const T* a = p.A + static_cast<long>(i) * p.lda;
      const T terms = vabs_dot<I>(a, x, n);
      rel = ratio(tmax(T(0), dist - neps * terms), tabs(bound) + terms);  // (as above)
      if (rel <= t.primal) return rel;
      ensure_scales(p);
      const T zr = natural_size(x, n);
      const T nat = zr * w_.amax[i];  // the row's natural size
      // beyond the evaluation's rounding (c n eps |terms|) and x's (capped: see README)
      const T fl = neps * terms + tmin(neps * (vabs_dot<I>(a, w_.xi, n) + nat), tmax(T(0.5) * t.primal, neps) * nat);
      rel = ratio(tmax(T(0), dist - fl), tabs(bound) + terms);
    }
    return rel;
  };
  T pr = T(0);
  T primal = T(0);  // kkt_.primal, the largest absolute violation (finalize's KktResiduals)
  for (int i = 0; i < p.m; ++i) {
    const bool lf = lower_finite(p.l[i]);
    const bool uf = upper_finite(p.u[i]);
    if (!lf && !uf) continue;  // a free row is never in W (y = 0): no residual, s not needed
    const T si = w_.s[i];
    const T vlo = lf ? p.l[i] - si : T(0);
    const T vhi = uf ? si - p.u[i] : T(0);
    primal = tmax(primal, tmax(vlo, vhi));
    if (vlo > T(0)) pr = tmax(pr, row_ratio(i, vlo, p.l[i]));
    if (vhi > T(0)) pr = tmax(pr, row_ratio(i, vhi, p.u[i]));
  }
  kkt_.primal = primal;
  T co = T(0);
  for (int j = 0; j < k_; ++j) {
    const int i = w_.ws_row[j];
    if (w_.y[i] == T(0)) continue;
    const T bound = w_.y[i] > T(0) ? p.u[i] : p.l[i];
    co = tmax(co, row_ratio(i, tabs(w_.s[i] - bound), bound));
  }
  kkt_.rel_stationarity = st;
  kkt_.rel_primal = pr;
  kkt_.rel_complementarity = co;
}

// The rounding allowance c n eps of this scalar (c = Floor<T>::noise: 64 for double, far
// below any tolerance: 64 n eps = 1.4e-12 at n = 100; 4 for float, where c n eps exceeds
// the tolerance floors at n > 20: the promise then includes the evaluation's own rounding).
template <typename T>
T SolverCore<T>::noise_eps(int n) {
  return T(Floor<T>::noise) * T(n) * std::numeric_limits<T>::epsilon();
}

// sum_j |P_ij| xi_j + sum_{k in W} |a_ki| eta_k: the size of the rounding that x (xi) and
// the multipliers (eta, multiplier_noise) carry into g_i = (P x + q + A'y)_i, per unit of
// c n eps. A component whose terms all vanish at the solution (a multiplier converging to 0,
// x_i = 2e-15 where 0 is exact) is then judged against that, not against its own noise.
template <typename T>
T SolverCore<T>::grad_floor(const ProblemView<T>& p, int i) const {
  T f = linalg::abs_dot(p.P + static_cast<long>(i) * p.ldp, w_.xi, p.n);
  for (int j = 0; j < k_; ++j) f += tabs(p.A[static_cast<long>(w_.ws_row[j]) * p.lda + i]) * w_.eta[j];
  return f;
}

// Y = max(max_{k in W} |y_k| / er_k, G): the multipliers' size in natural units, at least the
// data's natural gradient size G = max_j |q_j| dv_j: where the multipliers at the solution are
// all small next to q (the optimum sits where q is balanced by few rows) the others are noise
// of q's size. (Not x's size: an iterate running away along a near-recession direction would
// then hide a gradient of q's size behind its own magnitude.)
template <typename T>
T SolverCore<T>::multiplier_size(const ProblemView<T>& p, T zx) const {
  (void)zx;
  T y = T(0);
  for (int j = 0; j < k_; ++j) y = tmax(y, tabs(w_.u[j]) / w_.er[w_.ws_row[j]]);
  for (int j = 0; j < p.n; ++j) y = tmax(y, tabs(p.q[j]) * w_.dv[j]);
  return y;
}

// eta = |R^-1| |R| |u|: the componentwise bound of the rounding of u = R^-1 w (Skeel), which
// carries R's conditioning. R^-1 is formed explicitly into the strictly lower triangle of R's
// storage (transposed; R itself is upper), O(k^3 / 6): only when a stationarity component
// failed its cheap test.
template <typename T>
void SolverCore<T>::multiplier_noise() {
  const int k = k_;
  const int ld = w_.n_max;
  T* R = w_.R;
  auto Rij = [&](int i, int j) { return R[static_cast<long>(j) * ld + i]; };      // i <= j
  auto X = [&](int i, int j) -> T& { return R[static_cast<long>(i) * ld + j]; };  // i < j: (R^-1)_ij
  for (int c = 0; c < k; ++c) {
    for (int i = c - 1; i >= 0; --i) {
      T v = Rij(i, c) * w_.rinv[c];
      for (int j = i + 1; j < c; ++j) v += Rij(i, j) * X(j, c);
      X(i, c) = -v * w_.rinv[i];
    }
  }
  T* tt = w_.d;  // (tmp and z hold the callers' P x / gradient and magnitudes)
  for (int i = 0; i < k; ++i) {
    T v = T(0);
    for (int j = i; j < k; ++j) v += tabs(Rij(i, j)) * tabs(w_.u[j]);
    tt[i] = v;
  }
  for (int i = 0; i < k; ++i) {
    T v = tabs(w_.rinv[i]) * tt[i];
    for (int j = i + 1; j < k; ++j) v += tabs(X(i, j)) * tt[j];
    w_.eta[i] = v;
  }
}

// "Optimal" is a promise: the relative residuals within the documented tolerances.
template <typename T>
bool SolverCore<T>::accepted(const Tols& t) const {
  return kkt_.rel_stationarity <= t.stat && kkt_.rel_primal <= t.primal && kkt_.rel_complementarity <= t.primal;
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
  n_implied_ = 0;
  for (int i = 0; i < m; ++i) w_.ws_pos[i] = kOutside;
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
// Tolerances in T, derived from the (double) Options. For float they are derived only when
// the Options changed: on an M4F (no double FPU) each derivation is ~10 soft-double helper
// calls; the Options' bytes are compared instead, which needs no floating point. For double
// the derivation is cheaper than the comparison.
template <typename T>
void SolverCore<T>::derive_tolerances(const Options& opt) {
  // Padding bytes can only make equal Options compare unequal (one derivation more), never the
  // reverse, so comparing the representation is safe here.
  const bool derive = sizeof(T) >= sizeof(double) || !tols_set_ ||
                      // NOLINTNEXTLINE(bugprone-suspicious-memory-comparison)
                      std::memcmp(&opt, &tols_for_, sizeof(Options)) != 0;
  if (!derive) return;
  tols_.primal = T(dmax(opt.primal_tol, Floor<T>::primal));
  tols_.cert = T(dmax(opt.certificate_tol, Floor<T>::cert));
  tols_.dual = T(dmax(opt.dual_tol, Floor<T>::dual));
  tols_.dep = T(dmax(opt.dependence_tol, Floor<T>::dep));
  tols_.stat = T(dmax(opt.stationarity_tol, Floor<T>::stat));
  tols_.r_tiny = T(Floor<T>::r_tiny);
  tols_.pivot_rel = T(dmax(opt.singular_pivot_tol, Floor<T>::pivot));
  if (sizeof(T) < sizeof(double)) std::memcpy(&tols_for_, &opt, sizeof(Options));
  tols_set_ = true;
}

// The factor and the initial working set: kept (warm, matrices unchanged: members whose bound
// became infinite leave, equality flags follow l == u) or rebuilt (factorize, then re-add the
// previous working set). Returns kOptimal, or the status that ends the solve.
template <typename T>
template <int I>
Status SolverCore<T>::prepare(const ProblemView<T>& p, const Options& opt, bool reuse) {
  const int m = p.m;
  for (int i = 0; i < m; ++i) w_.ws_pos[i] = kOutside;
  if (reuse) {
    for (int j = 0; j < k_; ++j) w_.ws_pos[w_.ws_row[j]] = j;
    for (int j = k_ - 1; j >= 0; --j) {
      const int row = w_.ws_row[j];
      const bool fin = w_.ws_sign[j] > 0 ? lower_finite(p.l[row]) : upper_finite(p.u[row]);
      if (!fin) {
        drop_from_working_set<I>(j);
      } else {
        w_.ws_eq[j] = p.l[row] == p.u[row] ? 1 : 0;
      }
    }
    return Status::kOptimal;
  }
  const int old_k = (opt.warm_start || pending_ws_) ? k_ : 0;
  n_ = p.n;
  m_ = m;
  convexified_ = false;
  boost_ = 0;
  aug_mu_ = T(0);
  const Status fs = factorize<I>(p, opt, tols_, 0);
  k_ = 0;
  pending_ws_ = false;
  if (fs != Status::kOptimal) {
    factor_valid_ = false;
    have_x_ = false;
    write_zero_result(p.n, m, p_finite(p) ? fs : Status::kInvalidInput);
    return status_;
  }
  readd_working_set<I>(p, old_k, tols_);
  return Status::kOptimal;
}

// A step that recomputes x and u from the factor of the working set (numerically stable: the
// two parts of x are P-orthogonal) and continues the iterations: it removes the rounding an
// incrementally updated x accumulates along a long path. Counts as one step of the budget.
template <typename T>
template <int I>
Status SolverCore<T>::refine(const ProblemView<T>& p, const T* qv) {
  if (iterations_ >= budget_) return Status::kMaxIterations;
  ++iterations_;
  recompute_primal_dual<I>(p, qv);
  drop_negative_multipliers<I>(p, qv, tols_.dual);
  return run_active_set<I>(p, qv, tols_, budget_);
}

// One equality-constrained start from the working set, then the active-set iterations. With
// defer (direct mode), an optimal run's refinement is left to solve_impl, which decides on the
// KKT certificate finalize computes anyway (certificate_tight, accepted); "infeasible" is
// re-checked after a refinement before it is believed.
template <typename T>
template <int I>
Status SolverCore<T>::subproblem(const ProblemView<T>& p, const T* qv, bool defer) {
  recompute_primal_dual<I>(p, qv);
  drop_negative_multipliers<I>(p, qv, tols_.dual);
  const int it0 = iterations_;
  Status r = run_active_set<I>(p, qv, tols_, budget_);
  if (iterations_ == it0) return r;
  if ((r == Status::kOptimal && !defer) || r == Status::kInfeasible) r = refine<I>(p, qv);
  return r;
}

// Proximal convergence, on the ORIGINAL problem's stationarity: g = P x + q + A'y at the
// subproblem's solution (= D (x_c - x) up to rounding), componentwise against the size of its
// terms: the largest |g_i| / (|q_i| + sum_j |P_ij x_j| + sum_k |A_ki y_k|) beyond the
// rounding floor, which finalize's promise measures too; converged below stat / 2 (room for
// their different rounding).
template <typename T>
T SolverCore<T>::prox_residual(const ProblemView<T>& p) {
  const int n = p.n;
  const T* x = w_.x;
  T* g = w_.z;
  T* mag = w_.tmp;
  for (int i = 0; i < n; ++i) {
    const T* Pi = p.P + static_cast<long>(i) * p.ldp;
    g[i] = dot(Pi, x, n) + p.q[i];
    mag[i] = tabs(p.q[i]) + linalg::abs_dot(Pi, x, n);
  }
  for (int j = 0; j < k_; ++j) {
    const T* a = p.A + static_cast<long>(w_.ws_row[j]) * p.lda;
    const T yj = w_.ws_sign[j] > 0 ? -w_.u[j] : w_.u[j];
    axpy(yj, a, g, n);
    const T ay = tabs(yj);
    for (int i = 0; i < n; ++i) mag[i] += ay * tabs(a[i]);
  }
  T worst = T(0);
  bool eta_ready = false;
  T zx = T(0);
  T yz = T(0);
  for (int i = 0; i < n; ++i) {
    T gi = tabs(g[i]);
    if (!(gi > T(0.5) * tols_.stat * mag[i])) {
      if (gi > T(0)) worst = tmax(worst, gi / mag[i]);
      continue;
    }
    if (!eta_ready) {
      multiplier_noise();
      zx = natural_size(x, n);
      yz = multiplier_size(p, zx);
      eta_ready = true;
    }
    const T nat = zx * w_.pmax[i] + yz * w_.acol[i];
    gi = tmax(T(0), gi - noise_eps(n) * mag[i] -
                        tmin(noise_eps(n) * (grad_floor(p, i) + nat), tmax(T(0.5) * tols_.stat, noise_eps(n)) * nat));
    if (gi == T(0)) continue;
    worst = tmax(worst, mag[i] > T(0) ? gi / mag[i] : T(kInfinity));
  }
  return worst;
}

// d = Z w with w = [-L11^-T l; 1; 0] for column c of C = Z'PZ as negative_curvature factored
// it (L11 its first c columns, l row c of them): w'Cw is column c's pivot (negative: a
// direction of negative curvature; ~0: a flat one). Zeroed (flat) columns of L11 give w_j = 0.
// Written to w_.dir; O((n - k)^2 + n (n - k)).
template <typename T>
template <int I>
void SolverCore<T>::face_direction(int col) {
  const int n = n_;
  const int k = k_;
  const int r = n - k;
  const int ld = w_.n_max;
  auto C = [&](int a, int b) -> T { return w_.R[static_cast<long>(k + a) + static_cast<long>(k + b) * ld]; };
  T* w = w_.tmp;
  for (int a = 0; a < r; ++a) w[a] = T(0);
  w[col] = T(1);
  for (int j = col - 1; j >= 0; --j) {
    const T ljj = C(j, j);
    if (ljj == T(0)) continue;
    T v = -C(col, j);
    for (int a = j + 1; a < col; ++a) v -= C(a, j) * w[a];
    w[j] = v / ljj;
  }
  T* d = w_.dir;
  for (int i = 0; i < n; ++i) d[i] = T(0);
  for (int a = 0; a < r; ++a) {
    if (w[a] != T(0)) vaxpy<I>(w[a], w_.J + static_cast<long>(k + a) * ld, d, n);
  }
}

// The reduced Hessian on the working set: Z = J(:, k..n-1) spans the null space of W's
// normals with Z'(P + D)Z = I, so Z'PZ = I - Z'DZ =: C ((n-k)^2, built in the unused lower
// right block of R's storage). A Cholesky of C with a pivot below -1e-8 (C is I-scaled: that
// is d'Pd < -1e-8 d'(P + D)d) gives d = Z w with C's Schur complement as d'Pd < 0, A_W d = 0:
// written to w_.dir, oriented so that it descends (g'd <= 0). Pivots within 1e-8 of zero count
// as flat directions (convex, not strictly). O(n (n-k)^2); only in convexified mode.
template <typename T>
template <int I>
bool SolverCore<T>::negative_curvature(const ProblemView<T>& p) {
  const int n = n_;
  const int k = k_;
  const int r = n - k;
  if (r <= 0) return false;
  const int ld = w_.n_max;
  const T tau = sizeof(T) >= sizeof(double) ? T(1e-8) : T(1e-3);
  auto C = [&](int a, int b) -> T& { return w_.R[static_cast<long>(k + a) + static_cast<long>(k + b) * ld]; };
  auto Z = [&](int a) { return w_.J + static_cast<long>(k + a) * ld; };
  for (int b = 0; b < r; ++b) {
    const T* zb = Z(b);
    for (int a = b; a < r; ++a) {
      const T* za = Z(a);
      T sdz = T(0);
      for (int i = 0; i < n; ++i) sdz += w_.prox_d[i] * za[i] * zb[i];
      C(a, b) = (a == b ? T(1) : T(0)) - sdz;
    }
  }
  int neg = -1;
  T negpiv = T(0);
  face_definite_ = true;
  flat_col_ = -1;
  for (int c = 0; c < r && neg < 0; ++c) {
    T piv = C(c, c);
    for (int j = 0; j < c; ++j) piv -= C(c, j) * C(c, j);
    if (piv < -tau) {
      neg = c;
      negpiv = piv;
      break;
    }
    if (piv <= tau) {  // flat: no curvature to factor, the column leaves the factor
      face_definite_ = false;
      if (flat_col_ < 0) flat_col_ = c;
      for (int a = c; a < r; ++a) C(a, c) = T(0);
      continue;
    }
    const T lc = std::sqrt(piv);
    C(c, c) = lc;
    for (int a = c + 1; a < r; ++a) {
      T v = C(a, c);
      for (int j = 0; j < c; ++j) v -= C(a, j) * C(c, j);
      C(a, c) = v / lc;
    }
  }
  if (neg < 0) return false;
  face_definite_ = false;
  (void)negpiv;
  face_direction<I>(neg);
  T* d = w_.dir;
  // confirm on P itself (d'Pd < 0), and orient d downhill: g = P x + q (A_W d = 0)
  T dpd = T(0);
  T gd = T(0);
  for (int i = 0; i < n; ++i) {
    const T* Pi = p.P + static_cast<long>(i) * p.ldp;
    dpd += d[i] * vdot<I>(Pi, d, n);
    gd += d[i] * (vdot<I>(Pi, w_.x, n) + p.q[i]);
  }
  if (!(dpd < T(0))) return false;
  if (gd > T(0)) {
    for (int i = 0; i < n; ++i) d[i] = -d[i];
  }
  return true;
}

// At a point with negative curvature d on its working set (negative_curvature): move along d,
// which keeps W's rows and lowers the objective, to the first row outside W it meets; the
// proximal iterations go on from there (x_c). With no row in the way the objective is
// unbounded below along d: kNonconvex, d the certificate. Counts as one step.
template <typename T>
template <int I>
Status SolverCore<T>::escape_along_direction(const ProblemView<T>& p, T cap, bool need_row) {
  const int n = n_;
  const T* d = w_.dir;
  T tmin = cap;
  for (int i = 0; i < p.m; ++i) {
    // (an edge extension, need_row, also passes rows implied by W: dependent on it, A_i d = 0
    // but for rounding, which at a degenerate vertex would stop it at t = 0; the subproblem
    // from the new centre enforces every row)
    if (w_.ws_pos[i] >= 0 || (need_row && w_.ws_pos[i] == kImplied)) continue;
    const T* a = p.A + static_cast<long>(i) * p.lda;
    const T ad = vdot<I>(a, d, n);
    const T lim = noise_eps(n) * vabs_dot<I>(a, d, n);
    const T s = vdot<I>(a, w_.x, n);
    if (ad > lim && upper_finite(p.u[i])) tmin = tmin < (p.u[i] - s) / ad ? tmin : tmax(T(0), (p.u[i] - s) / ad);
    if (ad < -lim && lower_finite(p.l[i])) tmin = tmin < (p.l[i] - s) / ad ? tmin : tmax(T(0), (p.l[i] - s) / ad);
  }
  if (need_row && !(tmin < cap && tmin > T(0))) return Status::kNotSolved;
  if (!(tmin < T(kInfinity))) return Status::kNonconvex;
  for (int i = 0; i < n; ++i) w_.x_prox[i] = w_.x[i] + tmin * d[i];
  return Status::kOptimal;
}

// The working set's face is strictly convex (negative_curvature found every pivot of
// C = Z'PZ above its threshold, face_definite_), but the proximal iterations approach its
// minimizer only at the rate D / (lambda + D) per outer iteration, and convexified weights
// are as large as P's own entries (a rate near 1). The face's minimizer is one Newton step
// away: w = -C^-1 Z'g (g = P x + q; A_W Z = 0, so W's rows and multipliers drop out), taken
// as far as the first row outside W allows (escape_along_direction, capped at the full step)
// and made the next proximal centre. Uses C's factor as negative_curvature left it in R's
// lower right block. O(n^2 + n (n - k)); counts as one step.
template <typename T>
template <int I>
bool SolverCore<T>::face_newton(const ProblemView<T>& p) {
  const int n = n_;
  const int k = k_;
  const int r = n - k;
  const int ld = w_.n_max;
  auto C = [&](int a, int b) -> T { return w_.R[static_cast<long>(k + a) + static_cast<long>(k + b) * ld]; };
  auto Z = [&](int a) { return w_.J + static_cast<long>(k + a) * ld; };
  T* g = w_.z;
  T* w = w_.tmp;
  for (int i = 0; i < n; ++i) g[i] = vdot<I>(p.P + static_cast<long>(i) * p.ldp, w_.x, n) + p.q[i];
  for (int a = 0; a < r; ++a) w[a] = -vdot<I>(Z(a), g, n);
  for (int a = 0; a < r; ++a) {  // L y = -Z'g
    T v = w[a];
    for (int b = 0; b < a; ++b) v -= C(a, b) * w[b];
    w[a] = v / C(a, a);
  }
  for (int a = r - 1; a >= 0; --a) {  // L' w = y
    T v = w[a];
    for (int b = a + 1; b < r; ++b) v -= C(b, a) * w[b];
    w[a] = v / C(a, a);
  }
  T* d = w_.dir;
  for (int i = 0; i < n; ++i) d[i] = T(0);
  for (int a = 0; a < r; ++a) vaxpy<I>(w[a], Z(a), d, n);
  (void)escape_along_direction<I>(p, T(1), false);
  return true;
}

// On a working set that held for the last outer iteration, the proximal steps repeat: along
// a direction without curvature (an LP's edge) by the same s = x_{k+1} - x_k each time, so a
// long edge (Klee-Minty's, 5^n long) costs |edge| / |s| outer iterations. The step is
// extended instead: x + t s with t the minimizer of the objective along s
// (-g's / s'Ps, g = P x + q; unbounded for s'Ps <= 0), stopped at the first row outside W
// in the way (escape_along_direction), and the result becomes the next proximal centre (any
// centre is valid; the objective falls and the point stays feasible for the rows the
// ratio test saw). Nothing is done when s does not descend or nothing stops it (the
// unbounded test judges that case). O(n^2 + m n); one step when taken.
template <typename T>
template <int I>
bool SolverCore<T>::extrapolate_step(const ProblemView<T>& p) {
  const int n = n_;
  const int k = k_;
  const int ld = w_.n_max;
  T* s = w_.dir;
  T* g = w_.z;
  T* c = w_.tmp;
  for (int i = 0; i < n; ++i) g[i] = vdot<I>(p.P + static_cast<long>(i) * p.ldp, w_.x, n) + p.q[i];
  for (int a = k; a < n; ++a) c[a] = vdot<I>(w_.J + static_cast<long>(a) * ld, g, n);
  for (int i = 0; i < n; ++i) s[i] = T(0);
  for (int a = k; a < n; ++a) vaxpy<I>(-c[a], w_.J + static_cast<long>(a) * ld, s, n);
  T gs = T(0);
  T gsa = T(0);
  T sps = T(0);
  T spsa = T(0);
  for (int i = 0; i < n; ++i) {
    const T* Pi = p.P + static_cast<long>(i) * p.ldp;
    gs += g[i] * s[i];
    gsa += tabs(g[i] * s[i]);
    sps += s[i] * vdot<I>(Pi, s, n);
    spsa += tabs(s[i]) * vabs_dot<I>(Pi, s, n);
  }
  if (!(gs < -tols_.stat * gsa)) return false;
  // Only along a direction without curvature (s'Ps at its rounding level): with curvature the
  // objective's minimizer along s can be arbitrarily far (a recession direction mixed with a
  // weakly curved one), and the proximal iterations converge on curved directions themselves.
  if (sps > noise_eps(n) * spsa) return false;
  T cap = T(kInfinity);
  // and not to a row 1000 times farther than the point's own size: a far row would make the
  // iterate's rounding, not the step, the size of the next steps (a recession direction then
  // no longer passes its rounding-level test)
  const T zs = natural_size(s, n);
  if (!(zs > T(0))) return false;
  cap = tmin(cap, T(1e3) * (natural_size(w_.x, n) + zs) / zs);
  if (!(cap > T(1))) return false;  // no further than the proximal step itself went
  // Only to a row: the minimizer along s of a small curvature (a semidefinite P's recession
  // direction mixed with a weakly curved one) can be arbitrarily far; the proximal
  // iterations handle curvature themselves. The check comes before x_prox is written.
  return escape_along_direction<I>(p, cap, true) == Status::kOptimal;
}

// A face with a flat direction (a pivot of C = Z'PZ within its threshold of 0, flat_col_):
// along d = Z w (face_direction) the objective is linear to that threshold, and the proximal
// iterations walk it at the rate |g'd| / D per outer iteration. If d descends beyond the
// stationarity tolerance (g'd < -stat |g|'|d|), the step goes straight to the first row
// outside W in its way (escape_along_direction), the next proximal centre. With no row in
// the way nothing is claimed (d'Pd is zero only to the threshold) and the iterations go on.
template <typename T>
template <int I>
bool SolverCore<T>::flat_face_step(const ProblemView<T>& p) {
  const int n = n_;
  face_direction<I>(flat_col_);
  T* d = w_.dir;
  T gd = T(0);
  T gda = T(0);
  for (int i = 0; i < n; ++i) {
    const T gi = vdot<I>(p.P + static_cast<long>(i) * p.ldp, w_.x, n) + p.q[i];
    gd += gi * d[i];
    gda += tabs(gi * d[i]);
  }
  if (!(tabs(gd) > tols_.stat * gda)) return false;
  if (gd > T(0)) {
    for (int i = 0; i < n; ++i) d[i] = -d[i];
  }
  return escape_along_direction<I>(p, T(kInfinity), false) == Status::kOptimal;
}

// Proximal-point outer iterations: minimize f(x) + 1/2 (x - x_c)' D (x - x_c) from x_c = the
// previous solution (warm) or 0, each outer iteration re-entering from the previous working
// set with the same factor of P + D. Each outer iteration is one step of the budget.
template <typename T>
template <int I>
Status SolverCore<T>::run_proximal(const ProblemView<T>& p, const Options& opt, bool start_from_x, int budget) {
  const int n = p.n;
  T* xc = w_.x_prox;
  T* qe = w_.q_eff;
  for (int i = 0; i < n; ++i) xc[i] = start_from_x ? w_.x_out[i] : T(0);
  // A centre whose objective terms overflow (a warm point of +-1e300 from
  // set_working_set_from_point) would put every subproblem's gradient beyond rounding: 0 instead.
  if (start_from_x) {
    T terms = T(0);
    for (int i = 0; i < n; ++i)
      terms += tabs(xc[i]) * (tabs(p.q[i]) + vabs_dot<I>(p.P + static_cast<long>(i) * p.ldp, xc, n));
    if (!finite(terms))
      for (int i = 0; i < n; ++i) xc[i] = T(0);
  }
  const int max_outer = opt.max_prox_iterations > 0 ? opt.max_prox_iterations : 1;
  const int saved_budget = budget_;
  budget_ = budget;
  Status st = Status::kMaxIterations;
  int stable = 0;  // outer iterations in a row without a working-set change
  int level = 1;   // current proximal weight level (rho / 100^(level-1))
  bool can_refine = true;
  for (int outer = 0; outer < max_outer; ++outer) {
    if (iterations_ >= budget_) break;
    ++iterations_;
    ++prox_iterations_;
    const int it_before = iterations_;
    for (int i = 0; i < n; ++i) qe[i] = p.q[i] - w_.prox_d[i] * xc[i];
    const Status inner = subproblem<I>(p, qe, false);
    if (inner != Status::kOptimal) {
      st = inner;
      break;
    }
    T res = prox_residual(p);
    int refined = 0;
    if (res > T(0.5) * tols_.stat && res < T(1e4) * tols_.stat) {
      // near the fixed point the subproblem's own rounding can be what is left: one step of
      // iterative refinement of it (counted), then the test again (far from it, 1e4 times the
      // tolerance and more, the outer iterations themselves are what is missing)
      if (iterations_ >= budget_) break;
      ++iterations_;
      refined = 1;
      refine_kkt<I>(p, qe);
      res = prox_residual(p);
    }
    // Nonconvex P: a converged or stalled point with negative curvature on its working set is
    // a saddle or worse; leave it along that direction (or report kNonconvex if nothing stops it).
    stable = iterations_ - refined == it_before ? stable + 1 : 0;
    const bool converged = res <= T(0.5) * tols_.stat;
    if (convexified_ && (converged || stable >= 2) && negative_curvature<I>(p)) {
      if (iterations_ >= budget_) break;
      ++iterations_;
      st = escape_along_direction<I>(p, T(kInfinity), false);
      if (st != Status::kOptimal) break;
      st = Status::kMaxIterations;
      stable = 0;
      continue;
    }
    if (convexified_ && !converged && stable >= 2 && (face_definite_ || flat_col_ >= 0) && k_ < n) {
      if (iterations_ >= budget_) break;
      ++iterations_;
      if (face_definite_ ? face_newton<I>(p) : flat_face_step<I>(p)) {
        stable = 0;
        continue;
      }
    }
    if (converged) {
      st = Status::kOptimal;
      break;
    }
    for (int i = 0; i < n; ++i) w_.dir[i] = w_.x[i] - xc[i];
    if (unbounded_direction(p, w_.dir)) {
      st = Status::kUnbounded;
      break;
    }
    if (!convexified_ && k_ < n) {
      if (iterations_ >= budget_) break;
      if (extrapolate_step<I>(p)) {
        ++iterations_;
        continue;
      }
    }
    if (stable >= 3 && can_refine && !convexified_ && level < 4) {
      can_refine = reduce_prox_weights<I>(p, opt, level);
      stable = 0;
    }
    for (int i = 0; i < n; ++i) xc[i] = w_.x[i];
  }
  budget_ = saved_budget;
  return st;
}

// Stalled on a fixed working set (slow linear convergence along directions of small
// curvature): divide the proximal weights by 100 and refactor (run_proximal: at most 3 times,
// O(n^3 + k n^2) each), re-adding the working set. If the smaller weights lose definiteness to
// rounding, go back to the current level and return false (no further reductions).
template <typename T>
template <int I>
bool SolverCore<T>::reduce_prox_weights(const ProblemView<T>& p, const Options& opt, int& level) {
  const int keep = k_;
  bool ok = true;
  if (factorize<I>(p, opt, tols_, level + 1) == Status::kOptimal) {
    ++level;
  } else {
    ok = false;
    factorize<I>(p, opt, tols_, level);
  }
  readd_working_set<I>(p, keep, tols_);
  return ok;
}

template <typename T>
template <int I>
Status SolverCore<T>::solve_impl(const ProblemView<T>& p, const Options& opt, Matrices matrices) {
  iterations_ = 0;
  s_fresh_ = false;
  prox_iterations_ = 0;
  infeas_row_ = -1;
  n_implied_ = 0;
  // (an equality-augmented factor depends on which rows are equalities: refactor)
  const bool reuse = opt.warm_start && !pending_ws_ && matrices == Matrices::kUnchanged && factor_valid_ && p.n == n_ &&
                     p.m == m_ && aug_mu_ == T(0);
  Status valid = validate(p);
  if (valid == Status::kOptimal && !reuse) valid = check_matrices_and_row_norms<I>(p);
  if (!reuse) scales_valid_ = false;
  if (valid != Status::kOptimal) {
    factor_valid_ = false;
    k_ = 0;
    have_x_ = false;
    pending_ws_ = false;
    write_zero_result(p.n, p.m, Status::kInvalidInput);
    return status_;
  }
  derive_tolerances(opt);
  if (!reuse && opt.eager_scales) ensure_scales(p);
  const int n = p.n;
  const int m = p.m;
  budget_ = budget_override_ >= 0 ? budget_override_ : (opt.max_iterations > 0 ? opt.max_iterations : 4 * (n + m) + 50);
  const bool start_from_x = have_x_ && opt.warm_start && n == n_;
  if (prepare<I>(p, opt, reuse) != Status::kOptimal) return status_;
  n_ = n;
  m_ = m;

  // Zero rows: feasible iff 0 is within the bounds (the relative violation of a zero row is
  // |bound| / |bound|: any l > 0 or u < 0 is infeasible, its certificate the unit vector).
  for (int i = 0; n_zero_rows_ > 0 && i < m; ++i) {
    if (w_.row_norm[i] == T(0) && (p.l[i] > T(0) || p.u[i] < T(0))) {
      for (int j = 0; j < n; ++j) w_.x[j] = w_.xi[j] = T(0);
      k_ = 0;
      have_x_ = false;
      infeas_row_ = i;
      infeas_sign_ = p.l[i] > T(0) ? 1 : -1;
      finalize<I>(p, Status::kInfeasible);
      return status_;
    }
  }

  if (!prox_) {
    // q, or q~ = q - mu A_E'b_E of an equality-augmented factor
    const T* qd = p.q;
    if (aug_mu_ != T(0)) {
      T* qt = w_.q_eff;
      for (int i = 0; i < n; ++i) qt[i] = p.q[i];
      for (int e = 0; e < m; ++e) {
        if (p.l[e] == p.u[e]) axpy(-aug_mu_ * p.l[e], p.A + static_cast<long>(e) * p.lda, qt, n);
      }
      qd = qt;
    }
    Status st = subproblem<I>(p, qd, true);
    const bool stepped = iterations_ > 0;
    have_x_ = true;
    finalize<I>(p, st);
    // The deferred refinement: only if the certificate is not at rounding level or the
    // promise does not hold (once: a second refinement would start from the same factor).
    if (status_ == Status::kOptimal && stepped && (!certificate_tight(p, tols_) || !accepted(tols_))) {
      st = refine<I>(p, qd);
      finalize<I>(p, st);
    }
    polish<I>(p, qd);
  } else {
    // Safety net: Jacobi-scaled weights make small-scale variables converge fast, but they
    // raise the condition of P + D by up to max P_jj / min P_jj; a weakly curved column coupled
    // to strongly curved ones then costs the subproblems accuracy and the loop does not meet
    // its stop test. What the first run leaves of the budget goes to a second run with uniform
    // weights (better conditioned, LP-friendly) from cold.
    const bool net = !reuse && !uniform_prox_ && !solve_jacobi_again_;
    Status st = run_proximal<I>(p, opt, start_from_x, budget_);
    have_x_ = true;
    finalize<I>(p, st);
    polish<I>(p, w_.q_eff);
    const bool done = (status_ == Status::kOptimal && accepted(tols_)) || status_ == Status::kInfeasible ||
                      status_ == Status::kUnbounded || status_ == Status::kNumericalError;
    if (net && !done) safety_net<I>(p, opt);
  }
  if (status_ == Status::kOptimal && !accepted(tols_)) status_ = Status::kInaccurate;
  return status_;
}

// Iterative refinement where the promise does not hold yet (at most twice; each a step): the
// factor's own backward error (a member row met to 1e-16 where its terms are 1e-15) is what a
// fresh solve from the factor repeats and a correction from the residual removes. q_eff: the
// last subproblem's linear term (proximal mode; its solution is the answer's x).
template <typename T>
template <int I>
void SolverCore<T>::polish(const ProblemView<T>& p, const T* q_eff) {
  for (int pass = 0; pass < 2 && status_ == Status::kOptimal && !accepted(tols_); ++pass) {
    if (iterations_ >= budget_) return;
    ++iterations_;
    refine_kkt<I>(p, q_eff);
    const Status st = run_active_set<I>(p, q_eff, tols_, budget_);
    finalize<I>(p, st);
  }
}

// The safety net's second run (uniform proximal weights, cold, the rest of the budget). Its
// answer is kept if the promise holds for it; otherwise the first answer is restored by
// running the first way again, if the budget still allows (deterministic: the same answer).
template <typename T>
template <int I>
void SolverCore<T>::safety_net(const ProblemView<T>& p, const Options& opt) {
  const int it_first = iterations_;
  const int prox_first = prox_iterations_;
  const int total = budget_;
  auto fresh = [&]() {
    k_ = 0;
    factor_valid_ = false;
    have_x_ = false;
    pending_ws_ = false;
  };
  if (total - it_first <= 0) return;  // nothing left (an override of 0 or less means "none")
  uniform_prox_ = true;
  fresh();
  budget_override_ = total - it_first;
  solve_impl<I>(p, opt, Matrices::kChanged);
  budget_override_ = -1;
  uniform_prox_ = false;  // the next fresh factorization tries Jacobi weights again
  int it_total = it_first + iterations_;
  int prox_total = prox_first + prox_iterations_;
  const bool better = status_ == Status::kOptimal && accepted(tols_);
  if (!better && total - it_total >= it_first) {
    fresh();
    solve_jacobi_again_ = true;
    budget_override_ = it_first;
    solve_impl<I>(p, opt, Matrices::kChanged);
    budget_override_ = -1;
    solve_jacobi_again_ = false;
    it_total += iterations_;
    prox_total += prox_iterations_;
  }
  iterations_ = it_total;
  prox_iterations_ = prox_total;
  budget_ = total;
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
    if (lower_finite(p.l[i]) && tabs(si - p.l[i]) <= tol * (T(1) + tabs(p.l[i])))
      sign = 1;
    else if (upper_finite(p.u[i]) && tabs(si - p.u[i]) <= tol * (T(1) + tabs(p.u[i])))
      sign = -1;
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
  r.farkas = status_ == Status::kInfeasible ? w_.y : nullptr;
  r.direction = (status_ == Status::kUnbounded || status_ == Status::kNonconvex) ? w_.dir : nullptr;
  return r;
}

}  // namespace hqpctl::qp
