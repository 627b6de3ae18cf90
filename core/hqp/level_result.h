#pragma once
// Per-level outcome of an HQP solve. Residuals are recomputed from the FINAL x on the original
// rows (so they include everything lower levels did, which must be nothing):
//   eq_residual_sq    = sum_i we_i (A_i x - b_i)^2                     (|v_p|^2)
//   ineq_violation_sq = sum_i wi_i dist(C_i x, [lo_i, hi_i])^2         (|w_p|^2)
#include "core/hqp/status.h"
#include "core/qp/status.h"

namespace hqpctl::hqp {

template <typename T>
struct LevelResult {
  Status status = Status::kNotSolved;  ///< kOptimal, or why this level is not optimal
  /// How x was obtained: kKeptPrevious = the higher levels' point (the level's QP gave nothing
  /// usable); kSlackQp with a non-optimal status = the QP's point, checked against every higher
  /// row and better for this level than the higher levels' point.
  LevelPath path = LevelPath::kSkipped;
  qp::Status qp_status = qp::Status::kNotSolved;  ///< of the last QP of this level (if any)
  T eq_residual_sq = T(0);
  T ineq_violation_sq = T(0);
  int iterations = 0;           ///< QP active-set steps spent on this level (0 = closed form)
  int prox_iterations = 0;      ///< proximal outer iterations of the QP (semidefinite path)
  int rank = 0;                 ///< rank of A_p Z_{p-1} (this level's new independent rows)
  bool rank_deficient = false;  ///< rank < number of (weighted, nonzero) equality rows
  int nullspace_dim = 0;        ///< dim of the freedom left for lower levels after this level
  int fixed_rows = 0;           ///< inequality rows turned into equalities (slack != 0)
  bool polished = false;        ///< slack QP answer replaced by its exact active-set solution
                                ///< (certified unless status says otherwise)
};

}  // namespace hqpctl::hqp
