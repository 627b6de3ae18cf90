#pragma once
// A structure-exploiting solver of the multiple-shooting MPC QP, size-erased (one compiled copy
// per scalar): a primal-dual interior-point method (Mehrotra predictor-corrector) whose Newton
// systems are solved by the Riccati recursion, stage by stage. Memory is linear in the horizon
// (per stage: the gain K_k, the factor L_k of D_k, the iterate, slacks and multipliers of the
// bounds); the time per iteration is O(P (nx^3 + nx^2 nu)). The problem is the one of
// ModelView with M = P, no rate terms and hard bounds:
//   min  sum_{k=1}^{P-1} 1/2 |C x_k - r_k|_Q^2 + 1/2 |x_P - x_T|_Pf^2 + sum_{k<P} 1/2 |u_k - u_ref,k|_R^2
//   s.t. x_{k+1} = A_k x_k + B_k u_k + c_k,  u_lo <= u_k <= u_hi,  x_lo <= x_k <= x_hi (k >= 1)
// C may be null (C = I, ny = nx). Derivation: README.md ("The multiple-shooting QP by Riccati").
// Not warm-started (interior-point iterates gain little from a previous solution); the
// iterate is kept dynamically feasible (x re-simulated from u after every step).
#include <cstdint>

#include "core/mpc/model_view.h"
#include "core/mpc/status.h"

namespace hqpctl::mpc {

struct IpmOptions {
  /// Iteration cap (each: one factorization, two Riccati solves).
  int max_iterations = 60;
  /// Converged when the bound residuals and the stationarity residual are below tolerance times
  /// their scales (float: raised to 1e-3), and the mean complementarity below
  /// complementarity_tolerance.
  double tolerance = 1e-11;
  /// Mean complementarity t lambda at convergence (absolute; float: raised to 1e-6). A bound's slack
  /// or multiplier is then below it divided by the other, which is what bounds the error of
  /// the inputs.
  double complementarity_tolerance = 1e-14;
  /// Fraction of the step to the boundary of the positive orthant taken.
  double step_fraction = 0.995;
};

template <typename T>
struct IpmWorkspace {
  int nx_max = 0, nu_max = 0, horizon_max = 0;
  int nbx_max = 0;       ///< bounded state components (per stage)
  T* x = nullptr;        ///< (horizon_max + 1) x nx_max
  T* u = nullptr;        ///< horizon_max x nu_max
  T* dx = nullptr;       ///< (horizon_max + 1) x nx_max
  T* du = nullptr;       ///< horizon_max x nu_max
  T* t = nullptr;        ///< horizon_max x nb: slacks of the bounds of stage k (nb = 2 nu_max + 2 nbx_max)
  T* lam = nullptr;      ///< multipliers, same layout
  T* prod = nullptr;     ///< predictor's dt * dlam (Mehrotra's second-order term)
  T* K = nullptr;        ///< horizon_max x nu_max x nx_max
  T* L = nullptr;        ///< horizon_max x nu_max x nu_max
  T* kff = nullptr;      ///< horizon_max x nu_max
  T* CQC = nullptr;      ///< nx_max x nx_max
  T* scratch = nullptr;  ///< ipm_scratch_size(nx_max, nu_max)
  int* bx = nullptr;     ///< nbx_max: the bounded state components
};

constexpr int ipm_scratch_size(int nx, int nu) { return 4 * nx * nx + 3 * nx * nu + nu * nu + 4 * nx + 5 * nu; }

template <typename T>
class RiccatiIpmCore {
 public:
  explicit RiccatiIpmCore(const IpmWorkspace<T>& w) : w_(w) {}

  /// Solves for the measured state x0. kOptimal, kMaxIterations (not converged: the bounds may
  /// be infeasible; no certificate), kInvalidInput, kNotPositiveDefinite (a D_k not definite).
  Status solve(const ModelView<T>& m, const ReferenceView<T>& r, const IpmOptions& o, const T* x0);

  const T* u0() const { return w_.u; }
  const T* input(int k) const { return w_.u + k * w_.nu_max; }
  const T* state(int k) const { return w_.x + k * w_.nx_max; }
  int iterations() const { return iterations_; }
  T objective() const { return objective_; }
  T mu() const { return mu_; }

 private:
  Status validate(const ModelView<T>& m, const ReferenceView<T>& r, const T* x0) const;
  struct Bound {
    bool on = false;
    T value = T(0);
    int sign = 1;  ///< +1 lower (s = v - lo), -1 upper (s = hi - v)
  };
  Bound bound(int k, int slot) const;
  T var(int k, int slot) const;  ///< the variable a bound slot of stage k acts on
  T dvar(int k, int slot) const;
  void rollout();
  int initialize(const T* x0);
  void bound_step(int k, int s, T sigma_mu, bool corrector, T* dt, T* dl) const;
  bool iterate(T mu, int active, T frac);
  T grad_x(int k, int i) const;  ///< d cost / d x_k[i] (k = 1 .. P)
  T grad_u(int k, int i) const;
  bool factor();
  void solve_newton(T sigma_mu, bool corrector);
  T stationarity(T* scale);
  T cost() const;

  IpmWorkspace<T> w_;
  ModelView<T> m_{};
  ReferenceView<T> r_{};
  int nx_ = 0, nu_ = 0, ny_ = 0, P_ = 0, nb_ = 0;
  int iterations_ = 0;
  T objective_ = T(0);
  T mu_ = T(0);
};

extern template class RiccatiIpmCore<float>;
extern template class RiccatiIpmCore<double>;

}  // namespace hqpctl::mpc
