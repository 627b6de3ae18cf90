#pragma once
// StackSolver: the glue between the task rows (StackRows) and core/hqp's HqpSolver. The rows are
// handed over as a size-erased hqp::StackView pointing straight into StackRows (row-major pools
// with leading dimension kMaxVars, level offsets): no copy. Row weights are already applied by
// the tasks (rows scaled by sqrt(weight)), so the view's weight pointers are null (= 1).
#include "core/hqp/hqp_solver.h"
#include "core/hqp/stack_view.h"
#include "core/wbc/stack_rows.h"
#include "core/wbc/wbc_dims.h"
#include "core/wbc/wbc_solution.h"
#include "core/wbc/wbc_status.h"

namespace hqpctl::wbc {

template <typename Scalar>
class StackSolver {
 public:
  using Hqp = hqp::HqpSolver<Scalar, kMaxVars, kMaxLevels, kMaxEqRows, kMaxIneqRows>;

  StackSolver() = default;
  StackSolver(const StackSolver&) = delete;
  StackSolver& operator=(const StackSolver&) = delete;

  Hqp& hqp() { return hqp_; }
  void reset() { hqp_.forget_warm_start(); }

  /// Solves the cascade; x (kMaxVars entries) gets the solution (zeros beyond rows.nx).
  /// kOk: every level optimal. kLowerLevelNotOptimal: the first level is optimal but a lower one
  /// is not (x is the optimum of the levels above the failed one). kSolverFailed otherwise: a
  /// control step must not act on a point that is not the optimum of the hard level.
  WbcStatus solve(const StackRows<Scalar>& rows, Scalar* x, WbcSolution<Scalar>& report) {
    hqp::StackView<Scalar> v;
    v.nx = rows.nx;
    v.num_levels = rows.num_levels;
    v.A = rows.A.data();
    v.lda = kMaxVars;
    v.b = rows.b.data();
    v.eq_weight = nullptr;
    v.C = rows.C.data();
    v.ldc = kMaxVars;
    v.lo = rows.lower.data();
    v.hi = rows.upper.data();
    v.in_weight = nullptr;
    v.eq_begin = rows.eq_begin;
    v.in_begin = rows.ineq_begin;
    const hqp::Status st = hqp_.solve(v);
    report.hqp_iterations = hqp_.total_iterations();
    report.hqp_status = static_cast<int>(st);
    report.num_levels = rows.num_levels;
    for (int p = 0; p < rows.num_levels && p < kMaxLevels; ++p) {
      const hqp::LevelResult<Scalar>& l = hqp_.level(p);
      LevelReport<Scalar>& r = report.levels[p];
      r.eq_rows = rows.level_eq_rows(p);
      r.ineq_rows = rows.level_ineq_rows(p);
      r.eq_residual_sq = l.eq_residual_sq;
      r.ineq_violation_sq = l.ineq_violation_sq;
      r.iterations = l.iterations;
      r.status = static_cast<int>(l.status);
    }
    WbcStatus result = WbcStatus::kOk;
    if (st != hqp::Status::kOptimal) {
      // A level QP that stops, fails or ends inaccurate leaves x at the optimum of the levels
      // above it (hqp_core checks every point it takes against them). That is still a physically
      // consistent command when the failed level is not the first one.
      if (st != hqp::Status::kMaxIterations && st != hqp::Status::kQpFailure && st != hqp::Status::kInaccurate)
        return WbcStatus::kSolverFailed;
      int first_bad = 0;
      while (first_bad < rows.num_levels && hqp_.level(first_bad).status == hqp::Status::kOptimal) ++first_bad;
      if (first_bad == 0) return WbcStatus::kSolverFailed;
      result = WbcStatus::kLowerLevelNotOptimal;
    }
    const Scalar* xs = hqp_.x();
    for (int i = 0; i < kMaxVars; ++i) x[i] = i < rows.nx ? xs[i] : Scalar(0);
    return result;
  }

 private:
  Hqp hqp_;
};

}  // namespace hqpctl::wbc
