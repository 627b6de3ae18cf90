#pragma once
// Dense vector kernels shared by the size-erased algorithms of core/qp and core/hqp: raw
// pointers and runtime lengths, no allocation, no Eigen::Dynamic. One definition each, so the
// QP and the HQP agree to the bit on what a dot product or a norm is.
#include <cmath>
#include <limits>

// HQPCTL_LINALG_ISA names an inline namespace, so a translation unit compiled for another
// instruction set (core/qp/solver_core_avx2.cpp: avx2) gets its own symbols for the kernels
// that are not inlined, and the linker can never mix the copies.
#ifndef HQPCTL_LINALG_ISA
#define HQPCTL_LINALG_ISA base
#endif

namespace hqpctl::linalg {
inline namespace HQPCTL_LINALG_ISA {

/// Dot product with four independent accumulators. Strict IEEE order forbids the compiler to
/// vectorize a single-accumulator reduction; this one it can overlap, and the summation order
/// stays fixed, so results are reproducible run to run and host to target.
template <typename T>
inline T dot(const T* a, const T* b, int n) {
  T s0 = T(0), s1 = T(0), s2 = T(0), s3 = T(0);
  int i = 0;
  for (; i + 4 <= n; i += 4) {
    s0 += a[i] * b[i];
    s1 += a[i + 1] * b[i + 1];
    s2 += a[i + 2] * b[i + 2];
    s3 += a[i + 3] * b[i + 3];
  }
  for (; i < n; ++i) s0 += a[i] * b[i];
  return (s0 + s1) + (s2 + s3);
}

/// sum_i |a_i b_i|: the size of the terms of a . b (the scale a relative residual of a . b is
/// measured against). Same accumulator pattern as dot.
template <typename T>
inline T abs_dot(const T* a, const T* b, int n) {
  T s0 = T(0), s1 = T(0), s2 = T(0), s3 = T(0);
  int i = 0;
  for (; i + 4 <= n; i += 4) {
    s0 += std::fabs(a[i] * b[i]);
    s1 += std::fabs(a[i + 1] * b[i + 1]);
    s2 += std::fabs(a[i + 2] * b[i + 2]);
    s3 += std::fabs(a[i + 3] * b[i + 3]);
  }
  for (; i < n; ++i) s0 += std::fabs(a[i] * b[i]);
  return (s0 + s1) + (s2 + s3);
}

/// s0 = a0 . b, s1 = a1 . b in one pass over b (two accumulators each; a fixed order).
template <typename T>
inline void dot_two(const T* a0, const T* a1, const T* b, int n, T& s0, T& s1) {
  T p0 = T(0), p1 = T(0), q0 = T(0), q1 = T(0);
  int i = 0;
  for (; i + 2 <= n; i += 2) {
    p0 += a0[i] * b[i];
    p1 += a0[i + 1] * b[i + 1];
    q0 += a1[i] * b[i];
    q1 += a1[i + 1] * b[i + 1];
  }
  if (i < n) {
    p0 += a0[i] * b[i];
    q0 += a1[i] * b[i];
  }
  s0 = p0 + p1;
  s1 = q0 + q1;
}

/// y += alpha x. x and y must not overlap (__restrict: no runtime alias check in front of the
/// vector loop, which cost as much as the loop itself at the lengths of these problems).
template <typename T>
inline void axpy(T alpha, const T* __restrict x, T* __restrict y, int n) {
  for (int i = 0; i < n; ++i) y[i] += alpha * x[i];
}

/// y += alpha0 x0 + alpha1 x1 (y loaded and stored once for two columns). No overlap of y with
/// x0 or x1.
template <typename T>
inline void axpy2(T alpha0, const T* __restrict x0, T alpha1, const T* __restrict x1, T* __restrict y, int n) {
  for (int i = 0; i < n; ++i) y[i] += alpha0 * x0[i] + alpha1 * x1[i];
}

/// y0 += alpha0 x, y1 += alpha1 x (x loaded once for two columns). No overlaps.
template <typename T>
inline void axpy_two(T alpha0, T alpha1, const T* __restrict x, T* __restrict y0, T* __restrict y1, int n) {
  for (int i = 0; i < n; ++i) {
    y0[i] += alpha0 * x[i];
    y1[i] += alpha1 * x[i];
  }
}

/// sqrt(a^2 + b^2) without std::hypot's cost (a library call; it was 15% of a cold QP solve);
/// falls back to std::hypot only when the squares over- or underflow.
template <typename T>
inline T fast_hypot(T a, T b) {
  const T h2 = a * a + b * b;
  if (h2 > std::numeric_limits<T>::min() && h2 < std::numeric_limits<T>::max()) return std::sqrt(h2);
  return std::hypot(a, b);
}

/// The two-pass scaled Euclidean norm (never over- or underflows for finite input). Kept out
/// of line: it is the rare path of scaled_norm2 and would otherwise be inlined at every call.
template <typename T>
[[gnu::noinline]] T scaled_norm2_two_pass(const T* x, int n) {
  T amax = T(0);
  for (int i = 0; i < n; ++i) {
    const T a = std::fabs(x[i]);
    if (a > amax) amax = a;
  }
  if (amax == T(0)) return T(0);
  T s = T(0);
  for (int i = 0; i < n; ++i) {
    const T v = x[i] / amax;
    s += v * v;
  }
  return amax * std::sqrt(s);
}

/// Euclidean norm without overflow or underflow of the squares for any finite input (a plain
/// sqrt(dot) overflows above ~1e154 in double, ~1e19 in float). Fast path: the plain sum of
/// squares, when it lies safely inside the normal range (then it is exact to rounding); only
/// otherwise the two-pass scaled sum (the n divisions of which were a measurable cost).
template <typename T>
inline T scaled_norm2(const T* x, int n) {
  const T ss = dot(x, x, n);
  // finite ss: no square overflowed; ss >= min / eps: squares lost to underflow are below
  // eps * ss, i.e. rounding level
  if (ss >= std::numeric_limits<T>::min() / std::numeric_limits<T>::epsilon() && ss <= std::numeric_limits<T>::max()) {
    return std::sqrt(ss);
  }
  return scaled_norm2_two_pass(x, n);
}

}  // namespace HQPCTL_LINALG_ISA
}  // namespace hqpctl::linalg
