#pragma once
// The campaign's independent oracle (long double; no code shared with core/qp or core/linalg).
//
// Scale. Every measure is relative, and invariant under a positive diagonal scaling of the
// variables and of the rows: componentwise terms (|a_ij x_j|, |P_ij x_j|, |A_ij y_i|) plus a
// normwise floor computed in the oracle's own equilibration of the data (Ruiz's iteration on
// K = [P A'; A 0], 15 sweeps: d_j for variables, e_i for rows, so that D K D has rows of
// infinity norm ~1). The floor is what keeps a zero at a vertex (x_j = -3e-17 on x_j >= 0)
// from being judged relative to its own rounding noise; it is the normwise-relative test in
// equilibrated coordinates z = x / d, y~ = y / e (the test OSQP uses in its scaled problem).
//
//   stationarity_j = |(P x + q + A'y)_j| / (|q_j| + sum_k |P_jk x_k| + sum_i |A_ij y_i|
//                                          + Z max_k |P_jk| d_k + Y max_i |A_ij| e_i)
//   primal_i       = violation of row i / (sum_j |a_ij x_j| + |bound| + Z max_j |a_ij| d_j)
//   dual_i         = (|y_i| / e_i) / Y  for y_i > 0 with u_i infinite or y_i < 0 with l_i infinite
//   compl_i        = (|y_i| / e_i) / Y  *  |a_i x - bound y_i acts on| / (row i's primal scale)
// with Z = max_j |x_j| / d_j and Y = max_i |y_i| / e_i. When the objective is identically zero
// (P = 0, q = 0) only the primal measure is formed: every feasible point is optimal with y = 0.
#include <cstdint>
#include <vector>

#include "case.h"

namespace hqpctl::qp_adv {

using LD = long double;

/// Read-only problem data (row-major, leading dimension n). P may be null (= 0).
struct ProblemRef {
  int n = 0, m = 0;
  const double* P = nullptr;
  const double* q = nullptr;
  const double* A = nullptr;
  const double* l = nullptr;
  const double* u = nullptr;
};
ProblemRef ref_of(const Case& c);

struct Equilibration {
  std::vector<LD> d;  ///< n variable factors
  std::vector<LD> e;  ///< m row factors
};
Equilibration equilibrate(const ProblemRef& p, int sweeps = 15);

/// Tolerances of the oracle (README "Tolerances"): core/qp's documented relative tolerances
/// (primal_tol 1e-9, stationarity_tol 1e-9) plus gamma_{n+m+2} = (n+m+2) 2^-53, the most a
/// double evaluation of the same sums (the solver's) can differ from the long-double one,
/// relative to the sum of |terms|.
struct Tolerances {
  LD stationarity = 0, primal = 0, dual = 0, complementarity = 0, certificate = 0;
  LD feasible_point = 0;  ///< a known point counts as feasible at this relative violation
};
Tolerances tolerances(int n, int m);

struct KktMeasures {
  LD stationarity = 0, primal = 0, dual = 0, complementarity = 0;
  bool finite = true;
  int worst_row = -1;  ///< row (or variable, for stationarity) of the largest measure
};
KktMeasures kkt_measures(const ProblemRef& p, const Equilibration& eq, const double* x, const double* y);
/// Which of the four measures fails (nullptr: none).
const char* kkt_failure(const KktMeasures& k, const Tolerances& t);

/// Largest componentwise relative violation of l <= A x <= u (no floor: for generator points).
LD max_relative_violation(const ProblemRef& p, const double* x);

struct CertificateCheck {
  bool ok = false;
  const char* why = "";  ///< first failed condition
  LD residual = 0;       ///< relative residual of the defining equation
  LD margin = 0;         ///< relative gap / descent / curvature (positive = proves the claim)
};
/// Farkas vector y (m): y_i > 0 only where u_i finite, y_i < 0 only where l_i finite,
/// |(A'y)_j| <= tol (sum_i |y_i a_ij| + Y max_i |a_ij| e_i), and
/// G = -sum_i (u_i max(y_i,0) - l_i max(-y_i,0)) > tol * sum_i |y_i| |bound_i|, G > 0.
CertificateCheck check_farkas(const ProblemRef& p, const Equilibration& eq, const double* y, LD tol);
/// Unbounded direction d (n): P d ~ 0, q'd < 0, A d inside the recession cone of the bounds.
CertificateCheck check_unbounded(const ProblemRef& p, const Equilibration& eq, const double* d, LD tol);
/// Nonconvex direction d (n): d'P d < -tol sum |d_j P_jk d_k|, A_W d ~ 0 for the rows in W
/// (in_w, m flags; may be null) and for every equality row.
CertificateCheck check_nonconvex(const ProblemRef& p, const Equilibration& eq, const double* d,
                                 const std::uint8_t* in_w, LD tol);

/// Eigenvalues of a symmetric n x n matrix (row-major, long double), cyclic Jacobi; ascending.
/// For the harness's own checks of the generated Hessians (O(n^3) per sweep).
std::vector<LD> symmetric_eigenvalues(std::vector<LD> M, int n);

/// Smallest eigenvalue of Z'PZ relative to max |P_ij|, Z an orthonormal basis of the null
/// space of the rows in W (in_w, m flags; may be null) and of every equality row (modified
/// Gram-Schmidt twice, rows dependent to 1e-10 dropped). +inf when the null space is {0}.
/// Second-order test of a KKT point on a nonconvex problem: >= -tol means a local minimizer
/// on its working set ("convex on the optimal face").
LD reduced_hessian_min_eigenvalue(const ProblemRef& p, const std::uint8_t* in_w);

/// Objective 1/2 x'Px + q'x in long double.
LD objective(const ProblemRef& p, const double* x);

// ---- Feasibility oracle (feasibility.cpp) -----------------------------------------------
/// Decides whether l <= A x <= u has a solution: phase 1 of the simplex method in long
/// double, dense tableau, Bland's rule (no cycling), on min sum of scaled violations. Its
/// answer is then *checked* like any other certificate: the point by max_relative_violation
/// (<= Tolerances::feasible_point), the phase-1 duals as a Farkas vector by check_farkas.
/// kUndecided when neither checks (or the pivot cap is hit). For small/medium problems:
/// O((2n + 3m)^2 m) per pivot sweep; used with n <= 12, m <= 30 in the campaign.
struct Feasibility {
  enum class Kind { kFeasible, kInfeasible, kUndecided } kind = Kind::kUndecided;
  std::vector<double> x;  ///< feasible point (kFeasible)
  std::vector<double> y;  ///< Farkas vector (kInfeasible)
  LD min_violation = 0;   ///< phase-1 optimum (scaled rows)
  int pivots = 0;
};
Feasibility decide_feasibility(const ProblemRef& p, const Equilibration& eq);

}  // namespace hqpctl::qp_adv
