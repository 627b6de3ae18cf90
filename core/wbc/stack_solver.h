#pragma once
// TEMPORARY stub until core/hqp's solver lands: returns kSolverFailed.
#include "core/wbc/stack_rows.h"
#include "core/wbc/wbc_solution.h"
#include "core/wbc/wbc_status.h"

namespace hqpctl::wbc {

template <typename Scalar>
class StackSolver {
 public:
  void reset() {}
  WbcStatus solve(const StackRows<Scalar>&, Scalar*, WbcSolution<Scalar>&) {
    return WbcStatus::kSolverFailed;
  }
};

}  // namespace hqpctl::wbc
