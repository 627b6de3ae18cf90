// Discretization and linearization (see discretize.h).
#include "core/mpc/discretize.h"

#include <cmath>
#include <limits>

namespace hqpctl::mpc {

namespace {
// Scratch layout: vectors k1 k2 k3 k4 xs xp xm Fp Fm (nx each, one spare), up um (nu each),
// then fx (nx x nx), fu (nx x nu), and four nx x (nx + nu) stage derivatives.
template <typename T>
struct Scratch {
  T *k1, *k2, *k3, *k4, *xs, *xp, *xm, *Fp, *Fm, *up, *um, *fx, *fu, *dprev, *dnew, *dx, *acc;
  Scratch(T* w, int nx, int nu) {
    k1 = w;
    k2 = k1 + nx;
    k3 = k2 + nx;
    k4 = k3 + nx;
    xs = k4 + nx;
    xp = xs + nx;
    xm = xp + nx;
    Fp = xm + nx;
    Fm = Fp + nx;
    up = Fm + 2 * nx;
    um = up + nu;
    fx = um + nu;
    fu = fx + nx * nx;
    dprev = fu + nx * nu;
    dnew = dprev + nx * (nx + nu);
    dx = dnew + nx * (nx + nu);
    acc = dx + nx * (nx + nu);
  }
};
}  // namespace

template <typename T>
void Discretizer<T>::step(const NonlinearModel<T>& m, Discretization d, T dt, const T* x, const T* u, T* x_next) {
  const int nx = m.num_states();
  Scratch<T> s(w_, nx_max_, nu_max_);
  m.f(x, u, s.k1);
  if (d == Discretization::kEuler) {
    for (int i = 0; i < nx; ++i) x_next[i] = x[i] + dt * s.k1[i];
    return;
  }
  const T h2 = T(0.5) * dt;
  for (int i = 0; i < nx; ++i) s.xs[i] = x[i] + h2 * s.k1[i];
  m.f(s.xs, u, s.k2);
  for (int i = 0; i < nx; ++i) s.xs[i] = x[i] + h2 * s.k2[i];
  m.f(s.xs, u, s.k3);
  for (int i = 0; i < nx; ++i) s.xs[i] = x[i] + dt * s.k3[i];
  m.f(s.xs, u, s.k4);
  const T h6 = dt / T(6);
  for (int i = 0; i < nx; ++i) x_next[i] = x[i] + h6 * (s.k1[i] + T(2) * (s.k2[i] + s.k3[i]) + s.k4[i]);
}

template <typename T>
bool Discretizer<T>::linearize(const NonlinearModel<T>& m, Discretization d, T dt, const T* x, const T* u, T* A,
                               int lda, T* B, int ldb, T* x_next) {
  const int nx = m.num_states(), nu = m.num_inputs();
  Scratch<T> s(w_, nx_max_, nu_max_);
  bool analytic = false;
  if (d == Discretization::kEuler) {
    analytic = m.jacobians(x, u, s.fx, nx, s.fu, nu);
    if (analytic) {
      for (int i = 0; i < nx; ++i) {
        for (int j = 0; j < nx; ++j) A[i * lda + j] = (i == j ? T(1) : T(0)) + dt * s.fx[i * nx + j];
        for (int j = 0; j < nu; ++j) B[i * ldb + j] = dt * s.fu[i * nu + j];
      }
    }
  } else {
    analytic = m.jacobians(x, u, s.fx, nx, s.fu, nu);
    if (analytic) rk4_chain(m, dt, x, u, A, lda, B, ldb);
  }
  if (!analytic) numeric(m, d, dt, x, u, A, lda, B, ldb);
  if (x_next) step(m, d, dt, x, u, x_next);
  return analytic;
}

// d x_next / d(x, u) through the four RK4 stages: with D_i = d k_i / d(x, u) (nx x (nx + nu)),
//   D_1 = [f_x, f_u](x_1),  D_i = f_x(x_i) (E + c_i dt D_{i-1}) + [0, f_u(x_i)],  E = [I, 0],
//   d x_next = E + dt/6 (D_1 + 2 D_2 + 2 D_3 + D_4),  c = (1/2, 1/2, 1) for stages 2, 3, 4.
// fx, fu of x_1 are in the scratch already (linearize() evaluated them).
template <typename T>
void Discretizer<T>::rk4_chain(const NonlinearModel<T>& m, T dt, const T* x, const T* u, T* A, int lda, T* B, int ldb) {
  const int nx = m.num_states(), nu = m.num_inputs(), W = nx + nu;
  Scratch<T> s(w_, nx_max_, nu_max_);
  for (int i = 0; i < nx; ++i) {
    for (int j = 0; j < nx; ++j) s.dprev[i * W + j] = s.fx[i * nx + j];
    for (int j = 0; j < nu; ++j) s.dprev[i * W + nx + j] = s.fu[i * nu + j];
  }
  for (int i = 0; i < nx * W; ++i) s.acc[i] = s.dprev[i];
  m.f(x, u, s.k1);
  const T* kprev = s.k1;
  T* kbuf[3] = {s.k2, s.k3, s.k4};
  const T coef[3] = {T(0.5), T(0.5), T(1)};
  const T weight[3] = {T(2), T(2), T(1)};
  for (int st = 0; st < 3; ++st) {
    const T c = coef[st] * dt;
    for (int i = 0; i < nx; ++i) s.xs[i] = x[i] + c * kprev[i];
    m.jacobians(s.xs, u, s.fx, nx, s.fu, nu);
    for (int i = 0; i < nx; ++i)
      for (int j = 0; j < W; ++j) s.dx[i * W + j] = (i == j ? T(1) : T(0)) + c * s.dprev[i * W + j];
    for (int i = 0; i < nx; ++i) {
      T* row = s.dnew + i * W;
      for (int j = 0; j < W; ++j) row[j] = T(0);
      for (int t = 0; t < nx; ++t) {
        const T a = s.fx[i * nx + t];
        if (a == T(0)) continue;
        const T* dxt = s.dx + t * W;
        for (int j = 0; j < W; ++j) row[j] += a * dxt[j];
      }
      for (int j = 0; j < nu; ++j) row[nx + j] += s.fu[i * nu + j];
    }
    for (int i = 0; i < nx * W; ++i) s.acc[i] += weight[st] * s.dnew[i];
    m.f(s.xs, u, kbuf[st]);
    kprev = kbuf[st];
    T* t = s.dprev;
    s.dprev = s.dnew;
    s.dnew = t;
  }
  const T h6 = dt / T(6);
  for (int i = 0; i < nx; ++i) {
    for (int j = 0; j < nx; ++j) A[i * lda + j] = (i == j ? T(1) : T(0)) + h6 * s.acc[i * W + j];
    for (int j = 0; j < nu; ++j) B[i * ldb + j] = h6 * s.acc[i * W + nx + j];
  }
}

// Central differences of the discrete map, step h = eps^(1/3) max(1, |v|) (balances the O(h^2)
// truncation against the O(eps / h) rounding).
template <typename T>
void Discretizer<T>::numeric(const NonlinearModel<T>& m, Discretization d, T dt, const T* x, const T* u, T* A, int lda,
                             T* B, int ldb) {
  const int nx = m.num_states(), nu = m.num_inputs();
  Scratch<T> s(w_, nx_max_, nu_max_);
  const T base = std::cbrt(std::numeric_limits<T>::epsilon());
  for (int i = 0; i < nu; ++i) s.up[i] = u[i];
  for (int j = 0; j < nx + nu; ++j) {
    const bool is_x = j < nx;
    const T v = is_x ? x[j] : u[j - nx];
    const T h = base * (std::fabs(v) > T(1) ? std::fabs(v) : T(1));
    for (int i = 0; i < nx; ++i) s.xp[i] = s.xm[i] = x[i];
    for (int i = 0; i < nu; ++i) s.up[i] = s.um[i] = u[i];
    if (is_x) {
      s.xp[j] = v + h;
      s.xm[j] = v - h;
    } else {
      s.up[j - nx] = v + h;
      s.um[j - nx] = v - h;
    }
    const T width = (v + h) - (v - h);  // the step actually taken (rounding of v + h)
    step(m, d, dt, s.xp, s.up, s.Fp);
    step(m, d, dt, s.xm, s.um, s.Fm);
    for (int i = 0; i < nx; ++i) {
      const T g = (s.Fp[i] - s.Fm[i]) / width;
      if (is_x)
        A[i * lda + j] = g;
      else
        B[i * ldb + (j - nx)] = g;
    }
  }
}

template class Discretizer<float>;
template class Discretizer<double>;

}  // namespace hqpctl::mpc
