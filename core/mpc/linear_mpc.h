#pragma once
// LinearMpc<T, Size>: the condensed linear MPC with fixed capacities (no heap). Size gives the
// capacities (MpcSize below); the active sizes are runtime values (resize()). Owns the model,
// the references, the condensed QP and one qp::Solver, and runs the size-erased
// CondensedCore<T> on them: the algorithm exists once per scalar whatever the capacity.
//
//   using Size = mpc::MpcSize<12, 4, 12, 29>;        // nx, nu, ny, horizon (capacities)
//   static mpc::LinearMpc<double, Size> ctl;          // large: static or a member
//   ctl.resize(12, 4, 12, 29);                        // nx nu ny P [M]; C = I when ny == nx
//   ctl.A(i, j) = ...; ctl.B(i, j) = ...; ctl.Q(i, i) = ...; ctl.R(i, i) = ...; ctl.Pf(i, j) = ...;
//   ctl.u_lo(i) = -0.5; ctl.u_hi(i) = 0.5;
//   ctl.build();                                      // LTI: once (H, F, G, W, S)
//   mpc::Status st = ctl.solve(x_measured);           // every period: warm-started QP
//   const double* u = ctl.u0();
// Time-varying models (Size::kTimeVarying): stage accessors A(k, i, j), B(k, ...), ..., and
// build() every period (see README.md for its cost).
#include <cstdint>

#include "core/mpc/condensed_core.h"
#include "core/mpc/condensed_workspace.h"
#include "core/mpc/model_view.h"
#include "core/mpc/options.h"
#include "core/mpc/qp_engine.h"
#include "core/mpc/status.h"
#include "core/qp/problem.h"

namespace hqpctl::mpc {

/// Capacities of a linear MPC. NXB: state components that may carry bounds (0: none; their
/// rows and slacks are what grows the QP), NDB: inputs that may carry rate bounds, TV: stage-
/// wise model (A_k, B_k, C_k, c_k, bounds per stage).
template <int NX, int NU, int NY, int NP, int NXB = 0, int NDB = 0, bool TV = false>
struct MpcSize {
  static_assert(NX > 0 && NU > 0 && NY >= 0 && NP > 0 && NXB >= 0 && NXB <= NX && NDB >= 0 && NDB <= NU,
                "bad MPC capacity");
  static constexpr int kStates = NX;
  static constexpr int kInputs = NU;
  static constexpr int kOutputs = NY;
  static constexpr int kHorizon = NP;
  static constexpr int kBoundedStates = NXB;
  static constexpr int kRateBoundedInputs = NDB;
  static constexpr bool kTimeVarying = TV;
  /// QP variables: M nu inputs and one slack per bounded state component.
  static constexpr int kVariables = NU * NP + NXB;
  /// QP rows: input bounds, rate bounds, two soft rows per bounded state and stage, slacks.
  static constexpr int kRows = NU * NP + NDB * NP + 2 * NXB * NP + NXB;
};

template <typename T, typename Size>
class LinearMpc {
  static constexpr int NX = Size::kStates;
  static constexpr int NU = Size::kInputs;
  static constexpr int NY = Size::kOutputs > 0 ? Size::kOutputs : 1;
  static constexpr int NP = Size::kHorizon;
  static constexpr int NS = Size::kTimeVarying ? NP : 1;  ///< stored model stages
  static constexpr int NZ = Size::kVariables;
  static constexpr int NC = Size::kRows;
  static constexpr int NXI = NX + NU;
  static constexpr int NTH = NX + NU;

 public:
  using Scalar = T;
  using QpEngineType = QpEngineFor<T, NZ, NC>;
  static constexpr bool kTimeVarying = Size::kTimeVarying;
  static constexpr int kMaxVariables = NZ;
  static constexpr int kMaxRows = NC;

  LinearMpc() : core_(make_workspace(), &qp_) { resize(NX, NU, Size::kOutputs, NP); }
  LinearMpc(const LinearMpc&) = delete;  // the core points into this object's storage
  LinearMpc& operator=(const LinearMpc&) = delete;

  /// Active sizes; clears the model (A = B = 0, C = I where ny == nx else 0, weights 0, no
  /// bounds, no references). M = 0 means M = P. False (nothing changed) above capacity.
  bool resize(int nx, int nu, int ny, int horizon, int control_horizon = 0) {
    if (control_horizon == 0) control_horizon = horizon;
    if (nx < 1 || nx > NX || nu < 1 || nu > NU || ny < 0 || ny > Size::kOutputs || horizon < 1 || horizon > NP ||
        control_horizon < 1 || control_horizon > horizon)
      return false;
    nx_ = nx;
    nu_ = nu;
    ny_ = ny;
    P_ = horizon;
    M_ = control_horizon;
    const T inf = T(qp::kInfinity);
    for (int k = 0; k < NS; ++k) {
      for (int i = 0; i < NX * NX; ++i) A_[k][i] = T(0);
      for (int i = 0; i < NX * NU; ++i) B_[k][i] = T(0);
      for (int i = 0; i < NY * NX; ++i) C_[k][i] = T(0);
      for (int i = 0; i < NX; ++i) c_[k][i] = T(0);
      if (ny == nx)
        for (int i = 0; i < ny; ++i) C_[k][i * NX + i] = T(1);
      for (int i = 0; i < NX; ++i) {
        x_lo_[k][i] = -inf;
        x_hi_[k][i] = inf;
      }
      for (int i = 0; i < NU; ++i) {
        u_lo_[k][i] = -inf;
        u_hi_[k][i] = inf;
      }
    }
    for (int i = 0; i < NY * NY; ++i) Q_[i] = T(0);
    for (int i = 0; i < NU * NU; ++i) R_[i] = S_[i] = T(0);
    for (int i = 0; i < NX * NX; ++i) Pf_[i] = T(0);
    for (int i = 0; i < NU; ++i) {
      du_lo_[i] = -inf;
      du_hi_[i] = inf;
    }
    has_c_ = false;
    clear_references();
    return true;
  }

  int nx() const { return nx_; }
  int nu() const { return nu_; }
  int ny() const { return ny_; }
  int horizon() const { return P_; }
  int control_horizon() const { return M_; }

  // --- model (stage k: time-varying sizes only; the LTI forms address stage 0) ---
  T& A(int i, int j) { return A_[0][i * NX + j]; }
  T& B(int i, int j) { return B_[0][i * NU + j]; }
  T& C(int i, int j) { return C_[0][i * NX + j]; }
  T& c(int i) {
    has_c_ = true;
    return c_[0][i];
  }
  T& A(int k, int i, int j) { return A_[stage(k)][i * NX + j]; }
  T& B(int k, int i, int j) { return B_[stage(k)][i * NU + j]; }
  T& C(int k, int i, int j) { return C_[stage(k)][i * NX + j]; }
  T& c(int k, int i) {
    has_c_ = true;
    return c_[stage(k)][i];
  }
  T& Q(int i, int j) { return Q_[i * NY + j]; }
  T& R(int i, int j) { return R_[i * NU + j]; }
  T& S(int i, int j) { return S_[i * NU + j]; }  ///< rate weight on u_k - u_{k-1}
  T& Pf(int i, int j) { return Pf_[i * NX + j]; }
  // --- bounds (+-qp::kInfinity = none); x bounds of stage k = 1..P, u bounds of k = 0..P-1 ---
  T& x_lo(int i) { return x_lo_[0][i]; }
  T& x_hi(int i) { return x_hi_[0][i]; }
  T& u_lo(int i) { return u_lo_[0][i]; }
  T& u_hi(int i) { return u_hi_[0][i]; }
  T& x_lo(int k, int i) { return x_lo_[stage(k - 1)][i]; }
  T& x_hi(int k, int i) { return x_hi_[stage(k - 1)][i]; }
  T& u_lo(int k, int i) { return u_lo_[stage(k)][i]; }
  T& u_hi(int k, int i) { return u_hi_[stage(k)][i]; }
  T& du_lo(int i) { return du_lo_[i]; }
  T& du_hi(int i) { return du_hi_[i]; }
  // --- references (writing one makes it part of the problem; update_references() applies
  //     changes after build() without rebuilding the matrices) ---
  T& y_ref(int k, int i) {
    has_y_ref_ = true;
    return y_ref_[k - 1][i];
  }  ///< k = 1 .. P-1
  T& x_T(int i) {
    has_x_T_ = true;
    return x_T_[i];
  }
  T& u_ref(int k, int i) {
    has_u_ref_ = true;
    return u_ref_[k][i];
  }  ///< k = 0 .. M-1
  /// Sets r_k = y for every stage and x_T = x (either pointer may be null: that part unused).
  void set_setpoint(const T* y, const T* x) {
    if (y)
      for (int k = 1; k < P_; ++k)
        for (int i = 0; i < ny_; ++i) y_ref(k, i) = y[i];
    if (x)
      for (int i = 0; i < nx_; ++i) x_T(i) = x[i];
  }
  void clear_references() {
    has_y_ref_ = has_x_T_ = has_u_ref_ = false;
    for (int k = 0; k < NP; ++k) {
      for (int i = 0; i < NY; ++i) y_ref_[k][i] = T(0);
      for (int i = 0; i < NU; ++i) u_ref_[k][i] = T(0);
    }
    for (int i = 0; i < NX; ++i) x_T_[i] = T(0);
  }

  Options& options() { return opt_; }
  const Options& options() const { return opt_; }

  /// Builds the condensed QP (kOptimal on success; kInvalidInput, kNotPositiveDefinite).
  Status build() { return core_.build(model_view(), reference_view(), opt_); }
  /// Applies changed references without rebuilding H and G (LTI tracking).
  Status update_references() { return core_.set_references(reference_view()); }
  /// One step: measured state (nx) and previous input (nu; only read with rate terms).
  Status solve(const T* x0, const T* u_prev = nullptr) { return core_.solve(x0, u_prev); }

  const T* u0() const { return core_.u0(); }
  /// Predicted states x_0..x_P (rows of x, leading dimension ldx) and inputs u_0..u_{P-1};
  /// returns the MPC cost (with its constant). Either pointer may be null.
  T predict(T* x, int ldx, T* u, int ldu) { return core_.predict(x, ldx, u, ldu); }
  Status status() const { return core_.status(); }
  qp::Status qp_status() const { return core_.qp_status(); }
  int iterations() const { return core_.iterations(); }
  bool shortcut() const { return core_.shortcut(); }
  std::uint64_t qp_ticks() const { return core_.qp_ticks(); }
  int num_variables() const { return core_.num_variables(); }
  int num_rows() const { return core_.num_rows(); }
  qp::ProblemView<T> qp_view() const { return core_.qp_view(); }
  QpEngineType& qp() { return qp_; }
  const CondensedCore<T>& core() const { return core_; }
  /// For size-erased writers of a time-varying model (NonlinearMpc): the stage storage and
  /// the core to build and solve with their own views.
  CondensedCore<T>& mutable_core() { return core_; }
  MutableModel<T> mutable_model() {
    constexpr int st = Size::kTimeVarying ? 1 : 0;
    MutableModel<T> v;
    v.A = A_[0];
    v.lda = NX;
    v.A_stride = st * NX * NX;
    v.B = B_[0];
    v.ldb = NU;
    v.B_stride = st * NX * NU;
    v.C = C_[0];
    v.ldc = NX;
    v.C_stride = st * NY * NX;
    v.c = c_[0];
    v.c_stride = st * NX;
    v.x_lo = x_lo_[0];
    v.x_hi = x_hi_[0];
    v.xb_stride = st * NX;
    v.u_lo = u_lo_[0];
    v.u_hi = u_hi_[0];
    v.ub_stride = st * NU;
    v.y_ref = y_ref_[0];
    v.y_stride = NY;
    v.x_T = x_T_;
    v.u_ref = u_ref_[0];
    v.u_stride = NU;
    return v;
  }

  ModelView<T> model_view() const {
    ModelView<T> v;
    v.nx = nx_;
    v.nu = nu_;
    v.ny = ny_;
    v.horizon = P_;
    v.control_horizon = M_;
    constexpr int st = Size::kTimeVarying ? 1 : 0;
    v.A = A_[0];
    v.lda = NX;
    v.A_stride = st * NX * NX;
    v.B = B_[0];
    v.ldb = NU;
    v.B_stride = st * NX * NU;
    v.C = C_[0];
    v.ldc = NX;
    v.C_stride = st * NY * NX;
    v.c = has_c_ ? c_[0] : nullptr;
    v.c_stride = st * NX;
    v.Q = Q_;
    v.ldq = NY;
    v.R = R_;
    v.ldr = NU;
    v.S = S_;
    v.lds = NU;
    v.Pf = Pf_;
    v.ldpf = NX;
    v.x_lo = x_lo_[0];
    v.x_hi = x_hi_[0];
    v.xb_stride = st * NX;
    v.u_lo = u_lo_[0];
    v.u_hi = u_hi_[0];
    v.ub_stride = st * NU;
    v.du_lo = du_lo_;
    v.du_hi = du_hi_;
    v.time_varying = Size::kTimeVarying;
    return v;
  }
  ReferenceView<T> reference_view() const {
    ReferenceView<T> r;
    r.y_ref = has_y_ref_ ? y_ref_[0] : nullptr;
    r.y_stride = NY;
    r.x_T = has_x_T_ ? x_T_ : nullptr;
    r.u_ref = has_u_ref_ ? u_ref_[0] : nullptr;
    r.u_stride = NU;
    return r;
  }

 private:
  static int stage(int k) { return Size::kTimeVarying ? k : 0; }

  CondensedWorkspace<T> make_workspace() {
    CondensedWorkspace<T> w;
    w.nx_max = NX;
    w.nu_max = NU;
    w.ny_max = NY;
    w.horizon_max = NP;
    w.n_max = NZ;
    w.m_max = NC;
    w.theta_max = NTH;
    w.xi_max = NXI;
    w.H = H_;
    w.q = q_;
    w.A = G_;
    w.l = l_;
    w.u = u_;
    w.row_lo = row_lo_;
    w.row_hi = row_hi_;
    w.N = N_;
    w.f = f_;
    w.row_tag = row_tag_;
    w.F = F_;
    w.qff = qff_;
    w.K = K_;
    w.L = L_;
    w.Pc = Pc_;
    w.kff = kff_;
    w.scratch = scratch_;
    w.traj_x = traj_x_;
    w.traj_u = traj_u_;
    w.lambda = lambda_;
    w.grad = grad_;
    w.theta = theta_;
    w.z = z_;
    w.u0 = u0_;
    w.slack_of = slack_of_;
    w.prev_tag = prev_tag_;
    w.prev_active = prev_active_;
    w.ws = ws_;
    return w;
  }

  int nx_ = NX, nu_ = NU, ny_ = 0, P_ = NP, M_ = NP;
  bool has_c_ = false, has_y_ref_ = false, has_x_T_ = false, has_u_ref_ = false;
  Options opt_{};
  // model
  T A_[NS][NX * NX];
  T B_[NS][NX * NU];
  T C_[NS][NY * NX];
  T c_[NS][NX];
  T Q_[NY * NY];
  T R_[NU * NU];
  T S_[NU * NU];
  T Pf_[NX * NX];
  T x_lo_[NS][NX];
  T x_hi_[NS][NX];
  T u_lo_[NS][NU];
  T u_hi_[NS][NU];
  T du_lo_[NU];
  T du_hi_[NU];
  T y_ref_[NP][NY];
  T x_T_[NX];
  T u_ref_[NP][NU];
  // condensed QP and its maps
  T H_[NZ * NZ];
  T q_[NZ];
  T G_[NC * NZ];
  T l_[NC];
  T u_[NC];
  T row_lo_[NC];
  T row_hi_[NC];
  T N_[NC * NTH];
  T f_[NC];
  std::int32_t row_tag_[NC];
  T F_[NZ * NTH];
  T qff_[NZ];
  T K_[NP * NU * NXI];
  T L_[NP * NU * NU];
  T Pc_[NP * NXI];
  T kff_[NP * NU];
  T scratch_[condensed_scratch_size(NXI, NU, NY)];
  T traj_x_[(NP + 1) * NX];
  T traj_u_[(NP + 1) * NU];
  T lambda_[NX];
  T grad_[NZ];
  T theta_[NTH];
  T z_[NZ];
  T u0_[NU];
  int slack_of_[NX];
  std::int32_t prev_tag_[NC];
  qp::ActiveState prev_active_[NC];
  qp::ActiveState ws_[NC];
  QpEngineType qp_;
  CondensedCore<T> core_;
};

}  // namespace hqpctl::mpc
