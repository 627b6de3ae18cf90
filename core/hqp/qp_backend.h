#pragma once
// The QP the cascade calls, behind a tiny interface: the algorithm (hqp_core.cpp) is compiled
// once per scalar and must not know the capacity of the QP solver instance that its owner
// (HqpSolver<T, ...>) chose. Dispatch costs one indirect call per level QP.
#include "core/qp/options.h"
#include "core/qp/problem.h"
#include "core/qp/result.h"
#include "core/qp/solver_core.h"  // qp::Matrices
#include "core/qp/status.h"

namespace hqpctl::hqp {

template <typename T>
class QpBackend {
 public:
  virtual qp::Status solve(const qp::ProblemView<T>& p) = 0;
  /// Solves again after only q changed (P, A, l, u, n, m as in the previous solve): reuses
  /// the factorization and the working set (core/qp's Matrices::kUnchanged path).
  virtual qp::Status solve_new_q(const qp::ProblemView<T>& p) = 0;
  virtual qp::ResultView<T> result() const = 0;
  virtual void reset() = 0;
  virtual void set_working_set(const qp::ActiveState* active, int m) = 0;
  virtual qp::Options& options() = 0;
  virtual int max_variables() const = 0;
  virtual int max_rows() const = 0;

 protected:
  ~QpBackend() = default;  // never deleted through this interface (no heap anywhere)
};

/// Adapter for qp::Solver<T, N, M> (or anything with the same members).
template <typename T, typename QpSolver>
class QpBackendFor final : public QpBackend<T> {
 public:
  QpSolver& solver() { return solver_; }
  qp::Status solve(const qp::ProblemView<T>& p) override { return solver_.solve(p); }
  qp::Status solve_new_q(const qp::ProblemView<T>& p) override { return solver_.solve(p, qp::Matrices::kUnchanged); }
  qp::ResultView<T> result() const override { return solver_.result(); }
  void reset() override { solver_.reset(); }
  void set_working_set(const qp::ActiveState* a, int m) override { solver_.set_working_set(a, m); }
  qp::Options& options() override { return solver_.options(); }
  int max_variables() const override { return QpSolver::kMaxVariables; }
  int max_rows() const override { return QpSolver::kMaxRows; }

 private:
  QpSolver solver_;
};

}  // namespace hqpctl::hqp
