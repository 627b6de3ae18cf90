#pragma once
// What a solve returns. Sign convention of the multipliers (the OSQP / DAQP one):
//   stationarity   P x + q + A' y = 0
//   y_i >= 0 when row i is at its upper bound, y_i <= 0 at its lower bound, 0 when inactive,
//   any sign for equality rows.
#include "core/qp/status.h"

namespace hqpctl::qp {

/// Infinity norms of the KKT residuals of the ORIGINAL problem at the returned (x, y).
template <typename T>
struct KktResiduals {
  T stationarity = T(0);     ///< |P x + q + A' y|_inf
  T primal = T(0);           ///< max bound violation of A x (0 if feasible)
  T dual = T(0);             ///< max wrong-sign part of y (y_i > 0 with u_i infinite, etc.)
  T complementarity = T(0);  ///< max |y_i| * distance of a_i x to the bound y_i acts on
  // Relative residuals, the ones the status promises (README "Statuses"); each is an upper
  // bound of the exact ratio (the denominators are formed exactly only where it matters):
  T rel_stationarity = T(0);     ///< max_i |(P x + q + A'y)_i| / (|q_i| + sum_j |P_ij x_j| + sum_k |A_ki y_k|)
  T rel_primal = T(0);           ///< max_i violation_i / (|bound_i| + sum_j |a_ij x_j|)
  T rel_complementarity = T(0);  ///< max over rows with y_i != 0 of |a_i x - bound| / (|bound| + sum_j |a_ij x_j|)
};

/// Size-erased read-only view of a result (what core/hqp and tools consume).
template <typename T>
struct ResultView {
  Status status = Status::kNotSolved;
  int n = 0;
  int m = 0;
  int iterations = 0;       ///< active-set steps (adds + drops), summed over outer iterations
  int prox_iterations = 0;  ///< proximal outer iterations (0 when P was factored directly)
  T objective = T(0);       ///< 1/2 x'Px + q'x (without any constant r)
  KktResiduals<T> kkt;
  const T* x = nullptr;                 ///< n
  const T* y = nullptr;                 ///< m
  const ActiveState* active = nullptr;  ///< m
  /// Certificates behind a non-optimal status (checked by the solver before it reports it;
  /// nullptr for other statuses):
  /// - kInfeasible: `farkas` (m entries), y with |A'y| ~ 0 and
  ///   sum_i (u_i max(y_i, 0) - l_i max(-y_i, 0)) < 0 (y_i > 0 only where u_i is finite,
  ///   y_i < 0 only where l_i is finite): no x can satisfy l <= A x <= u.
  /// - kUnbounded: `direction` (n), d with P d ~ 0, q'd < 0 and A d inside the recession cone
  ///   of the bounds (objective -> -inf along x + t d).
  /// - kNonconvex: `direction` (n), d with d'P d < 0 and A_W d = 0 for the working set W.
  const T* farkas = nullptr;
  const T* direction = nullptr;
};

}  // namespace hqpctl::qp
