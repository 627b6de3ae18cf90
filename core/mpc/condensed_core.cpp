// The condensed linear MPC (see condensed_core.h and README.md for the derivations).
//
// Everything is built from one primitive, a rollout of the prediction model under the form's
// input policy (input form: u_k = z_k; factored form: u_k = -K_k xi_k - k_k + L_k^-T w_k), and
// in the input form its adjoint (the gradient of the cost). A column of the constraint matrix
// is the rollout of one unit decision variable; a column of the parameter map N is the rollout
// of one unit parameter; the offsets f are the rollout of the affine terms and references.
#include "core/mpc/condensed_core.h"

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
bool lo_absent(T v) {
  return v <= T(-qp::kInfinity);
}
template <typename T>
bool hi_absent(T v) {
  return v >= T(qp::kInfinity);
}

// Bounds lo <= hi (null = absent): no NaN, lo <= hi, lo not +inf, hi not -inf.
template <typename T>
bool bounds_valid(const T* lo, const T* hi, int n) {
  for (int i = 0; i < n; ++i) {
    const T a = lo ? lo[i] : T(-qp::kInfinity);
    const T b = hi ? hi[i] : T(qp::kInfinity);
    if (std::isnan(a) || std::isnan(b) || a > b) return false;
    if (hi_absent(a) || lo_absent(b)) return false;
  }
  return true;
}

// y = (W + W')/2 x (W: n x n, leading dimension ld).
template <typename T>
void sym_gemv(const T* W, int ld, int n, const T* x, T* y) {
  for (int i = 0; i < n; ++i) {
    T s = T(0);
    for (int j = 0; j < n; ++j) s += T(0.5) * (W[i * ld + j] + W[j * ld + i]) * x[j];
    y[i] = s;
  }
}

template <typename T>
T pd_tolerance(double requested) {
  const double floor = sizeof(T) == sizeof(float) ? 1e-6 : 0.0;
  return static_cast<T>(requested > floor ? requested : floor);
}

}  // namespace

// ------------------------------------------------------------------------------------------
// Validation and layout
// ------------------------------------------------------------------------------------------

template <typename T>
Status CondensedCore<T>::validate(const ModelView<T>& m, const Options& opt) const {
  if (qp_ == nullptr) return Status::kInvalidInput;
  if (m.nx < 1 || m.nx > w_.nx_max || m.nu < 1 || m.nu > w_.nu_max || m.ny < 0 || m.ny > w_.ny_max || m.horizon < 1 ||
      m.horizon > w_.horizon_max || m.control_horizon < 1 || m.control_horizon > m.horizon ||
      m.horizon > kMaxTaggedStage || m.nx > kMaxTaggedComponent || m.nu > kMaxTaggedComponent)
    return Status::kInvalidInput;
  if (!m.A || !m.B || !m.R || !m.Pf || (m.ny > 0 && (!m.C || !m.Q))) return Status::kInvalidInput;
  if (m.lda < m.nx || m.ldb < m.nu || m.ldr < m.nu || m.ldpf < m.nx || (m.ny > 0 && (m.ldc < m.nx || m.ldq < m.ny)) ||
      (m.S && m.lds < m.nu))
    return Status::kInvalidInput;
  if (m.A_stride < 0 || m.B_stride < 0 || m.C_stride < 0 || m.c_stride < 0 || m.xb_stride < 0 || m.ub_stride < 0)
    return Status::kInvalidInput;
  for (int k = 0; k < m.horizon; ++k) {
    if ((k == 0 || m.A_stride) && !dense::all_finite(m.A + k * m.A_stride, m.lda, m.nx, m.nx))
      return Status::kInvalidInput;
    if ((k == 0 || m.B_stride) && !dense::all_finite(m.B + k * m.B_stride, m.ldb, m.nx, m.nu))
      return Status::kInvalidInput;
    if (m.ny > 0 && (k == 0 || m.C_stride) && !dense::all_finite(m.C + k * m.C_stride, m.ldc, m.ny, m.nx))
      return Status::kInvalidInput;
    if (m.c && (k == 0 || m.c_stride) && !finite_vec(m.c + k * m.c_stride, m.nx)) return Status::kInvalidInput;
    if ((k == 0 || m.ub_stride) &&
        !bounds_valid(m.u_lo ? m.u_lo + k * m.ub_stride : nullptr, m.u_hi ? m.u_hi + k * m.ub_stride : nullptr, m.nu))
      return Status::kInvalidInput;
    if ((k == 0 || m.xb_stride) &&
        !bounds_valid(m.x_lo ? m.x_lo + k * m.xb_stride : nullptr, m.x_hi ? m.x_hi + k * m.xb_stride : nullptr, m.nx))
      return Status::kInvalidInput;
  }
  if (!dense::all_finite(m.R, m.ldr, m.nu, m.nu) || !dense::all_finite(m.Pf, m.ldpf, m.nx, m.nx) ||
      (m.ny > 0 && !dense::all_finite(m.Q, m.ldq, m.ny, m.ny)) || (m.S && !dense::all_finite(m.S, m.lds, m.nu, m.nu)))
    return Status::kInvalidInput;
  if (!bounds_valid(m.du_lo, m.du_hi, m.nu)) return Status::kInvalidInput;
  if (!(opt.slack_weight >= 0) || !(opt.slack_linear_weight >= 0) || !std::isfinite(opt.slack_weight) ||
      !std::isfinite(opt.slack_linear_weight) ||
      (opt.soft_state_constraints && opt.slack_weight == 0 && opt.slack_linear_weight == 0) ||
      !(opt.definiteness_tolerance >= 0) || !std::isfinite(opt.definiteness_tolerance))
    return Status::kInvalidInput;
  return Status::kOptimal;
}

template <typename T>
bool CondensedCore<T>::references_valid(const ReferenceView<T>& r) const {
  if (r.y_ref && ny_ > 0)
    for (int k = 1; k < P_; ++k)
      if (!finite_vec(r.y_ref + (k - 1) * r.y_stride, ny_)) return false;
  if (r.x_T && !finite_vec(r.x_T, nx_)) return false;
  if (r.u_ref)
    for (int k = 0; k < M_; ++k)
      if (!finite_vec(r.u_ref + k * r.u_stride, nu_)) return false;
  return r.y_stride >= 0 && r.u_stride >= 0;
}

// Rows in increasing tag order: inputs (stage, component), rates, states (stage, component,
// lower before upper), slacks. Slacks: one per state component with a finite bound at some
// stage, when the state bounds are soft.
template <typename T>
bool CondensedCore<T>::layout_rows(const ModelView<T>& m, const Options& opt) {
  const T inf = T(qp::kInfinity);
  ns_ = 0;
  for (int j = 0; j < nx_; ++j) {
    w_.slack_of[j] = -1;
    if (!opt.soft_state_constraints) continue;
    for (int k = 1; k <= P_; ++k) {
      const int o = (k - 1) * m.xb_stride + j;
      const bool lo = m.x_lo && !lo_absent(m.x_lo[o]);
      const bool hi = m.x_hi && !hi_absent(m.x_hi[o]);
      if (lo || hi) {
        w_.slack_of[j] = ns_++;
        break;
      }
    }
  }
  nU_ = M_ * nu_;
  n_ = nU_ + ns_;
  if (n_ > w_.n_max) return false;
  int r = 0;
  auto add = [&](RowKind kind, int stage, int comp, T lo, T hi) {
    if (r >= w_.m_max) return false;
    w_.row_tag[r] = row_tag(kind, stage, comp);
    w_.row_lo[r] = lo;
    w_.row_hi[r] = hi;
    ++r;
    return true;
  };
  // Held inputs u_k = u_{M-1} (k >= M) meet the same bounds unless the bounds vary per stage.
  const int ku = m.ub_stride ? P_ : M_;
  for (int k = 0; k < ku; ++k)
    for (int i = 0; i < nu_; ++i) {
      const T lo = m.u_lo ? m.u_lo[k * m.ub_stride + i] : -inf;
      const T hi = m.u_hi ? m.u_hi[k * m.ub_stride + i] : inf;
      if ((!lo_absent(lo) || !hi_absent(hi)) && !add(RowKind::kInput, k, i, lo, hi)) return false;
    }
  for (int k = 0; k < M_; ++k)
    for (int i = 0; i < nu_; ++i) {
      const T lo = m.du_lo ? m.du_lo[i] : -inf;
      const T hi = m.du_hi ? m.du_hi[i] : inf;
      if ((!lo_absent(lo) || !hi_absent(hi)) && !add(RowKind::kRate, k, i, lo, hi)) return false;
    }
  for (int k = 1; k <= P_; ++k)
    for (int j = 0; j < nx_; ++j) {
      const int o = (k - 1) * m.xb_stride + j;
      const T lo = m.x_lo ? m.x_lo[o] : -inf;
      const T hi = m.x_hi ? m.x_hi[o] : inf;
      const bool has_lo = !lo_absent(lo), has_hi = !hi_absent(hi);
      if (!has_lo && !has_hi) continue;
      if (w_.slack_of[j] < 0) {
        if (!add(RowKind::kStateHard, k, j, lo, hi)) return false;
        continue;
      }
      if (has_lo && !add(RowKind::kStateLower, k, j, lo, inf)) return false;
      if (has_hi && !add(RowKind::kStateUpper, k, j, -inf, hi)) return false;
    }
  for (int j = 0; j < nx_; ++j)
    if (w_.slack_of[j] >= 0 && !add(RowKind::kSlack, 0, w_.slack_of[j], T(0), inf)) return false;
  m_ = r;
  return true;
}

// ------------------------------------------------------------------------------------------
// Factored form: the finite-horizon Riccati recursion (a block factorization of H)
// ------------------------------------------------------------------------------------------

// Backward over k = P-1 .. 0 with xi_k = x_k, or (x_k, u_{k-1}) when the rate weight or a
// control horizon M < P needs the previous input in the state:
//   input stage (k < M):  D_k = R^ + B^'P B^,  G_k = S^ + B^'P A^,  K_k = D_k^-1 G_k,
//                         P_k = Q^ + A^'P A^ - G_k' K_k
//   held stage (k >= M):  P_k = Q^ + A~'P A~   (A~ carries u_{k-1} = u_{M-1} on)
// with P = P_{k+1}, P_P = diag(Pf, 0). Stores K_k, the Cholesky factor L_k of D_k and
// Pc_k = P_{k+1} c^_k (for the feedforward of the affine term).
// A^_k (or A~_k at held stages) and Q^_k of the Riccati recursion (xi x xi, leading dimension xi).
template <typename T>
void CondensedCore<T>::stage_matrices(int k, T* Ah, T* Qh) const {
  const int xi = nxi_, nu = nu_, nx = nx_;
  const bool input = k < M_;
  const T* Ak = A_(k);
  const T* Bk = B_(k);
  for (int i = 0; i < xi * xi; ++i) Ah[i] = Qh[i] = T(0);
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < nx; ++j) Ah[i * xi + j] = Ak[i * m_view_.lda + j];
  if (augmented_ && !input) {  // the held input carried on: x' = A x + B u_{k-1}
    for (int i = 0; i < nx; ++i)
      for (int j = 0; j < nu; ++j) Ah[i * xi + nx + j] = Bk[i * m_view_.ldb + j];
    for (int j = 0; j < nu; ++j) Ah[(nx + j) * xi + nx + j] = T(1);
  }
  if (k >= 1 && ny_ > 0) {  // C' Q C
    const T* Ck = C_(k);
    for (int a = 0; a < ny_; ++a)
      for (int b = 0; b < ny_; ++b) {
        const T qab = sym(m_view_.Q, m_view_.ldq, a, b);
        if (qab == T(0)) continue;
        for (int i = 0; i < nx; ++i) {
          const T ci = qab * Ck[a * m_view_.ldc + i];
          if (ci != T(0)) linalg::axpy(ci, Ck + b * m_view_.ldc, Qh + i * xi, nx);
        }
      }
  }
  if (augmented_ && input && has_rate_weight_)
    for (int i = 0; i < nu; ++i)
      for (int j = 0; j < nu; ++j) Qh[(nx + i) * xi + nx + j] = sym(m_view_.S, m_view_.lds, i, j);
}

// Input stage k: D_k = R^ + B^'P B^, G_k = S^ + B^'P A^, K_k = D_k^-1 G_k (stored with the
// Cholesky factor L_k of D_k), and Pk -= G_k' K_k. T1 (xi x xi), Bh, PB (xi x nu), G (nu x xi)
// and D (nu x nu) are scratch. False when D_k is not positive definite.
template <typename T>
bool CondensedCore<T>::input_stage(int k, const T* Pn, const T* Ah, T* Pk, T* T1, T* Bh, T* PB, T* G, T* D) {
  const int xi = nxi_, nu = nu_, nx = nx_;
  const T* Bk = B_(k);
  for (int i = 0; i < xi * nu; ++i) Bh[i] = T(0);
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < nu; ++j) Bh[i * nu + j] = Bk[i * m_view_.ldb + j];
  if (augmented_)
    for (int j = 0; j < nu; ++j) Bh[(nx + j) * nu + j] = T(1);
  dense::gemm(Pn, xi, Bh, nu, xi, xi, nu, PB, nu);    // PB = P B^
  dense::gemm_tn(Bh, nu, PB, nu, xi, nu, nu, D, nu);  // D = B^' P B^
  dense::gemm_tn(PB, nu, Ah, xi, xi, nu, xi, G, xi);  // G = B^' P A^
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j <= i; ++j) {
      T dij = sym(m_view_.R, m_view_.ldr, i, j);
      if (has_rate_weight_) dij += sym(m_view_.S, m_view_.lds, i, j);
      D[i * nu + j] = D[j * nu + i] = T(0.5) * (D[i * nu + j] + D[j * nu + i]) + dij;
    }
  if (augmented_ && has_rate_weight_)  // cross term S^ = [0, -S]
    for (int i = 0; i < nu; ++i)
      for (int j = 0; j < nu; ++j) G[i * xi + nx + j] -= sym(m_view_.S, m_view_.lds, i, j);
  T* Lk = w_.L + k * w_.nu_max * w_.nu_max;
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nu; ++j) Lk[i * w_.nu_max + j] = D[i * nu + j];
  if (!dense::cholesky(Lk, w_.nu_max, nu, pd_tolerance<T>(opt_.definiteness_tolerance))) return false;
  T* Kk = w_.K + k * w_.nu_max * w_.xi_max;
  for (int c = 0; c < xi; ++c) {  // K_k = D^-1 G, column by column (T1's first nu entries)
    for (int i = 0; i < nu; ++i) T1[i] = G[i * xi + c];
    dense::solve_lower(Lk, w_.nu_max, nu, T1);
    dense::solve_lower_t(Lk, w_.nu_max, nu, T1);
    for (int i = 0; i < nu; ++i) Kk[i * w_.xi_max + c] = T1[i];
  }
  for (int i = 0; i < nu; ++i)  // Pk -= G' K
    for (int a = 0; a < xi; ++a) {
      const T g = G[i * xi + a];
      if (g != T(0)) linalg::axpy(-g, Kk + i * w_.xi_max, Pk + a * xi, xi);
    }
  return true;
}

template <typename T>
Status CondensedCore<T>::riccati() {
  const int xi = nxi_, nu = nu_, nx = nx_;
  const int X2 = xi * xi;
  T* Pn = w_.scratch;
  T* Pk = Pn + X2;
  T* Ah = Pk + X2;
  T* Qh = Ah + X2;
  T* T1 = Qh + X2;
  T* Bh = T1 + X2;
  T* PB = Bh + xi * nu;
  T* G = PB + xi * nu;
  T* D = G + nu * xi;
  for (int i = 0; i < X2; ++i) Pn[i] = T(0);
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < nx; ++j) Pn[i * xi + j] = sym(m_view_.Pf, m_view_.ldpf, i, j);
  for (int k = P_ - 1; k >= 0; --k) {
    stage_matrices(k, Ah, Qh);
    T* pc = w_.Pc + k * w_.xi_max;  // Pc_k = P_{k+1} c^_k
    const T* ck = c_(k);
    for (int i = 0; i < xi; ++i) pc[i] = ck ? linalg::dot(Pn + i * xi, ck, nx) : T(0);
    dense::gemm(Pn, xi, Ah, xi, xi, xi, xi, T1, xi);     // T1 = P A^
    dense::gemm_tn(Ah, xi, T1, xi, xi, xi, xi, Pk, xi);  // Pk = A^' P A^
    for (int i = 0; i < X2; ++i) Pk[i] += Qh[i];
    if (k < M_ && !input_stage(k, Pn, Ah, Pk, T1, Bh, PB, G, D)) return Status::kNotPositiveDefinite;
    for (int i = 0; i < xi; ++i)
      for (int j = 0; j < i; ++j) Pk[i * xi + j] = Pk[j * xi + i] = T(0.5) * (Pk[i * xi + j] + Pk[j * xi + i]);
    if (!dense::all_finite(Pk, xi, xi, xi)) return Status::kNotPositiveDefinite;
    T* t = Pn;
    Pn = Pk;
    Pk = t;
  }
  return Status::kOptimal;
}

// Linear terms of the value function, backward: with h = P_{k+1} c^_k + p_{k+1},
//   input stage: g = r^_k + B^'h, k_k = D_k^-1 g, p_k = q^_k + A^'h - K_k' g
//   held stage:  p_k = q^_k + A~'h
// where q^_k = (-C_k'Q r_k, 0), r^_k = -R u_ref,k, p_P = (-Pf x_T, 0).
template <typename T>
void CondensedCore<T>::feedforward() {
  const int xi = nxi_, nu = nu_, nx = nx_;
  T* base = w_.scratch + condensed_scratch_size(w_.xi_max, w_.nu_max, w_.ny_max) - 4 * w_.xi_max - 2 * w_.ny_max;
  T* p = base;
  T* h = p + w_.xi_max;
  T* g = h + w_.xi_max;
  T* ng = g + w_.xi_max;
  T* ey = ng + w_.xi_max;  // ny_max
  for (int i = 0; i < xi; ++i) p[i] = T(0);
  if (ref_.x_T)
    for (int i = 0; i < nx; ++i) p[i] = -linalg::dot(m_view_.Pf + i * m_view_.ldpf, ref_.x_T, nx);
  for (int k = P_ - 1; k >= 0; --k) {
    const T* pc = w_.Pc + k * w_.xi_max;
    for (int i = 0; i < xi; ++i) h[i] = pc[i] + p[i];
    const T* Ak = A_(k);
    const T* Bk = B_(k);
    // p <- q^_k + A^'h (x part; the u part of A^ is zero at input stages)
    for (int i = 0; i < xi; ++i) p[i] = T(0);
    dense::gemv_t_add(Ak, m_view_.lda, nx, nx, h, p);
    if (k >= 1 && ny_ > 0 && ref_.y_ref) {  // q^_k = -C_k' Q r_k
      sym_gemv(m_view_.Q, m_view_.ldq, ny_, ref_.y_ref + (k - 1) * ref_.y_stride, ey);
      const T* Ck = C_(k);
      for (int a = 0; a < ny_; ++a) linalg::axpy(-ey[a], Ck + a * m_view_.ldc, p, nx);
    }
    if (k < M_) {
      for (int i = 0; i < nu; ++i) g[i] = T(0);
      if (ref_.u_ref) {  // r^_k = -R u_ref,k
        sym_gemv(m_view_.R, m_view_.ldr, nu, ref_.u_ref + k * ref_.u_stride, ng);
        for (int i = 0; i < nu; ++i) g[i] = -ng[i];
      }
      dense::gemv_t_add(Bk, m_view_.ldb, nx, nu, h, g);
      if (augmented_)
        for (int i = 0; i < nu; ++i) g[i] += h[nx + i];
      for (int i = 0; i < nu; ++i) ng[i] = -g[i];  // p -= K_k' g
      dense::gemv_t_add(w_.K + k * w_.nu_max * w_.xi_max, w_.xi_max, nu, xi, ng, p);
      T* kf = w_.kff + k * w_.nu_max;
      const T* Lk = w_.L + k * w_.nu_max * w_.nu_max;
      for (int i = 0; i < nu; ++i) kf[i] = g[i];
      dense::solve_lower(Lk, w_.nu_max, nu, kf);
      dense::solve_lower_t(Lk, w_.nu_max, nu, kf);
    } else if (augmented_) {
      // held stage: u part of A~'h = B_k' h_x + h_u
      for (int i = 0; i < nu; ++i) p[nx + i] = h[nx + i];
      dense::gemv_t_add(Bk, m_view_.ldb, nx, nu, h, p + nx);
    }
  }
}

// ------------------------------------------------------------------------------------------
// Rollouts, rows, adjoint
// ------------------------------------------------------------------------------------------

// Trajectory from stage s: x_s (null = 0) and u_{s-1} (null = 0), then for k = s .. P-1 the
// form's policy with decision vector z (null = 0) plus a unit decision variable unit_col (-1:
// none), and with drive the affine terms c_k and the feedforward k_k.
template <typename T>
void CondensedCore<T>::rollout(int s, const T* x_s, const T* u_prev, const T* z, int unit_col, bool drive) {
  const int nx = nx_, nu = nu_;
  T* X = w_.traj_x;
  T* U = w_.traj_u + w_.nu_max;  // U + k * nu_max = u_k, k >= -1
  const int ldx = w_.nx_max, ldu = w_.nu_max;
  T* xs = X + s * ldx;
  for (int i = 0; i < nx; ++i) xs[i] = x_s ? x_s[i] : T(0);
  T* up = U + (s - 1) * ldu;
  for (int i = 0; i < nu; ++i) up[i] = u_prev ? u_prev[i] : T(0);
  T* v = w_.scratch + condensed_scratch_size(w_.xi_max, w_.nu_max, w_.ny_max) - 4 * w_.xi_max - 2 * w_.ny_max +
         3 * w_.xi_max;
  const int unit_stage = unit_col >= 0 ? unit_col / nu : -1;
  for (int k = s; k < P_; ++k) {
    T* uk = U + k * ldu;
    const T* xk = X + k * ldx;
    if (k < M_) {
      bool inject = false;
      for (int i = 0; i < nu; ++i) {
        v[i] = z ? z[k * nu + i] : T(0);
        inject = inject || v[i] != T(0);
      }
      if (k == unit_stage) {
        v[unit_col % nu] += T(1);
        inject = true;
      }
      if (factored_) {
        const T* Lk = w_.L + k * w_.nu_max * w_.nu_max;
        const T* Kk = w_.K + k * w_.nu_max * w_.xi_max;
        if (inject) dense::solve_lower_t(Lk, w_.nu_max, nu, v);
        const T* ukm1 = U + (k - 1) * ldu;
        for (int i = 0; i < nu; ++i) {
          const T* ki = Kk + i * w_.xi_max;
          T s_ = (inject ? v[i] : T(0)) - linalg::dot(ki, xk, nx);
          if (augmented_) s_ -= linalg::dot(ki + nx, ukm1, nu);
          if (drive) s_ -= w_.kff[k * w_.nu_max + i];
          uk[i] = s_;
        }
      } else {
        for (int i = 0; i < nu; ++i) uk[i] = v[i];
      }
    } else {
      const T* held = U + (M_ - 1) * ldu;
      for (int i = 0; i < nu; ++i) uk[i] = held[i];
    }
    T* xn = X + (k + 1) * ldx;
    dense::gemv(A_(k), m_view_.lda, nx, nx, xk, xn);
    dense::gemv_add(B_(k), m_view_.ldb, nx, nu, uk, xn);
    const T* ck = c_(k);
    if (drive && ck)
      for (int i = 0; i < nx; ++i) xn[i] += ck[i];
  }
}

// dst[row * ld + col] = the row's value on the last rollout (stages before s count as 0).
template <typename T>
void CondensedCore<T>::rows_from_trajectory(int s, T* dst, int ld, int col) const {
  const T* X = w_.traj_x;
  const T* U = w_.traj_u + w_.nu_max;
  for (int r = 0; r < m_; ++r) {
    const std::int32_t t = w_.row_tag[r];
    const int k = tag_stage(t), c = tag_comp(t);
    T v = T(0);
    switch (tag_kind(t)) {
      case RowKind::kInput:
        if (k >= s) v = U[k * w_.nu_max + c];
        break;
      case RowKind::kRate:
        if (k >= s) v = U[k * w_.nu_max + c] - U[(k - 1) * w_.nu_max + c];
        break;
      case RowKind::kStateHard:
      case RowKind::kStateLower:
      case RowKind::kStateUpper:
        if (k >= s) v = X[k * w_.nx_max + c];
        break;
      case RowKind::kSlack:
        break;
    }
    dst[r * ld + col] = v;
  }
}

// Input form: g (M nu entries) = d cost / d(u_0 .. u_{M-1}) on the last rollout from stage s
// (earlier stages are zero), by the adjoint recursion
//   lambda_P = Pf (x_P - x_T),  lambda_k = A_k' lambda_{k+1} + C_k'Q (C_k x_k - r_k)  (1 <= k < P)
//   g_k = B_k' lambda_{k+1} (+ sum over the held stages for k = M-1) + R (u_k - u_ref,k)
//       + S (u_k - u_{k-1}) - S (u_{k+1} - u_k) (k + 1 < M)
template <typename T>
void CondensedCore<T>::gradient(int s, bool drive, T* g) {
  const int nx = nx_, nu = nu_;
  const T* X = w_.traj_x;
  const T* U = w_.traj_u + w_.nu_max;
  T* base = w_.scratch + condensed_scratch_size(w_.xi_max, w_.nu_max, w_.ny_max) - 4 * w_.xi_max - 2 * w_.ny_max;
  T* lam = w_.lambda;
  T* lam2 = base;
  T* bt = base + w_.xi_max;
  T* e = base + 4 * w_.xi_max;  // ny_max
  T* qe = e + w_.ny_max;        // ny_max
  auto xk = [&](int k, int i) { return k >= s ? X[k * w_.nx_max + i] : T(0); };
  auto uk = [&](int k, int i) { return k >= s - 1 ? U[k * w_.nu_max + i] : T(0); };
  for (int i = 0; i < nx; ++i) lam2[i] = xk(P_, i) - (drive && ref_.x_T ? ref_.x_T[i] : T(0));
  for (int i = 0; i < nx; ++i) {
    T sacc = T(0);
    for (int j = 0; j < nx; ++j) sacc += sym(m_view_.Pf, m_view_.ldpf, i, j) * lam2[j];
    lam[i] = sacc;
  }
  T* held = g + (M_ - 1) * nu;  // accumulates the held stages' B' lambda into u_{M-1}
  for (int i = 0; i < nu; ++i) held[i] = T(0);
  for (int k = P_ - 1; k >= 0; --k) {
    for (int i = 0; i < nu; ++i) bt[i] = T(0);
    dense::gemv_t_add(B_(k), m_view_.ldb, nx, nu, lam, bt);
    if (k >= M_ - 1) {  // u_{M-1} also acts at every held stage
      for (int i = 0; i < nu; ++i) held[i] += bt[i];
    } else {
      for (int i = 0; i < nu; ++i) g[k * nu + i] = bt[i];
    }
    for (int i = 0; i < nx; ++i) lam2[i] = T(0);
    dense::gemv_t_add(A_(k), m_view_.lda, nx, nx, lam, lam2);
    if (k >= 1 && ny_ > 0) {
      const T* Ck = C_(k);
      for (int a = 0; a < ny_; ++a) {
        T sacc = T(0);
        for (int i = 0; i < nx; ++i) sacc += Ck[a * m_view_.ldc + i] * xk(k, i);
        if (drive && ref_.y_ref) sacc -= ref_.y_ref[(k - 1) * ref_.y_stride + a];
        e[a] = sacc;
      }
      for (int a = 0; a < ny_; ++a) {
        T sacc = T(0);
        for (int b = 0; b < ny_; ++b) sacc += sym(m_view_.Q, m_view_.ldq, a, b) * e[b];
        qe[a] = sacc;
      }
      dense::gemv_t_add(Ck, m_view_.ldc, ny_, nx, qe, lam2);
    }
    for (int i = 0; i < nx; ++i) lam[i] = lam2[i];
  }
  for (int j = 0; j < M_; ++j)
    for (int i = 0; i < nu; ++i) {
      T sacc = T(0);
      for (int c = 0; c < nu; ++c) {
        const T ur = drive && ref_.u_ref ? ref_.u_ref[j * ref_.u_stride + c] : T(0);
        sacc += sym(m_view_.R, m_view_.ldr, i, c) * (uk(j, c) - ur);
        if (has_rate_weight_) {
          const T sic = sym(m_view_.S, m_view_.lds, i, c);
          sacc += sic * (uk(j, c) - uk(j - 1, c));
          if (j + 1 < M_) sacc -= sic * (uk(j + 1, c) - uk(j, c));
        }
      }
      g[j * nu + i] += sacc;
    }
}

// ------------------------------------------------------------------------------------------
// Building the QP
// ------------------------------------------------------------------------------------------

template <typename T>
void CondensedCore<T>::fill_decision_columns() {
  const int ld = w_.n_max;
  for (int r = 0; r < m_; ++r)
    for (int j = 0; j < n_; ++j) w_.A[r * ld + j] = T(0);
  for (int j = 0; j < nU_; ++j) {
    const int s = j / nu_;
    rollout(s, nullptr, nullptr, nullptr, j, false);
    rows_from_trajectory(s, w_.A, ld, j);
  }
  for (int r = 0; r < m_; ++r) {
    const std::int32_t t = w_.row_tag[r];
    const RowKind kind = tag_kind(t);
    if (kind == RowKind::kStateLower || kind == RowKind::kStateUpper)
      w_.A[r * ld + nU_ + w_.slack_of[tag_comp(t)]] = kind == RowKind::kStateLower ? T(1) : T(-1);
    else if (kind == RowKind::kSlack)
      w_.A[r * ld + nU_ + tag_comp(t)] = T(1);
  }
}

// Columns of N (rows' dependence on theta) and, in the input form, of F (q's dependence).
template <typename T>
void CondensedCore<T>::fill_parameter_columns() {
  T* e = w_.theta;
  for (int i = 0; i < ntheta_; ++i) {
    for (int j = 0; j < w_.theta_max; ++j) e[j] = T(0);
    e[i] = T(1);
    rollout(0, e, uses_u_prev_ ? e + nx_ : nullptr, nullptr, -1, false);
    rows_from_trajectory(0, w_.N, w_.theta_max, i);
    if (!factored_) {
      gradient(0, false, w_.grad);
      for (int j = 0; j < nU_; ++j) w_.F[j * w_.theta_max + i] = w_.grad[j];
    }
  }
}

// Offsets f (and qff in the input form): the rollout with theta = 0 under the affine terms and
// references (the factored form's feedforward first).
template <typename T>
void CondensedCore<T>::fill_offsets() {
  drive_ = m_view_.c != nullptr || ref_.y_ref != nullptr || ref_.x_T != nullptr || ref_.u_ref != nullptr;
  if (!drive_) {
    for (int r = 0; r < m_; ++r) w_.f[r] = T(0);
    for (int j = 0; j < nU_; ++j) w_.qff[j] = T(0);
    for (int k = 0; k < M_; ++k)
      for (int i = 0; i < nu_; ++i) w_.kff[k * w_.nu_max + i] = T(0);
    return;
  }
  if (factored_) feedforward();
  rollout(0, nullptr, nullptr, nullptr, -1, true);
  rows_from_trajectory(0, w_.f, 1, 0);
  if (!factored_) gradient(0, true, w_.qff);
}

// H = dg/dz column by column (adjoint of each unit rollout), then its symmetric part; the
// slack block is diagonal.
template <typename T>
void CondensedCore<T>::hessian_input_form() {
  const int ld = w_.n_max;
  for (int i = 0; i < n_; ++i)
    for (int j = 0; j < n_; ++j) w_.H[i * ld + j] = T(0);
  for (int j = 0; j < nU_; ++j) {
    const int s = j / nu_;
    rollout(s, nullptr, nullptr, nullptr, j, false);
    gradient(s, false, w_.grad);
    for (int i = 0; i < nU_; ++i) w_.H[i * ld + j] = w_.grad[i];
  }
  for (int i = 0; i < nU_; ++i)
    for (int j = 0; j < i; ++j) {
      const T v = T(0.5) * (w_.H[i * ld + j] + w_.H[j * ld + i]);
      w_.H[i * ld + j] = w_.H[j * ld + i] = v;
    }
}

template <typename T>
Status CondensedCore<T>::build(const ModelView<T>& m, const ReferenceView<T>& r, const Options& opt) {
  built_ = false;
  status_ = validate(m, opt);
  if (status_ != Status::kOptimal) {
    write_zero_result();
    return status_;
  }
  m_view_ = m;
  opt_ = opt;
  nx_ = m.nx;
  nu_ = m.nu;
  ny_ = m.ny;
  P_ = m.horizon;
  M_ = m.control_horizon;
  has_rate_weight_ = false;
  if (m.S)
    for (int i = 0; i < nu_; ++i)
      for (int j = 0; j < nu_; ++j) has_rate_weight_ = has_rate_weight_ || m.S[i * m.lds + j] != T(0);
  bool rate_bounds = false;
  for (int i = 0; i < nu_; ++i)
    rate_bounds = rate_bounds || (m.du_lo && !lo_absent(m.du_lo[i])) || (m.du_hi && !hi_absent(m.du_hi[i]));
  uses_u_prev_ = has_rate_weight_ || rate_bounds;
  augmented_ = has_rate_weight_ || M_ < P_;
  nxi_ = nx_ + (augmented_ ? nu_ : 0);
  ntheta_ = nx_ + (uses_u_prev_ ? nu_ : 0);
  factored_ = opt.form == Form::kFactored;
  if (!layout_rows(m, opt) || !references_valid(r) || r.y_stride < 0) {
    status_ = Status::kInvalidInput;
    write_zero_result();
    return status_;
  }
  ref_ = r;
  // The Riccati recursion also in the input form: its stage Hessians D_k are definite exactly
  // when the condensed H is, so a nonconvex cost is refused at build in both forms (handed to
  // core/qp, a concave cost with bounded inputs would come back as a local minimizer).
  status_ = riccati();
  if (status_ != Status::kOptimal) {
    write_zero_result();
    return status_;
  }
  fill_decision_columns();
  fill_parameter_columns();
  const int ld = w_.n_max;
  if (factored_) {
    for (int i = 0; i < n_; ++i)
      for (int j = 0; j < n_; ++j) w_.H[i * ld + j] = i == j && i < nU_ ? T(1) : T(0);
    for (int j = 0; j < nU_; ++j) w_.q[j] = T(0);
  } else {
    hessian_input_form();
  }
  for (int a = 0; a < ns_; ++a) {
    w_.H[(nU_ + a) * ld + nU_ + a] = static_cast<T>(opt.slack_weight);
    w_.q[nU_ + a] = static_cast<T>(opt.slack_linear_weight);
  }
  fill_offsets();
  qp_->options() = opt.qp;
  qp_fresh_ = true;
  if (!m.time_varying && factored_ && (ns_ == 0 || opt.slack_weight > 0))
    prefactor();
  else if (have_prev_ && opt.shift_working_set && opt.qp.warm_start)
    shift_working_set();
  built_ = true;
  status_ = Status::kNotBuilt;  // nothing solved yet
  return Status::kOptimal;
}

template <typename T>
Status CondensedCore<T>::set_references(const ReferenceView<T>& r) {
  if (!built_) return Status::kNotBuilt;
  if (!references_valid(r)) return Status::kInvalidInput;
  ref_ = r;
  fill_offsets();
  return Status::kOptimal;
}

// LTI, factored form: the QP's Hessian diag(I, slack weights) and its constraint matrix are
// fixed, so its factorization belongs to the offline build like the rest of the condensing.
// A solve with every row but the slacks' s >= 0 relaxed factors it (the optimum is z = 0); the
// first step then reuses the factorization (Matrices::kUnchanged) and starts its active-set
// iterations from that working set (no input or state row in it: a cold start).
template <typename T>
void CondensedCore<T>::prefactor() {
  const T inf = T(qp::kInfinity);
  for (int r = 0; r < m_; ++r) {
    const bool slack = tag_kind(w_.row_tag[r]) == RowKind::kSlack;
    w_.l[r] = slack ? T(0) : -inf;
    w_.u[r] = inf;
  }
  // the natural units too: they depend on P and A only, and would otherwise be formed in the
  // first step whose acceptance test needs them (~0.2-0.4 M instructions on the M7 at NH = 10)
  const bool eager = qp_->options().eager_scales;
  qp_->options().eager_scales = true;
  const qp::Status st = qp_->solve(qp_view(), qp::Matrices::kChanged);
  qp_->options().eager_scales = eager;
  qp_fresh_ = st != qp::Status::kOptimal;  // otherwise the first step refactors
  have_prev_ = false;
}

// The previous step's rows, moved one stage earlier, give the new QP's initial working set:
// new row (stage k) takes the state of the old row with the same kind and component at stage
// k + 1 (slack rows keep theirs). Both tag lists are increasing, so one merge pass.
template <typename T>
void CondensedCore<T>::shift_working_set() {
  int o = 0;
  for (int r = 0; r < m_; ++r) {
    const std::int32_t t = w_.row_tag[r];
    const RowKind kind = tag_kind(t);
    const std::int32_t want = kind == RowKind::kSlack ? t : t + (1 << 16);
    while (o < prev_m_ && w_.prev_tag[o] < want) ++o;
    w_.ws[r] = o < prev_m_ && w_.prev_tag[o] == want ? w_.prev_active[o] : qp::ActiveState::kInactive;
    if (w_.ws[r] == qp::ActiveState::kEquality &&
        !(w_.row_lo[r] == w_.row_hi[r]))  // equality flags follow the new bounds
      w_.ws[r] = qp::ActiveState::kInactive;
  }
  qp_->set_working_set(w_.ws, m_);
}

// ------------------------------------------------------------------------------------------
// The online step
// ------------------------------------------------------------------------------------------

template <typename T>
Status CondensedCore<T>::solve(const T* x0, const T* u_prev) {
  shortcut_ = false;
  iterations_ = 0;
  qp_ticks_ = 0;
  if (!built_) return status_ = Status::kNotBuilt;
  if (!x0 || !finite_vec(x0, nx_) || (uses_u_prev_ && u_prev && !finite_vec(u_prev, nu_))) {
    write_zero_result();
    return status_ = Status::kInvalidInput;
  }
  T* th = w_.theta;
  for (int i = 0; i < nx_; ++i) th[i] = x0[i];
  for (int i = nx_; i < ntheta_; ++i) th[i] = u_prev ? u_prev[i - nx_] : T(0);
  const T inf = T(qp::kInfinity);
  bool inside = true;
  for (int r = 0; r < m_; ++r) {
    const T aff = linalg::dot(w_.N + r * w_.theta_max, th, ntheta_) + w_.f[r];
    const T lo = w_.row_lo[r], hi = w_.row_hi[r];
    const T l = lo_absent(lo) ? -inf : lo - aff;
    const T u = hi_absent(hi) ? inf : hi - aff;
    w_.l[r] = l;
    w_.u[r] = u;
    inside = inside && l <= T(0) && u >= T(0);
  }
  if (!factored_)
    for (int j = 0; j < nU_; ++j) w_.q[j] = linalg::dot(w_.F + j * w_.theta_max, th, ntheta_) + w_.qff[j];
  if (factored_ && opt_.unconstrained_shortcut && inside) {
    for (int j = 0; j < n_; ++j) w_.z[j] = T(0);
    shortcut_ = true;
    qp_status_ = qp::Status::kOptimal;
    status_ = Status::kOptimal;
  } else {
    const std::uint64_t t0 = opt_.clock ? opt_.clock() : 0;
    qp_status_ = qp_->solve(qp_view(), qp_fresh_ ? qp::Matrices::kChanged : qp::Matrices::kUnchanged);
    if (opt_.clock) qp_ticks_ = opt_.clock() - t0;
    qp_fresh_ = false;
    const qp::ResultView<T> res = qp_->result();
    iterations_ = res.iterations;
    for (int j = 0; j < n_; ++j) w_.z[j] = res.x[j];
    for (int r = 0; r < m_; ++r) {
      w_.prev_tag[r] = w_.row_tag[r];
      w_.prev_active[r] = res.active[r];
    }
    prev_m_ = m_;
    have_prev_ = true;
    status_ = from_qp(qp_status_);
  }
  // u_0
  T* u0 = w_.u0;
  if (factored_) {
    for (int i = 0; i < nu_; ++i) u0[i] = w_.z[i];
    dense::solve_lower_t(w_.L, w_.nu_max, nu_, u0);
    for (int i = 0; i < nu_; ++i) {
      const T* ki = w_.K + i * w_.xi_max;
      u0[i] -= linalg::dot(ki, x0, nx_) + (drive_ ? w_.kff[i] : T(0));
      if (augmented_ && uses_u_prev_ && u_prev) u0[i] -= linalg::dot(ki + nx_, u_prev, nu_);
    }
  } else {
    for (int i = 0; i < nu_; ++i) u0[i] = w_.z[i];
  }
  return status_;
}

template <typename T>
T CondensedCore<T>::cost_of_trajectory(const T* z) const {
  const int nx = nx_, nu = nu_;
  const T* X = w_.traj_x;
  const T* U = w_.traj_u + w_.nu_max;
  // quadratic form 1/2 v'Wv with v = a - b (b may be null)
  auto quad = [](const T* W, int ld, const T* a, const T* b, int n) {
    T s = T(0);
    for (int i = 0; i < n; ++i) {
      const T vi = a[i] - (b ? b[i] : T(0));
      for (int j = 0; j < n; ++j) s += vi * W[i * ld + j] * (a[j] - (b ? b[j] : T(0)));
    }
    return T(0.5) * s;
  };
  T J = T(0);
  T* y = w_.scratch + condensed_scratch_size(w_.xi_max, w_.nu_max, w_.ny_max) - 2 * w_.ny_max;
  for (int k = 1; k < P_ && ny_ > 0; ++k) {
    dense::gemv(C_(k), m_view_.ldc, ny_, nx, X + k * w_.nx_max, y);
    J += quad(m_view_.Q, m_view_.ldq, y, ref_.y_ref ? ref_.y_ref + (k - 1) * ref_.y_stride : nullptr, ny_);
  }
  J += quad(m_view_.Pf, m_view_.ldpf, X + P_ * w_.nx_max, ref_.x_T, nx);
  for (int k = 0; k < M_; ++k) {
    J += quad(m_view_.R, m_view_.ldr, U + k * w_.nu_max, ref_.u_ref ? ref_.u_ref + k * ref_.u_stride : nullptr, nu);
    if (has_rate_weight_) J += quad(m_view_.S, m_view_.lds, U + k * w_.nu_max, U + (k - 1) * w_.nu_max, nu);
  }
  for (int a = 0; a < ns_; ++a) {
    const T s = z[nU_ + a];
    J += T(0.5) * static_cast<T>(opt_.slack_weight) * s * s + static_cast<T>(opt_.slack_linear_weight) * s;
  }
  return J;
}

template <typename T>
T CondensedCore<T>::predict(T* x, int ldx, T* u, int ldu) {
  if (!built_) return T(0);
  const T* th = w_.theta;
  rollout(0, th, uses_u_prev_ ? th + nx_ : nullptr, w_.z, -1, true);
  const T* X = w_.traj_x;
  const T* U = w_.traj_u + w_.nu_max;
  if (x)
    for (int k = 0; k <= P_; ++k)
      for (int i = 0; i < nx_; ++i) x[k * ldx + i] = X[k * w_.nx_max + i];
  if (u)
    for (int k = 0; k < P_; ++k)
      for (int i = 0; i < nu_; ++i) u[k * ldu + i] = U[k * w_.nu_max + i];
  return cost_of_trajectory(w_.z);
}

template <typename T>
qp::ProblemView<T> CondensedCore<T>::qp_view() const {
  qp::ProblemView<T> v;
  v.n = n_;
  v.m = m_;
  v.P = w_.H;
  v.ldp = w_.n_max;
  v.q = w_.q;
  v.A = w_.A;
  v.lda = w_.n_max;
  v.l = w_.l;
  v.u = w_.u;
  return v;
}

template <typename T>
void CondensedCore<T>::write_zero_result() {
  for (int j = 0; j < w_.n_max; ++j) w_.z[j] = T(0);
  for (int i = 0; i < w_.nu_max; ++i) w_.u0[i] = T(0);
}

template class CondensedCore<float>;
template class CondensedCore<double>;

}  // namespace hqpctl::mpc
