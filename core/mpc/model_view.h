#pragma once
// Size-erased, read-only view of a linear (time-invariant or time-varying) MPC problem: what
// the algorithms take (compiled once per scalar). All matrices are row-major with a leading
// dimension; stage data of a time-varying model is found at `pointer + k * stride` (stride 0:
// the same data at every stage, the LTI case).
//
//   dynamics   x_{k+1} = A_k x_k + B_k u_k + c_k           k = 0 .. P-1
//   outputs    y_k = C_k x_k
//   inputs     u_k free for k < M (control horizon), u_k = u_{M-1} for k >= M
//   cost       sum_{k=1}^{P-1} 1/2 |C_k x_k - r_k|_Q^2 + 1/2 |x_P - x_T|_Pf^2
//            + sum_{k=0}^{M-1} 1/2 |u_k - u_ref,k|_R^2 + 1/2 |u_k - u_{k-1}|_S^2   (u_{-1} = u_prev)
//   bounds     x_lo,k <= x_k <= x_hi,k (k = 1..P; soft or hard), u_lo,k <= u_k <= u_hi,k,
//              du_lo <= u_k - u_{k-1} <= du_hi (k = 0..M-1)
// A bound with |value| >= qp::kInfinity (1e20) is absent. Weights are read as their symmetric
// part ((W + W')/2). Derivations: core/mpc/README.md.
namespace hqpctl::mpc {

template <typename T>
struct ModelView {
  int nx = 0;               ///< states
  int nu = 0;               ///< inputs
  int ny = 0;               ///< outputs (rows of C)
  int horizon = 0;          ///< P: predicted steps x_1 .. x_P, inputs u_0 .. u_{P-1}
  int control_horizon = 0;  ///< M (1 <= M <= P): free inputs u_0 .. u_{M-1}
  const T* A = nullptr;
  int lda = 0;
  int A_stride = 0;  ///< nx x nx per stage
  const T* B = nullptr;
  int ldb = 0;
  int B_stride = 0;  ///< nx x nu per stage
  const T* C = nullptr;
  int ldc = 0;
  int C_stride = 0;  ///< ny x nx per stage
  const T* c = nullptr;
  int c_stride = 0;  ///< nx per stage; null = 0
  const T* Q = nullptr;
  int ldq = 0;  ///< ny x ny on the outputs, stages 1 .. P-1
  const T* R = nullptr;
  int ldr = 0;  ///< nu x nu, stages 0 .. M-1
  const T* S = nullptr;
  int lds = 0;  ///< nu x nu on u_k - u_{k-1}, stages 0 .. M-1; null = 0
  const T* Pf = nullptr;
  int ldpf = 0;  ///< nx x nx terminal weight on x_P - x_T
  const T* x_lo = nullptr;
  const T* x_hi = nullptr;
  int xb_stride = 0;  ///< nx; stage k at (k-1) * stride
  const T* u_lo = nullptr;
  const T* u_hi = nullptr;
  int ub_stride = 0;  ///< nu; stage k at k * stride
  const T* du_lo = nullptr;
  const T* du_hi = nullptr;   ///< nu; null = none
  bool time_varying = false;  ///< any stride above is nonzero (informational: LTV rebuilds)
};

/// Online data that changes the problem's linear terms but not its matrices.
template <typename T>
struct ReferenceView {
  const T* y_ref = nullptr;
  int y_stride = 0;        ///< r_k (ny) for k = 1 .. P-1 at (k-1) * stride; null = 0
  const T* x_T = nullptr;  ///< nx terminal state target; null = 0
  const T* u_ref = nullptr;
  int u_stride = 0;  ///< u_ref,k (nu) for k = 0 .. M-1 at k * stride; null = 0
};

}  // namespace hqpctl::mpc

namespace hqpctl::mpc {

/// Writable stage storage of a time-varying LinearMpc, for size-erased writers (the
/// linearization of NonlinearMpc fills A_k, B_k, c_k, bounds and references through it).
/// Same layout and strides as ModelView / ReferenceView.
template <typename T>
struct MutableModel {
  T* A = nullptr;
  int lda = 0;
  int A_stride = 0;
  T* B = nullptr;
  int ldb = 0;
  int B_stride = 0;
  T* C = nullptr;
  int ldc = 0;
  int C_stride = 0;
  T* c = nullptr;
  int c_stride = 0;
  T* x_lo = nullptr;
  T* x_hi = nullptr;
  int xb_stride = 0;
  T* u_lo = nullptr;
  T* u_hi = nullptr;
  int ub_stride = 0;
  T* y_ref = nullptr;
  int y_stride = 0;
  T* x_T = nullptr;
  T* u_ref = nullptr;
  int u_stride = 0;
};

}  // namespace hqpctl::mpc
