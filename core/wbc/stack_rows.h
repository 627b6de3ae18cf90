#pragma once
// The rows of one HQP stack as the tasks write them: one pool of equality rows A x = b and one of
// two-sided inequality rows lower <= C x <= upper (a bound of +-1e20 means "none"), with level p
// owning rows [eq_begin[p], eq_begin[p+1]) and [ineq_begin[p], ineq_begin[p+1]). Columns: the
// active problem has nx = 18 + 3 * (stance feet) variables; columns >= nx stay zero.
#include <Eigen/Core>

#include "core/wbc/stack_config.h"
#include "core/wbc/wbc_dims.h"

namespace hqpctl::wbc {

template <typename Scalar>
struct StackRows {
  Eigen::Matrix<Scalar, kMaxEqRows, kMaxVars, Eigen::RowMajor> A;  // row-major: rows are
  // contiguous, so a solver can take A.data() with leading dimension kMaxVars without a copy
  Eigen::Matrix<Scalar, kMaxEqRows, 1> b;
  Eigen::Matrix<Scalar, kMaxIneqRows, kMaxVars, Eigen::RowMajor> C;
  Eigen::Matrix<Scalar, kMaxIneqRows, 1> lower;
  Eigen::Matrix<Scalar, kMaxIneqRows, 1> upper;
  int nx = kNv;
  int num_levels = 0;
  int num_eq = 0;
  int num_ineq = 0;
  int eq_begin[kMaxLevels + 1] = {};
  int ineq_begin[kMaxLevels + 1] = {};
  // Which task wrote which rows (diagnostics, tests).
  int eq_task_begin[kNumTaskKinds] = {};
  int eq_task_count[kNumTaskKinds] = {};
  int ineq_task_begin[kNumTaskKinds] = {};
  int ineq_task_count[kNumTaskKinds] = {};

  /// "No bound": the core/qp convention (|bound| >= 1e20 is infinite), finite in float too.
  static constexpr Scalar inf() { return Scalar(1e20); }

  /// Starts an empty stack with nx active columns.
  void clear(int active_vars) {
    nx = active_vars;
    num_levels = 0;
    num_eq = 0;
    num_ineq = 0;
    eq_begin[0] = 0;
    ineq_begin[0] = 0;
    for (int k = 0; k < kNumTaskKinds; ++k) {
      eq_task_begin[k] = eq_task_count[k] = ineq_task_begin[k] = ineq_task_count[k] = 0;
    }
  }
  /// Reserves n zeroed equality rows; returns the first row index, or -1 if they do not fit.
  int add_eq(int n) {
    if (num_eq + n > kMaxEqRows) return -1;
    const int r = num_eq;
    A.middleRows(r, n).setZero();
    b.segment(r, n).setZero();
    num_eq += n;
    return r;
  }
  /// Reserves n zeroed inequality rows (bounds -inf..inf); -1 if they do not fit.
  int add_ineq(int n) {
    if (num_ineq + n > kMaxIneqRows) return -1;
    const int r = num_ineq;
    C.middleRows(r, n).setZero();
    lower.segment(r, n).setConstant(-inf());
    upper.segment(r, n).setConstant(inf());
    num_ineq += n;
    return r;
  }
  /// Closes the current level (rows added since the last close belong to it).
  void close_level() {
    ++num_levels;
    eq_begin[num_levels] = num_eq;
    ineq_begin[num_levels] = num_ineq;
  }
  int level_eq_rows(int p) const { return eq_begin[p + 1] - eq_begin[p]; }
  int level_ineq_rows(int p) const { return ineq_begin[p + 1] - ineq_begin[p]; }
};

}  // namespace hqpctl::wbc
