#pragma once
// Solver instances shared by the hqp tests: static objects (no heap, so CppUTest's leak
// detector stays quiet) with capacity for the largest random stacks (40 variables, 6 levels).
#include <Eigen/Dense>
#include <vector>

#include "core/hqp/hqp_solver.h"
#include "core/hqp/stack.h"
#include "dense_stack.h"

namespace hqpctl::test {

using BigStack = hqp::Stack<double, 40, 6, 120, 48>;
using BigSolver = hqp::HqpSolver<double, 40, 6, 120, 48>;

BigStack& big_stack();
BigSolver& big_solver();  // options reset to defaults by fresh_big_solver()
BigSolver& fresh_big_solver(hqp::Mode mode = hqp::Mode::kHierarchical);

/// Max over levels of |a - b| / (1 + |b|).
double max_scaled_diff(const std::vector<double>& a, const std::vector<double>& b);

struct SolvedStack {
  hqp::Status status;
  Eigen::VectorXd x;
  std::vector<double> v2, w2;  // as reported by the solver
};

SolvedStack solve_dense(const DenseStack& d, hqp::Mode mode = hqp::Mode::kHierarchical, bool fresh = true);

}  // namespace hqpctl::test
