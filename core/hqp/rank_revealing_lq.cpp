#include "core/hqp/rank_revealing_lq.h"

#include "core/linalg/kernels.h"

#include <cmath>
#include <cstring>

namespace hqpctl::hqp {
namespace {

using linalg::fast_hypot;

// Householder vector for x (n entries, in place): on return x[0] = beta, x[1..] = v tail,
// returns tau (0 when x is already beta e1).
template <typename T>
T make_reflector(T* x, int n) {
  const T alpha = x[0];
  T tail = T(0);
  if (n > 1) tail = linalg::scaled_norm2(x + 1, n - 1);
  if (tail == T(0)) return T(0);
  const T nrm = fast_hypot(alpha, tail);
  const T beta = alpha >= T(0) ? -nrm : nrm;
  const T tau = (beta - alpha) / beta;
  const T scale = T(1) / (alpha - beta);
  for (int i = 1; i < n; ++i) x[i] *= scale;
  x[0] = beta;
  return tau;
}

// a (n entries) <- a (I - tau v v'), v = [1; vt].
template <typename T>
inline void apply_reflector_row(T* a, const T* vt, T tau, int n) {
  T s = a[0] + linalg::dot(vt, a + 1, n - 1);
  s *= tau;
  a[0] -= s;
  linalg::axpy(-s, vt, a + 1, n - 1);  // a and vt never overlap (rows of M, or M and a vector)
}

}  // namespace

template <typename T>
LqFactor<T> lq_factorize(T* M, int m, int k, int ld, const T* row_scale, T tol, T* tau, int* perm, T* work) {
  LqFactor<T> f;
  f.m = m;
  f.k = k;
  for (int i = 0; i < m; ++i) {
    perm[i] = i;
    work[i] = row_scale[i];
  }
  const int steps = m < k ? m : k;
  int r = 0;
  for (int j = 0; j < steps; ++j) {
    // Pivot: largest remaining norm relative to the row's own scale. Remaining norms are
    // recomputed (not downdated): O(m k) per step, cheap at these sizes and immune to the
    // cancellation that makes downdated norms lie.
    // Squared norms (no sqrt/division per row): |rest|^2 > (tol s)^2 <=> rel > tol.
    int best = -1;
    T best_ss = T(0);
    T best_s2 = T(1);
    for (int i = j; i < m; ++i) {
      const T s = work[i];
      if (!(s > T(0))) continue;
      const T* a = M + i * ld + j;
      const T ss = linalg::dot(a, a, k - j);
      const T s2 = s * s;
      if (best < 0 ? ss > T(0) : ss * best_s2 > best_ss * s2) {
        best_ss = ss;
        best_s2 = s2;
        best = i;
      }
    }
    if (best < 0 || !(best_ss > tol * tol * best_s2)) break;
    if (best != j) {
      T* a = M + j * ld;
      T* c = M + best * ld;
      for (int l = 0; l < k; ++l) {
        const T t = a[l];
        a[l] = c[l];
        c[l] = t;
      }
      const int tp = perm[j];
      perm[j] = perm[best];
      perm[best] = tp;
      const T ts = work[j];
      work[j] = work[best];
      work[best] = ts;
    }
    T* piv = M + j * ld + j;
    tau[j] = make_reflector(piv, k - j);
    if (tau[j] != T(0)) {
      for (int i = j + 1; i < m; ++i) apply_reflector_row(M + i * ld + j, piv + 1, tau[j], k - j);
    }
    ++r;
  }
  f.rank = r;
  return f;
}

// The two full-width loops of apply_block_right, over columns t = B..len-1 of one row z:
//   y_i += sum_t z_t V(t, i)          (block_tail_y)
//   z_t -= sum_i w_i V(t, i)          (block_tail_update)
// Columns are taken in pairs (t, t+1): y has one accumulator per pair position, added at the
// end, so the summation order is fixed and the same on every target. The paired part is
// block_pairs_*; on x86 hosts its pair is one SSE2 register (GCC vector extension, overloads
// below), elsewhere the same arithmetic runs on scalars in the same order (the same bits
// unless the compiler fuses multiply-adds: GCC does on the Cortex-M7, -ffp-contract=fast).
// Both return the first column left for the scalar tail.
template <typename T, int B>
inline int block_pairs_y(const T* z, const T* const* p, int len, T* y0, T* y1) {
  int t = B;
  for (; t + 2 <= len; t += 2) {
    for (int i = 0; i < B; ++i) {
      y0[i] += z[t] * p[i][t];
      y1[i] += z[t + 1] * p[i][t + 1];
    }
  }
  return t;
}

template <typename T, int B>
inline int block_pairs_update(T* z, const T* const* p, int len, const T* w) {
  int t = B;
  for (; t + 2 <= len; t += 2) {
    T s0 = T(0);
    T s1 = T(0);
    for (int i = 0; i < B; ++i) {
      s0 += w[i] * p[i][t];
      s1 += w[i] * p[i][t + 1];
    }
    z[t] -= s0;
    z[t + 1] -= s1;
  }
  return t;
}

#if defined(__SSE2__)
using V2d = double __attribute__((vector_size(16)));
inline V2d load2(const double* a) {
  V2d v;
  std::memcpy(&v, a, sizeof v);  // unaligned load (movupd)
  return v;
}
inline void store2(double* a, V2d v) { std::memcpy(a, &v, sizeof v); }

template <int B>
inline int block_pairs_y_sse2(const double* z, const double* const* p, int len, double* y0, double* y1) {
  V2d acc[B];
  for (int i = 0; i < B; ++i) acc[i] = V2d{y0[i], y1[i]};
  int t = B;
  for (; t + 2 <= len; t += 2) {
    const V2d zt = load2(z + t);
    for (int i = 0; i < B; ++i) acc[i] += zt * load2(p[i] + t);
  }
  for (int i = 0; i < B; ++i) {
    y0[i] = acc[i][0];
    y1[i] = acc[i][1];
  }
  return t;
}

template <int B>
inline int block_pairs_update_sse2(double* z, const double* const* p, int len, const double* w) {
  int t = B;
  for (; t + 2 <= len; t += 2) {
    V2d acc = V2d{0.0, 0.0};
    for (int i = 0; i < B; ++i) acc += w[i] * load2(p[i] + t);
    store2(z + t, load2(z + t) - acc);
  }
  return t;
}

template <>
inline int block_pairs_y<double, 4>(const double* z, const double* const* p, int len, double* y0, double* y1) {
  return block_pairs_y_sse2<4>(z, p, len, y0, y1);
}
template <>
inline int block_pairs_y<double, 2>(const double* z, const double* const* p, int len, double* y0, double* y1) {
  return block_pairs_y_sse2<2>(z, p, len, y0, y1);
}
template <>
inline int block_pairs_update<double, 4>(double* z, const double* const* p, int len, const double* w) {
  return block_pairs_update_sse2<4>(z, p, len, w);
}
template <>
inline int block_pairs_update<double, 2>(double* z, const double* const* p, int len, const double* w) {
  return block_pairs_update_sse2<2>(z, p, len, w);
}
#endif

template <typename T, int B>
inline void block_tail_y(const T* z, const T* const* p, int len, T* y) {
  T y0[B] = {};
  T y1[B] = {};
  for (int t = block_pairs_y<T, B>(z, p, len, y0, y1); t < len; ++t) {
    for (int i = 0; i < B; ++i) y0[i] += z[t] * p[i][t];
  }
  for (int i = 0; i < B; ++i) y[i] += y0[i] + y1[i];
}

template <typename T, int B>
inline void block_tail_update(T* z, const T* const* p, int len, const T* w) {
  for (int t = block_pairs_update<T, B>(z, p, len, w); t < len; ++t) {
    T s0 = T(0);
    for (int i = 0; i < B; ++i) s0 += w[i] * p[i][t];
    z[t] -= s0;
  }
}

// Blocked form of Z <- Z H_j ... H_{j+B-1} (compact WY, as LAPACK's larft/larfb):
//   H_j ... H_{j+B-1} = I - V T V',  V = [v_j ... v_{j+B-1}] (k - j rows, unit diagonal),
//   T upper triangular B x B: T_ii = tau_i, T(0:i, i) = -tau_i T(0:i, 0:i) V(:, 0:i)' v_i.
// Each row z of Z is then read and written once per block (y = z V, w = y T, z -= w V')
// instead of twice per reflector: the same flops, a quarter of the passes over Z and of the
// short-loop overhead (this product was the largest cost of a warm HQP solve).
template <typename T, int B>
void apply_block_right(const T* M, int ld, const T* tau, int j, int k, T* Z, int n, int ldz) {
  const int len = k - j;  // columns j..k-1 of Z are touched
  // p[i][t] = V(t, i) for t > i (relative column t); the unit diagonal and zeros above it are
  // handled explicitly.
  const T* p[B];
  for (int i = 0; i < B; ++i) p[i] = M + (j + i) * ld + (j + i) + 1 - (i + 1);
  // T (B x B upper triangular)
  T Tm[B][B] = {};
  for (int i = 0; i < B; ++i) {
    Tm[i][i] = tau[j + i];
    // c(l) = V(:, l)' v_i for l < i: v_i is zero above row i, 1 at row i
    T c[B] = {};
    for (int l = 0; l < i; ++l) {
      T sum = p[l][i];  // V(i, l) * 1
      for (int t = i + 1; t < len; ++t) sum += p[l][t] * p[i][t];
      c[l] = sum;
    }
    for (int r = 0; r < i; ++r) {
      T sum = T(0);
      for (int l = r; l < i; ++l) sum += Tm[r][l] * c[l];
      Tm[r][i] = -tau[j + i] * sum;
    }
  }
  for (int row = 0; row < n; ++row) {
    T* z = Z + row * ldz + j;
    // y = z V: head t < B (triangular part), then the full-width tail
    T y[B];
    for (int i = 0; i < B; ++i) {
      T sum = z[i];
      for (int t = i + 1; t < B && t < len; ++t) sum += z[t] * p[i][t];
      y[i] = sum;
    }
    block_tail_y<T, B>(z, p, len, y);
    // w = y T
    T w[B];
    for (int c = 0; c < B; ++c) {
      T sum = T(0);
      for (int r = 0; r <= c; ++r) sum += y[r] * Tm[r][c];
      w[c] = sum;
    }
    // z -= w V'
    for (int t = 0; t < B && t < len; ++t) {
      T sum = w[t];
      for (int i = 0; i < t; ++i) sum += w[i] * p[i][t];
      z[t] -= sum;
    }
    block_tail_update<T, B>(z, p, len, w);
  }
}

template <typename T>
void lq_apply_q_right(const T* M, int ld, const T* tau, const LqFactor<T>& f, T* Z, int n, int ldz) {
  const int k = f.k;
  // blocks of 4, then 2, then 1 (a remainder of 3 is 2 + 1: one kernel less in flash)
  int j = 0;
  for (; j + 4 <= f.rank; j += 4) apply_block_right<T, 4>(M, ld, tau, j, k, Z, n, ldz);
  if (j + 2 <= f.rank) {
    apply_block_right<T, 2>(M, ld, tau, j, k, Z, n, ldz);
    j += 2;
  }
  if (j < f.rank) apply_block_right<T, 1>(M, ld, tau, j, k, Z, n, ldz);
}

template <typename T>
void lq_apply_q(const T* M, int ld, const T* tau, const LqFactor<T>& f, T* v) {
  for (int j = f.rank - 1; j >= 0; --j) {
    if (tau[j] == T(0)) continue;
    apply_reflector_row(v + j, M + j * ld + j + 1, tau[j], f.k - j);
  }
}

template <typename T>
void lq_apply_qt(const T* M, int ld, const T* tau, const LqFactor<T>& f, T* v) {
  for (int j = 0; j < f.rank; ++j) {
    if (tau[j] == T(0)) continue;
    apply_reflector_row(v + j, M + j * ld + j + 1, tau[j], f.k - j);
  }
}

template <typename T>
T lq_least_squares(const T* M, int ld, const int* perm, const LqFactor<T>& f, const T* rhs, T* y, T* work) {
  const int m = f.m;
  const int r = f.rank;
  T* c = work;      // m: permuted right-hand side, then U' c
  T* G = work + m;  // m x r, row-major (ld r): [L11; L21]
  for (int i = 0; i < m; ++i) c[i] = rhs[perm[i]];
  if (r == 0) {
    T s = T(0);
    for (int i = 0; i < m; ++i) s += c[i] * c[i];
    return s;
  }
  if (r == m) {
    // Square lower-triangular, full rank by the pivot test: forward substitution, exact fit.
    for (int i = 0; i < r; ++i) {
      T s = c[i];
      const T* row = M + i * ld;
      for (int l = 0; l < i; ++l) s -= row[l] * y[l];
      y[i] = s / row[i];
    }
    return T(0);
  }
  for (int i = 0; i < m; ++i) {
    const T* row = M + i * ld;
    const int last = i < r ? i : r - 1;
    for (int l = 0; l < r; ++l) G[i * r + l] = l <= last ? row[l] : T(0);
  }
  // Unpivoted Householder QR of G (full column rank r), applied to c on the fly.
  for (int j = 0; j < r; ++j) {
    // column j, rows j..m-1 (strided by r)
    const T alpha = G[j * r + j];
    T amax = T(0);
    for (int i = j + 1; i < m; ++i) {
      const T a = std::fabs(G[i * r + j]);
      if (a > amax) amax = a;
    }
    if (amax == T(0)) continue;
    T ss = T(0);
    for (int i = j + 1; i < m; ++i) {
      const T v = G[i * r + j] / amax;
      ss += v * v;
    }
    const T tail = amax * std::sqrt(ss);
    const T nrm = fast_hypot(alpha, tail);
    const T beta = alpha >= T(0) ? -nrm : nrm;
    const T tau = (beta - alpha) / beta;
    const T scale = T(1) / (alpha - beta);
    for (int i = j + 1; i < m; ++i) G[i * r + j] *= scale;
    G[j * r + j] = beta;
    for (int l = j + 1; l < r; ++l) {
      T s = G[j * r + l];
      for (int i = j + 1; i < m; ++i) s += G[i * r + j] * G[i * r + l];
      s *= tau;
      G[j * r + l] -= s;
      for (int i = j + 1; i < m; ++i) G[i * r + l] -= s * G[i * r + j];
    }
    T s = c[j];
    for (int i = j + 1; i < m; ++i) s += G[i * r + j] * c[i];
    s *= tau;
    c[j] -= s;
    for (int i = j + 1; i < m; ++i) c[i] -= s * G[i * r + j];
  }
  for (int i = r - 1; i >= 0; --i) {
    T s = c[i];
    for (int l = i + 1; l < r; ++l) s -= G[i * r + l] * y[l];
    y[i] = s / G[i * r + i];
  }
  T res = T(0);
  for (int i = r; i < m; ++i) res += c[i] * c[i];
  return res;
}

template LqFactor<float> lq_factorize(float*, int, int, int, const float*, float, float*, int*, float*);
template LqFactor<double> lq_factorize(double*, int, int, int, const double*, double, double*, int*, double*);
template void lq_apply_q_right(const float*, int, const float*, const LqFactor<float>&, float*, int, int);
template void lq_apply_q_right(const double*, int, const double*, const LqFactor<double>&, double*, int, int);
template void lq_apply_q(const float*, int, const float*, const LqFactor<float>&, float*);
template void lq_apply_q(const double*, int, const double*, const LqFactor<double>&, double*);
template void lq_apply_qt(const float*, int, const float*, const LqFactor<float>&, float*);
template void lq_apply_qt(const double*, int, const double*, const LqFactor<double>&, double*);
template float lq_least_squares(const float*, int, const int*, const LqFactor<float>&, const float*, float*, float*);
template double lq_least_squares(const double*, int, const int*, const LqFactor<double>&, const double*, double*,
                                 double*);

}  // namespace hqpctl::hqp
