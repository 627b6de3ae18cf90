#pragma once
// QpOracle: a QpBackend interposed between core/hqp and its own qp::Solver
// (HqpSolver::set_qp_backend). It forwards every call and checks every "optimal" the QP returns
// with the independent long-double certificate of tests/qp/kkt_check.h plus core/qp's
// documented primal tolerance:
//   primal          violation <= 1e3 primal_tol (1 + |bound|) + 16 eps |a||x|  (README: a
//                   dependent row violated by less than 1e3 primal_tol is accepted)
//   stationarity    kkt_check's componentwise scaled residual <= 1e-8, or the absolute residual
//                   <= 1e-8 (1 + |q| + |P||x| + |A||y|) (core/hqp's contract, README)
//   dual, complementarity   kkt_check's scaled values <= 1e-8
// A QP that breaks this is a core/qp finding: the oracle keeps a copy of the first one of each
// solve (preallocated, so checking allocates nothing) for the campaign to write to
// tests/hqp/data/qp_findings/ in hqp_solve's QP format.
//
// Fault injection (tests of core/hqp's handling of every qp::Status): with a fault rate > 0 the
// oracle replaces, at random, the status of a QP answer by any qp::Status value and its x by
// the QP's own x, zeros, huge or NaN values — everything a broken QP could return.
#include <cstdint>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "core/hqp/qp_backend.h"

namespace hqpctl::test {

class QpOracle final : public hqp::QpBackend<double> {
 public:
  QpOracle(hqp::QpBackend<double>& inner, int max_n, int max_m);

  qp::Status solve(const qp::ProblemView<double>& p) override;
  qp::Status solve_new_q(const qp::ProblemView<double>& p) override;
  qp::ResultView<double> result() const override;
  void reset() override { inner_.reset(); }
  void set_working_set(const qp::ActiveState* a, int m) override { inner_.set_working_set(a, m); }
  qp::Options& options() override { return inner_.options(); }
  int max_variables() const override { return inner_.max_variables(); }
  int max_rows() const override { return inner_.max_rows(); }

  /// Clears the per-solve finding (call before each HQP solve).
  void begin_solve() { finding_ = false; }
  bool finding() const { return finding_; }
  const char* finding_what() const { return what_; }
  /// The QP of the finding in hqp_solve's QP format (JSON text; host side, allocates).
  std::string finding_json() const;

  void set_faults(double rate, std::uint64_t seed) {
    fault_rate_ = rate;
    rng_.seed(seed);
  }
  bool faulted() const { return faulted_; }  ///< the last answer was falsified

  std::FILE* trace = nullptr;  ///< one line per QP call (explain mode)
  long solves = 0;
  long optimal = 0;
  long findings = 0;
  long faults = 0;

 private:
  void check(const qp::ProblemView<double>& p, const qp::ResultView<double>& r);
  void keep(const qp::ProblemView<double>& p, const char* what, double value);
  qp::Status answer(const qp::ProblemView<double>& p, qp::Status st);

  hqp::QpBackend<double>& inner_;
  int max_n_, max_m_;
  bool finding_ = false;
  char what_[160] = {};
  int fn_ = 0, fm_ = 0;
  std::vector<double> fP_, fq_, fA_, fl_, fu_;  // reserved to capacity: never reallocate
  double fault_rate_ = 0.0;
  std::mt19937_64 rng_;
  bool faulted_ = false;
  qp::ResultView<double> fake_;
  std::vector<double> fake_x_;
};

}  // namespace hqpctl::test
