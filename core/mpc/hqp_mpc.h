#pragma once
// HqpMpc: hierarchical MPC in multiple-shooting form (the slides' "HQP with MPC"). The decision
// vector is z = (z_0, ..., z_{P-1}), z_i = (x~_{i+1}, u~_i) (states and inputs, deviations from
// a linearization trajectory), and the priority stack is
//   level 0   the linearized dynamics over the whole horizon, block-banded:
//               x~_{i+1} - A_i x~_i - B_i u~_i = c_i        (x~_0 = the measured deviation)
//             plus whatever the caller adds to level 0 (hard limits: input bounds, ...)
//   level 1.. the caller's tasks over the horizon (rows on x_index / u_index columns)
// solved by core/hqp (strict priorities: no lower task can trade against the dynamics).
// core/hqp keeps each level's QP working set between periods (its warm start).
//
//   using Mpc = mpc::HqpMpc<double, 3, 2, 10, 3, 40, 60>;  // nx, nu, P; levels, eq, ineq rows
//   static Mpc mpc;                                          // large: static or a member
//   mpc.resize(3, 2, 10);
//   ... mpc.A(k, i, j) = ...; mpc.B(k, i, j) = ...; mpc.c(k, i) = ...;   (every period)
//   mpc.begin(x0);                                           // level 0: dynamics
//   T* row = mpc.stack().add_inequality(lo, hi); row[mpc.u_index(k, 0)] = 1;   // in level 0
//   mpc.stack().add_level(); row = mpc.stack().add_equality(b); ...          // tasks
//   hqp::Status st = mpc.solve();  mpc.u(0, i) ...
//
// Capacities: NX, NU, NP (horizon); NL task levels below the dynamics; ME equality rows and MI
// inequality rows of the caller in total (the dynamics' P nx rows are added to ME). The stack
// and the HQP solver are dense in z (P (nx + nu) variables): memory grows with the square of
// the horizon (README.md states the sizes).
#include <cmath>

#include "core/hqp/hqp_solver.h"
#include "core/hqp/stack.h"
#include "core/mpc/row_sink.h"

namespace hqpctl::mpc {

/// Writable stage models of an HqpMpc (row-major, stage k at pointer + k * stride), for
/// size-erased writers (the fleet's linearization).
template <typename T>
struct StageModels {
  T* A = nullptr;
  int lda = 0;
  int A_stride = 0;
  T* B = nullptr;
  int ldb = 0;
  int B_stride = 0;
  T* c = nullptr;
  int c_stride = 0;
};

template <typename T, int NX, int NU, int NP, int NL, int ME, int MI>
class HqpMpc {
  static_assert(NX > 0 && NU > 0 && NP > 0 && NL >= 0 && ME >= 0 && MI >= 0, "bad HqpMpc capacity");

 public:
  using Scalar = T;
  static constexpr int kVariables = NP * (NX + NU);
  static constexpr int kLevels = NL + 1;
  static constexpr int kEqRows = NP * NX + ME;
  static constexpr int kInRows = MI;
  using StackType = hqp::Stack<T, kVariables, kLevels, kEqRows, kInRows>;
  using SolverType = hqp::HqpSolver<T, kVariables, kLevels, kEqRows, kInRows>;

  HqpMpc() { resize(NX, NU, NP); }
  HqpMpc(const HqpMpc&) = delete;
  HqpMpc& operator=(const HqpMpc&) = delete;

  /// Active sizes; clears the stage models (A = B = 0, c = 0). New sizes also drop core/hqp's
  /// warm start. False above capacity.
  bool resize(int nx, int nu, int horizon) {
    if (nx < 1 || nx > NX || nu < 1 || nu > NU || horizon < 1 || horizon > NP) return false;
    if (nx != nx_ || nu != nu_ || horizon != P_) solver_.forget_warm_start();
    nx_ = nx;
    nu_ = nu;
    P_ = horizon;
    for (int k = 0; k < NP; ++k) {
      for (int i = 0; i < NX * NX; ++i) A_[k][i] = T(0);
      for (int i = 0; i < NX * NU; ++i) B_[k][i] = T(0);
      for (int i = 0; i < NX; ++i) c_[k][i] = T(0);
    }
    for (int i = 0; i < NX; ++i) x0_[i] = T(0);
    return true;
  }

  int nx() const { return nx_; }
  int nu() const { return nu_; }
  int horizon() const { return P_; }
  int num_variables() const { return P_ * (nx_ + nu_); }
  /// Column of x~_k[i] (k = 1 .. P) and of u~_k[i] (k = 0 .. P-1) in z.
  int x_index(int k, int i) const { return (k - 1) * (nx_ + nu_) + i; }
  int u_index(int k, int i) const { return k * (nx_ + nu_) + nx_ + i; }

  // Stage models x~_{k+1} = A_k x~_k + B_k u~_k + c_k (k = 0 .. P-1).
  T& A(int k, int i, int j) { return A_[k][i * NX + j]; }
  T& B(int k, int i, int j) { return B_[k][i * NU + j]; }
  T& c(int k, int i) { return c_[k][i]; }

  /// Empties the stack and writes level 0: the P nx dynamics rows from x~_0 = x0 (nx). Rows the
  /// caller adds next belong to level 0 until it calls stack().add_level(). False when x0 is
  /// not finite (the stack is then empty and solve() reports invalid input).
  bool begin(const T* x0) {
    stack_.reset(num_variables());
    stack_.add_level();
    for (int i = 0; i < nx_; ++i) {
      if (!std::isfinite(x0[i])) return false;
      x0_[i] = x0[i];
    }
    for (int k = 0; k < P_; ++k)
      for (int r = 0; r < nx_; ++r) {
        T rhs = c_[k][r];
        if (k == 0)
          for (int j = 0; j < nx_; ++j) rhs += A_[0][r * NX + j] * x0_[j];
        T* row = stack_.add_equality(rhs);
        row[x_index(k + 1, r)] = T(1);
        if (k > 0)
          for (int j = 0; j < nx_; ++j) row[x_index(k, j)] = -A_[k][r * NX + j];
        for (int j = 0; j < nu_; ++j) row[u_index(k, j)] = -B_[k][r * NU + j];
      }
    return true;
  }

  StackType& stack() { return stack_; }
  SolverType& solver() { return solver_; }
  const SolverType& solver() const { return solver_; }
  /// The stack behind the size-erased row interface (for writers compiled once per scalar).
  RowSink<T>& sink() { return sink_; }
  StageModels<T> stage_models() {
    StageModels<T> m;
    m.A = A_[0];
    m.lda = NX;
    m.A_stride = NX * NX;
    m.B = B_[0];
    m.ldb = NU;
    m.B_stride = NX * NU;
    m.c = c_[0];
    m.c_stride = NX;
    return m;
  }
  /// The solution z (num_variables() entries; deviations).
  const T* z() const { return solver_.x(); }

  hqp::Status solve() { return solver_.solve(stack_); }

  /// Solution (deviations): x~_k (k = 0 .. P; k = 0 is the measured one) and u~_k.
  T x(int k, int i) const { return k == 0 ? x0_[i] : solver_.x()[x_index(k, i)]; }
  T u(int k, int i) const { return solver_.x()[u_index(k, i)]; }
  /// max over the dynamics rows of |x~_{k+1} - A_k x~_k - B_k u~_k - c_k| at the solution.
  T dynamics_residual() const {
    T worst = T(0);
    for (int k = 0; k < P_; ++k)
      for (int r = 0; r < nx_; ++r) {
        T v = x(k + 1, r) - c_[k][r];
        for (int j = 0; j < nx_; ++j) v -= A_[k][r * NX + j] * x(k, j);
        for (int j = 0; j < nu_; ++j) v -= B_[k][r * NU + j] * u(k, j);
        if (v < T(0)) v = -v;
        if (v > worst) worst = v;
      }
    return worst;
  }

 private:
  int nx_ = NX, nu_ = NU, P_ = NP;
  T A_[NP][NX * NX];
  T B_[NP][NX * NU];
  T c_[NP][NX];
  T x0_[NX];
  StackType stack_;
  SolverType solver_;
  StackSink<StackType> sink_{stack_};
};

}  // namespace hqpctl::mpc
