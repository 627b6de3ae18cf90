#pragma once
// Solver options. Tolerances are given for double; the solver never uses a tolerance below
// what the scalar can resolve (see floors in README.md: float raises them to ~1e-5 / 1e-3).

namespace hqpctl::qp {

struct Options {
  /// The one step budget of a solve: adds, drops, proximal outer iterations, refinements and
  /// escapes, summed over every path (including the safety net's re-runs). 0 = automatic:
  /// 4 * (n + m) + 50. Worst case per step: O(n^2 + m n) flops (README "The iteration budget").
  int max_iterations = 0;

  /// Cap on proximal-point outer iterations (only used when P is singular/ill-conditioned).
  int max_prox_iterations = 2000;

  /// Relative primal tolerance of kOptimal: a row's violation <= primal_tol * (|bound| +
  /// sum_j |a_ij x_j|) + its rounding floor (README "Statuses").
  double primal_tol = 1e-9;

  /// An infeasibility certificate y (ResultView::farkas) is accepted when
  /// |A'y|_inf <= certificate_tol * max_c sum_i |y_i a_ic|, column by column in natural units
  /// up to rounding, and its bounds are inconsistent beyond what x of sensible size explains
  /// (README, kInfeasible). Looser would call nearly-dependent, consistent rows
  /// infeasible; tighter would miss certificates of rows dependent only to ~1e-10.
  double certificate_tol = 1e-9;

  /// Multipliers of inequality rows in the working set below -dual_tol are dropped
  /// (warm start / proximal re-entry); tiny negative values from rounding are clipped to 0.
  double dual_tol = 1e-12;

  /// A row is linearly dependent on the working set when the part of its normal outside the
  /// span of the active normals (in the P^-1 metric) has relative norm below this.
  double dependence_tol = 1e-10;

  /// Relative stationarity tolerance of kOptimal: |(P x + q + A'y)_i| <= stationarity_tol *
  /// (|q_i| + sum_j |P_ij x_j| + sum_k |A_ki y_k|) + its rounding floor, for every i. The
  /// proximal loop stops at half of it.
  double stationarity_tol = 1e-9;

  /// Cholesky pivot j below singular_pivot_tol * P_jj (column j numerically dependent on the
  /// earlier ones), or below 1e-14 * max_i P_ii (a zero column) => P treated as semidefinite
  /// and solved by proximal-point iterations on P + rho I.
  double singular_pivot_tol = 1e-10;

  /// Proximal weight, relative: rho = prox_rho * max(1, max_i P_ii). Smaller = fewer outer
  /// iterations on LP-like problems but a worse-conditioned factor.
  double prox_rho = 1e-6;

  /// Reuse the previous working set (and, with Matrices::kUnchanged, the factorization).
  bool warm_start = true;

  /// Use proximal iterations even if P is positive definite (testing / very ill-conditioned P).
  bool force_proximal = false;
};

}  // namespace hqpctl::qp
