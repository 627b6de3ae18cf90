// Linearized MPC of a nonlinear model (see nonlinear_core.h and README.md).
#include "core/mpc/nonlinear_core.h"

#include <cmath>

#include "core/qp/problem.h"

namespace hqpctl::mpc {

namespace {
template <typename T>
bool finite_vec(const T* v, int n) {
  for (int i = 0; i < n; ++i)
    if (!std::isfinite(v[i])) return false;
  return true;
}
template <typename T>
T shift_bound(T b, T by) {
  return std::fabs(b) >= T(qp::kInfinity) ? b : b - by;
}
}  // namespace

template <typename T>
void NonlinearCore<T>::rollout(const NonlinearModel<T>& model, const NonlinearSettings& s, const T* x0, const T* u,
                               T* x) {
  const int ldx = w_.nx_max, ldu = w_.nu_max;
  for (int i = 0; i < nx_; ++i) x[i] = x0[i];
  for (int k = 0; k < P_; ++k)
    disc_.step(model, s.discretization, static_cast<T>(s.dt), x + k * ldx, u + k * ldu, x + (k + 1) * ldx);
}

template <typename T>
void NonlinearCore<T>::linearization_trajectory(const NonlinearModel<T>& model, const NonlinearSettings& s,
                                                const T* x_meas, const T* u_prev) {
  const int ldx = w_.nx_max, ldu = w_.nu_max;
  T* xb = w_.xbar;
  T* ub = w_.ubar;
  switch (s.point) {
    case LinearizationPoint::kPreviousSolution:
      for (int k = 0; k < P_; ++k) {
        const int from = k + 1 < P_ ? k + 1 : P_ - 1;
        for (int i = 0; i < nu_; ++i)
          ub[k * ldu + i] = have_solution_ ? w_.usol[from * ldu + i] : (u_prev ? u_prev[i] : T(0));
      }
      rollout(model, s, x_meas, ub, xb);
      break;
    case LinearizationPoint::kMeasuredAndPreviousInput:
      for (int k = 0; k <= P_; ++k)
        for (int i = 0; i < nx_; ++i) xb[k * ldx + i] = x_meas[i];
      for (int k = 0; k < P_; ++k)
        for (int i = 0; i < nu_; ++i) ub[k * ldu + i] = u_prev ? u_prev[i] : T(0);
      break;
    case LinearizationPoint::kEquilibrium:
      for (int k = 0; k <= P_; ++k)
        for (int i = 0; i < nx_; ++i) xb[k * ldx + i] = w_.x_eq[i];
      for (int k = 0; k < P_; ++k)
        for (int i = 0; i < nu_; ++i) ub[k * ldu + i] = w_.u_eq[i];
      break;
    case LinearizationPoint::kDesiredTrajectory:
      for (int k = 0; k <= P_; ++k)
        for (int i = 0; i < nx_; ++i) xb[k * ldx + i] = w_.x_des[k * ldx + i];
      for (int k = 0; k < P_; ++k)
        for (int i = 0; i < nu_; ++i) ub[k * ldu + i] = w_.u_des[k * ldu + i];
      break;
  }
}

// Stage models, references and bounds in deviation coordinates.
template <typename T>
void NonlinearCore<T>::write_stages(const NonlinearModel<T>& model, const NonlinearSettings& s) {
  const int ldx = w_.nx_max, ldu = w_.nu_max;
  const T* xb = w_.xbar;
  const T* ub = w_.ubar;
  T* Fk = w_.tmp;
  // One linearization serves every stage when the point does not move along the horizon.
  const bool constant =
      s.point == LinearizationPoint::kMeasuredAndPreviousInput || s.point == LinearizationPoint::kEquilibrium;
  for (int k = 0; k < P_; ++k) {
    T* A = mm_.A + k * mm_.A_stride;
    T* B = mm_.B + k * mm_.B_stride;
    T* c = mm_.c + k * mm_.c_stride;
    if (!constant || k == 0) {
      disc_.linearize(model, s.discretization, static_cast<T>(s.dt), xb + k * ldx, ub + k * ldu, A, mm_.lda, B, mm_.ldb,
                      Fk);
      for (int i = 0; i < nx_; ++i) c[i] = Fk[i] - xb[(k + 1) * ldx + i];
    } else {
      const T* A0 = mm_.A;
      const T* B0 = mm_.B;
      for (int i = 0; i < nx_; ++i) {
        for (int j = 0; j < nx_; ++j) A[i * mm_.lda + j] = A0[i * mm_.lda + j];
        for (int j = 0; j < nu_; ++j) B[i * mm_.ldb + j] = B0[i * mm_.ldb + j];
        c[i] = mm_.c[i];
      }
    }
    T* C = mm_.C + k * mm_.C_stride;
    for (int i = 0; i < ny_; ++i)
      for (int j = 0; j < nx_; ++j) C[i * mm_.ldc + j] = w_.C[i * w_.nx_max + j];
    T* ulo = mm_.u_lo + k * mm_.ub_stride;
    T* uhi = mm_.u_hi + k * mm_.ub_stride;
    for (int i = 0; i < nu_; ++i) {
      ulo[i] = shift_bound(w_.u_lo[i], ub[k * ldu + i]);
      uhi[i] = shift_bound(w_.u_hi[i], ub[k * ldu + i]);
    }
    T* xlo = mm_.x_lo + k * mm_.xb_stride;  // stage k + 1
    T* xhi = mm_.x_hi + k * mm_.xb_stride;
    for (int i = 0; i < nx_; ++i) {
      xlo[i] = shift_bound(w_.x_lo[i], xb[(k + 1) * ldx + i]);
      xhi[i] = shift_bound(w_.x_hi[i], xb[(k + 1) * ldx + i]);
    }
    if (k < M_)
      for (int i = 0; i < nu_; ++i) mm_.u_ref[k * mm_.u_stride + i] = w_.u_ref[k * ldu + i] - ub[k * ldu + i];
    if (k >= 1)
      for (int a = 0; a < ny_; ++a) {
        T y = T(0);
        for (int j = 0; j < nx_; ++j) y += w_.C[a * w_.nx_max + j] * xb[k * ldx + j];
        mm_.y_ref[(k - 1) * mm_.y_stride + a] = w_.y_ref[(k - 1) * w_.ny_max + a] - y;
      }
  }
  for (int i = 0; i < nx_; ++i) mm_.x_T[i] = w_.x_T[i] - xb[P_ * ldx + i];
}

template <typename T>
Status NonlinearCore<T>::step(const NonlinearModel<T>& model, const ModelView<T>& view, const NonlinearSettings& s,
                              const Options& opt, const T* x_meas, const T* u_prev) {
  qp_iterations_ = 0;
  nx_ = model.num_states();
  nu_ = model.num_inputs();
  ny_ = view.ny;
  P_ = view.horizon;
  M_ = view.control_horizon;
  if (!disc_.fits(model) || nx_ != view.nx || nu_ != view.nu || !(s.dt > 0) || !std::isfinite(s.dt) ||
      s.iterations < 1 || !x_meas || !finite_vec(x_meas, nx_) || (u_prev && !finite_vec(u_prev, nu_))) {
    for (int i = 0; i < w_.nu_max; ++i) w_.usol[i] = T(0);
    return Status::kInvalidInput;
  }
  ModelView<T> v = view;
  v.A = mm_.A;
  v.B = mm_.B;
  v.C = mm_.C;
  v.c = mm_.c;
  v.x_lo = mm_.x_lo;
  v.x_hi = mm_.x_hi;
  v.u_lo = mm_.u_lo;
  v.u_hi = mm_.u_hi;
  v.time_varying = true;
  ReferenceView<T> r;
  r.y_ref = ny_ > 0 ? mm_.y_ref : nullptr;
  r.y_stride = mm_.y_stride;
  r.x_T = mm_.x_T;
  r.u_ref = mm_.u_ref;
  r.u_stride = mm_.u_stride;
  const int ldx = w_.nx_max, ldu = w_.nu_max;
  T* x0t = w_.tmp;
  T* upt = w_.tmp + w_.nx_max;
  linearization_trajectory(model, s, x_meas, u_prev);
  Status st = Status::kOptimal;
  for (int it = 0; it < s.iterations; ++it) {
    write_stages(model, s);
    Options o = opt;
    if (it > 0) o.shift_working_set = false;  // same period: the rows keep their stages
    st = lin_->build(v, r, o);
    if (st != Status::kOptimal) return st;
    for (int i = 0; i < nx_; ++i) x0t[i] = x_meas[i] - w_.xbar[i];
    for (int i = 0; i < nu_; ++i) upt[i] = (u_prev ? u_prev[i] : T(0)) - w_.ubar[i];
    st = lin_->solve(x0t, upt);
    qp_iterations_ += lin_->iterations();
    lin_->predict(w_.xpred, ldx, w_.usol, ldu);
    for (int k = 0; k <= P_; ++k)
      for (int i = 0; i < nx_; ++i) w_.xpred[k * ldx + i] += w_.xbar[k * ldx + i];
    for (int k = 0; k < P_; ++k)
      for (int i = 0; i < nu_; ++i) w_.usol[k * ldu + i] += w_.ubar[k * ldu + i];
    if (it < kRecordedPasses) {
      T step = T(0);
      for (int k = 0; k < P_; ++k)
        for (int i = 0; i < nu_; ++i) step = std::fmax(step, std::fabs(w_.usol[k * ldu + i] - w_.ubar[k * ldu + i]));
      pass_step_[it] = step;
      pass_error_[it] = max_prediction_error(model, s, x_meas);
    }
    if (st != Status::kOptimal && st != Status::kMaxIterations) break;
    if (it + 1 < s.iterations) {  // next pass: around this optimum, re-simulated
      for (int k = 0; k < P_; ++k)
        for (int i = 0; i < nu_; ++i) w_.ubar[k * ldu + i] = w_.usol[k * ldu + i];
      rollout(model, s, x_meas, w_.ubar, w_.xbar);
    }
  }
  have_solution_ = st == Status::kOptimal || st == Status::kMaxIterations;
  lin_error_ = max_prediction_error(model, s, x_meas);
  return st;
}

// Nonlinear rollout of usol from the measured state (into xnl) against the prediction xpred.
template <typename T>
T NonlinearCore<T>::max_prediction_error(const NonlinearModel<T>& model, const NonlinearSettings& s, const T* x_meas) {
  const int ldx = w_.nx_max;
  rollout(model, s, x_meas, w_.usol, w_.xnl);
  T err = T(0);
  for (int k = 0; k <= P_; ++k)
    for (int i = 0; i < nx_; ++i) err = std::fmax(err, std::fabs(w_.xpred[k * ldx + i] - w_.xnl[k * ldx + i]));
  return err;
}

template class NonlinearCore<float>;
template class NonlinearCore<double>;

}  // namespace hqpctl::mpc
