#pragma once
// The cascade, size-erased: one compiled copy per scalar (explicit instantiation for float and
// double in hqp_core.cpp). See README.md for the derivation of the level QPs.
#include "core/hqp/level_result.h"
#include "core/hqp/options.h"
#include "core/hqp/qp_backend.h"
#include "core/hqp/stack_view.h"
#include "core/hqp/status.h"
#include "core/hqp/workspace.h"

namespace hqpctl::hqp {

template <typename T>
class HqpCore {
 public:
  HqpCore(const Workspace<T>& w, QpBackend<T>* qp) : w_(w), qp_(qp) { forget_warm_start(); }

  /// Solves the stack in opt.mode. x() has s.nx entries afterwards (finite, also on errors).
  Status solve(const StackView<T>& s, const Options& opt);

  /// Drops the stored working sets (next solve is cold).
  void forget_warm_start();

  const T* x() const { return w_.x; }
  const LevelResult<T>& level(int p) const { return w_.levels[p]; }
  int num_levels() const { return num_levels_; }
  Status status() const { return status_; }
  int total_iterations() const;

 private:
  Status validate(const StackView<T>& s) const;
  Status solve_hierarchical(const StackView<T>& s, const Options& opt);
  Status solve_weighted(const StackView<T>& s, const Options& opt);
  Status solve_nullspace(const StackView<T>& s, const Options& opt);
  /// QP solve with per-slot warm start.
  qp::Status run_qp(int slot, int path, const qp::ProblemView<T>& p, const Options& opt,
                    int* iterations);
  /// Exact re-solve of the slack QP on its final active set (equality-constrained least
  /// squares by two rank-revealing LQs); writes the candidate to w_.xalt. False if unusable.
  bool polish_slack_qp(const StackView<T>& s, int m, int r, int k, int nrows, int i0, T tol_rank);
  /// Level objective |v|^2 + |w|^2 of level p at x, and whether every higher row (and
  /// nothing else) is within its effective bounds.
  T level_objective(const StackView<T>& s, int p, const T* x) const;
  bool higher_rows_met(const StackView<T>& s, int i0, const T* x, T tol_feas,
                       T* g_out = nullptr) const;  // g_out: C_i x per row, if met
  void finish_residuals(const StackView<T>& s);

  Workspace<T> w_;
  QpBackend<T>* qp_;
  int nx_ = 0;
  int k_ = 0;  ///< columns of Z (dimension of the remaining freedom)
  int num_levels_ = 0;
  int last_prox_ = 0;
  static constexpr int kMaxTrackedLevels = 32;  ///< levels whose last path is remembered
  LevelPath last_path_[kMaxTrackedLevels] = {};
  Status status_ = Status::kNotSolved;
};

extern template class HqpCore<float>;
extern template class HqpCore<double>;

}  // namespace hqpctl::hqp
