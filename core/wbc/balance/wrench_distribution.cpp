// The balancing-wrench distribution QP (5)-(7) (wrench_distribution.h) and the contact model (6)
// (contact.h), compiled once per scalar. Derivations: core/wbc/balance/README.md.
#include "core/wbc/balance/wrench_distribution.h"

#include <cmath>
#include <cstring>
#include <limits>

namespace hqpctl::wbc {

const char* to_string(DistributionStatus s) {
  switch (s) {
    case DistributionStatus::kOk:
      return "ok";
    case DistributionStatus::kInvalidInput:
      return "invalid_input";
    case DistributionStatus::kCapacityExceeded:
      return "capacity_exceeded";
    case DistributionStatus::kInfeasible:
      return "infeasible";
    case DistributionStatus::kSolverFailed:
      return "solver_failed";
  }
  return "unknown";
}

namespace {

template <class T>
bool finite(T v) {
  return std::isfinite(v);
}

template <class T>
T max_abs(T a, T b) {
  const T x = std::fabs(a);
  const T y = std::fabs(b);
  return x > y ? x : y;
}

/// Writes rows of A (row-major, leading dimension lda, ncols active columns), each entry once,
/// and remembers whether any entry differs bit for bit from what was there (the kUnchanged
/// decision).
template <class T>
struct RowWriter {
  T* A;
  T* l;
  T* u;
  int lda;
  int ncols;
  int row = 0;
  bool changed = false;

  void put(T* dst, T v) {
    // Bits, not values: -0 vs +0 or a NaN payload is a change too, since "unchanged" lets the
    // QP reuse its factorization of exactly these bits.
    if (std::memcmp(dst, &v, sizeof(T)) != 0) {  // NOLINT(bugprone-suspicious-memory-comparison)
      changed = true;
      *dst = v;
    }
  }
  /// Next row with bounds [lo, hi]; the caller writes each of its ncols entries once (put).
  T* begin(T lo, T hi) {
    T* r = A + row * lda;
    l[row] = lo;
    u[row] = hi;
    ++row;
    return r;
  }
  /// Sparse row  c1 x_j1 + c2 x_j2  in [lo, hi] (j2 < 0: one entry).
  void sparse(int j1, T c1, int j2, T c2, T lo, T hi) {
    T* r = begin(lo, hi);
    for (int j = 0; j < ncols; ++j) put(r + j, j == j1 ? c1 : j == j2 ? c2 : T(0));
  }
  void pair(int j1, T c1, int j2, T c2, T lo, T hi) { sparse(j1, c1, j2, c2, lo, hi); }
};

/// Rows (6) of one contact whose first component is column o (contact_model_rows, shifted).
template <class T>
void contact_rows(const ContactSpec<T>& c, int o, T a, RowWriter<T>& w) {
  ContactRow<T> rows[kMaxContactRows];
  const int n = contact_model_rows(c, a, rows);
  for (int i = 0; i < n; ++i)
    w.sparse(o + rows[i].j1, rows[i].c1, rows[i].j2 < 0 ? -1 : o + rows[i].j2, rows[i].c2, rows[i].lo, rows[i].hi);
}

template <class T>
bool all_finite(const T* v, int n) {
  for (int i = 0; i < n; ++i)
    if (!finite(v[i])) return false;
  return true;
}

}  // namespace

template <class T>
int contact_model_rows(const ContactSpec<T>& c, T a, ContactRow<T>* rows) {
  if (contact_dim(c.kind) == 0) return 0;
  const T inf = T(qp::kInfinity);
  const int iz = contact_fz_index(c.kind);
  int n = 0;
  auto put = [&](int j1, T c1, int j2, T c2, T lo, T hi) {
    ContactRow<T>& r = rows[n++];
    r.j1 = j1;
    r.c1 = c1;
    r.j2 = j2;
    r.c2 = c2;
    r.lo = lo;
    r.hi = hi;
  };
  put(iz, T(1), -1, T(0), a * c.fz_min, a * c.fz_max);  // a fz_min <= f_z <= a fz_max
  if (c.kind == ContactKind::kNormal) return n;
  for (int t = 0; t < 2; ++t) {           // |f_t| <= mu f_z as two one-sided rows each
    put(t, T(1), iz, -c.mu, -inf, T(0));  // f_t - mu f_z <= 0
    put(t, T(1), iz, c.mu, T(0), inf);    // f_t + mu f_z >= 0
  }
  if (c.kind != ContactKind::kSurface) return n;
  // p_x = -tau_y / f_z in [px_min, px_max]  <=>  px_min f_z <= -tau_y <= px_max f_z (f_z >= 0)
  put(4, T(-1), iz, -c.px_max, -inf, T(0));  // -tau_y - px_max f_z <= 0
  put(4, T(-1), iz, -c.px_min, T(0), inf);   // -tau_y - px_min f_z >= 0
  // p_y = tau_x / f_z in [py_min, py_max]
  put(3, T(1), iz, -c.py_max, -inf, T(0));
  put(3, T(1), iz, -c.py_min, T(0), inf);
  const T mt = torsion_coefficient(c);
  put(5, T(1), iz, -mt, -inf, T(0));  // tau_z - mu_t f_z <= 0
  put(5, T(1), iz, mt, T(0), inf);    // tau_z + mu_t f_z >= 0
  return n;
}

template <class T>
ContactSpecStatus validate(const ContactSpec<T>& s) {
  const int dim = contact_dim(s.kind);
  if (dim == 0) return ContactSpecStatus::kUnknownKind;
  const T vals[] = {s.fz_min, s.fz_max, s.mu, s.px_min, s.px_max, s.py_min, s.py_max, s.transition_time, s.mu_torsion};
  if (!all_finite(vals, 9) || !all_finite(s.weight, dim) || !all_finite(s.f_def, dim))
    return ContactSpecStatus::kNonFinite;
  if (s.frame < 0) return ContactSpecStatus::kBadFrame;
  if (!(s.fz_min >= T(0)) || !(s.fz_min <= s.fz_max)) return ContactSpecStatus::kBadForceBounds;
  if (s.kind != ContactKind::kNormal && !(s.mu >= T(0))) return ContactSpecStatus::kBadFriction;
  if (s.kind == ContactKind::kSurface && (!(s.px_min <= s.px_max) || !(s.py_min <= s.py_max)))
    return ContactSpecStatus::kBadCopArea;
  for (int i = 0; i < dim; ++i)
    if (!(s.weight[i] > T(0))) return ContactSpecStatus::kBadWeight;
  if (!(s.transition_time >= T(0))) return ContactSpecStatus::kBadTransitionTime;
  return ContactSpecStatus::kOk;
}

template <class T>
T torsion_coefficient(const ContactSpec<T>& s) {
  if (s.mu_torsion >= T(0)) return s.mu_torsion;
  return s.mu * (max_abs(s.px_min, s.px_max) + max_abs(s.py_min, s.py_max));
}

template <class T>
int balancing_dim(const ContactSpec<T>* contacts, int num_contacts) {
  if (contacts == nullptr || num_contacts < 0) return -1;
  int m = 0;
  for (int k = 0; k < num_contacts; ++k) {
    const int d = contact_dim(contacts[k].kind);
    if (d == 0) return -1;
    m += d;
  }
  return m;
}

template <class T>
DistributionStatus WrenchDistributionCore<T>::validate_input(const DistributionInput<T>& in, int* m_bal) const {
  if (in.num_contacts > s_.max_contacts || in.n > s_.max_joints) return DistributionStatus::kCapacityExceeded;
  if (in.contacts == nullptr || in.num_contacts <= 0 || in.n < 0 || in.xi_bal == nullptr || in.wrench_u == nullptr ||
      (in.n > 0 && in.tau_max == nullptr))
    return DistributionStatus::kInvalidInput;
  for (int k = 0; k < in.num_contacts; ++k) {
    if (validate(in.contacts[k]) != ContactSpecStatus::kOk) return DistributionStatus::kInvalidInput;
    if (in.activation != nullptr) {
      const T a = in.activation[k];
      if (!(a >= T(0) && a <= T(1))) return DistributionStatus::kInvalidInput;  // also NaN
    }
  }
  const int m = balancing_dim(in.contacts, in.num_contacts);
  const int rows = 6 + in.n;
  if (m <= 0 || m > s_.max_vars) return DistributionStatus::kInvalidInput;
  if (!all_finite(in.xi_bal, rows * m) || !all_finite(in.wrench_u, 6) ||
      (in.xi_rest != nullptr && !all_finite(in.xi_rest, rows)))
    return DistributionStatus::kInvalidInput;
  for (int i = 0; i < in.n; ++i)
    if (!(in.tau_max[i] >= T(0))) return DistributionStatus::kInvalidInput;  // NaN, negative
  *m_bal = m;
  return DistributionStatus::kOk;
}

template <class T>
bool WrenchDistributionCore<T>::write_matrices(const DistributionInput<T>& in) {
  // QP variables: the components of the contacts with a > 0, in contact order (var_map).
  int nv = 0;
  int o = 0;
  for (int k = 0; k < in.num_contacts; ++k) {
    const int d = contact_dim(in.contacts[k].kind);
    const bool on = in.activation == nullptr || in.activation[k] > T(0);
    for (int i = 0; i < d && on; ++i) s_.var_map[nv++] = o + i;
    o += d;
  }
  const bool resized = nv != nv_;
  nv_ = nv;
  RowWriter<T> w{s_.A, s_.l, s_.u, s_.max_vars, nv};
  // P = Q (diagonal), q = -Q F_def: 1/2 F'QF - F_def'QF has the minimizer of (5).
  int j = 0;
  for (int k = 0; k < in.num_contacts; ++k) {
    const ContactSpec<T>& c = in.contacts[k];
    if (in.activation != nullptr && !(in.activation[k] > T(0))) continue;
    for (int i = 0; i < contact_dim(c.kind); ++i, ++j) {
      T* prow = s_.P + j * s_.max_vars;
      for (int jj = 0; jj < nv; ++jj) w.put(prow + jj, jj == j ? c.weight[i] : T(0));
      s_.q[j] = -c.weight[i] * c.f_def[i];
    }
  }
  // (5) and (7): rows of Xi_bal (column-major, leading dimension 6+n); bounds in write_bounds.
  const int ld = 6 + in.n;
  for (int i = 0; i < ld; ++i) {
    T* r = w.begin(T(0), T(0));
    for (int jj = 0; jj < nv; ++jj) w.put(r + jj, in.xi_bal[i + s_.var_map[jj] * ld]);
  }
  j = 0;
  for (int k = 0; k < in.num_contacts; ++k) {
    const T a = in.activation != nullptr ? in.activation[k] : T(1);
    if (!(a > T(0))) continue;
    contact_rows(in.contacts[k], j, a, w);
    j += contact_dim(in.contacts[k].kind);
  }
  nr_ = w.row;
  return w.changed || resized;
}

template <class T>
DistributionStatus WrenchDistributionCore<T>::check_zero_solution(const DistributionInput<T>& in) const {
  const T eps = std::numeric_limits<T>::epsilon();
  const T tol = T(64) * eps > T(1e-9) ? T(64) * eps : T(1e-9);
  for (int i = 0; i < 6 + in.n; ++i) {
    const T rest = in.xi_rest != nullptr ? in.xi_rest[i] : T(0);
    if (i < 6) {
      if (std::fabs(in.wrench_u[i] - rest) > tol * (std::fabs(in.wrench_u[i]) + std::fabs(rest)))
        return DistributionStatus::kInfeasible;
    } else if (std::fabs(rest) > in.tau_max[i - 6] * (T(1) + tol)) {
      return DistributionStatus::kInfeasible;
    }
  }
  return DistributionStatus::kOk;
}

template <class T>
void WrenchDistributionCore<T>::write_bounds(const DistributionInput<T>& in) {
  const T inf = T(qp::kInfinity);
  for (int i = 0; i < 6 + in.n; ++i) {
    const T rest = in.xi_rest != nullptr ? in.xi_rest[i] : T(0);
    if (i < 6) {
      s_.l[i] = in.wrench_u[i] - rest;
      s_.u[i] = s_.l[i];
    } else {
      const T tm = in.tau_max[i - 6];
      s_.l[i] = finite(tm) ? -tm - rest : -inf;
      s_.u[i] = finite(tm) ? tm - rest : inf;
    }
  }
}

template <class T>
DistributionStatus WrenchDistributionCore<T>::build(const DistributionInput<T>& in, qp::ProblemView<T>* view,
                                                    qp::Matrices* matrices) {
  int m = 0;
  const DistributionStatus st = validate_input(in, &m);
  if (st != DistributionStatus::kOk) return st;
  m_bal_ = m;
  const int old_nr = nr_;
  const bool changed = write_matrices(in);
  write_bounds(in);
  view->n = nv_;
  if (nv_ == 0) {
    have_prev_ = false;
    return check_zero_solution(in);
  }
  *matrices = (have_prev_ && !changed && old_nr == nr_) ? qp::Matrices::kUnchanged : qp::Matrices::kChanged;
  have_prev_ = true;
  view->n = nv_;
  view->m = nr_;
  view->P = s_.P;
  view->ldp = s_.max_vars;
  view->q = s_.q;
  view->A = s_.A;
  view->lda = s_.max_vars;
  view->l = s_.l;
  view->u = s_.u;
  return DistributionStatus::kOk;
}

template <class T>
DistributionStatus WrenchDistributionCore<T>::finish(qp::Status qp_status, const T* x, T* f) {
  DistributionStatus st = DistributionStatus::kSolverFailed;
  if (qp_status == qp::Status::kOptimal && x != nullptr && all_finite(x, nv_))
    st = DistributionStatus::kOk;
  else if (qp_status == qp::Status::kInfeasible)
    st = DistributionStatus::kInfeasible;
  for (int i = 0; i < m_bal_; ++i) f[i] = T(0);
  if (st == DistributionStatus::kOk)
    for (int j = 0; j < nv_; ++j) f[s_.var_map[j]] = x[j];
  return st;
}

template <class T>
void WrenchDistributionCore<T>::zero_output(T* f, int m) const {
  for (int i = 0; i < m; ++i) f[i] = T(0);
}

template class WrenchDistributionCore<float>;
template class WrenchDistributionCore<double>;
template ContactSpecStatus validate<float>(const ContactSpec<float>&);
template ContactSpecStatus validate<double>(const ContactSpec<double>&);
template float torsion_coefficient<float>(const ContactSpec<float>&);
template double torsion_coefficient<double>(const ContactSpec<double>&);
template int contact_model_rows<float>(const ContactSpec<float>&, float, ContactRow<float>*);
template int contact_model_rows<double>(const ContactSpec<double>&, double, ContactRow<double>*);
template int balancing_dim<float>(const ContactSpec<float>*, int);
template int balancing_dim<double>(const ContactSpec<double>*, int);

}  // namespace hqpctl::wbc
