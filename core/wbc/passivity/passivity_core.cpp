// Size-erased assembly of the passivity-based balancing controller. Equations: README.md here.
#include "core/wbc/passivity/passivity_core.h"

#include <cmath>

#include "core/hqp/rank_revealing_lq.h"
#include "core/linalg/kernels.h"
#include "core/model/centroidal.h"
#include "core/model/dynamics.h"
#include "core/model/kinematics.h"
#include "core/wbc/so3.h"

namespace hqpctl::wbc::passivity {

const char* to_string(PassivityStatus s) {
  switch (s) {
    case PassivityStatus::kOk:
      return "ok";
    case PassivityStatus::kNotConfigured:
      return "not configured";
    case PassivityStatus::kInvalidInput:
      return "invalid input";
    case PassivityStatus::kCapacityExceeded:
      return "capacity exceeded";
    case PassivityStatus::kModelFailed:
      return "model failed";
    case PassivityStatus::kSingular:
      return "singular projected inertia";
    case PassivityStatus::kDistributionFailed:
      return "wrench distribution failed";
  }
  return "unknown";
}

namespace {

template <class T>
using V3 = Eigen::Matrix<T, 3, 1>;
template <class T>
using M3 = Eigen::Matrix<T, 3, 3>;

template <class T>
bool all_finite(const T* x, int n) {
  for (int i = 0; i < n; ++i)
    if (!std::isfinite(x[i])) return false;
  return true;
}

template <class T>
bool ref_finite(const CartesianReference<T>& r) {
  return r.position.allFinite() && r.orientation.coeffs().allFinite() && r.velocity.allFinite() &&
         r.angular_velocity.allFinite() && r.orientation.norm() > T(0.5);
}

/// Cartesian compliance wrench [K_t e_p + D_t (v - v_d); K_r log(R R_d^T) + D_r (w - w_d)].
template <class T>
void cartesian_wrench(const CartesianGains<T>& g, const CartesianReference<T>& r, const V3<T>& p, const M3<T>& R,
                      const V3<T>& vel, const V3<T>& w, T* out) {
  const V3<T> f = g.k_lin.cwiseProduct(p - r.position) + g.d_lin.cwiseProduct(vel - r.velocity);
  const M3<T> Re = R * r.orientation.normalized().toRotationMatrix().transpose();
  const V3<T> e = quaternion_log<T>(Eigen::Quaternion<T>(Re));
  const V3<T> m = g.k_ang.cwiseProduct(e) + g.d_ang.cwiseProduct(w - r.angular_velocity);
  for (int i = 0; i < 3; ++i) {
    out[i] = f[i];
    out[3 + i] = m[i];
  }
}

/// Mnu = T^{-T} M T^{-1} (both sides by row_to_nu; scratch Y: nv x nv).
template <class T>
void mass_to_nu(const model::DataView<T>& d, int nv, T* Mnu, T* Y, T* tmp) {
  // Y column i = row i of X = M T^{-1} (M symmetric: its row i is its column i).
  for (int i = 0; i < nv; ++i) row_to_nu<T>(d, nv, d.M + i * nv, Y + i * nv);
  // Column c of T^{-T} X = (row c of X^T T^{-1})^T = row_to_nu(column c of X) = row_to_nu(row c of Y).
  for (int c = 0; c < nv; ++c) {
    for (int i = 0; i < nv; ++i) tmp[i] = Y[c + i * nv];
    row_to_nu<T>(d, nv, tmp, Mnu + c * nv);
  }
  for (int c = 0; c < nv; ++c)
    for (int r = c + 1; r < nv; ++r) {
      const T s = T(0.5) * (Mnu[r + c * nv] + Mnu[c + r * nv]);
      Mnu[r + c * nv] = s;
      Mnu[c + r * nv] = s;
    }
}

/// Appends rows r0.. of the 6 x nv frame Jacobian in ws.Jf (selected by `sel`) to the level rows.
template <class T>
void append_frame_rows(const model::DataView<T>& d, const CoreWorkspace<T>& ws, const int* sel, int nsel,
                       const T* wrench, int* m) {
  const int nv = ws.nv;
  for (int s = 0; s < nsel; ++s) {
    for (int c = 0; c < nv; ++c) ws.tmp[c] = ws.Jf[sel[s] + 6 * c];
    T* row = ws.rows + (*m) * nv;
    row_to_nu<T>(d, nv, ws.tmp, row);
    ws.row_scale[*m] = std::sqrt(linalg::dot(row, row, nv));
    ws.wrench[*m] = wrench != nullptr ? wrench[s] : T(0);
    ++(*m);
  }
}

/// Appends unit rows e_{first..first+count-1} (tasks that are coordinates of nu).
template <class T>
void append_unit_rows(const CoreWorkspace<T>& ws, int first, int count, const T* wrench, int* m) {
  const int nv = ws.nv;
  for (int s = 0; s < count; ++s) {
    T* row = ws.rows + (*m) * nv;
    for (int c = 0; c < nv; ++c) row[c] = T(0);
    row[first + s] = T(1);
    ws.row_scale[*m] = T(1);
    ws.wrench[*m] = wrench[s];
    ++(*m);
  }
}

template <class T>
PassivityStatus balance_rows(const model::ModelView<T>& m, const model::DataView<T>& d, const CoreWorkspace<T>& ws,
                             const CoreInput<T>& in, int* rows) {
  static constexpr int kSel[3][6] = {{0, 1, 2, 0, 0, 0}, {0, 1, 2, 3, 4, 5}, {2, 0, 0, 0, 0, 0}};
  for (int k = 0; k < in.num_contacts; ++k) {
    const std::uint8_t kind = in.contact_kind[k];
    const int nr = contact_rows(kind);
    if (nr == 0) return PassivityStatus::kInvalidInput;
    if (*rows + nr > ws.max_rows) return PassivityStatus::kCapacityExceeded;
    const model::MatRef<T> J{ws.Jf, 6, ws.nv, 6};
    if (model::frame_jacobian<T>(m, d, in.contact_frame[k], model::Ref::kLocal, J) != model::Status::kOk)
      return PassivityStatus::kInvalidInput;
    append_frame_rows<T>(d, ws, kSel[kind], nr, nullptr, rows);
  }
  return PassivityStatus::kOk;
}

template <class T>
PassivityStatus interaction_rows(const model::ModelView<T>& m, const model::DataView<T>& d, const CoreWorkspace<T>& ws,
                                 const CoreInput<T>& in, int* rows) {
  static constexpr int kAll[6] = {0, 1, 2, 3, 4, 5};
  const int nv = ws.nv;
  for (int k = 0; k < in.num_interactions; ++k) {
    if (*rows + 6 > ws.max_rows) return PassivityStatus::kCapacityExceeded;
    const int f = in.interactions[k].frame;
    const model::MatRef<T> J{ws.Jf, 6, nv, 6};
    model::Transform<T> X;
    if (model::frame_jacobian<T>(m, d, f, model::Ref::kWorldAligned, J) != model::Status::kOk ||
        model::frame_placement<T>(m, d, f, &X) != model::Status::kOk)
      return PassivityStatus::kInvalidInput;
    T tw[6];
    for (int r = 0; r < 6; ++r) {
      T s = T(0);
      for (int c = 0; c < nv; ++c) s += ws.Jf[r + 6 * c] * in.v[c];
      tw[r] = s;
    }
    T F[6];
    cartesian_wrench<T>(in.interactions[k].gains, in.interaction_refs[k], X.p, X.R, V3<T>(tw[0], tw[1], tw[2]),
                        V3<T>(tw[3], tw[4], tw[5]), F);
    append_frame_rows<T>(d, ws, kAll, 6, F, rows);
  }
  return PassivityStatus::kOk;
}

/// Stacks the rows and compliance wrenches of the tasks on one level.
template <class T>
PassivityStatus level_rows(const model::ModelView<T>& m, const model::DataView<T>& d, const CoreWorkspace<T>& ws,
                           const CoreInput<T>& in, std::uint8_t tasks, const T* com_wrench, const T* pose_torque,
                           int* rows) {
  *rows = 0;
  const int n = ws.nv - 6;
  PassivityStatus s = PassivityStatus::kOk;
  if ((tasks & task_bit(TaskKind::kBalance)) != 0u) s = balance_rows<T>(m, d, ws, in, rows);
  if (s != PassivityStatus::kOk) return s;
  if ((tasks & task_bit(TaskKind::kInteraction)) != 0u) s = interaction_rows<T>(m, d, ws, in, rows);
  if (s != PassivityStatus::kOk) return s;
  if ((tasks & task_bit(TaskKind::kCom)) != 0u) {
    if (*rows + 6 > ws.max_rows) return PassivityStatus::kCapacityExceeded;
    append_unit_rows<T>(ws, 0, 6, com_wrench, rows);
  }
  if ((tasks & task_bit(TaskKind::kPosture)) != 0u) {
    if (*rows + n > ws.max_rows) return PassivityStatus::kCapacityExceeded;
    append_unit_rows<T>(ws, 6, n, pose_torque, rows);
  }
  return PassivityStatus::kOk;
}

/// Lower Cholesky factor in place (row-major, ld): false if not positive definite.
template <class T>
bool cholesky(T* A, int k, int ld) {
  for (int j = 0; j < k; ++j) {
    T* rj = A + j * ld;
    const T s = rj[j] - linalg::dot(rj, rj, j);
    if (!(s > T(0))) return false;
    rj[j] = std::sqrt(s);
    const T inv = T(1) / rj[j];
    for (int i = j + 1; i < k; ++i) {
      T* ri = A + i * ld;
      ri[j] = (ri[j] - linalg::dot(ri, rj, j)) * inv;
    }
  }
  return true;
}

/// y <- (L L^T)^{-1} y.
template <class T>
void cholesky_solve(const T* L, int k, int ld, T* y) {
  for (int i = 0; i < k; ++i) y[i] = (y[i] - linalg::dot(L + i * ld, y, i)) / L[i * ld + i];
  for (int i = k - 1; i >= 0; --i) {
    T s = y[i];
    for (int p = i + 1; p < k; ++p) s -= L[p * ld + i] * y[p];
    y[i] = s / L[i * ld + i];
  }
}

/// MZ = Mnu Z^T, S = Z Mnu Z^T = L L^T for level l (Zt: nv x k row-major).
template <class T>
bool factor_level(const CoreWorkspace<T>& ws, int l, int k) {
  const int nv = ws.nv;
  const T* Zt = ws.Zt + l * nv * nv;
  T* MZ = ws.MZ + l * nv * nv;
  T* S = ws.L + l * nv * nv;
  for (int i = 0; i < nv; ++i) {
    T* mz = MZ + i * nv;
    for (int c = 0; c < k; ++c) mz[c] = T(0);
    const T* mi = ws.Mnu + i * nv;  // column i = row i (symmetric)
    for (int j = 0; j < nv; ++j)
      if (mi[j] != T(0)) linalg::axpy(mi[j], Zt + j * nv, mz, k);
  }
  // S is symmetric: accumulate the lower triangle (row c, columns 0..c), which cholesky() reads.
  for (int c = 0; c < k; ++c)
    for (int e = 0; e <= c; ++e) S[c * nv + e] = T(0);
  for (int i = 0; i < nv; ++i) {
    const T* zi = Zt + i * nv;
    const T* mz = MZ + i * nv;
    for (int c = 0; c < k; ++c)
      if (zi[c] != T(0)) linalg::axpy(zi[c], mz, S + c * nv, c + 1);
  }
  return cholesky(S, k, nv);
}

/// Z_{l+1}^T = basis of null(J_l) inside range(Z_l^T): LQ of B = J_l Z_l^T (rank revealing).
template <class T>
int next_basis(const CoreWorkspace<T>& ws, int l, int rows, int k, T tol, int* rank) {
  const int nv = ws.nv;
  const T* Zt = ws.Zt + l * nv * nv;
  T* Zn = ws.Zt + (l + 1) * nv * nv;
  for (int r = 0; r < rows; ++r) {
    T* b = ws.B + r * nv;
    const T* j = ws.rows + r * nv;
    if (l == 0) {  // Z_0 = I
      for (int c = 0; c < k; ++c) b[c] = j[c];
      continue;
    }
    for (int c = 0; c < k; ++c) b[c] = T(0);
    for (int i = 0; i < nv; ++i)
      if (j[i] != T(0)) linalg::axpy(j[i], Zt + i * nv, b, k);
  }
  for (int i = 0; i < nv; ++i)
    for (int c = 0; c < k; ++c) Zn[i * nv + c] = Zt[i * nv + c];
  *rank = 0;
  if (rows == 0 || k == 0) return k;
  const hqp::LqFactor<T> f =
      hqp::lq_factorize<T>(ws.B, rows, k, nv, ws.row_scale, tol, ws.lq_tau, ws.lq_perm, ws.lq_work);
  const int r = f.rank;
  if (l == 0) {
    // Z_0 = I: the basis is Q's columns r..nv-1, Q e_j (cheaper than I Q on all nv columns).
    T* e = ws.tmp + 2 * nv;
    for (int j = r; j < k; ++j) {
      for (int i = 0; i < k; ++i) e[i] = i == j ? T(1) : T(0);
      hqp::lq_apply_q<T>(ws.B, nv, ws.lq_tau, f, e);
      for (int i = 0; i < nv; ++i) Zn[i * nv + (j - r)] = e[i];
    }
    *rank = r;
    return k - r;
  }
  hqp::lq_apply_q_right<T>(ws.B, nv, ws.lq_tau, f, Zn, nv, nv);
  for (int i = 0; i < nv; ++i) {
    T* z = Zn + i * nv;
    for (int c = 0; c + r < k; ++c) z[c] = z[c + r];
  }
  *rank = r;
  return k - r;
}

template <class T>
PassivityStatus check_input(const model::ModelView<T>& m, const CoreWorkspace<T>& ws, const CoreInput<T>& in) {
  if (in.options == nullptr || in.com_ref == nullptr || in.q == nullptr || in.v == nullptr || in.q_posture == nullptr ||
      !in.hierarchy.valid())
    return PassivityStatus::kNotConfigured;
  if (m.nb < 1 || m.nodes[0].joint != model::JointType::kFree || m.nodes[0].iv != 0 || m.nv != ws.nv)
    return PassivityStatus::kInvalidInput;
  if (!all_finite(in.q, m.nq) || !all_finite(in.v, m.nv) || !all_finite(in.q_posture, m.nv - 6) ||
      !ref_finite(*in.com_ref))
    return PassivityStatus::kInvalidInput;
  for (int k = 0; k < in.num_interactions; ++k)
    if (!ref_finite(in.interaction_refs[k])) return PassivityStatus::kInvalidInput;
  int m_bal = 0;
  for (int k = 0; k < in.num_contacts; ++k) m_bal += contact_rows(in.contact_kind[k]);
  if (m_bal > ws.max_bal) return PassivityStatus::kCapacityExceeded;
  return PassivityStatus::kOk;
}

/// Model quantities, nu, Mnu, the CoM compliance wrench and the posture torques.
template <class T>
PassivityStatus model_and_compliances(const model::ModelView<T>& m, const model::DataView<T>& d,
                                      const CoreWorkspace<T>& ws, const CoreInput<T>& in, CoreInfo<T>* info,
                                      T* pose_torque) {
  const int nv = ws.nv;
  const int n = nv - 6;
  if (model::forward_kinematics<T>(m, d, in.q, nullptr) != model::Status::kOk ||
      model::crba<T>(m, d) != model::Status::kOk || model::centroidal_map<T>(m, d) != model::Status::kOk)
    return PassivityStatus::kModelFailed;
  const M3<T> R = d.nodes[0].oMi.R;
  for (int r = 0; r < 3; ++r) {
    T s = T(0);
    for (int c = 0; c < nv; ++c) s += d.Jcom[r + 3 * c] * in.v[c];
    ws.nu[r] = s;
  }
  const V3<T> wb(in.v[3], in.v[4], in.v[5]);
  const V3<T> wc = R * wb;
  for (int r = 0; r < 3; ++r) ws.nu[3 + r] = wc[r];
  for (int j = 0; j < n; ++j) ws.nu[6 + j] = in.v[6 + j];
  mass_to_nu<T>(d, nv, ws.Mnu, ws.B, ws.tmp);
  const V3<T> com(d.com[0], d.com[1], d.com[2]);
  cartesian_wrench<T>(in.options->com_gains, *in.com_ref, com, R, V3<T>(ws.nu[0], ws.nu[1], ws.nu[2]), wc,
                      info->com_wrench);
  for (int j = 0; j < n; ++j) {
    const T s = in.posture_scale != nullptr ? in.posture_scale[j] : T(1);
    const int iq = m.nq - n + j;
    pose_torque[j] = s * (in.options->posture_k * (in.q[iq] - in.q_posture[j]) + in.options->posture_d * in.v[6 + j]);
  }
  for (int r = 0; r < 3; ++r) {
    info->com[r] = com[r];
    info->wrench_u[r] = -m.mass * m.gravity[r];
    info->wrench_u[3 + r] = T(0);
  }
  info->mass = m.mass;
  return PassivityStatus::kOk;
}

}  // namespace

template <class T>
void row_to_nu(const model::DataView<T>& d, int nv, const T* jv, T* out) {
  const T* J = d.Jcom;  // 3 x nv col-major; J[:, 0:3] = I for the free base (world linear velocity)
  const M3<T>& R = d.nodes[0].oMi.R;
  const T j0[3] = {jv[0], jv[1], jv[2]};
  T t1[3];
  for (int c = 0; c < 3; ++c)
    t1[c] = jv[3 + c] - (j0[0] * J[3 * (3 + c)] + j0[1] * J[1 + 3 * (3 + c)] + j0[2] * J[2 + 3 * (3 + c)]);
  for (int j = 6; j < nv; ++j) out[j] = jv[j] - (j0[0] * J[3 * j] + j0[1] * J[1 + 3 * j] + j0[2] * J[2 + 3 * j]);
  for (int c = 0; c < 3; ++c) out[3 + c] = t1[0] * R(c, 0) + t1[1] * R(c, 1) + t1[2] * R(c, 2);
  for (int c = 0; c < 3; ++c) out[c] = j0[c];
}

template <class T>
void apply_projector(const CoreWorkspace<T>& ws, const CoreInfo<T>& info, int level, const T* w, T* out) {
  const int nv = ws.nv;
  if (level == 0) {
    for (int i = 0; i < nv; ++i) out[i] = w[i];
    return;
  }
  const int k = info.null_dim[level];
  const T* Zt = ws.Zt + level * nv * nv;
  const T* MZ = ws.MZ + level * nv * nv;
  T* y = ws.tmp + 2 * nv;
  for (int c = 0; c < k; ++c) y[c] = T(0);
  for (int i = 0; i < nv; ++i)
    if (w[i] != T(0)) linalg::axpy(w[i], Zt + i * nv, y, k);
  cholesky_solve(ws.L + level * nv * nv, k, nv, y);
  for (int i = 0; i < nv; ++i) out[i] = k > 0 ? linalg::dot(MZ + i * nv, y, k) : T(0);
}

template <class T>
PassivityStatus assemble(const model::ModelView<T>& m, const model::DataView<T>& d, const CoreWorkspace<T>& ws,
                         const CoreInput<T>& in, CoreInfo<T>* info) {
  PassivityStatus s = check_input<T>(m, ws, in);
  if (s != PassivityStatus::kOk) return s;
  const int nv = ws.nv;
  T* pose_torque = ws.pose;
  s = model_and_compliances<T>(m, d, ws, in, info, pose_torque);
  if (s != PassivityStatus::kOk) return s;
  const Hierarchy& h = in.hierarchy;
  info->num_levels = h.num_levels;
  for (int i = 0; i < nv; ++i) ws.xi_rest[i] = T(0);
  T* Z0 = ws.Zt;
  for (int i = 0; i < nv * nv; ++i) Z0[i] = T(0);
  for (int i = 0; i < nv; ++i) Z0[i * nv + i] = T(1);
  int k = nv;
  for (int l = 0; l < h.num_levels; ++l) {
    int rows = 0;
    s = level_rows<T>(m, d, ws, in, h.level_tasks[l], info->com_wrench, pose_torque, &rows);
    if (s != PassivityStatus::kOk) return s;
    info->level_rows[l] = rows;
    info->null_dim[l] = k;
    if (l == 0) {
      info->m_bal = rows;  // xi_bal = J_bal^T: row-major m x nv is column-major nv x m
      for (int i = 0; i < rows * nv; ++i) ws.xi_bal[i] = ws.rows[i];
    } else if (k > 0) {
      if (!factor_level<T>(ws, l, k)) return PassivityStatus::kSingular;
      T* w = ws.tmp;
      T* x = ws.tmp + nv;
      for (int i = 0; i < nv; ++i) w[i] = T(0);
      for (int r = 0; r < rows; ++r) linalg::axpy(ws.wrench[r], ws.rows + r * nv, w, nv);
      apply_projector<T>(ws, *info, l, w, x);
      for (int i = 0; i < nv; ++i) ws.xi_rest[i] += x[i];
    }
    if (l + 1 < h.num_levels) k = next_basis<T>(ws, l, rows, k, in.options->rank_tol, &info->rank[l]);
  }
  // NaN/Inf gains or posture scales surface here (q, v and references were checked above).
  if (!all_finite(ws.xi_rest, nv) || !all_finite(info->com_wrench, 6)) return PassivityStatus::kInvalidInput;
  return PassivityStatus::kOk;
}

template PassivityStatus assemble(const model::ModelView<float>&, const model::DataView<float>&,
                                  const CoreWorkspace<float>&, const CoreInput<float>&, CoreInfo<float>*);
template PassivityStatus assemble(const model::ModelView<double>&, const model::DataView<double>&,
                                  const CoreWorkspace<double>&, const CoreInput<double>&, CoreInfo<double>*);
template void apply_projector(const CoreWorkspace<float>&, const CoreInfo<float>&, int, const float*, float*);
template void apply_projector(const CoreWorkspace<double>&, const CoreInfo<double>&, int, const double*, double*);
template void row_to_nu(const model::DataView<float>&, int, const float*, float*);
template void row_to_nu(const model::DataView<double>&, int, const double*, double*);

}  // namespace hqpctl::wbc::passivity
