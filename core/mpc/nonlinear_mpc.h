#pragma once
// NonlinearMpc<T, Size>: MPC of a nonlinear model x' = f(x, u) by linearization along a
// trajectory (the slides' four linearization points; default: the previous optimal trajectory
// re-simulated from the measured state), over a time-varying LinearMpc rebuilt every step.
// Capacities as LinearMpc (Size must be time-varying); the algorithm (NonlinearCore<T>,
// Discretizer<T>, CondensedCore<T>) exists once per scalar.
//
//   struct Unicycle : mpc::NonlinearModel<double> { ... f, optional jacobians ... } model;
//   using Size = mpc::MpcSize<3, 2, 2, 20, 0, 0, true>;
//   static mpc::NonlinearMpc<double, Size> ctl(model);
//   ctl.resize(2, 20);                            // ny, horizon (nx, nu from the model)
//   ctl.C(0, 0) = ctl.C(1, 1) = 1;  ctl.Q(...); ctl.R(...); ctl.Pf(...);  ctl.u_lo(0) = ...;
//   ctl.settings().dt = 0.1;
//   ctl.y_ref(k, i) = ...;                        // absolute references, every period
//   mpc::Status st = ctl.solve(x_measured, u_previous);
//   const double* u = ctl.u0();
// Costs, references and bounds are in absolute coordinates; the rate weight and rate bounds
// act on u~_k - u~_{k-1} (exact when u_bar is constant over the horizon; see README.md).
#include "core/mpc/linear_mpc.h"
#include "core/mpc/nonlinear_core.h"
#include "core/mpc/nonlinear_model.h"

namespace hqpctl::mpc {

template <typename T, typename Size>
class NonlinearMpc {
  static_assert(Size::kTimeVarying, "a linearized model varies along the horizon: use MpcSize<..., true>");
  static constexpr int NX = Size::kStates;
  static constexpr int NU = Size::kInputs;
  static constexpr int NY = Size::kOutputs > 0 ? Size::kOutputs : 1;
  static constexpr int NP = Size::kHorizon;

 public:
  using Scalar = T;
  explicit NonlinearMpc(const NonlinearModel<T>& model)
      : model_(&model), core_(make_workspace(), &lin_.mutable_core(), lin_.mutable_model()) {
    resize(Size::kOutputs, NP);
  }
  NonlinearMpc(const NonlinearMpc&) = delete;
  NonlinearMpc& operator=(const NonlinearMpc&) = delete;

  /// Outputs and horizons (states and inputs from the model). Clears weights, references and
  /// bounds; C = I where ny == nx. False above capacity or for a model that does not fit.
  bool resize(int ny, int horizon, int control_horizon = 0) {
    const int nx = model_->num_states(), nu = model_->num_inputs();
    if (nx < 1 || nx > NX || nu < 1 || nu > NU) return false;
    if (!lin_.resize(nx, nu, ny, horizon, control_horizon)) return false;
    const T inf = T(qp::kInfinity);
    for (int i = 0; i < NY * NX; ++i) C_[i] = T(0);
    if (ny == nx)
      for (int i = 0; i < ny; ++i) C_[i * NX + i] = T(1);
    for (int k = 0; k < NP; ++k) {
      for (int i = 0; i < NY; ++i) y_ref_[k * NY + i] = T(0);
      for (int i = 0; i < NU; ++i) u_ref_[k * NU + i] = u_des_[k * NU + i] = T(0);
    }
    for (int k = 0; k <= NP; ++k)
      for (int i = 0; i < NX; ++i) x_des_[k * NX + i] = T(0);
    for (int i = 0; i < NX; ++i) {
      x_T_[i] = x_eq_[i] = T(0);
      x_lo_[i] = -inf;
      x_hi_[i] = inf;
    }
    for (int i = 0; i < NU; ++i) {
      u_eq_[i] = T(0);
      u_lo_[i] = -inf;
      u_hi_[i] = inf;
    }
    core_.reset();
    return true;
  }

  // weights (as LinearMpc), outputs, rate bounds
  T& C(int i, int j) { return C_[i * NX + j]; }
  T& Q(int i, int j) { return lin_.Q(i, j); }
  T& R(int i, int j) { return lin_.R(i, j); }
  T& S(int i, int j) { return lin_.S(i, j); }
  T& Pf(int i, int j) { return lin_.Pf(i, j); }
  T& du_lo(int i) { return lin_.du_lo(i); }
  T& du_hi(int i) { return lin_.du_hi(i); }
  // absolute bounds, references, linearization data
  T& x_lo(int i) { return x_lo_[i]; }
  T& x_hi(int i) { return x_hi_[i]; }
  T& u_lo(int i) { return u_lo_[i]; }
  T& u_hi(int i) { return u_hi_[i]; }
  T& y_ref(int k, int i) { return y_ref_[(k - 1) * NY + i]; }  ///< k = 1 .. P-1
  T& x_T(int i) { return x_T_[i]; }
  T& u_ref(int k, int i) { return u_ref_[k * NU + i]; }  ///< k = 0 .. M-1
  T& x_eq(int i) { return x_eq_[i]; }                    ///< kEquilibrium
  T& u_eq(int i) { return u_eq_[i]; }
  T& x_des(int k, int i) { return x_des_[k * NX + i]; }  ///< kDesiredTrajectory, k = 0 .. P
  T& u_des(int k, int i) { return u_des_[k * NU + i]; }  ///< k = 0 .. P-1

  NonlinearSettings& settings() { return settings_; }
  Options& options() { return lin_.options(); }

  /// One step: linearize, rebuild, solve (settings().iterations times). u_prev may be null.
  Status solve(const T* x_meas, const T* u_prev = nullptr) {
    return core_.step(*model_, lin_.model_view(), settings_, lin_.options(), x_meas, u_prev);
  }
  void reset() { core_.reset(); }

  const T* u0() const { return usol_; }
  /// Last optimal inputs u_k (absolute, k = 0 .. P-1), predicted states x_k (linearized model,
  /// k = 0 .. P) and their nonlinear rollout from the measured state.
  const T* input(int k) const { return usol_ + k * NU; }
  const T* predicted_state(int k) const { return xpred_ + k * NX; }
  const T* simulated_state(int k) const { return xnl_ + k * NX; }
  /// max_k |predicted - simulated|_inf of the last step.
  T linearization_error() const { return core_.linearization_error(); }
  int qp_iterations() const { return core_.qp_iterations(); }
  T pass_error(int pass) const { return core_.pass_error(pass); }
  T pass_step(int pass) const { return core_.pass_step(pass); }
  LinearMpc<T, Size>& linear() { return lin_; }

 private:
  NonlinearWorkspace<T> make_workspace() {
    NonlinearWorkspace<T> w;
    w.nx_max = NX;
    w.nu_max = NU;
    w.ny_max = NY;
    w.horizon_max = NP;
    w.xbar = xbar_;
    w.ubar = ubar_;
    w.usol = usol_;
    w.xpred = xpred_;
    w.xnl = xnl_;
    w.x_eq = x_eq_;
    w.u_eq = u_eq_;
    w.x_des = x_des_;
    w.u_des = u_des_;
    w.C = C_;
    w.y_ref = y_ref_;
    w.x_T = x_T_;
    w.u_ref = u_ref_;
    w.x_lo = x_lo_;
    w.x_hi = x_hi_;
    w.u_lo = u_lo_;
    w.u_hi = u_hi_;
    w.tmp = tmp_;
    w.disc = disc_;
    return w;
  }

  const NonlinearModel<T>* model_;
  NonlinearSettings settings_{};
  LinearMpc<T, Size> lin_;
  T xbar_[(NP + 1) * NX];
  T ubar_[NP * NU];
  T usol_[NP * NU] = {};
  T xpred_[(NP + 1) * NX] = {};
  T xnl_[(NP + 1) * NX] = {};
  T x_eq_[NX];
  T u_eq_[NU];
  T x_des_[(NP + 1) * NX];
  T u_des_[NP * NU];
  T C_[NY * NX];
  T y_ref_[NP * NY];
  T x_T_[NX];
  T u_ref_[NP * NU];
  T x_lo_[NX];
  T x_hi_[NX];
  T u_lo_[NU];
  T u_hi_[NU];
  T tmp_[2 * (NX + NU)];
  T disc_[discretize_scratch_size(NX, NU)];
  NonlinearCore<T> core_;
};

}  // namespace hqpctl::mpc
