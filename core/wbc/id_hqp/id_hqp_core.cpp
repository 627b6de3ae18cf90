#include "core/wbc/id_hqp/id_hqp_core.h"

#include <cmath>

#include "core/model/centroidal.h"
#include "core/model/dynamics.h"
#include "core/model/kinematics.h"

namespace hqpctl::wbc::id_hqp {

const char* to_string(IdHqpStatus s) {
  switch (s) {
    case IdHqpStatus::kOk:
      return "ok";
    case IdHqpStatus::kInvalidInput:
      return "invalid_input";
    case IdHqpStatus::kNotConfigured:
      return "not_configured";
    case IdHqpStatus::kCapacityExceeded:
      return "capacity_exceeded";
    case IdHqpStatus::kModelFailed:
      return "model_failed";
    case IdHqpStatus::kSolverFailed:
      return "solver_failed";
    case IdHqpStatus::kLowerLevelNotOptimal:
      return "lower_level_not_optimal";
  }
  return "unknown";
}

namespace {

template <class T>
bool finite(T v) {
  return std::isfinite(v);
}

template <class T>
bool finite3(const Eigen::Matrix<T, 3, 1>& v) {
  return finite(v(0)) && finite(v(1)) && finite(v(2));
}

template <class T>
bool task_finite(const Task<T>& t, const TaskReference<T>& r) {
  return finite(t.weight) && finite3(t.kp_lin) && finite3(t.kd_lin) && finite3(t.kp_ang) && finite3(t.kd_ang) &&
         finite3(r.position) && finite3(r.velocity) && finite3(r.angular_velocity) && finite3(r.acceleration) &&
         finite3(r.angular_acceleration) && finite(r.orientation.w()) && finite(r.orientation.x()) &&
         finite(r.orientation.y()) && finite(r.orientation.z());
}

/// Row of the frame Jacobian that component i of a contact of this kind acts on.
int contact_jacobian_row(ContactKind kind, int i) {
  return kind == ContactKind::kNormal ? 2 : i;  // point: lin 0-2; surface: 0-5; normal: lin z
}

}  // namespace

template <class T>
IdHqpStatus IdHqpCore<T>::check_input(const CoreInput<T>& in) const {
  if (in.q == nullptr || in.v == nullptr || in.options == nullptr || in.tau_max == nullptr ||
      (in.num_contacts > 0 && (in.contacts == nullptr || in.activation == nullptr)) ||
      (in.num_tasks > 0 && (in.tasks == nullptr || in.refs == nullptr)))
    return IdHqpStatus::kInvalidInput;
  const IdHqpOptions<T>& o = *in.options;
  if (!finite(o.dt) || !finite(o.contact_kd) || !finite(o.force_scale) || !finite(o.force_unit) ||
      !finite(o.joint_kp) || !finite(o.joint_kd) || !finite(o.fallback_kd))
    return IdHqpStatus::kInvalidInput;
  for (int i = 0; i < m_.nq; ++i)
    if (!finite(in.q[i])) return IdHqpStatus::kInvalidInput;
  for (int i = 0; i < m_.nv; ++i)
    if (!finite(in.v[i])) return IdHqpStatus::kInvalidInput;
  const T qn = std::sqrt(in.q[3] * in.q[3] + in.q[4] * in.q[4] + in.q[5] * in.q[5] + in.q[6] * in.q[6]);
  if (!(qn > T(0.5) && qn < T(2))) return IdHqpStatus::kInvalidInput;
  for (int j = 0; j < s_.n; ++j)
    if (!(in.tau_max[j] >= T(0)) || (in.posture_ref != nullptr && !finite(in.posture_ref[j])))
      return IdHqpStatus::kInvalidInput;
  for (int k = 0; k < in.num_contacts; ++k) {
    const T a = in.activation[k];
    if (!(a >= T(0) && a <= T(1))) return IdHqpStatus::kInvalidInput;
  }
  for (int t = 0; t < in.num_tasks; ++t) {
    if (!task_finite(in.tasks[t], in.refs[t]) || !(in.tasks[t].weight > T(0)) || in.tasks[t].level < 1)
      return IdHqpStatus::kInvalidInput;
    if (in.tasks[t].kind == TaskKind::kPosture && in.posture_ref == nullptr) return IdHqpStatus::kInvalidInput;
    const TaskKind k = in.tasks[t].kind;
    const bool cartesian = k == TaskKind::kFramePosition || k == TaskKind::kFrameOrientation ||
                           k == TaskKind::kFramePose || k == TaskKind::kCom;
    if (cartesian && !(in.refs[t].orientation.norm() > T(0.5))) return IdHqpStatus::kInvalidInput;
  }
  return IdHqpStatus::kOk;
}

template <class T>
IdHqpStatus IdHqpCore<T>::run_model(const CoreInput<T>& in) {
  if (model::forward_kinematics<T>(m_, d_, in.q, in.v) != model::Status::kOk ||
      model::crba<T>(m_, d_) != model::Status::kOk || model::nonlinear_effects<T>(m_, d_) != model::Status::kOk ||
      model::centroidal_map<T>(m_, d_) != model::Status::kOk)
    return IdHqpStatus::kModelFailed;
  return IdHqpStatus::kOk;
}

/// Force columns of the engaged contacts (activation > 0), in contact order.
template <class T>
IdHqpStatus IdHqpCore<T>::layout(const CoreInput<T>& in) {
  nf_ = 0;
  for (int k = 0; k < in.num_contacts; ++k) {
    s_.contact_col[k] = -1;
    if (!(in.activation[k] > T(0))) continue;
    s_.contact_col[k] = nf_;
    nf_ += contact_dim(in.contacts[k].spec.kind);
  }
  if (nf_ > s_.force_max) return IdHqpStatus::kCapacityExceeded;
  nx_ = m_.nv + nf_;
  return nx_ <= s_.nx_max ? IdHqpStatus::kOk : IdHqpStatus::kCapacityExceeded;
}

/// Jc (the selected rows of each engaged contact's Jacobian in its contact axes) and its bias
/// Jdot_c v: kLocal for the frame's own (or flipped) axes — d/dt of the frame's body twist, which
/// is 0 for a contact that does not move — and kWorldAligned (classical acceleration) for kWorld.
template <class T>
IdHqpStatus IdHqpCore<T>::contact_jacobians(const CoreInput<T>& in) {
  const int nv = m_.nv;
  const model::MatRef<T> J{s_.J6, 6, nv, 6};
  for (int k = 0; k < in.num_contacts; ++k) {
    const int c0 = s_.contact_col[k];
    if (c0 < 0) continue;
    const Contact<T>& c = in.contacts[k];
    const model::Ref ref = c.axes == ContactAxes::kWorld ? model::Ref::kWorldAligned : model::Ref::kLocal;
    model::Motion<T> bias;
    if (model::frame_jacobian<T>(m_, d_, c.spec.frame, ref, J) != model::Status::kOk ||
        model::frame_bias_acceleration<T>(m_, d_, c.spec.frame, ref, &bias) != model::Status::kOk)
      return IdHqpStatus::kModelFailed;
    const int dim = contact_dim(c.spec.kind);
    for (int i = 0; i < dim; ++i) {
      const int r = contact_jacobian_row(c.spec.kind, i);
      const T sign = (c.axes == ContactAxes::kFlipped && (r % 3) != 0) ? T(-1) : T(1);
      T* row = s_.Jc + (c0 + i) * nv;
      for (int j = 0; j < nv; ++j) row[j] = sign * J(r, j);
      s_.cbias[c0 + i] = sign * (r < 3 ? bias.lin(r) : bias.ang(r - 3));
    }
  }
  return IdHqpStatus::kOk;
}

template <class T>
T* IdHqpCore<T>::eq_row(T b) {
  if (num_eq_ >= s_.me_max) return nullptr;
  T* row = s_.A + num_eq_ * s_.nx_max;
  for (int j = 0; j < s_.nx_max; ++j) row[j] = T(0);
  s_.b[num_eq_++] = b;
  return row;
}

template <class T>
T* IdHqpCore<T>::in_row(T lo, T hi) {
  if (num_in_ >= s_.mi_max) return nullptr;
  T* row = s_.C + num_in_ * s_.nx_max;
  for (int j = 0; j < s_.nx_max; ++j) row[j] = T(0);
  s_.lo[num_in_] = lo;
  s_.hi[num_in_++] = hi;
  return row;
}

/// Level 0. With M u_dot + h = S^T tau + Jc^T F (Jc in contact axes, F the engaged contacts;
/// the variables hold F / force_unit, so the force columns below carry a factor force_unit):
///   base rows          M_u u_dot - Jc_u^T F = -h_u                               (6 eq)
///   contact motion     Jc u_dot = -Jdot_c v - contact_kd Jc v                     (nf eq)
///   torque limits      -tau_max - h_a <= M_a u_dot - Jc_a^T F <= tau_max - h_a     (n ineq)
///   contact model (6)  balance/'s rows of each engaged contact at its activation   (ineq)
template <class T>
IdHqpStatus IdHqpCore<T>::write_level0(const CoreInput<T>& in) {
  const int nv = m_.nv;
  const T* M = d_.M;  // column-major nv x nv
  const T* h = d_.h;
  const T inf = T(hqp::kInfinity);
  for (int r = 0; r < 6; ++r) {
    T* a = eq_row(-h[r]);
    if (a == nullptr) return IdHqpStatus::kCapacityExceeded;
    for (int c = 0; c < nv; ++c) a[c] = M[r + c * nv];
    for (int i = 0; i < nf_; ++i) a[nv + i] = -sigma_ * s_.Jc[i * nv + r];
  }
  const T kd = in.options->contact_kd;
  for (int i = 0; i < nf_; ++i) {
    const T* jr = s_.Jc + i * nv;
    T jv = T(0);
    for (int c = 0; c < nv; ++c) jv += jr[c] * in.v[c];
    T* a = eq_row(-s_.cbias[i] - kd * jv);
    if (a == nullptr) return IdHqpStatus::kCapacityExceeded;
    for (int c = 0; c < nv; ++c) a[c] = jr[c];
  }
  for (int j = 0; j < s_.n; ++j) {
    const int r = s_.joint_iv[j];
    const T lim = in.tau_max[j] < inf ? in.tau_max[j] : inf;
    T* a = in_row(lim < inf ? -lim - h[r] : -inf, lim < inf ? lim - h[r] : inf);
    if (a == nullptr) return IdHqpStatus::kCapacityExceeded;
    for (int c = 0; c < nv; ++c) a[c] = M[r + c * nv];
    for (int i = 0; i < nf_; ++i) a[nv + i] = -sigma_ * s_.Jc[i * nv + r];
  }
  for (int k = 0; k < in.num_contacts; ++k) {
    const int c0 = s_.contact_col[k];
    if (c0 < 0) continue;
    ContactRow<T> rows[kMaxContactRows];
    const int nr = contact_model_rows(in.contacts[k].spec, in.activation[k], rows);
    for (int i = 0; i < nr; ++i) {
      // The rows are homogeneous in F except the f_z bounds: those scale with 1 / force_unit.
      const T lo = rows[i].lo > -inf ? rows[i].lo / sigma_ : rows[i].lo;
      const T hi = rows[i].hi < inf ? rows[i].hi / sigma_ : rows[i].hi;
      T* a = in_row(lo, hi);
      if (a == nullptr) return IdHqpStatus::kCapacityExceeded;
      a[nv + c0 + rows[i].j1] = rows[i].c1;
      if (rows[i].j2 >= 0) a[nv + c0 + rows[i].j2] = rows[i].c2;
    }
  }
  return IdHqpStatus::kOk;
}

/// Levels 1, 2, ...: every task on its level (configured order), rows scaled by sqrt(weight).
/// Empty levels are skipped (the next non-empty one takes their place).
template <class T>
IdHqpStatus IdHqpCore<T>::write_tasks(const CoreInput<T>& in) {
  TaskContext<T> ctx;
  ctx.m = m_;
  ctx.d = d_;
  ctx.in = &in;
  ctx.nv = m_.nv;
  ctx.n = s_.n;
  ctx.nx = nx_;
  ctx.force_unit = sigma_;
  ctx.joint_iv = s_.joint_iv;
  ctx.joint_iq = s_.joint_iq;
  ctx.contact_col = s_.contact_col;
  ctx.J6 = s_.J6;
  int max_level = 0;
  for (int t = 0; t < in.num_tasks; ++t) max_level = in.tasks[t].level > max_level ? in.tasks[t].level : max_level;
  for (int l = 1; l <= max_level; ++l) {
    const int eq0 = num_eq_;
    for (int t = 0; t < in.num_tasks; ++t) {
      const Task<T>& task = in.tasks[t];
      if (task.level != l || !task.active) continue;
      const int rows = task_rows(task.kind, s_.n, nx_);
      const TaskWriter<T> w = task_writer<T>(task.kind);
      if (rows < 0 || w == nullptr) return IdHqpStatus::kInvalidInput;
      if (num_eq_ + rows > s_.me_max) return IdHqpStatus::kCapacityExceeded;
      T* A = s_.A + num_eq_ * s_.nx_max;
      for (int i = 0; i < rows * s_.nx_max; ++i) A[i] = T(0);
      const IdHqpStatus st = w(ctx, task, in.refs[t], std::sqrt(task.weight), A, s_.nx_max, s_.b + num_eq_);
      if (st != IdHqpStatus::kOk) return st;
      num_eq_ += rows;
    }
    if (num_eq_ == eq0) continue;
    if (num_levels_ >= s_.nl_max) return IdHqpStatus::kCapacityExceeded;
    ++num_levels_;
    s_.eq_begin[num_levels_] = num_eq_;
    s_.in_begin[num_levels_] = num_in_;
  }
  return IdHqpStatus::kOk;
}

template <class T>
IdHqpStatus IdHqpCore<T>::assemble(const CoreInput<T>& in, hqp::StackView<T>* view) {
  num_eq_ = num_in_ = num_levels_ = 0;
  IdHqpStatus s = check_input(in);
  if (s == IdHqpStatus::kOk) s = run_model(in);
  if (s == IdHqpStatus::kOk) s = layout(in);
  if (s == IdHqpStatus::kOk) s = contact_jacobians(in);
  if (s != IdHqpStatus::kOk) return s;
  const T g = std::sqrt(m_.gravity.squaredNorm());
  sigma_ = in.options->force_unit > T(0) ? in.options->force_unit : (m_.mass * g > T(0) ? m_.mass * g : T(1));
  s_.eq_begin[0] = 0;
  s_.in_begin[0] = 0;
  s = write_level0(in);
  if (s != IdHqpStatus::kOk) return s;
  num_levels_ = 1;
  s_.eq_begin[1] = num_eq_;
  s_.in_begin[1] = num_in_;
  s = write_tasks(in);
  if (s != IdHqpStatus::kOk) return s;
  for (int i = 0; i < num_eq_; ++i)
    if (!finite(s_.b[i])) return IdHqpStatus::kInvalidInput;
  view->nx = nx_;
  view->num_levels = num_levels_;
  view->A = s_.A;
  view->lda = s_.nx_max;
  view->b = s_.b;
  view->eq_weight = nullptr;
  view->C = s_.C;
  view->ldc = s_.nx_max;
  view->lo = s_.lo;
  view->hi = s_.hi;
  view->in_weight = nullptr;
  view->eq_begin = s_.eq_begin;
  view->in_begin = s_.in_begin;
  return IdHqpStatus::kOk;
}

/// tau = M_a u_dot + h_a - Jc_a^T F (the actuated rows of the dynamics).
template <class T>
IdHqpStatus IdHqpCore<T>::finish(const T* x, T* u_dot_out, T* force_out, T* tau_out) const {
  const int nv = m_.nv;
  for (int i = 0; i < nx_; ++i)
    if (!finite(x[i])) return IdHqpStatus::kSolverFailed;
  for (int i = 0; i < nv; ++i) u_dot_out[i] = x[i];
  for (int i = 0; i < nf_; ++i) force_out[i] = sigma_ * x[nv + i];
  for (int j = 0; j < s_.n; ++j) {
    const int r = s_.joint_iv[j];
    T tau = d_.h[r];
    for (int c = 0; c < nv; ++c) tau += d_.M[r + c * nv] * x[c];
    for (int i = 0; i < nf_; ++i) tau -= s_.Jc[i * nv + r] * force_out[i];
    if (!finite(tau)) return IdHqpStatus::kSolverFailed;
    tau_out[j] = tau;
  }
  return IdHqpStatus::kOk;
}

template class IdHqpCore<float>;
template class IdHqpCore<double>;

}  // namespace hqpctl::wbc::id_hqp
