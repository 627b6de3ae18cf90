#pragma once
// Small dense kernels of the MPC builds (size-erased: raw pointers, runtime sizes, row-major
// with a leading dimension). No allocation; the caller owns every buffer. Loops are plain so the
// same arithmetic runs on the host and on the Cortex-M targets.
#include <cmath>

#include "core/linalg/kernels.h"

namespace hqpctl::mpc::dense {

/// y = A x  (A: rows x cols, leading dimension lda).
template <typename T>
inline void gemv(const T* A, int lda, int rows, int cols, const T* x, T* y) {
  for (int i = 0; i < rows; ++i) y[i] = linalg::dot(A + i * lda, x, cols);
}

/// y += A x.
template <typename T>
inline void gemv_add(const T* A, int lda, int rows, int cols, const T* x, T* y) {
  for (int i = 0; i < rows; ++i) y[i] += linalg::dot(A + i * lda, x, cols);
}

/// y += A' x  (A: rows x cols; y has cols entries).
template <typename T>
inline void gemv_t_add(const T* A, int lda, int rows, int cols, const T* x, T* y) {
  for (int i = 0; i < rows; ++i) {
    const T xi = x[i];
    if (xi != T(0)) linalg::axpy(xi, A + i * lda, y, cols);
  }
}

/// C = A B  (A: r x k, B: k x c); C must not alias A or B.
template <typename T>
inline void gemm(const T* A, int lda, const T* B, int ldb, int r, int k, int c, T* C, int ldc) {
  for (int i = 0; i < r; ++i) {
    T* ci = C + i * ldc;
    for (int j = 0; j < c; ++j) ci[j] = T(0);
    for (int t = 0; t < k; ++t) {
      const T a = A[i * lda + t];
      if (a != T(0)) linalg::axpy(a, B + t * ldb, ci, c);
    }
  }
}

/// C = A' B  (A: k x r, B: k x c); C must not alias A or B.
template <typename T>
inline void gemm_tn(const T* A, int lda, const T* B, int ldb, int k, int r, int c, T* C, int ldc) {
  for (int i = 0; i < r; ++i)
    for (int j = 0; j < c; ++j) C[i * ldc + j] = T(0);
  for (int t = 0; t < k; ++t) {
    const T* bt = B + t * ldb;
    for (int i = 0; i < r; ++i) {
      const T a = A[t * lda + i];
      if (a != T(0)) linalg::axpy(a, bt, C + i * ldc, c);
    }
  }
}

/// In-place Cholesky A = L L' of a symmetric matrix (lower triangle read and overwritten; the
/// strict upper triangle is zeroed). False when a pivot is not above rel_tol times its diagonal
/// entry (not numerically positive definite) or not finite.
template <typename T>
inline bool cholesky(T* A, int lda, int n, T rel_tol) {
  for (int j = 0; j < n; ++j) {
    T* aj = A + j * lda;
    const T diag = aj[j];
    const T d = diag - linalg::dot(aj, aj, j);
    if (!(d > rel_tol * std::fabs(diag)) || !(d > T(0)) || !std::isfinite(d)) return false;
    const T ljj = std::sqrt(d);
    aj[j] = ljj;
    const T inv = T(1) / ljj;
    for (int i = j + 1; i < n; ++i) {
      T* ai = A + i * lda;
      ai[j] = (ai[j] - linalg::dot(ai, aj, j)) * inv;
    }
    for (int i = j + 1; i < n; ++i) aj[i] = T(0);
  }
  return true;
}

/// Solves L y = b in place (L lower triangular, from cholesky()).
template <typename T>
inline void solve_lower(const T* L, int ldl, int n, T* b) {
  for (int i = 0; i < n; ++i) b[i] = (b[i] - linalg::dot(L + i * ldl, b, i)) / L[i * ldl + i];
}

/// Solves L' y = b in place.
template <typename T>
inline void solve_lower_t(const T* L, int ldl, int n, T* b) {
  for (int i = n - 1; i >= 0; --i) {
    T s = b[i];
    for (int k = i + 1; k < n; ++k) s -= L[k * ldl + i] * b[k];
    b[i] = s / L[i * ldl + i];
  }
}

/// True when all rows x cols entries are finite.
template <typename T>
inline bool all_finite(const T* A, int lda, int rows, int cols) {
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j)
      if (!std::isfinite(A[i * lda + j])) return false;
  return true;
}

}  // namespace hqpctl::mpc::dense
