#pragma once
// qp::Solver<T, NMax, MMax>: owns a fixed-size workspace (no heap) and runs the size-erased
// SolverCore<T> on it. Keep one instance per recurring problem: it keeps the working set and
// the factorization between calls for warm starts.
//
//   qp::Problem<double, 30, 66> prob;  prob.resize(n, m);  ... fill P, q, A, l, u ...
//   qp::Solver<double, 30, 66> solver;
//   qp::Status st = solver.solve(prob);                          // cold (or warm if repeated)
//   ... change only q, l, u ...
//   st = solver.solve(prob, qp::Matrices::kUnchanged);          // reuses the factorization
//   const double* x = solver.x();  double y0 = solver.y()[0];
//
// Instances are large (2 NMax^2 + ~8 NMax + ~6 MMax scalars): make them static or members,
// not stack locals, for big capacities.
#include <cstdint>

#include "core/qp/options.h"
#include "core/qp/problem.h"
#include "core/qp/result.h"
#include "core/qp/solver_core.h"
#include "core/qp/status.h"
#include "core/qp/workspace.h"

namespace hqpctl::qp {

template <typename T, int NMax, int MMax>
class Solver {
  static_assert(NMax > 0 && MMax > 0, "capacity must be positive");

 public:
  using Scalar = T;
  static constexpr int kMaxVariables = NMax;
  static constexpr int kMaxRows = MMax;

  Solver() : core_(make_workspace()) {}
  explicit Solver(const Options& opt) : opt_(opt), core_(make_workspace()) {}
  Solver(const Solver&) = delete;  // the core points into this object's storage
  Solver& operator=(const Solver&) = delete;

  Options& options() { return opt_; }
  const Options& options() const { return opt_; }

  Status solve(const ProblemView<T>& p, Matrices matrices = Matrices::kChanged) {
    return core_.solve(p, opt_, matrices);
  }
  Status solve(const Problem<T, NMax, MMax>& p, Matrices matrices = Matrices::kChanged) {
    return core_.solve(p.view(), opt_, matrices);
  }

  void reset() { core_.reset(); }
  void set_working_set(const ActiveState* active, int m) { core_.set_working_set(active, m); }
  void set_working_set_from_point(const ProblemView<T>& p, const T* x, T tol) {
    core_.set_working_set_from_point(p, x, tol);
  }

  ResultView<T> result() const { return core_.result(); }
  Status status() const { return core_.result().status; }
  const T* x() const { return x_out_; }
  const T* y() const { return y_; }
  const ActiveState* active_set() const { return active_; }
  int iterations() const { return core_.result().iterations; }
  T objective() const { return core_.result().objective; }

 private:
  Workspace<T> make_workspace() {
    Workspace<T> w;
    w.n_max = NMax;
    w.m_max = MMax;
    w.J = J_;
    w.R = R_;
    w.x = x_;
    w.x_prox = x_prox_;
    w.q_eff = q_eff_;
    w.d = d_;
    w.z = z_;
    w.r = r_;
    w.u = u_;
    w.tmp = tmp_;
    w.prox_d = prox_d_;
    w.rinv = rinv_;
    w.dir = dir_;
    w.dv = dv_;
    w.pmax = pmax_;
    w.acol = acol_;
    w.er = er_;
    w.amax = amax_;
    w.xi = xi_;
    w.eta = eta_;
    w.ws_row = ws_row_;
    w.ws_sign = ws_sign_;
    w.ws_eq = ws_eq_;
    w.s = s_;
    w.row_norm = row_norm_;
    w.ws_pos = ws_pos_;
    w.unit_col = unit_col_;
    w.y = y_;
    w.active = active_;
    w.x_out = x_out_;
    return w;
  }

  Options opt_{};
  T J_[NMax * NMax];
  T R_[NMax * NMax];
  T x_[NMax];
  T x_prox_[NMax];
  T q_eff_[NMax];
  T d_[NMax];
  T z_[NMax];
  T r_[NMax];
  T u_[NMax];
  T tmp_[NMax];
  T prox_d_[NMax];
  T rinv_[NMax];
  T dir_[NMax];
  T dv_[NMax];
  T pmax_[NMax];
  T acol_[NMax];
  T er_[MMax];
  T amax_[MMax];
  T xi_[NMax];
  T eta_[NMax];
  int ws_row_[NMax];
  std::int8_t ws_sign_[NMax];
  std::uint8_t ws_eq_[NMax];
  T s_[MMax];
  T row_norm_[MMax];
  int ws_pos_[MMax];
  int unit_col_[MMax];
  T y_[MMax];
  ActiveState active_[MMax];
  T x_out_[NMax];
  SolverCore<T> core_;
};

}  // namespace hqpctl::qp
