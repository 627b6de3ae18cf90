#pragma once
// Rank-revealing LQ factorization with row pivoting (Householder reflectors from the right),
// the null-space engine of the cascade. For M (m x k, row-major):
//
//   Pi M Q = [ L11  0 ]      L11: r x r lower triangular, |L11_jj| decided "nonzero",
//            [ L21  E ]      E: the rest, |row of E| <= tol * scale (treated as 0)
//
// with Q = H_0 H_1 ... H_{r-1} orthogonal (k x k). Then Q[:, r:] is an orthonormal basis of
// null(M) and Q[:, :r] of range(M'). This is QR with column pivoting of M' (Businger-Golub),
// done on rows so every inner loop runs over contiguous memory. Pivot = the row with the
// largest remaining norm relative to its scale; stop when that relative norm <= tol.
// It never forms an inverse; least squares uses a second (unpivoted) QR of [L11; L21].
//
// Size-erased (pointers + counts), compiled once per scalar (float, double).
namespace hqpctl::hqp {

template <typename T>
struct LqFactor {
  int m = 0;     ///< rows
  int k = 0;     ///< columns
  int rank = 0;  ///< r
};

/// Factorizes M in place (M[i * ld + j]). row_scale[i] >= 0 is the reference norm of original
/// row i for the relative rank test (0 = the row is dependent by definition). On return, row i
/// of M is original row perm[i]; entries (i, 0..i) hold L (for i < r), (i, i+1..k-1) the
/// reflector i's tail (v_i with implicit v_i[0] = 1), tau[i] its factor (H = I - tau v v').
/// work: m scalars. tau: min(m, k) scalars.
template <typename T>
LqFactor<T> lq_factorize(T* M, int m, int k, int ld, const T* row_scale, T tol, T* tau, int* perm, T* work);

/// Z (n x k, row-major, ldz) <- Z Q, with Q = H_0 ... H_{r-1} from lq_factorize.
template <typename T>
void lq_apply_q_right(const T* M, int ld, const T* tau, const LqFactor<T>& f, T* Z, int n, int ldz);

/// v (k entries) <- Q v (Q = H_0 ... H_{r-1}): maps rotated coordinates back.
template <typename T>
void lq_apply_q(const T* M, int ld, const T* tau, const LqFactor<T>& f, T* v);

/// v (k entries) <- Q' v: maps original coordinates to rotated ones.
template <typename T>
void lq_apply_qt(const T* M, int ld, const T* tau, const LqFactor<T>& f, T* v);

/// Least squares in the rotated coordinates: y (r entries) minimizes |[L11; L21] y - Pi rhs|
/// (rhs in ORIGINAL row order, m entries), so z = Q [y; 0] is the minimum-norm least-squares
/// solution of M z = rhs. Returns the squared residual |M z - rhs|^2 (up to the neglected E).
/// work: m * r + m scalars.
template <typename T>
T lq_least_squares(const T* M, int ld, const int* perm, const LqFactor<T>& f, const T* rhs, T* y, T* work);

extern template LqFactor<float> lq_factorize(float*, int, int, int, const float*, float, float*, int*, float*);
extern template LqFactor<double> lq_factorize(double*, int, int, int, const double*, double, double*, int*, double*);
extern template void lq_apply_q_right(const float*, int, const float*, const LqFactor<float>&, float*, int, int);
extern template void lq_apply_q_right(const double*, int, const double*, const LqFactor<double>&, double*, int, int);
extern template void lq_apply_q(const float*, int, const float*, const LqFactor<float>&, float*);
extern template void lq_apply_q(const double*, int, const double*, const LqFactor<double>&, double*);
extern template void lq_apply_qt(const float*, int, const float*, const LqFactor<float>&, float*);
extern template void lq_apply_qt(const double*, int, const double*, const LqFactor<double>&, double*);
extern template float lq_least_squares(const float*, int, const int*, const LqFactor<float>&, const float*, float*,
                                       float*);
extern template double lq_least_squares(const double*, int, const int*, const LqFactor<double>&, const double*, double*,
                                        double*);

}  // namespace hqpctl::hqp
