#pragma once
// Options of the condensed MPC (defaults documented here; derivations in README.md).
#include <cstdint>

#include "core/qp/options.h"

namespace hqpctl::mpc {

/// Which decision variables the condensed QP uses (both give the same optimum).
enum class Form : std::uint8_t {
  /// z = (w_0 .. w_{M-1}, slacks): inputs in the coordinates of the finite-horizon Riccati
  /// factorization of the condensed Hessian, u_k = -K_k xi_k - k_k + L_k^-T w_k. The QP's
  /// Hessian is the identity, its linear term constant, and only the bounds move with x0:
  /// well conditioned (float-accurate) and the unconstrained optimum is w = 0.
  kFactored = 0,
  /// z = (u_0 .. u_{M-1}, slacks): the slides' min 1/2 z'Hz + theta'F'z s.t. Gz <= W + S theta.
  /// cond(H) grows with the horizon (1.6e6 on the quadrotor at P = 29), which float cannot
  /// resolve; H may be semidefinite (core/qp's proximal mode).
  kInputs = 1,
};

struct Options {
  Form form = Form::kFactored;

  /// State bounds as soft constraints: one slack s_j >= 0 per bounded state component, shared
  /// by all stages and both sides, costing 1/2 slack_weight s_j^2 + slack_linear_weight s_j.
  /// Then no measured state can make the QP infeasible (input bounds stay hard). false: hard
  /// state bounds; an infeasible problem returns Status::kInfeasible.
  bool soft_state_constraints = true;
  double slack_weight = 1e3;
  /// The linear part makes the penalty exact (no violation while the constraint's multiplier
  /// is below it), the quadratic part keeps the QP definite.
  double slack_linear_weight = 1e3;

  /// Factored form: when the unconstrained optimum (w = 0, slacks 0) meets every bound it is
  /// the optimum (strictly convex QP), found without calling the QP: an O(m) test.
  bool unconstrained_shortcut = true;

  /// After a rebuild (time-varying model) the previous step's active set, moved one stage
  /// earlier, is the QP's initial working set (the receding horizon's shift).
  bool shift_working_set = true;

  /// Factored form: a stage Hessian D_k = R + S + B'P_{k+1}B counts as positive definite when
  /// every Cholesky pivot exceeds this times its diagonal entry (float: raised to 1e-6).
  double definiteness_tolerance = 1e-12;

  /// Options of the QP solves (tolerances, iteration cap, warm start).
  qp::Options qp{};

  /// Optional clock (instructions on the target, nanoseconds on a host): when set, each step
  /// records the clock difference around its QP call (qp_ticks()), so a benchmark can split a
  /// step into the QP and the MPC's own work. A plain function pointer: no allocation.
  std::uint64_t (*clock)() = nullptr;
};

}  // namespace hqpctl::mpc
