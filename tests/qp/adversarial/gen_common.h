#pragma once
// Building blocks of the generators (long double, no code shared with core/qp): random
// orthogonal matrices, matrices with a prescribed spectrum, and the KKT construction
// "choose x*, the active set and the multipliers, then set q and the bounds", which makes
// (x*, y*) an exact KKT point of the generated data up to the rounding of q, l, u to double.
#include <vector>

#include "case.h"
#include "oracle.h"
#include "rng.h"

namespace hqpctl::qp_adv {

/// n x n, row-major, long double.
struct LdMat {
  int n = 0;
  std::vector<LD> v;
  LD& operator()(int i, int j) { return v[static_cast<size_t>(i) * n + j]; }
  LD operator()(int i, int j) const { return v[static_cast<size_t>(i) * n + j]; }
};

/// Random orthogonal matrix (product of n Householder reflections of Gaussian vectors);
/// its columns are an orthonormal basis.
LdMat random_orthogonal(int n, Rng& rng);

/// P = Q diag(lambda) Q' rounded to double, exactly symmetric (row-major n x n).
std::vector<double> from_spectrum(const LdMat& Q, const std::vector<LD>& lambda);

/// Eigenvalues log-spaced from lmax down to lmax * ratio (n values, largest first).
std::vector<LD> log_spectrum(int n, LD lmax, LD ratio);

/// m x n Gaussian entries.
std::vector<double> gaussian_matrix(int m, int n, Rng& rng);

/// Row i of A, length n.
inline double* row(std::vector<double>& A, int n, int i) { return A.data() + static_cast<size_t>(i) * n; }

/// Role of a row in the KKT construction.
enum class Role { kEquality, kLower, kUpper, kInactive };
/// Which bounds an inactive (or active) row has.
enum class Kind { kBoth, kLowerOnly, kUpperOnly, kFree };

struct RowPlan {
  Role role = Role::kInactive;
  Kind kind = Kind::kBoth;
  LD y = 0;    ///< multiplier (sign follows the role: >= 0 upper, <= 0 lower)
  LD gap = 1;  ///< distance of the inactive bounds (and of the far bound of an active row)
};

/// Random plan: the first meq rows equalities, n_active of the others active (random side,
/// a fraction weak_frac of them with y = 0), the rest inactive with random bound kinds.
/// Multipliers log-uniform in [1e-2, 10] * yscale.
std::vector<RowPlan> plan_rows(int m, int meq, int n_active, Rng& rng, LD yscale = 1, double weak_frac = 0.1);

/// Gaps of the plan: gap_i = factor_i * (sum_j |a_ij| (|x*_j| + xs)), factor log-uniform in
/// [10^glo, 10^ghi].
void set_gaps(std::vector<RowPlan>& plan, const std::vector<double>& A, int n, const std::vector<double>& xstar, LD xs,
              Rng& rng, double glo = -2, double ghi = 0);

/// KKT construction: with c.P, c.A, c.n, c.m set, sets l, u from s = A x*, q = -P x* - A'y*,
/// c.xstar, c.ystar, c.x0 = x*, truth kOptimal.
void build_from_kkt(Case& c, const std::vector<RowPlan>& plan, const std::vector<double>& xstar);

/// Projects the rows of `support` so that sum_{i in support} y_i a_i = 0 (long double).
void project_support(std::vector<double>& A, int n, const std::vector<int>& support, const std::vector<LD>& y);

/// Infeasible by construction (Farkas): picks a support S (k rows, k >= 2) among rows whose
/// plan is set, makes sum_{i in S} y_i a_i = 0 by projecting the rows of S, and sets the
/// bounds of S around s = A x0 shifted by eps_i = eps * (sum_j |a_ij x0_j| + |s_i|) so that
/// sum (u y+ - l y-) = -sum |y_i| eps_i < 0 (eps > 0: infeasible; eps < 0: barely feasible,
/// slack |eps| relative). Rows outside S get bounds containing s. Sets c.farkas (eps > 0)
/// or c.x0 (eps < 0), q = random, truth kInfeasible or kOptimal (the caller's P must make
/// the problem bounded). `support` lists the rows of S.
void build_farkas(Case& c, const std::vector<int>& support, const std::vector<double>& x0, LD eps, Rng& rng);

/// Appends the n rows e_j' (box rows x_j in [l_j, u_j], planned like any other row) to A.
void append_identity_rows(std::vector<double>& A, int n, int* m);

/// Positive diagonal rescaling of an existing case (x = D x', rows times S): P' = D P D,
/// q' = D q, A' = S A D, bounds times S, certificates mapped accordingly. False (case
/// unchanged) if a finite bound would reach the infinity convention (1e20) or a nonzero entry
/// would leave the normal double range.
bool rescale(Case& c, const std::vector<LD>& D, const std::vector<LD>& S);

}  // namespace hqpctl::qp_adv

namespace hqpctl::qp_adv {

/// Random permutation of the rows (A, l, u, y*, Farkas vector move together).
void permute_rows(Case& c, Rng& rng);

/// Positive definite P = Q diag(log-spaced lmax .. lmax / cond) Q'.
std::vector<double> random_definite(int n, LD lmax, LD cond, Rng& rng);

/// Unit vector of length n (entries rounded to double, so |v| = 1 to rounding): dense
/// Gaussian, sparse (1..3 nonzeros) or an axis.
std::vector<LD> random_direction(int n, Rng& rng);

/// Orthogonal Q whose first column is the unit vector v (a Householder reflection mapping
/// e_1 to v, times a random orthogonal matrix acting on the other n - 1 coordinates).
LdMat orthogonal_with_first_column(const std::vector<LD>& v, Rng& rng);

/// A random point with entries N(0, scale^2).
std::vector<double> random_point(int n, double scale, Rng& rng);

}  // namespace hqpctl::qp_adv
