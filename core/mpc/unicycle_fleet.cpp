// The unicycle fleet as HQP-MPC (see unicycle_fleet.h and README.md).
#include "core/mpc/unicycle_fleet.h"

#include <cmath>

#include "core/qp/problem.h"

namespace hqpctl::mpc {

template <typename T>
void UnicycleModel<T>::f(const T* x, const T* u, T* xd) const {
  xd[0] = u[0] * std::cos(x[2]);
  xd[1] = u[0] * std::sin(x[2]);
  xd[2] = u[1];
}

template <typename T>
bool UnicycleModel<T>::jacobians(const T* x, const T* u, T* fx, int ldx, T* fu, int ldu) const {
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) fx[i * ldx + j] = T(0);
    for (int j = 0; j < 2; ++j) fu[i * ldu + j] = T(0);
  }
  const T c = std::cos(x[2]), s = std::sin(x[2]);
  fx[0 * ldx + 2] = -u[0] * s;
  fx[1 * ldx + 2] = u[0] * c;
  fu[0 * ldu + 0] = c;
  fu[1 * ldu + 0] = s;
  fu[2 * ldu + 1] = T(1);
  return true;
}

template <typename T>
bool FleetCore<T>::resize(int n, int horizon) {
  if (n < 1 || n > w_.n_max || horizon < 1 || horizon > w_.horizon_max) return false;
  if (n != n_ || horizon != P_) have_solution_ = false;
  n_ = n;
  P_ = horizon;
  nx_ = 3 * n;
  nu_ = 2 * n;
  return true;
}

template <typename T>
bool FleetCore<T>::linearize(const T* q, const FleetSettings& s, const StageModels<T>& m) {
  for (int i = 0; i < nx_; ++i)
    if (!std::isfinite(q[i])) return false;
  if (!(s.dt > 0) || !std::isfinite(s.dt)) return false;
  const int ldx = 3 * w_.n_max, ldu = 2 * w_.n_max;
  const T dt = static_cast<T>(s.dt);
  // u_bar: the previous plan shifted by one stage (last input repeated); nothing yet: rest.
  for (int k = 0; k < P_; ++k) {
    const int from = k + 1 < P_ ? k + 1 : P_ - 1;
    for (int i = 0; i < nu_; ++i) w_.ubar[k * ldu + i] = have_solution_ ? w_.usol[from * ldu + i] : T(0);
  }
  for (int i = 0; i < nx_; ++i) w_.xbar[i] = q[i];
  T F[3];
  for (int k = 0; k < P_; ++k) {
    T* A = m.A + k * m.A_stride;
    T* B = m.B + k * m.B_stride;
    T* c = m.c + k * m.c_stride;
    for (int i = 0; i < nx_; ++i) {
      for (int j = 0; j < nx_; ++j) A[i * m.lda + j] = T(0);
      for (int j = 0; j < nu_; ++j) B[i * m.ldb + j] = T(0);
    }
    for (int r = 0; r < n_; ++r) {
      const T* xr = w_.xbar + k * ldx + 3 * r;
      const T* ur = w_.ubar + k * ldu + 2 * r;
      T* xn = w_.xbar + (k + 1) * ldx + 3 * r;
      disc_.linearize(model_, s.discretization, dt, xr, ur, A + 3 * r * m.lda + 3 * r, m.lda, B + 3 * r * m.ldb + 2 * r,
                      m.ldb, F);
      for (int i = 0; i < 3; ++i) {
        xn[i] = F[i];         // re-simulated: the next linearization state is F itself,
        c[3 * r + i] = T(0);  // so c_k = F(x_bar_k, u_bar_k) - x_bar_{k+1} = 0
      }
    }
  }
  // circle directions from the measured positions
  T pc[2] = {T(0), T(0)};
  for (int r = 0; r < n_; ++r)
    for (int c = 0; c < 2; ++c) pc[c] += q[3 * r + c] / static_cast<T>(n_);
  for (int r = 0; r < n_; ++r) {
    const T dx = q[3 * r] - pc[0], dy = q[3 * r + 1] - pc[1];
    const T d = std::sqrt(dx * dx + dy * dy);
    if (d > T(1e-6)) {
      w_.dir[2 * r] = dx / d;
      w_.dir[2 * r + 1] = dy / d;
    } else {  // on the centroid: a direction of its own around the circle
      const T a = T(6.283185307179586) * static_cast<T>(r) / static_cast<T>(n_);
      w_.dir[2 * r] = std::cos(a);
      w_.dir[2 * r + 1] = std::sin(a);
    }
  }
  return true;
}

// Level 0 (after the dynamics): input limits on u = u_bar + u~.
template <typename T>
void FleetCore<T>::add_limits(RowSink<T>& sink, const FleetSettings& s) {
  const int ldu = 2 * w_.n_max;
  const T vmax = static_cast<T>(s.v_max), wmax = static_cast<T>(s.omega_max);
  for (int k = 0; k < P_; ++k)
    for (int r = 0; r < n_; ++r) {
      const T vb = w_.ubar[k * ldu + 2 * r], wb = w_.ubar[k * ldu + 2 * r + 1];
      T* row = sink.add_inequality(-vmax - vb, vmax - vb, T(1));
      if (row) row[ui(k, 2 * r)] = T(1);
      row = sink.add_inequality(-wmax - wb, wmax - wb, T(1));
      if (row) row[ui(k, 2 * r + 1)] = T(1);
    }
}

// Level 1: minimum distance, linearized around the predicted positions. Returns the rows that
// did not fit.
template <typename T>
int FleetCore<T>::add_distances(RowSink<T>& sink, const FleetSettings& s) {
  const int ldx = 3 * w_.n_max;
  const T inf = T(qp::kInfinity);
  const T dmin = static_cast<T>(s.min_distance), act = static_cast<T>(s.pair_activation);
  int dropped = 0;
  distance_rows_ = 0;
  for (int k = 1; k <= P_; ++k)
    for (int i = 0; i < n_; ++i)
      for (int j = i + 1; j < n_; ++j) {
        const T* pi = w_.xbar + k * ldx + 3 * i;
        const T* pj = w_.xbar + k * ldx + 3 * j;
        const T dx = pi[0] - pj[0], dy = pi[1] - pj[1];
        const T d = std::sqrt(dx * dx + dy * dy);
        if (d >= act) continue;
        const T nx = d > T(1e-9) ? dx / d : T(1), ny = d > T(1e-9) ? dy / d : T(0);
        T* row = sink.add_inequality(dmin - d, inf, T(1));
        if (!row) {
          ++dropped;
          continue;
        }
        ++distance_rows_;
        row[xi(k, 3 * i)] = nx;
        row[xi(k, 3 * i + 1)] = ny;
        row[xi(k, 3 * j)] = -nx;
        row[xi(k, 3 * j + 1)] = -ny;
      }
  return dropped;
}

// Levels 2 and 3: the centroid reference, and the circle along each unicycle's direction n_i.
template <typename T>
void FleetCore<T>::add_formation(RowSink<T>& sink, const FleetSettings& s) {
  const int ldx = 3 * w_.n_max;
  const T inv_n = T(1) / static_cast<T>(n_);
  sink.add_level();
  for (int k = 1; k <= P_; ++k)
    for (int c = 0; c < 2; ++c) {
      T mean = T(0);
      for (int r = 0; r < n_; ++r) mean += w_.xbar[k * ldx + 3 * r + c] * inv_n;
      T* row = sink.add_equality(w_.centroid[k * 2 + c] - mean, T(1));
      if (!row) continue;
      for (int r = 0; r < n_; ++r) row[xi(k, 3 * r + c)] = inv_n;
    }
  sink.add_level();
  const T rad = static_cast<T>(s.radius);
  for (int k = 1; k <= P_; ++k) {
    T pc[2] = {T(0), T(0)};
    for (int r = 0; r < n_; ++r)
      for (int c = 0; c < 2; ++c) pc[c] += w_.xbar[k * ldx + 3 * r + c] * inv_n;
    for (int i = 0; i < n_; ++i) {
      const T* n = w_.dir + 2 * i;
      const T* p = w_.xbar + k * ldx + 3 * i;
      T* row = sink.add_equality(rad - (n[0] * (p[0] - pc[0]) + n[1] * (p[1] - pc[1])), T(1));
      if (!row) continue;
      for (int c = 0; c < 2; ++c) {
        row[xi(k, 3 * i + c)] += n[c];
        for (int j = 0; j < n_; ++j) row[xi(k, 3 * j + c)] -= n[c] * inv_n;
      }
    }
  }
}

template <typename T>
int FleetCore<T>::add_tasks(RowSink<T>& sink, const FleetSettings& s) {
  add_limits(sink, s);  // level 0, after the dynamics
  sink.add_level();     // level 1
  const int dropped = add_distances(sink, s);
  add_formation(sink, s);  // levels 2, 3
  sink.add_level();        // level 4: effort
  const int ldu = 2 * w_.n_max;
  const T we = static_cast<T>(s.effort_weight);
  for (int k = 0; k < P_; ++k)
    for (int i = 0; i < nu_; ++i) {
      T* row = sink.add_equality(-w_.ubar[k * ldu + i], we);
      if (row) row[ui(k, i)] = T(1);
    }
  return dropped;
}

template <typename T>
void FleetCore<T>::finish(const T* z, bool solved) {
  const int ldu = 2 * w_.n_max;
  for (int k = 0; k < P_; ++k)
    for (int i = 0; i < nu_; ++i) w_.usol[k * ldu + i] = w_.ubar[k * ldu + i] + (solved ? z[ui(k, i)] : T(0));
  have_solution_ = true;
}

template <typename T>
FleetErrors<T> FleetCore<T>::errors(const T* q, const FleetSettings& s) const {
  FleetErrors<T> e;
  T pc[2] = {T(0), T(0)};
  for (int r = 0; r < n_; ++r)
    for (int c = 0; c < 2; ++c) pc[c] += q[3 * r + c] / static_cast<T>(n_);
  e.centroid = std::hypot(pc[0] - w_.centroid[0], pc[1] - w_.centroid[1]);
  e.min_distance = T(qp::kInfinity);
  for (int i = 0; i < n_; ++i) {
    const T ri = std::hypot(q[3 * i] - pc[0], q[3 * i + 1] - pc[1]);
    const T err = std::fabs(ri - static_cast<T>(s.radius));
    if (err > e.radius) e.radius = err;
    for (int j = i + 1; j < n_; ++j) {
      const T d = std::hypot(q[3 * i] - q[3 * j], q[3 * i + 1] - q[3 * j + 1]);
      if (d < e.min_distance) e.min_distance = d;
    }
  }
  return e;
}

template class UnicycleModel<float>;
template class UnicycleModel<double>;
template class FleetCore<float>;
template class FleetCore<double>;

}  // namespace hqpctl::mpc
