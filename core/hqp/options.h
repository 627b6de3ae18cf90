#pragma once
// Options of the HQP solver. Tolerances are relative (scale-free) and given for double; the
// float build raises them to what float resolves (see README.md: "Tolerances").

namespace hqpctl::hqp {

enum class Mode : unsigned char {
  kHierarchical = 0,         ///< Strict priorities: the level cascade (the default).
  kWeighted = 1,             ///< All levels in one QP, level p weighted by level_weight^p.
  kNullspaceProjection = 2,  ///< Classic closed form for equality-only stacks (inequalities ignored).
};

struct Options {
  Mode mode = Mode::kHierarchical;

  /// Rank decision of the rank-revealing LQ of A_p Z_{p-1}: a row counts as dependent (on the
  /// higher levels and on this level's rows already taken) when the part of it outside their
  /// span has norm <= rank_tolerance * |original row|, i.e. sin(angle) <= rank_tolerance.
  /// Why relative per row: tasks mix units (forces in N, accelerations in rad/s^2); a global
  /// threshold would call a small-unit row dependent. Why 1e-9: rounding in Z after a few
  /// levels is ~1e-14 relative, while a genuine near-singularity below 1e-9 would amplify
  /// noise by 1e9 into x. float: max(rank_tolerance, 1e-4).
  double rank_tolerance = 1e-9;

  /// An inequality row counts as met when it violates its bound by at most
  /// feasibility_tolerance * (1 + |bound|) (same convention as the QP solver's primal_tol).
  double feasibility_tolerance = 1e-9;

  /// A slack |w_i| above this (relative to 1 + |bound|) turns row i into an equality for all
  /// lower levels: every optimal point of its level has C_i x = bound + w_i (otherwise w_i could
  /// shrink), so it is exact and it shrinks the lower levels' QPs.
  double slack_fix_tolerance = 1e-7;

  /// Slack QP: relative Tikhonov weight on the null-space step (times max(1, max diag of the
  /// level Hessian)). The level QP is only semidefinite (directions the level does not see);
  /// the term makes it definite so the QP solver needs no proximal iterations, and the exact
  /// active-set polish that follows removes the bias it introduces. 0 = off (proximal QP).
  double slack_regularization = 1e-9;

  /// A slack-QP answer that the polish does not make exact still carries the Tikhonov term's
  /// bias: its gradient reg (d - centre) is the stationarity residual of the unregularized QP.
  /// Accepted when that is at most this, relative to the QP's gradient terms (float: >= 1e-3);
  /// otherwise the term is re-centred at the answer and the QP solved again (a proximal step,
  /// warm), at most slack_refinements times, and a level that stays biased reports kInaccurate.
  double slack_stationarity_tolerance = 1e-9;
  int slack_refinements = 3;

  /// The exact active-set polish of a slack QP is kept when it is feasible and its level
  /// objective is within polish_acceptance (relative) of the QP's answer or better: the QP's
  /// own point may be better only by being infeasible within its tolerance.
  double polish_acceptance = 1e-9;

  /// Weighted mode: level p (0-based) gets weight level_weight^p on its squared residuals.
  double level_weight = 1e-3;

  /// Keep each level's QP working set across solves (warm start of a control loop).
  bool warm_start = true;

  /// QP iteration cap per level QP (0 = the QP solver's automatic cap, 4 (n + m) + 50). A level
  /// runs at most 3 + slack_refinements QPs (feasibility, slack, its retry, refinements).
  int max_qp_iterations = 0;
};

}  // namespace hqpctl::hqp
