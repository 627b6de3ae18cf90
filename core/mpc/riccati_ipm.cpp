// Interior-point method with Riccati-solved Newton systems (see riccati_ipm.h, README.md).
//
// Each bound is a row s(v) = a (v - b) >= 0 on one variable v (a = +1 lower, -1 upper) with a
// slack t and a multiplier lambda. With r = t - s(v) and the complementarity residual r_c
// (t lambda, plus Mehrotra's dt dlam - sigma mu in the corrector), eliminating dt and dlam from
// the Newton system leaves an LQ problem in (du, dx) with the extra diagonal weight lambda / t on
// v and the linear term a (r_c - lambda r) / t, which the Riccati recursion solves:
//   dt = a dv - r,   dlam = (-r_c - lambda dt) / t.
#include "core/mpc/riccati_ipm.h"

#include <cmath>

#include "core/mpc/dense.h"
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
bool finite_bound(T b) {
  return std::fabs(b) < T(qp::kInfinity);
}
template <typename T>
T sym(const T* W, int ld, int i, int j) {
  return T(0.5) * (W[i * ld + j] + W[j * ld + i]);
}
}  // namespace

template <typename T>
Status RiccatiIpmCore<T>::validate(const ModelView<T>& m, const ReferenceView<T>& r, const T* x0) const {
  if (m.nx < 1 || m.nx > w_.nx_max || m.nu < 1 || m.nu > w_.nu_max || m.horizon < 1 || m.horizon > w_.horizon_max ||
      m.control_horizon != m.horizon || !m.A || !m.B || !m.R || !m.Pf || (m.ny > 0 && !m.Q) ||
      (m.ny > 0 && !m.C && m.ny != m.nx) || m.C_stride != 0 || !x0)
    return Status::kInvalidInput;
  if (m.du_lo || m.du_hi) return Status::kInvalidInput;  // no rate terms on this path
  if (m.S)
    for (int i = 0; i < m.nu; ++i)
      for (int j = 0; j < m.nu; ++j)
        if (m.S[i * m.lds + j] != T(0)) return Status::kInvalidInput;
  if (!finite_vec(x0, m.nx)) return Status::kInvalidInput;
  for (int k = 0; k < m.horizon; ++k) {
    if ((k == 0 || m.A_stride) && !dense::all_finite(m.A + k * m.A_stride, m.lda, m.nx, m.nx))
      return Status::kInvalidInput;
    if ((k == 0 || m.B_stride) && !dense::all_finite(m.B + k * m.B_stride, m.ldb, m.nx, m.nu))
      return Status::kInvalidInput;
    if (m.c && (k == 0 || m.c_stride) && !finite_vec(m.c + k * m.c_stride, m.nx)) return Status::kInvalidInput;
    for (int i = 0; i < m.nu; ++i) {
      const T lo = m.u_lo ? m.u_lo[k * m.ub_stride + i] : T(-qp::kInfinity);
      const T hi = m.u_hi ? m.u_hi[k * m.ub_stride + i] : T(qp::kInfinity);
      if (std::isnan(lo) || std::isnan(hi) || lo > hi || lo >= T(qp::kInfinity) || hi <= T(-qp::kInfinity))
        return Status::kInvalidInput;
    }
    for (int i = 0; i < m.nx; ++i) {
      const T lo = m.x_lo ? m.x_lo[k * m.xb_stride + i] : T(-qp::kInfinity);
      const T hi = m.x_hi ? m.x_hi[k * m.xb_stride + i] : T(qp::kInfinity);
      if (std::isnan(lo) || std::isnan(hi) || lo > hi || lo >= T(qp::kInfinity) || hi <= T(-qp::kInfinity))
        return Status::kInvalidInput;
    }
  }
  if (!dense::all_finite(m.R, m.ldr, m.nu, m.nu) || !dense::all_finite(m.Pf, m.ldpf, m.nx, m.nx) ||
      (m.ny > 0 && !dense::all_finite(m.Q, m.ldq, m.ny, m.ny)) ||
      (m.ny > 0 && m.C && !dense::all_finite(m.C, m.ldc, m.ny, m.nx)))
    return Status::kInvalidInput;
  if (r.y_ref && m.ny > 0)
    for (int k = 1; k < m.horizon; ++k)
      if (!finite_vec(r.y_ref + (k - 1) * r.y_stride, m.ny)) return Status::kInvalidInput;
  if ((r.x_T && !finite_vec(r.x_T, m.nx))) return Status::kInvalidInput;
  if (r.u_ref)
    for (int k = 0; k < m.horizon; ++k)
      if (!finite_vec(r.u_ref + k * r.u_stride, m.nu)) return Status::kInvalidInput;
  return Status::kOptimal;
}

// Slot s of stage k: s < nu_max lower bound of u_k[s]; nu_max + i upper of u_k[i];
// 2 nu_max + j lower of x_{k+1}[bx[j]]; 2 nu_max + nbx_max + j upper.
template <typename T>
typename RiccatiIpmCore<T>::Bound RiccatiIpmCore<T>::bound(int k, int s) const {
  Bound b;
  const int nu = w_.nu_max, nbx = w_.nbx_max;
  if (s < 2 * nu) {
    const int i = s < nu ? s : s - nu;
    if (i >= nu_) return b;
    const T* src = s < nu ? m_.u_lo : m_.u_hi;
    if (!src) return b;
    b.value = src[k * m_.ub_stride + i];
    b.sign = s < nu ? 1 : -1;
  } else {
    const int j = s - 2 * nu < nbx ? s - 2 * nu : s - 2 * nu - nbx;
    if (j >= nbx || w_.bx[j] < 0) return b;
    const T* src = s - 2 * nu < nbx ? m_.x_lo : m_.x_hi;
    if (!src) return b;
    b.value = src[k * m_.xb_stride + w_.bx[j]];
    b.sign = s - 2 * nu < nbx ? 1 : -1;
  }
  b.on = finite_bound(b.value);
  return b;
}

template <typename T>
T RiccatiIpmCore<T>::var(int k, int s) const {
  const int nu = w_.nu_max, nbx = w_.nbx_max;
  if (s < 2 * nu) return w_.u[k * nu + (s < nu ? s : s - nu)];
  const int j = s - 2 * nu < nbx ? s - 2 * nu : s - 2 * nu - nbx;
  return w_.x[(k + 1) * w_.nx_max + w_.bx[j]];
}

template <typename T>
T RiccatiIpmCore<T>::dvar(int k, int s) const {
  const int nu = w_.nu_max, nbx = w_.nbx_max;
  if (s < 2 * nu) return w_.du[k * nu + (s < nu ? s : s - nu)];
  const int j = s - 2 * nu < nbx ? s - 2 * nu : s - 2 * nu - nbx;
  return w_.dx[(k + 1) * w_.nx_max + w_.bx[j]];
}

template <typename T>
void RiccatiIpmCore<T>::rollout() {
  const int ldx = w_.nx_max, ldu = w_.nu_max;
  for (int k = 0; k < P_; ++k) {
    T* xn = w_.x + (k + 1) * ldx;
    dense::gemv(m_.A + k * m_.A_stride, m_.lda, nx_, nx_, w_.x + k * ldx, xn);
    dense::gemv_add(m_.B + k * m_.B_stride, m_.ldb, nx_, nu_, w_.u + k * ldu, xn);
    if (m_.c)
      for (int i = 0; i < nx_; ++i) xn[i] += m_.c[k * m_.c_stride + i];
  }
}

// d cost / d x_k[i] for k = 1 .. P.
template <typename T>
T RiccatiIpmCore<T>::grad_x(int k, int i) const {
  const T* x = w_.x + k * w_.nx_max;
  T g = T(0);
  if (k == P_) {
    for (int j = 0; j < nx_; ++j) g += sym(m_.Pf, m_.ldpf, i, j) * (x[j] - (r_.x_T ? r_.x_T[j] : T(0)));
    return g;
  }
  for (int j = 0; j < nx_; ++j) g += w_.CQC[i * w_.nx_max + j] * x[j];
  if (r_.y_ref && ny_ > 0) {  // - (C' Q r_k)_i
    const T* rk = r_.y_ref + (k - 1) * r_.y_stride;
    for (int a = 0; a < ny_; ++a) {
      const T cai = m_.C ? m_.C[a * m_.ldc + i] : (a == i ? T(1) : T(0));
      if (cai == T(0)) continue;
      T qr = T(0);
      for (int b = 0; b < ny_; ++b) qr += sym(m_.Q, m_.ldq, a, b) * rk[b];
      g -= cai * qr;
    }
  }
  return g;
}

template <typename T>
T RiccatiIpmCore<T>::grad_u(int k, int i) const {
  const T* u = w_.u + k * w_.nu_max;
  const T* ur = r_.u_ref ? r_.u_ref + k * r_.u_stride : nullptr;
  T g = T(0);
  for (int j = 0; j < nu_; ++j) g += sym(m_.R, m_.ldr, i, j) * (u[j] - (ur ? ur[j] : T(0)));
  return g;
}

// Backward Riccati recursion of the Newton system's LQ problem (weights + lambda / t on the
// bounded variables): stores K_k and the Cholesky factor L_k of D_k. With R~ = R + Sigma_u,
//   D = R~ + B'P B,  K = D^-1 B'P A,  P_k = Q~_k + (A - B K)' P (A - B K) + K' R~ K
// (the Joseph form of Q~ + A'PA - G'K: a sum of semidefinite terms, so rounding cannot make it
// indefinite when the barrier weights on bounded states are huge; the subtractive form lost
// definiteness there).
template <typename T>
bool RiccatiIpmCore<T>::factor() {
  const int nx = nx_, nu = nu_, ldx = w_.nx_max, ldu = w_.nu_max;
  T* Pn = w_.scratch;
  T* Pk = Pn + ldx * ldx;
  T* T1 = Pk + ldx * ldx;
  T* Acl = T1 + ldx * ldx;
  T* PB = Acl + ldx * ldx;
  T* G = PB + ldx * ldu;
  T* RK = G + ldx * ldu;    // R~ K, nu x nx
  T* Rs = RK + ldx * ldu;   // symmetric part of R, nu x nu
  T* sig = Rs + ldu * ldu;  // Sigma_u of the stage, nu
  const T tol = static_cast<T>(sizeof(T) == sizeof(float) ? 1e-6 : 1e-13);
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nu; ++j) Rs[i * nu + j] = sym(m_.R, m_.ldr, i, j);
  auto add_sigma_x = [&](T* Pm, int slot_stage) {  // lambda / t on the bounded x_{slot_stage + 1}
    const T* t = w_.t + slot_stage * nb_;
    const T* lam = w_.lam + slot_stage * nb_;
    for (int s = 2 * ldu; s < nb_; ++s) {
      if (t[s] == T(0)) continue;  // no bound in this slot (slacks of bounds are > 0)
      const int j = s - 2 * ldu < w_.nbx_max ? s - 2 * ldu : s - 2 * ldu - w_.nbx_max;
      const int c = w_.bx[j];
      Pm[c * nx + c] += lam[s] / t[s];
    }
  };
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < nx; ++j) Pn[i * nx + j] = sym(m_.Pf, m_.ldpf, i, j);
  add_sigma_x(Pn, P_ - 1);
  for (int k = P_ - 1; k >= 0; --k) {
    const T* A = m_.A + k * m_.A_stride;
    const T* B = m_.B + k * m_.B_stride;
    T* Lk = w_.L + k * ldu * ldu;
    T* Kk = w_.K + k * ldu * ldx;
    const T* t = w_.t + k * nb_;
    const T* lam = w_.lam + k * nb_;
    for (int i = 0; i < nu; ++i)
      sig[i] = (t[i] > T(0) ? lam[i] / t[i] : T(0)) + (t[ldu + i] > T(0) ? lam[ldu + i] / t[ldu + i] : T(0));
    dense::gemm(Pn, nx, B, m_.ldb, nx, nx, nu, PB, nu);     // PB = P B
    dense::gemm_tn(B, m_.ldb, PB, nu, nx, nu, nu, T1, nu);  // T1 = B'P B
    for (int i = 0; i < nu; ++i)
      for (int j = 0; j <= i; ++j)
        Lk[i * ldu + j] = Lk[j * ldu + i] = T(0.5) * (T1[i * nu + j] + T1[j * nu + i]) + Rs[i * nu + j];
    for (int i = 0; i < nu; ++i) Lk[i * ldu + i] += sig[i];
    dense::gemm_tn(PB, nu, A, m_.lda, nx, nu, nx, G, nx);  // G = B'P A
    if (!dense::cholesky(Lk, ldu, nu, tol)) return false;
    for (int c = 0; c < nx; ++c) {  // K = D^-1 G
      T* col = T1;
      for (int i = 0; i < nu; ++i) col[i] = G[i * nx + c];
      dense::solve_lower(Lk, ldu, nu, col);
      dense::solve_lower_t(Lk, ldu, nu, col);
      for (int i = 0; i < nu; ++i) Kk[i * ldx + c] = col[i];
    }
    if (k == 0) break;
    for (int i = 0; i < nx; ++i) {  // Acl = A - B K
      T* row = Acl + i * nx;
      for (int j = 0; j < nx; ++j) row[j] = A[i * m_.lda + j];
      for (int c = 0; c < nu; ++c) linalg::axpy(-B[i * m_.ldb + c], Kk + c * ldx, row, nx);
    }
    dense::gemm(Pn, nx, Acl, nx, nx, nx, nx, T1, nx);     // T1 = P Acl
    dense::gemm_tn(Acl, nx, T1, nx, nx, nx, nx, Pk, nx);  // Pk = Acl' P Acl
    for (int a = 0; a < nu; ++a) {                        // RK = R~ K
      T* row = RK + a * nx;
      for (int j = 0; j < nx; ++j) row[j] = sig[a] * Kk[a * ldx + j];
      for (int b2 = 0; b2 < nu; ++b2) linalg::axpy(Rs[a * nu + b2], Kk + b2 * ldx, row, nx);
    }
    for (int a = 0; a < nu; ++a)  // Pk += K' R~ K
      for (int i = 0; i < nx; ++i) linalg::axpy(Kk[a * ldx + i], RK + a * nx, Pk + i * nx, nx);
    for (int i = 0; i < nx; ++i) {
      linalg::axpy(T(1), w_.CQC + i * ldx, Pk + i * nx, nx);
      for (int j = 0; j < i; ++j) Pk[i * nx + j] = Pk[j * nx + i] = T(0.5) * (Pk[i * nx + j] + Pk[j * nx + i]);
    }
    add_sigma_x(Pk, k - 1);
    T* tmp = Pn;
    Pn = Pk;
    Pk = tmp;
  }
  return true;
}

// The Newton step: the linear pass of the LQ problem (gradient of the barrier Lagrangian plus
// the slacks' terms), the forward pass, then dt and dlam per bound.
template <typename T>
void RiccatiIpmCore<T>::solve_newton(T sigma_mu, bool corrector) {
  const int nx = nx_, nu = nu_, ldx = w_.nx_max, ldu = w_.nu_max;
  T* vec = w_.scratch + 4 * ldx * ldx + 3 * ldx * ldu + ldu * ldu + ldu;
  T* p = vec;
  T* pn = p + ldx;
  T* g = pn + ldx + 2 * ldx;
  // bound terms of stage k's slots: into gu (u slots) or gx (x slots)
  auto bound_terms = [&](int k, T* gu, T* gx) {
    for (int s = 0; s < nb_; ++s) {
      const Bound b = bound(k, s);
      if (!b.on) continue;
      const bool on_u = s < 2 * w_.nu_max;
      if ((on_u && !gu) || (!on_u && !gx)) continue;
      const T t = w_.t[k * nb_ + s], lam = w_.lam[k * nb_ + s];
      const T a = T(b.sign);
      const T r = t - a * (var(k, s) - b.value);
      const T rc = t * lam + (corrector ? w_.prod[k * nb_ + s] - sigma_mu : T(0));
      const T term = -a * lam + a * (rc - lam * r) / t;
      if (on_u)
        gu[s < w_.nu_max ? s : s - w_.nu_max] += term;
      else {
        const int j = s - 2 * w_.nu_max < w_.nbx_max ? s - 2 * w_.nu_max : s - 2 * w_.nu_max - w_.nbx_max;
        gx[w_.bx[j]] += term;
      }
    }
  };
  for (int i = 0; i < nx; ++i) p[i] = grad_x(P_, i);
  bound_terms(P_ - 1, nullptr, p);
  for (int k = P_ - 1; k >= 0; --k) {
    const T* A = m_.A + k * m_.A_stride;
    const T* B = m_.B + k * m_.B_stride;
    // g points into w_.scratch, the capacity template's storage (never null; the analyzer cannot
    // see that through the size-erased workspace).
    // NOLINTNEXTLINE(clang-analyzer-core.NullDereference)
    for (int i = 0; i < nu; ++i) g[i] = grad_u(k, i);
    bound_terms(k, g, nullptr);
    dense::gemv_t_add(B, m_.ldb, nx, nu, p, g);  // g = g~_u + B'p
    T* kf = w_.kff + k * ldu;
    const T* Lk = w_.L + k * ldu * ldu;
    for (int i = 0; i < nu; ++i) kf[i] = g[i];
    dense::solve_lower(Lk, ldu, nu, kf);
    dense::solve_lower_t(Lk, ldu, nu, kf);
    if (k == 0) break;
    for (int i = 0; i < nx; ++i) pn[i] = grad_x(k, i);
    bound_terms(k - 1, nullptr, pn);
    dense::gemv_t_add(A, m_.lda, nx, nx, p, pn);  // + A'p
    for (int i = 0; i < nu; ++i) g[i] = -g[i];
    dense::gemv_t_add(w_.K + k * ldu * ldx, ldx, nu, nx, g, pn);  // - K'g
    for (int i = 0; i < nx; ++i) p[i] = pn[i];
  }
  for (int i = 0; i < nx; ++i) w_.dx[i] = T(0);
  for (int k = 0; k < P_; ++k) {
    const T* Kk = w_.K + k * ldu * ldx;
    T* du = w_.du + k * ldu;
    const T* dxk = w_.dx + k * ldx;
    for (int i = 0; i < nu; ++i) du[i] = -linalg::dot(Kk + i * ldx, dxk, nx) - w_.kff[k * ldu + i];
    T* dxn = w_.dx + (k + 1) * ldx;
    dense::gemv(m_.A + k * m_.A_stride, m_.lda, nx, nx, dxk, dxn);
    dense::gemv_add(m_.B + k * m_.B_stride, m_.ldb, nx, nu, du, dxn);
  }
}

// Stationarity of the Lagrangian in u with the x-stationarity met by the adjoint:
//   nu_{P-1} = -g_x(P), nu_{k-1} = -g_x(k) + A_k' nu_k,  r_u(k) = g_u(k) - B_k' nu_k,
// g = grad f - a lambda on the bounded variables. Returns max |r_u|; *scale: 1 + max |g|.
template <typename T>
T RiccatiIpmCore<T>::stationarity(T* scale) {
  const int nx = nx_, nu = nu_, ldx = w_.nx_max;
  T* vec = w_.scratch + 4 * ldx * ldx + 3 * ldx * w_.nu_max + w_.nu_max * w_.nu_max + w_.nu_max;
  T* nv = vec;
  T* nn = nv + ldx;
  T* gx = nn + ldx;
  T* gu = gx + ldx;
  T worst = T(0);
  T sc = T(1);
  auto add_bounds = [&](int k, T* into_u, T* into_x) {
    for (int s = 0; s < nb_; ++s) {
      const Bound b = bound(k, s);
      if (!b.on) continue;
      const T v = -T(b.sign) * w_.lam[k * nb_ + s];
      if (s < 2 * w_.nu_max) {
        if (into_u) into_u[s < w_.nu_max ? s : s - w_.nu_max] += v;
      } else if (into_x) {
        const int j = s - 2 * w_.nu_max < w_.nbx_max ? s - 2 * w_.nu_max : s - 2 * w_.nu_max - w_.nbx_max;
        into_x[w_.bx[j]] += v;
      }
    }
  };
  for (int i = 0; i < nx; ++i) gx[i] = grad_x(P_, i);
  add_bounds(P_ - 1, nullptr, gx);
  for (int i = 0; i < nx; ++i) {
    nv[i] = -gx[i];
    sc = std::fmax(sc, T(1) + std::fabs(gx[i]));
  }
  for (int k = P_ - 1; k >= 0; --k) {
    for (int i = 0; i < nu; ++i) gu[i] = grad_u(k, i);
    add_bounds(k, gu, nullptr);
    const T* B = m_.B + k * m_.B_stride;
    for (int i = 0; i < nu; ++i) {
      T s = gu[i];
      T mag = std::fabs(gu[i]);
      for (int c = 0; c < nx; ++c) {
        s -= B[c * m_.ldb + i] * nv[c];
        mag += std::fabs(B[c * m_.ldb + i] * nv[c]);
      }
      worst = std::fmax(worst, std::fabs(s));
      sc = std::fmax(sc, T(1) + mag);
    }
    if (k == 0) break;
    for (int i = 0; i < nx; ++i) gx[i] = grad_x(k, i);
    add_bounds(k - 1, nullptr, gx);
    for (int i = 0; i < nx; ++i) nn[i] = -gx[i];
    dense::gemv_t_add(m_.A + k * m_.A_stride, m_.lda, nx, nx, nv, nn);
    for (int i = 0; i < nx; ++i) nv[i] = nn[i];
  }
  *scale = sc;
  return worst;
}

template <typename T>
T RiccatiIpmCore<T>::cost() const {
  T J = T(0);
  for (int k = 1; k <= P_; ++k) {
    const T* x = w_.x + k * w_.nx_max;
    if (k == P_) {
      for (int i = 0; i < nx_; ++i)
        for (int j = 0; j < nx_; ++j)
          J += T(0.5) * (x[i] - (r_.x_T ? r_.x_T[i] : T(0))) * m_.Pf[i * m_.ldpf + j] *
               (x[j] - (r_.x_T ? r_.x_T[j] : T(0)));
      continue;
    }
    for (int a = 0; a < ny_; ++a) {  // 1/2 |C x - r|_Q^2
      T ea = T(0);
      for (int j = 0; j < nx_; ++j) ea += (m_.C ? m_.C[a * m_.ldc + j] : (a == j ? T(1) : T(0))) * x[j];
      if (r_.y_ref) ea -= r_.y_ref[(k - 1) * r_.y_stride + a];
      for (int b = 0; b < ny_; ++b) {
        T eb = T(0);
        for (int j = 0; j < nx_; ++j) eb += (m_.C ? m_.C[b * m_.ldc + j] : (b == j ? T(1) : T(0))) * x[j];
        if (r_.y_ref) eb -= r_.y_ref[(k - 1) * r_.y_stride + b];
        J += T(0.5) * ea * m_.Q[a * m_.ldq + b] * eb;
      }
    }
  }
  for (int k = 0; k < P_; ++k) {
    const T* u = w_.u + k * w_.nu_max;
    const T* ur = r_.u_ref ? r_.u_ref + k * r_.u_stride : nullptr;
    for (int i = 0; i < nu_; ++i)
      for (int j = 0; j < nu_; ++j)
        J += T(0.5) * (u[i] - (ur ? ur[i] : T(0))) * m_.R[i * m_.ldr + j] * (u[j] - (ur ? ur[j] : T(0)));
  }
  return J;
}

// Start: inputs at 0 clipped into their bounds, states simulated, slacks max(s(v), 1),
// multipliers 1. Returns the number of bounds, or -1 when more state components carry bounds
// than the workspace has room for.
template <typename T>
int RiccatiIpmCore<T>::initialize(const T* x0) {
  int nbx = 0;
  for (int j = 0; j < w_.nbx_max; ++j) w_.bx[j] = -1;
  for (int c = 0; c < nx_; ++c) {
    bool any = false;
    for (int k = 0; k < P_ && !any; ++k)
      any = (m_.x_lo && finite_bound(m_.x_lo[k * m_.xb_stride + c])) ||
            (m_.x_hi && finite_bound(m_.x_hi[k * m_.xb_stride + c]));
    if (!any) continue;
    if (nbx >= w_.nbx_max) return -1;
    w_.bx[nbx++] = c;
  }
  for (int i = 0; i < nx_; ++i)  // C'QC
    for (int j = 0; j < nx_; ++j) {
      T s = T(0);
      for (int a = 0; a < ny_; ++a)
        for (int b = 0; b < ny_; ++b) {
          const T ca = m_.C ? m_.C[a * m_.ldc + i] : (a == i ? T(1) : T(0));
          const T cb = m_.C ? m_.C[b * m_.ldc + j] : (b == j ? T(1) : T(0));
          s += ca * sym(m_.Q, m_.ldq, a, b) * cb;
        }
      w_.CQC[i * w_.nx_max + j] = s;
    }
  for (int i = 0; i < nx_; ++i) w_.x[i] = x0[i];
  for (int k = 0; k < P_; ++k)
    for (int i = 0; i < nu_; ++i) {
      T u0 = T(0);
      const Bound lo = bound(k, i), hi = bound(k, w_.nu_max + i);
      if (lo.on && u0 < lo.value) u0 = lo.value;
      if (hi.on && u0 > hi.value) u0 = hi.value;
      w_.u[k * w_.nu_max + i] = u0;
    }
  rollout();
  int active = 0;
  for (int k = 0; k < P_; ++k)
    for (int s = 0; s < nb_; ++s) {
      const Bound b = bound(k, s);
      w_.t[k * nb_ + s] = w_.lam[k * nb_ + s] = w_.prod[k * nb_ + s] = T(0);
      if (!b.on) continue;
      const T sv = T(b.sign) * (var(k, s) - b.value);
      w_.t[k * nb_ + s] = sv > T(1) ? sv : T(1);
      w_.lam[k * nb_ + s] = T(1);
      ++active;
    }
  return active;
}

// dt, dlam of bound slot s of stage k for the last Newton solve; sigma_mu and corrector as in
// solve_newton.
template <typename T>
void RiccatiIpmCore<T>::bound_step(int k, int s, T sigma_mu, bool corrector, T* dt, T* dl) const {
  const Bound b = bound(k, s);
  const T t = w_.t[k * nb_ + s], lam = w_.lam[k * nb_ + s], a = T(b.sign);
  const T res = t - a * (var(k, s) - b.value);
  *dt = a * dvar(k, s) - res;
  const T rc = t * lam + (corrector ? w_.prod[k * nb_ + s] - sigma_mu : T(0));
  *dl = (-rc - lam * *dt) / t;
}

// One Mehrotra iteration at complementarity mu: factor, predictor (affine) step, centering
// sigma = (mu_aff / mu)^3, corrector step, update. False when a D_k is not definite.
template <typename T>
bool RiccatiIpmCore<T>::iterate(T mu, int active, T frac) {
  if (!factor()) return false;
  solve_newton(T(0), false);
  T ap = T(1), ad = T(1);
  for (int k = 0; k < P_; ++k)
    for (int s = 0; s < nb_; ++s) {
      if (!bound(k, s).on) continue;
      T dt, dl;
      bound_step(k, s, T(0), false, &dt, &dl);
      if (dt < T(0)) ap = std::fmin(ap, -w_.t[k * nb_ + s] / dt);
      if (dl < T(0)) ad = std::fmin(ad, -w_.lam[k * nb_ + s] / dl);
      w_.prod[k * nb_ + s] = dt * dl;
    }
  T mu_aff = T(0);
  for (int k = 0; k < P_ && active > 0; ++k)
    for (int s = 0; s < nb_; ++s) {
      if (!bound(k, s).on) continue;
      T dt, dl;
      bound_step(k, s, T(0), false, &dt, &dl);
      mu_aff += (w_.t[k * nb_ + s] + ap * dt) * (w_.lam[k * nb_ + s] + ad * dl);
    }
  if (active > 0) mu_aff /= T(active);
  const T ratio = mu > T(0) ? mu_aff / mu : T(0);
  const T sigma_mu = ratio * ratio * ratio * mu;
  solve_newton(sigma_mu, true);
  ap = T(1);
  ad = T(1);
  for (int k = 0; k < P_; ++k)
    for (int s = 0; s < nb_; ++s) {
      if (!bound(k, s).on) continue;
      T dt, dl;
      bound_step(k, s, sigma_mu, true, &dt, &dl);
      if (dt < T(0)) ap = std::fmin(ap, -frac * w_.t[k * nb_ + s] / dt);
      if (dl < T(0)) ad = std::fmin(ad, -frac * w_.lam[k * nb_ + s] / dl);
    }
  // slacks and multipliers first (their steps read the old v), then u and x
  for (int k = 0; k < P_; ++k)
    for (int s = 0; s < nb_; ++s) {
      if (!bound(k, s).on) continue;
      T dt, dl;
      bound_step(k, s, sigma_mu, true, &dt, &dl);
      w_.t[k * nb_ + s] += ap * dt;
      w_.lam[k * nb_ + s] += ad * dl;
    }
  for (int k = 0; k < P_; ++k)
    for (int i = 0; i < nu_; ++i) w_.u[k * w_.nu_max + i] += ap * w_.du[k * w_.nu_max + i];
  rollout();
  return true;
}

template <typename T>
Status RiccatiIpmCore<T>::solve(const ModelView<T>& m, const ReferenceView<T>& r, const IpmOptions& o, const T* x0) {
  iterations_ = 0;
  const Status v = validate(m, r, x0);
  if (v != Status::kOptimal) {
    for (int i = 0; i < w_.horizon_max * w_.nu_max; ++i) w_.u[i] = T(0);
    return v;
  }
  m_ = m;
  r_ = r;
  nx_ = m.nx;
  nu_ = m.nu;
  ny_ = m.ny;
  P_ = m.horizon;
  nb_ = 2 * w_.nu_max + 2 * w_.nbx_max;
  const int active = initialize(x0);
  if (active < 0) return Status::kInvalidInput;
  // float: the stationarity residual of the adjoint stalls near 1e-4 of its scale (rounding of the
  // long recursions), so float converges to 1e-3 relative, and 1e-6 in complementarity
  const bool single = sizeof(T) == sizeof(float);
  const T tol = static_cast<T>(single ? (o.tolerance > 1e-3 ? o.tolerance : 1e-3) : o.tolerance);
  const T mu_tol = static_cast<T>(single ? (o.complementarity_tolerance > 1e-6 ? o.complementarity_tolerance : 1e-6)
                                         : o.complementarity_tolerance);
  Status st = Status::kMaxIterations;
  for (int it = 0; it <= o.max_iterations; ++it) {
    T mu = T(0), worst_r = T(0);
    for (int k = 0; k < P_; ++k)
      for (int s = 0; s < nb_; ++s) {
        const Bound b = bound(k, s);
        if (!b.on) continue;
        mu += w_.t[k * nb_ + s] * w_.lam[k * nb_ + s];
        const T rr = w_.t[k * nb_ + s] - T(b.sign) * (var(k, s) - b.value);
        worst_r = std::fmax(worst_r, std::fabs(rr) / (T(1) + std::fabs(b.value)));
      }
    mu_ = mu = active > 0 ? mu / T(active) : T(0);
    T scale = T(1);
    const T stat = stationarity(&scale);
    if (stat <= tol * scale && worst_r <= tol && mu <= mu_tol) {
      st = Status::kOptimal;
      break;
    }
    if (it == o.max_iterations) break;
    iterations_ = it + 1;
    if (!iterate(mu, active, static_cast<T>(o.step_fraction))) {
      // At the first iteration: the stage Hessians themselves are not definite. Later: the
      // iterates diverged (the barrier weights overflow: typically infeasible bounds, for
      // which this method gives no certificate). The inputs are the last finite iterate.
      st = it == 0 ? Status::kNotPositiveDefinite : Status::kMaxIterations;
      break;
    }
    if (active == 0) {  // an unconstrained LQ: the Newton step is its solution
      st = Status::kOptimal;
      break;
    }
  }
  objective_ = cost();
  if (!finite_vec(w_.u, w_.horizon_max * w_.nu_max)) {
    for (int i = 0; i < w_.horizon_max * w_.nu_max; ++i) w_.u[i] = T(0);
    return Status::kQpFailure;
  }
  return st;
}

template class RiccatiIpmCore<float>;
template class RiccatiIpmCore<double>;

}  // namespace hqpctl::mpc
