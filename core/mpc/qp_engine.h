#pragma once
// The QP behind a small interface, so the size-erased MPC algorithms (compiled once per scalar)
// need not know the capacity of the qp::Solver<T, N, M> their owner chose. One indirect call
// per solve. (core/hqp has its own adapter with the same idea; this one also passes
// qp::Matrices, which the warm-started LTI step needs.)
#include "core/qp/options.h"
#include "core/qp/problem.h"
#include "core/qp/qp_solver.h"
#include "core/qp/result.h"
#include "core/qp/status.h"

namespace hqpctl::mpc {

template <typename T>
class QpEngine {
 public:
  virtual qp::Status solve(const qp::ProblemView<T>& p, qp::Matrices matrices) = 0;
  virtual qp::ResultView<T> result() const = 0;
  virtual void reset() = 0;
  virtual void set_working_set(const qp::ActiveState* active, int m) = 0;
  virtual qp::Options& options() = 0;
  virtual int max_variables() const = 0;
  virtual int max_rows() const = 0;

 protected:
  ~QpEngine() = default;  // never deleted through this interface (no heap anywhere)
};

/// Adapter owning a qp::Solver<T, N, M>.
template <typename T, int N, int M>
class QpEngineFor final : public QpEngine<T> {
 public:
  qp::Status solve(const qp::ProblemView<T>& p, qp::Matrices matrices) override { return solver_.solve(p, matrices); }
  qp::ResultView<T> result() const override { return solver_.result(); }
  void reset() override { solver_.reset(); }
  void set_working_set(const qp::ActiveState* a, int m) override { solver_.set_working_set(a, m); }
  qp::Options& options() override { return solver_.options(); }
  int max_variables() const override { return N; }
  int max_rows() const override { return M; }
  qp::Solver<T, N, M>& solver() { return solver_; }

 private:
  qp::Solver<T, N, M> solver_;
};

}  // namespace hqpctl::mpc
