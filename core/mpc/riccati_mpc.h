#pragma once
// RiccatiMpc<T, NX, NU, NP, NXB, TV>: the multiple-shooting MPC QP solved by the Riccati
// interior-point method (riccati_ipm.h), with storage linear in the horizon: the model, and per
// stage the gain K_k, the factor of D_k, the iterate and the bounds' slacks and multipliers. The
// cost is on the states (C = I): stage weight Q on x_k - x_ref (k = 1 .. P-1), terminal Pf on
// x_P - x_T, R on u_k - u_ref; hard bounds on u and x (NXB state components may carry them); LTI,
// or per-stage A_k, B_k, c_k and bounds with TV. No rate terms, no control horizon (LinearMpc
// has them). One compiled algorithm per scalar (RiccatiIpmCore<T>).
//
//   static mpc::RiccatiMpc<double, 12, 4, 29> ipm;      // ~41 KB in double
//   ipm.resize(12, 4, 29);  ipm.A(i, j) = ...;  ...  ipm.u_lo(i) = -0.5;  ipm.u_hi(i) = 0.5;
//   mpc::Status st = ipm.solve(x_measured);  const double* u = ipm.u0();
#include "core/mpc/model_view.h"
#include "core/mpc/riccati_ipm.h"
#include "core/mpc/status.h"
#include "core/qp/problem.h"

namespace hqpctl::mpc {

template <typename T, int NX, int NU, int NP, int NXB = 0, bool TV = false>
class RiccatiMpc {
  static_assert(NX > 0 && NU > 0 && NP > 0 && NXB >= 0 && NXB <= NX, "bad RiccatiMpc capacity");
  static constexpr int NS = TV ? NP : 1;
  static constexpr int NB = 2 * NU + 2 * NXB;
  static constexpr int NBX = NXB > 0 ? NXB : 1;

 public:
  using Scalar = T;
  RiccatiMpc() : core_(make_workspace()) { resize(NX, NU, NP); }
  RiccatiMpc(const RiccatiMpc&) = delete;
  RiccatiMpc& operator=(const RiccatiMpc&) = delete;

  /// Active sizes; clears the model, weights, bounds (none) and references. False above capacity.
  bool resize(int nx, int nu, int horizon) {
    if (nx < 1 || nx > NX || nu < 1 || nu > NU || horizon < 1 || horizon > NP) return false;
    nx_ = nx;
    nu_ = nu;
    P_ = horizon;
    const T inf = T(qp::kInfinity);
    for (int k = 0; k < NS; ++k) {
      for (int i = 0; i < NX * NX; ++i) A_[k][i] = T(0);
      for (int i = 0; i < NX * NU; ++i) B_[k][i] = T(0);
      for (int i = 0; i < NX; ++i) {
        c_[k][i] = T(0);
        x_lo_[k][i] = -inf;
        x_hi_[k][i] = inf;
      }
      for (int i = 0; i < NU; ++i) {
        u_lo_[k][i] = -inf;
        u_hi_[k][i] = inf;
      }
    }
    for (int i = 0; i < NX * NX; ++i) Q_[i] = Pf_[i] = T(0);
    for (int i = 0; i < NU * NU; ++i) R_[i] = T(0);
    for (int i = 0; i < NX; ++i) x_ref_[i] = x_T_[i] = T(0);
    for (int i = 0; i < NU; ++i) u_ref_[i] = T(0);
    has_c_ = has_ref_ = false;
    return true;
  }

  T& A(int i, int j) { return A_[0][i * NX + j]; }
  T& B(int i, int j) { return B_[0][i * NU + j]; }
  T& c(int i) {
    has_c_ = true;
    return c_[0][i];
  }
  T& A(int k, int i, int j) { return A_[TV ? k : 0][i * NX + j]; }
  T& B(int k, int i, int j) { return B_[TV ? k : 0][i * NU + j]; }
  T& c(int k, int i) {
    has_c_ = true;
    return c_[TV ? k : 0][i];
  }
  T& Q(int i, int j) { return Q_[i * NX + j]; }  ///< on x_k - x_ref, k = 1 .. P-1
  T& R(int i, int j) { return R_[i * NU + j]; }
  T& Pf(int i, int j) { return Pf_[i * NX + j]; }
  T& x_lo(int i) { return x_lo_[0][i]; }
  T& x_hi(int i) { return x_hi_[0][i]; }
  T& u_lo(int i) { return u_lo_[0][i]; }
  T& u_hi(int i) { return u_hi_[0][i]; }
  T& x_lo(int k, int i) { return x_lo_[TV ? k - 1 : 0][i]; }  ///< stage k = 1 .. P
  T& x_hi(int k, int i) { return x_hi_[TV ? k - 1 : 0][i]; }
  T& u_lo(int k, int i) { return u_lo_[TV ? k : 0][i]; }
  T& u_hi(int k, int i) { return u_hi_[TV ? k : 0][i]; }
  T& x_ref(int i) {
    has_ref_ = true;
    return x_ref_[i];
  }  ///< constant over the horizon
  T& x_T(int i) {
    has_ref_ = true;
    return x_T_[i];
  }
  T& u_ref(int i) {
    has_ref_ = true;
    return u_ref_[i];
  }

  IpmOptions& options() { return opt_; }
  Status solve(const T* x0) { return core_.solve(model_view(), reference_view(), opt_, x0); }
  const T* u0() const { return core_.u0(); }
  const T* input(int k) const { return core_.input(k); }
  const T* state(int k) const { return core_.state(k); }
  int iterations() const { return core_.iterations(); }
  T objective() const { return core_.objective(); }

  ModelView<T> model_view() const {
    ModelView<T> v;
    v.nx = nx_;
    v.nu = nu_;
    v.ny = nx_;
    v.horizon = P_;
    v.control_horizon = P_;
    constexpr int st = TV ? 1 : 0;
    v.A = A_[0];
    v.lda = NX;
    v.A_stride = st * NX * NX;
    v.B = B_[0];
    v.ldb = NU;
    v.B_stride = st * NX * NU;
    v.C = nullptr;
    v.ldc = NX;
    v.C_stride = 0;  // C = I
    v.c = has_c_ ? c_[0] : nullptr;
    v.c_stride = st * NX;
    v.Q = Q_;
    v.ldq = NX;
    v.R = R_;
    v.ldr = NU;
    v.Pf = Pf_;
    v.ldpf = NX;
    v.x_lo = x_lo_[0];
    v.x_hi = x_hi_[0];
    v.xb_stride = st * NX;
    v.u_lo = u_lo_[0];
    v.u_hi = u_hi_[0];
    v.ub_stride = st * NU;
    v.time_varying = TV;
    return v;
  }
  ReferenceView<T> reference_view() const {
    ReferenceView<T> r;
    if (has_ref_) {
      r.y_ref = x_ref_;
      r.y_stride = 0;  // the same state reference at every stage
      r.x_T = x_T_;
      r.u_ref = u_ref_;
      r.u_stride = 0;
    }
    return r;
  }

 private:
  IpmWorkspace<T> make_workspace() {
    IpmWorkspace<T> w;
    w.nx_max = NX;
    w.nu_max = NU;
    w.horizon_max = NP;
    w.nbx_max = NXB;
    w.x = x_;
    w.u = u_;
    w.dx = dx_;
    w.du = du_;
    w.t = t_;
    w.lam = lam_;
    w.prod = prod_;
    w.K = K_;
    w.L = L_;
    w.kff = kff_;
    w.CQC = CQC_;
    w.scratch = scratch_;
    w.bx = bx_;
    return w;
  }

  int nx_ = NX, nu_ = NU, P_ = NP;
  bool has_c_ = false, has_ref_ = false;
  IpmOptions opt_{};
  T A_[NS][NX * NX];
  T B_[NS][NX * NU];
  T c_[NS][NX];
  T Q_[NX * NX];
  T R_[NU * NU];
  T Pf_[NX * NX];
  T x_lo_[NS][NX];
  T x_hi_[NS][NX];
  T u_lo_[NS][NU];
  T u_hi_[NS][NU];
  T x_ref_[NX];
  T x_T_[NX];
  T u_ref_[NU];
  T x_[(NP + 1) * NX];
  T u_[NP * NU];
  T dx_[(NP + 1) * NX];
  T du_[NP * NU];
  T t_[NP * NB];
  T lam_[NP * NB];
  T prod_[NP * NB];
  T K_[NP * NU * NX];
  T L_[NP * NU * NU];
  T kff_[NP * NU];
  T CQC_[NX * NX];
  T scratch_[ipm_scratch_size(NX, NU)];
  int bx_[NBX];
  RiccatiIpmCore<T> core_;
};

}  // namespace hqpctl::mpc
