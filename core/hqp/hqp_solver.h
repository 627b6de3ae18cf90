#pragma once
// HqpSolver<T, NX, NL, ME, MI>: owns the fixed-size workspace (no heap) and one QP solver
// instance, and runs the size-erased HqpCore<T> on them. Capacities match Stack<T, NX, NL, ME, MI>.
// Keep one instance per recurring stack: it keeps each level's QP working set between calls
// (warm start of a control loop).
//
//   hqp::Stack<double, 30, 4, 48, 44> stack;   ... fill ...
//   hqp::HqpSolver<double, 30, 4, 48, 44> solver;       // large: make it static or a member
//   hqp::Status st = solver.solve(stack);               // options().mode selects the approach
//   const double* x = solver.x();
//   double v2 = solver.level(0).eq_residual_sq;
#include <cstdint>

#include "core/hqp/hqp_core.h"
#include "core/hqp/level_result.h"
#include "core/hqp/options.h"
#include "core/hqp/qp_backend.h"
#include "core/hqp/stack.h"
#include "core/hqp/stack_view.h"
#include "core/hqp/status.h"
#include "core/hqp/workspace.h"
#include "core/qp/qp_solver.h"

namespace hqpctl::hqp {

template <typename T, int NX, int NL, int ME, int MI>
class HqpSolver {
  static_assert(NX > 0 && NL > 0 && ME >= 0 && MI >= 0, "bad capacity");
  static constexpr int kME = ME > 0 ? ME : 1;
  static constexpr int kMI = MI > 0 ? MI : 1;
  static constexpr int kNQ = NX + kMI;   // z and one slack per inequality row
  static constexpr int kMR = kME + kMI;  // rows of one rank-revealing step

 public:
  using Scalar = T;
  using StackType = Stack<T, NX, NL, ME, MI>;
  using QpSolverType = qp::Solver<T, kNQ, kMI>;

  HqpSolver() : core_(make_workspace(), &qp_) {}
  explicit HqpSolver(const Options& opt) : opt_(opt), core_(make_workspace(), &qp_) {}
  HqpSolver(const HqpSolver&) = delete;  // the core points into this object's storage
  HqpSolver& operator=(const HqpSolver&) = delete;

  Options& options() { return opt_; }
  const Options& options() const { return opt_; }
  /// Options of the level QPs (tolerances, caps); shared by all levels.
  qp::Options& qp_options() { return qp_.options(); }

  /// Matrices::kUnchanged: the caller guarantees that A, C, both weight vectors, nx and the
  /// levels' row counts are bit-identical to the previous solve's (b, lo, hi may change).
  /// Trusted, not checked: the solve reuses every level's factor and null-space basis and the
  /// level QPs' active sets (see README.md, "Warm start"). Falls back to kChanged after
  /// forget_warm_start(), a different layout or options, or a previous solve that did not
  /// run the cascade (invalid input, another mode).
  Status solve(const StackView<T>& s, Matrices m = Matrices::kChanged) { return core_.solve(s, opt_, m); }
  Status solve(const StackType& s, Matrices m = Matrices::kChanged) { return core_.solve(s.view(), opt_, m); }

  void forget_warm_start() { core_.forget_warm_start(); }

  /// Every level QP goes through a QpBackend: by default the solver's own qp::Solver
  /// (own_qp_backend()). A caller may interpose another one — tests record, check or falsify
  /// what the QP returns — that forwards to own_qp_backend(); it must outlive its use.
  /// nullptr restores the default. The stored working sets are dropped.
  void set_qp_backend(QpBackend<T>* qp) {
    core_.set_qp_backend(qp != nullptr ? qp : &qp_);
    core_.forget_warm_start();
  }
  QpBackend<T>& own_qp_backend() { return qp_; }

  Status status() const { return core_.status(); }
  const T* x() const { return core_.x(); }
  int num_levels() const { return core_.num_levels(); }
  const LevelResult<T>& level(int p) const { return core_.level(p); }
  int total_iterations() const { return core_.total_iterations(); }

 private:
  Workspace<T> make_workspace() {
    Workspace<T> w;
    w.nx_max = NX;
    w.nl_max = NL;
    w.me_max = kME;
    w.mi_max = kMI;
    w.nq_max = kNQ;
    w.Z = Z_;
    w.F = F_;
    w.ftau = ftau_;
    w.fscale = fscale_;
    w.fperm = fperm_;
    w.geo = geo_;
    w.fixed_by = fixed_by_;
    w.x = x_;
    w.xc = xc_;
    w.y = y_;
    w.M = M_;
    w.row_scale = row_scale_;
    w.rhs = rhs_;
    w.perm = perm_;
    w.tau = tau_;
    w.lq_work = lq_work_;
    w.G = G_;
    w.rhs2 = rhs2_;
    w.ref_scale = ref_scale_;
    w.tau2 = tau2_;
    w.perm2 = perm2_;
    w.d = d_;
    w.xalt = xalt_;
    w.xqp = xqp_;
    w.delta = delta_;
    w.CZ = CZ_;
    w.c_norm = c_norm_;
    w.g = g_;
    w.gx = gx_;
    w.elo = elo_;
    w.ehi = ehi_;
    w.fixed = fixed_;
    w.qp_row = qp_row_;
    w.act_row = act_row_;
    w.P = P_;
    w.q = q_;
    w.A = A_;
    w.l = l_;
    w.u = u_;
    w.ws = ws_;
    w.ws_m = ws_m_;
    w.ws_n = ws_n_;
    w.ws_path = ws_path_;
    w.levels = levels_;
    return w;
  }

  Options opt_{};
  T Z_[NX * NX];
  T F_[kME * NX];
  T ftau_[kME];
  T fscale_[kME];
  int fperm_[kME];
  LevelGeometry geo_[NL];
  int fixed_by_[kMI];
  T x_[NX];
  T xc_[NX];
  T y_[NX];
  T M_[kMR * NX];
  T row_scale_[kMR];
  T rhs_[kMR];
  int perm_[kMR];
  T tau_[NX];
  T lq_work_[kMR * (NX + 1)];
  T G_[kMR * NX];
  T rhs2_[kMR];
  T ref_scale_[kMR];
  T tau2_[NX];
  int perm2_[kMR];
  T d_[NX];
  T xalt_[NX];
  T xqp_[NX];
  T delta_[NX];
  T CZ_[kMI * NX];
  T c_norm_[kMI];
  T g_[kMI];
  T gx_[kMI];
  T elo_[kMI];
  T ehi_[kMI];
  RowState fixed_[kMI];
  int qp_row_[kMI];
  int act_row_[kMI];
  T P_[kNQ * kNQ];
  T q_[kNQ];
  T A_[kMI * kNQ];
  T l_[kMI];
  T u_[kMI];
  qp::ActiveState ws_[(2 * NL + 1) * kMI];
  int ws_m_[2 * NL + 1];
  int ws_n_[2 * NL + 1];
  LevelPath ws_path_[2 * NL + 1];
  LevelResult<T> levels_[NL];
  QpBackendFor<T, QpSolverType> qp_;
  HqpCore<T> core_;
};

}  // namespace hqpctl::hqp
