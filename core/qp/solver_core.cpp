// STUB (API commit): the algorithm follows.
#include "core/qp/solver_core.h"

namespace hqpctl::qp {

template <typename T>
Status SolverCore<T>::solve(const ProblemView<T>& p, const Options& opt, Matrices matrices) {
  (void)p;
  (void)opt;
  (void)matrices;
  status_ = Status::kNotSolved;
  return status_;
}

template <typename T>
void SolverCore<T>::reset() {
  k_ = 0;
  factor_valid_ = false;
  have_x_ = false;
  pending_ws_ = false;
}

template <typename T>
void SolverCore<T>::set_working_set(const ActiveState* active, int m) {
  (void)active;
  (void)m;
}

template <typename T>
void SolverCore<T>::set_working_set_from_point(const ProblemView<T>& p, const T* x, T tol) {
  (void)p;
  (void)x;
  (void)tol;
}

template <typename T>
ResultView<T> SolverCore<T>::result() const {
  ResultView<T> r;
  r.status = status_;
  r.n = n_;
  r.m = m_;
  r.iterations = iterations_;
  r.prox_iterations = prox_iterations_;
  r.objective = objective_;
  r.kkt = kkt_;
  r.x = w_.x_out;
  r.y = w_.y;
  r.active = w_.active;
  return r;
}

template class SolverCore<float>;
template class SolverCore<double>;

}  // namespace hqpctl::qp
