#include "solver_fixture.h"

#include <algorithm>
#include <cmath>

namespace hqpctl::test {

namespace {
BigStack g_stack;
BigSolver g_solver;
}  // namespace

BigStack& big_stack() { return g_stack; }
BigSolver& big_solver() { return g_solver; }

BigSolver& fresh_big_solver(hqp::Mode mode) {
  g_solver.options() = hqp::Options{};
  g_solver.options().mode = mode;
  g_solver.forget_warm_start();
  return g_solver;
}

double max_scaled_diff(const std::vector<double>& a, const std::vector<double>& b) {
  double m = 0.0;
  for (size_t i = 0; i < std::min(a.size(), b.size()); ++i)
    m = std::max(m, std::fabs(a[i] - b[i]) / (1.0 + std::fabs(b[i])));
  if (a.size() != b.size()) m = 1e300;
  return m;
}

SolvedStack solve_dense(const DenseStack& d, hqp::Mode mode, bool fresh) {
  SolvedStack out;
  BigStack& s = g_stack;
  if (!to_stack(d, s)) {
    out.status = hqp::Status::kInvalidInput;
    return out;
  }
  BigSolver& solver = fresh ? fresh_big_solver(mode) : g_solver;
  if (!fresh) solver.options().mode = mode;
  out.status = solver.solve(s);
  out.x = Eigen::Map<const Eigen::VectorXd>(solver.x(), d.n);
  for (int p = 0; p < solver.num_levels(); ++p) {
    out.v2.push_back(solver.level(p).eq_residual_sq);
    out.w2.push_back(solver.level(p).ineq_violation_sq);
  }
  return out;
}

}  // namespace hqpctl::test
