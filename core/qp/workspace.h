#pragma once
// Size-erased workspace of the solver: pointers into storage owned by Solver<T, NMax, MMax>
// plus the capacities. The algorithm (solver_core.cpp) is compiled once per scalar over this.
#include <cstdint>

#include "core/qp/status.h"

namespace hqpctl::qp {

template <typename T>
struct Workspace {
  int n_max = 0;
  int m_max = 0;
  // n_max x n_max, column-major (column j at J + j * n_max).
  T* J = nullptr;  ///< J = L^-T Q: J'PJ = I (P = LL', or P + rho I in proximal mode)
  T* R = nullptr;  ///< upper triangular k x k: J'N = [R; 0], N = signed active normals
  // n_max vectors
  T* x = nullptr;
  T* x_prox = nullptr;  ///< proximal centre x_k
  T* q_eff = nullptr;   ///< q - rho x_k (or q)
  T* d = nullptr;
  T* z = nullptr;
  T* r = nullptr;
  T* u = nullptr;  ///< multipliers of the working set, >= 0 for inequalities
  T* tmp = nullptr;
  T* prox_d = nullptr;             ///< diagonal proximal weights (proximal mode)
  T* rinv = nullptr;               ///< 1 / R_jj of the working set (substitutions multiply, not divide)
  T* dir = nullptr;                ///< certificate direction (kUnbounded, kNonconvex)
  T* dv = nullptr;                 ///< natural unit of variable j (Ruiz factor, natural_scales)
  T* pmax = nullptr;               ///< max_k |P_jk| dv_k
  T* acol = nullptr;               ///< max_i |a_ij| er_i
  T* xi = nullptr;                 ///< magnitudes summed into x_j since its last recompute (its rounding scale)
  T* eta = nullptr;                ///< rounding scale of the multipliers u (multiplier_noise)
  int* ws_row = nullptr;           ///< row index of working-set member
  std::int8_t* ws_sign = nullptr;  ///< +1: a'x >= l side, -1: -a'x >= -u side
  std::uint8_t* ws_eq = nullptr;   ///< 1 if the member is an equality row (free multiplier)
  // m_max vectors
  T* s = nullptr;         ///< A x
  T* row_norm = nullptr;  ///< |a_i|_2
  T* er = nullptr;        ///< natural unit of row i (Ruiz factor)
  T* amax = nullptr;      ///< max_j |a_ij| dv_j
  int* ws_pos = nullptr;  ///< position of row i in the working set, -1 if not in it
  /// The one nonzero column of row i (a bound row a_i = alpha e_c), -1 for any other row:
  /// a'x and J'a of such a row cost O(1) and O(n) instead of O(n) and O(n^2).
  int* unit_col = nullptr;
  T* y = nullptr;  ///< result multipliers
  ActiveState* active = nullptr;
  T* x_out = nullptr;  ///< result x (n_max)
};

}  // namespace hqpctl::qp
