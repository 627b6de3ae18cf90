#pragma once
// Independent optimality certificate of a lexicographic (HQP) solution, per level, at a given x.
// Shares no code with core/hqp or core/qp: the test's own dense data (DenseStack), residuals in
// long double, multipliers from a small non-negative least-squares problem (Lawson-Hanson with
// free variables, Eigen's complete orthogonal decomposition).
//
// Why a certificate at x suffices: level p's optimal (v, w) is unique (strictly convex in them),
// so the optimal set of levels 0..p is determined by any of its points x*:
//   S_p = S_{p-1} ∩ {A_p x = A_p x*} ∩ {C_i x = C_i x* : row i violated at x*}
//                 ∩ {lo_i <= C_i x <= hi_i : row i met at x*}.
// x* is lexicographically optimal iff, for every p, it minimizes level p's objective
//   F_p(x) = 1/2 sum we_i (a_i x - b_i)^2 + 1/2 sum wi_i dist(c_i x, [lo_i, hi_i])^2
// over S_{p-1} (built from x* itself). F_p is convex and C^1, S_{p-1} is a polyhedron, so that is
// the KKT condition  -grad F_p(x*) = E' mu + sum_active sign_i lambda_i c_i, lambda >= 0.
// Tested relative to the size of its terms (a backward-error measure, scale-free):
//   |grad F + E' mu + C_act' lambda|_inf <= tol * max_k scale_k,
//   scale_k = sum we |a_ik| (sum_j |a_ij x_j| + |b_i|) + sum wi |c_ik| (sum_j |c_ij x_j| + |bound_i|)
//             + sum |mu_j e_jk| + sum |lambda_i c_ik|.
#include <Eigen/Dense>

#include "dense_stack.h"

namespace hqpctl::test {

struct CertificateOptions {
  double active = 1e-7;  ///< a higher row within this of a bound (relative) is active
  double fixed = 1e-7;   ///< a higher row violated by more than fixed (1 + |bound|) is an
                         ///< equality below its level (the solver's slack_fix_tolerance)
  /// The solver counts a row as met when it is violated by at most its feasibility tolerance;
  /// the certificate is also evaluated with level p's rows within band (1 + |bound|) of a bound
  /// taken as met, and with their bound moved by up to that band (a bounded multiplier), a
  /// backward error of at most band (1 + |bound|); the best of the three counts.
  double band = 1e-8;
};

struct LevelCertificate {
  double stationarity = 0.0;  ///< relative residual (see above); +inf if it could not be formed
  int equalities = 0;         ///< rows of S_{p-1} held as equalities
  int active = 0;             ///< active inequality rows of S_{p-1}
};

/// Certificate of level p at x (the higher levels' optimal sets are built from x).
LevelCertificate certify_level(const DenseStack& d, const Eigen::VectorXd& x, int p,
                               const CertificateOptions& opt = CertificateOptions{});

/// Largest violation of level p's inequality rows at x, relative to 1 + |bound| (0 if met).
double max_relative_violation(const DenseStack& d, const Eigen::VectorXd& x, int p);

/// Per-level |v|^2 and |w|^2 at x in long double, and a bound on the rounding error of a
/// double evaluation of each (sum of weight * (|a||x| + |b|)^2 terms times 8 eps).
void long_double_residuals(const DenseStack& d, const Eigen::VectorXd& x, std::vector<double>& v2,
                           std::vector<double>& w2, std::vector<double>& err);

}  // namespace hqpctl::test
