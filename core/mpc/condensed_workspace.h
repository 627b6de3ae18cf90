#pragma once
// Size-erased workspace of the condensed MPC: pointers into storage owned by
// LinearMpc<T, Size> plus the capacities. The algorithm (condensed_core.cpp) is compiled once
// per scalar over this. Matrices are row-major with the leading dimensions named below.
#include <cstdint>

#include "core/qp/status.h"

namespace hqpctl::mpc {

template <typename T>
struct CondensedWorkspace {
  int nx_max = 0;
  int nu_max = 0;
  int ny_max = 0;
  int horizon_max = 0;
  int n_max = 0;      ///< QP variables (M nu + slacks)
  int m_max = 0;      ///< QP rows
  int theta_max = 0;  ///< parameters theta = (x0, u_prev): nx_max + nu_max
  int xi_max = 0;     ///< Riccati state xi = (x_k, u_{k-1}): nx_max + nu_max
  // QP data, leading dimension n_max
  T* H = nullptr;  ///< n_max x n_max
  T* q = nullptr;
  T* A = nullptr;  ///< m_max x n_max
  T* l = nullptr;
  T* u = nullptr;
  // rows: bound before the parameter shift, affine part N theta + f, what the row is
  T* row_lo = nullptr;
  T* row_hi = nullptr;
  T* N = nullptr;  ///< m_max x theta_max
  T* f = nullptr;
  std::int32_t* row_tag = nullptr;
  // input form: q = F theta + qff
  T* F = nullptr;  ///< n_max x theta_max
  T* qff = nullptr;
  // factored form, per stage k < horizon_max
  T* K = nullptr;        ///< nu x xi per stage, leading dimension xi_max, stage stride nu_max * xi_max
  T* L = nullptr;        ///< nu x nu per stage (Cholesky factor of D_k), ld nu_max, stride nu_max^2
  T* Pc = nullptr;       ///< P_{k+1} c_k (xi) per stage, stride xi_max
  T* kff = nullptr;      ///< feedforward k_k (nu) per stage, stride nu_max
  T* scratch = nullptr;  ///< temporaries: condensed_scratch_size(xi_max, nu_max, ny_max)
  // trajectory of a rollout: x_k at traj_x + k nx_max (k = 0..P), u_k at traj_u + (k+1) nu_max
  // (k = -1..P-1)
  T* traj_x = nullptr;
  T* traj_u = nullptr;
  T* lambda = nullptr;      ///< nx_max (adjoint)
  T* grad = nullptr;        ///< n_max
  T* theta = nullptr;       ///< theta_max
  T* z = nullptr;           ///< n_max: the step's QP solution (w or u, then slacks)
  T* u0 = nullptr;          ///< nu_max
  int* slack_of = nullptr;  ///< nx_max: slack index of a state component, -1 if none
  // receding-horizon warm start of rebuilt problems (previous rows and their states)
  std::int32_t* prev_tag = nullptr;        ///< m_max
  qp::ActiveState* prev_active = nullptr;  ///< m_max
  qp::ActiveState* ws = nullptr;           ///< m_max
};

/// Scalars of CondensedWorkspace::scratch for the given capacities.
constexpr int condensed_scratch_size(int xi, int nu, int ny) {
  return 7 * xi * xi + 3 * xi * nu + 2 * nu * nu + 4 * xi + 2 * ny;
}

}  // namespace hqpctl::mpc
