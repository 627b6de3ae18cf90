#include "core/hqp/hqp_core.h"

#include <cmath>
#include <cstring>
#include <limits>

#include "core/hqp/rank_revealing_lq.h"
#include "core/linalg/kernels.h"

namespace hqpctl::hqp {
namespace {

using linalg::dot;

template <typename T>
bool finite(T v) {
  return std::isfinite(v);
}

// Largest accepted magnitude of a matrix entry, right-hand side or finite bound: squares of
// residuals must not overflow (double: 1e150, float: 1e15; robots use < 1e10).
template <typename T>
constexpr T max_magnitude() {
  return sizeof(T) < sizeof(double) ? T(1e15) : T(1e150);
}

template <typename T>
bool sane(T v) {
  return std::isfinite(v) && std::fabs(v) <= max_magnitude<T>();
}

// sane() for every entry of a row. Fast path: a finite sum of squares <= lim^2 bounds every
// entry by lim (and proves them finite); it is one vectorized dot product, where the entry-by-
// entry test was 3% of a warm solve. Anything else is decided entry by entry.
// norm_out (optional): |a| (from the same sum when it is finite).
template <typename T>
bool row_sane(const T* a, int n, T* norm_out = nullptr) {
  const T lim = max_magnitude<T>();
  const T ss = dot(a, a, n);
  if (ss <= lim * lim) {
    if (norm_out != nullptr) *norm_out = std::sqrt(ss);
    return true;
  }
  for (int j = 0; j < n; ++j)
    if (!sane(a[j])) return false;
  if (norm_out != nullptr) *norm_out = linalg::scaled_norm2(a, n);
  return true;
}

template <typename T>
bool is_inf_lo(T v) {
  return v <= T(-kInfinity);
}
template <typename T>
bool is_inf_hi(T v) {
  return v >= T(kInfinity);
}

// out (k) = a' Z, Z row-major n x k (ld): the row a expressed in the null-space coordinates.
template <typename T>
void project_row(const T* a, const T* Z, int n, int k, int ld, T* out, bool z_identity) {
  if (z_identity) {  // first level: Z = I, a Z = a (no n k product)
    for (int c = 0; c < k; ++c) out[c] = a[c];
    return;
  }
  for (int c = 0; c < k; ++c) out[c] = T(0);
  int pend = -1;  // nonzero entries of a in pairs: one pass over out per two rows of Z
  for (int j = 0; j < n; ++j) {
    if (a[j] == T(0)) continue;
    if (pend < 0) {
      pend = j;
      continue;
    }
    linalg::axpy2(a[pend], Z + pend * ld, a[j], Z + j * ld, out, k);
    pend = -1;
  }
  if (pend >= 0) linalg::axpy(a[pend], Z + pend * ld, out, k);
}

// x += Z[:, c0:c0+cnt] v
template <typename T>
void add_basis_combination(T* x, const T* Z, int n, int ld, int c0, int cnt, const T* v) {
  for (int j = 0; j < n; ++j) x[j] += dot(Z + j * ld + c0, v, cnt);
}

// Z <- Z[:, r:k] (drop the first r columns in place).
template <typename T>
void drop_columns(T* Z, int n, int k, int ld, int r) {
  if (r == 0) return;
  for (int j = 0; j < n; ++j) {
    T* z = Z + j * ld;
    std::memmove(z, z + r, sizeof(T) * static_cast<unsigned>(k - r));  // overlapping rows
  }
}

// Z (n x n, ld) = I: zero rows, then the diagonal (no per-entry select).
template <typename T>
void set_identity(T* Z, int n, int ld) {
  for (int i = 0; i < n; ++i) {
    T* z = Z + i * ld;
    for (int c = 0; c < n; ++c) z[c] = T(0);
    z[i] = T(1);
  }
}

// Violation of g against [lo, hi] (signed: > 0 above hi, < 0 below lo, 0 inside).
template <typename T>
T signed_violation(T g, T lo, T hi) {
  if (!is_inf_hi(hi) && g > hi) return g - hi;
  if (!is_inf_lo(lo) && g < lo) return g - lo;
  return T(0);
}

template <typename T>
T shifted(T bound, T g) {
  if (is_inf_hi(bound)) return T(kInfinity);
  if (is_inf_lo(bound)) return T(-kInfinity);
  return bound - g;
}

// Whether a row's part in the current freedom, cz (cnt entries), is at most tol_rank times the
// row's norm: the rank decision of step 1 applied to an inequality row. Such a row cannot
// change within that freedom; given to a QP as it is (rounding-level entries) it would be
// "met" by a step of 1/eps.
template <typename T>
bool negligible_in_freedom(const T* cz, int cnt, T row_norm, T tol_rank) {
  const T lim = tol_rank * row_norm;
  return dot(cz, cz, cnt) <= lim * lim;
}

template <typename T>
bool all_finite(const T* v, int n) {
  for (int j = 0; j < n; ++j)
    if (!finite(v[j])) return false;
  return true;
}

}  // namespace

template <typename T>
typename HqpCore<T>::Tolerances HqpCore<T>::tolerances(const Options& opt) {
  Tolerances t{
      T(opt.rank_tolerance),       T(opt.feasibility_tolerance),        T(opt.slack_fix_tolerance),
      T(opt.slack_regularization), T(opt.slack_stationarity_tolerance), T(10.0 * opt.slack_stationarity_tolerance)};
  if (sizeof(T) < sizeof(double)) {
    if (t.bias < T(1e-3)) t.bias = T(1e-3);
    if (t.cert < T(1e-2)) t.cert = T(1e-2);
    // float resolves ~1e-7 relative; rounding in Z after a few levels is ~1e-5.
    if (t.rank < T(1e-4)) t.rank = T(1e-4);
    if (t.feas < T(1e-5)) t.feas = T(1e-5);
    if (t.fix < T(1e-3)) t.fix = T(1e-3);
    // below ~1e-5 relative the QP's float Cholesky calls the Hessian singular and falls back
    // to proximal iterations (up to 2000 outer steps measured); the polish removes the bias
    if (opt.slack_regularization > 0.0 && t.reg < T(1e-4)) t.reg = T(1e-4);
  }
  return t;
}

template <typename T>
void HqpCore<T>::forget_warm_start() {
  for (int i = 0; i <= 2 * w_.nl_max; ++i) {
    w_.ws_m[i] = -1;
    w_.ws_n[i] = -1;
    w_.ws_path[i] = LevelPath::kSkipped;
  }
  for (int p = 0; p < kMaxTrackedLevels; ++p) last_path_[p] = LevelPath::kSkipped;
  geometry_valid_ = false;
}

template <typename T>
int HqpCore<T>::total_iterations() const {
  int s = 0;
  for (int p = 0; p < num_levels_; ++p) s += w_.levels[p].iterations;
  return s;
}

template <typename T>
Status HqpCore<T>::validate(const StackView<T>& s, bool matrices_known) {
  if (s.nx < 1 || s.nx > w_.nx_max || s.num_levels < 0 || s.num_levels > w_.nl_max) return Status::kInvalidInput;
  if (s.num_levels == 0) return Status::kOptimal;
  if (s.eq_begin == nullptr || s.in_begin == nullptr) return Status::kInvalidInput;
  if (s.eq_begin[0] != 0 || s.in_begin[0] != 0) return Status::kInvalidInput;
  for (int p = 0; p < s.num_levels; ++p) {
    if (s.eq_begin[p + 1] < s.eq_begin[p] || s.in_begin[p + 1] < s.in_begin[p]) return Status::kInvalidInput;
  }
  const int me = s.total_eq();
  const int mi = s.total_in();
  if (me > w_.me_max || mi > w_.mi_max) return Status::kInvalidInput;
  if ((me > 0 && (s.A == nullptr || s.b == nullptr || s.lda < s.nx)) ||
      (mi > 0 && (s.C == nullptr || s.lo == nullptr || s.hi == nullptr || s.ldc < s.nx)))
    return Status::kInvalidInput;
  if (!matrices_known) eq_norm_max_ = T(0);
  for (int i = 0; i < me; ++i) {
    if (!sane(s.b[i])) return Status::kInvalidInput;
    if (matrices_known) continue;
    T norm = T(0);
    if (!row_sane(s.A + i * s.lda, s.nx, &norm)) return Status::kInvalidInput;
    eq_norm_max_ = std::fmax(eq_norm_max_, norm);
    if (s.eq_weight != nullptr && !(finite(s.eq_weight[i]) && s.eq_weight[i] >= T(0))) return Status::kInvalidInput;
  }
  for (int i = 0; i < mi; ++i) {
    // |C_i| is kept for the cascade's rank decisions on inequality rows (begin_cascade)
    if (!matrices_known && !row_sane(s.C + i * s.ldc, s.nx, &w_.c_norm[i])) return Status::kInvalidInput;
    const T lo = s.lo[i];
    const T hi = s.hi[i];
    if (std::isnan(lo) || std::isnan(hi)) return Status::kInvalidInput;
    if ((!is_inf_lo(lo) && !sane(lo)) || (!is_inf_hi(hi) && !sane(hi))) return Status::kInvalidInput;
    if (lo >= T(kInfinity) || hi <= T(-kInfinity) || lo > hi) return Status::kInvalidInput;
    if (!matrices_known && s.in_weight != nullptr && !(finite(s.in_weight[i]) && s.in_weight[i] > T(0)))
      return Status::kInvalidInput;
  }
  return Status::kOptimal;
}

// The layout and the options the geometry depends on must be the last solve's; the matrices'
// entries are the caller's promise (kUnchanged), not checked.
template <typename T>
bool HqpCore<T>::geometry_reusable(const StackView<T>& s, const Options& opt) const {
  if (!geometry_valid_ || !opt.warm_start || opt.mode != Mode::kHierarchical) return false;
  if (s.nx != geo_nx_ || s.num_levels != geo_levels_ || tolerances(opt).rank != geo_rank_tol_) return false;
  if (s.num_levels > 0 && (s.eq_begin == nullptr || s.in_begin == nullptr)) return false;
  for (int p = 0; p < s.num_levels; ++p) {
    const LevelGeometry& g = w_.geo[p];
    if (s.eq_begin[p] != g.e0 || s.eq_begin[p + 1] != g.e1 || s.in_begin[p] != g.i0 || s.in_begin[p + 1] != g.i1)
      return false;
  }
  return true;
}

template <typename T>
const qp::ActiveState* HqpCore<T>::stored_working_set(int slot, LevelPath path, const qp::ProblemView<T>& p,
                                                      const Options& opt) const {
  if (!opt.warm_start || w_.ws_m[slot] != p.m || w_.ws_n[slot] != p.n || w_.ws_path[slot] != path) return nullptr;
  return w_.ws + slot * w_.mi_max;
}

template <typename T>
qp::Status HqpCore<T>::run_qp(int slot, LevelPath path, const qp::ProblemView<T>& p, const Options& opt,
                              int* iterations) {
  qp_->options().max_iterations = opt.max_qp_iterations;
  qp_->reset();
  const qp::ActiveState* ws = stored_working_set(slot, path, p, opt);
  if (ws != nullptr && p.m > 0) qp_->set_working_set(ws, p.m);
  const qp::Status st = qp_->solve(p);
  const qp::ResultView<T> r = qp_->result();
  *iterations += r.iterations;
  last_prox_ = r.prox_iterations;
  store_working_set(slot, path, p, st, r);
  return st;
}

template <typename T>
qp::Status HqpCore<T>::resolve_qp(int slot, LevelPath path, const qp::ProblemView<T>& p, const Options& opt,
                                  int* iterations) {
  qp_->options().max_iterations = opt.max_qp_iterations;
  const qp::Status st = qp_->solve_new_q(p);
  const qp::ResultView<T> r = qp_->result();
  *iterations += r.iterations;
  last_prox_ = r.prox_iterations;
  store_working_set(slot, path, p, st, r);
  return st;
}

template <typename T>
void HqpCore<T>::store_working_set(int slot, LevelPath path, const qp::ProblemView<T>& p, qp::Status st,
                                   const qp::ResultView<T>& r) {
  qp::ActiveState* ws = w_.ws + slot * w_.mi_max;
  if (st == qp::Status::kOptimal && r.active != nullptr) {
    // ws points into the capacity template's storage (never null; the analyzer cannot see
    // that through the size-erased workspace).
    // NOLINTNEXTLINE(clang-analyzer-core.NullDereference)
    for (int i = 0; i < p.m; ++i) ws[i] = r.active[i];
    w_.ws_m[slot] = p.m;
    w_.ws_n[slot] = p.n;
    w_.ws_path[slot] = path;
  } else {
    w_.ws_m[slot] = -1;
  }
}

template <typename T>
Status HqpCore<T>::solve(const StackView<T>& s, const Options& opt, Matrices m) {
  num_levels_ = 0;
  nx_ = 0;
  for (int i = 0; i < w_.nx_max; ++i) w_.x[i] = T(0);
  for (int p = 0; p < w_.nl_max; ++p) w_.levels[p] = LevelResult<T>{};
  reuse_ = m == Matrices::kUnchanged && geometry_reusable(s, opt);
  geometry_valid_ = false;  // until the cascade below has run on these matrices
  status_ = validate(s, reuse_);
  if (status_ != Status::kOptimal) {
    for (int p = 0; p < w_.nl_max; ++p) w_.levels[p].status = Status::kInvalidInput;
    return status_;
  }
  nx_ = s.nx;
  num_levels_ = s.num_levels;
  switch (opt.mode) {
    case Mode::kWeighted:
      status_ = solve_weighted(s, opt);
      break;
    case Mode::kNullspaceProjection:
      status_ = solve_nullspace(s, opt);
      break;
    case Mode::kHierarchical:
    default:
      status_ = solve_hierarchical(s, opt);
      geometry_valid_ = true;
      geo_nx_ = s.nx;
      geo_levels_ = s.num_levels;
      geo_rank_tol_ = tolerances(opt).rank;
      geo_z_identity_ = z_identity_;
      break;
  }
  // Never hand out a non-finite x. Every point the cascade accepts is checked, so this is a
  // last line of defence.
  if (!all_finite(w_.x, nx_)) {
    for (int i = 0; i < nx_; ++i) w_.x[i] = T(0);
    status_ = Status::kQpFailure;
    for (int p = 0; p < num_levels_; ++p) w_.levels[p].status = Status::kQpFailure;
  }
  finish_residuals(s);
  return status_;
}

template <typename T>
void HqpCore<T>::finish_residuals(const StackView<T>& s) {
  for (int p = 0; p < s.num_levels; ++p) {
    LevelResult<T>& L = w_.levels[p];
    T v2 = T(0);
    for (int i = s.eq_begin[p]; i < s.eq_begin[p + 1]; ++i) {
      const T wt = s.eq_weight ? s.eq_weight[i] : T(1);
      const T r = dot(s.A + i * s.lda, w_.x, nx_) - s.b[i];
      v2 += wt * r * r;
    }
    T w2 = T(0);
    for (int i = s.in_begin[p]; i < s.in_begin[p + 1]; ++i) {
      const T wt = s.in_weight ? s.in_weight[i] : T(1);
      const T v = signed_violation(dot(s.C + i * s.ldc, w_.x, nx_), s.lo[i], s.hi[i]);
      w2 += wt * v * v;
    }
    L.eq_residual_sq = v2;
    L.ineq_violation_sq = w2;
  }
}

template <typename T>
T HqpCore<T>::level_objective(const StackView<T>& s, int p, const T* x) const {
  T obj = T(0);
  for (int i = s.eq_begin[p]; i < s.eq_begin[p + 1]; ++i) {
    const T wt = s.eq_weight ? s.eq_weight[i] : T(1);
    const T r = dot(s.A + i * s.lda, x, nx_) - s.b[i];
    obj += wt * r * r;
  }
  for (int i = s.in_begin[p]; i < s.in_begin[p + 1]; ++i) {
    const T wt = s.in_weight ? s.in_weight[i] : T(1);
    const T v = signed_violation(dot(s.C + i * s.ldc, x, nx_), s.lo[i], s.hi[i]);
    obj += wt * v * v;
  }
  return obj;
}

template <typename T>
bool HqpCore<T>::higher_rows_met(const StackView<T>& s, int i0, const T* x, T tol_feas, T* g_out,
                                 const T* g_ref) const {
  for (int i = 0; i < i0; ++i) {
    if (w_.fixed[i] != RowState::kFree) continue;
    const T g = dot(s.C + i * s.ldc, x, nx_);
    if (g_out != nullptr) g_out[i] = g;
    const T lo = w_.elo[i];
    const T hi = w_.ehi[i];
    const T size = g_ref != nullptr ? T(1) + std::fabs(g_ref[i]) : T(1);
    // negated "within" tests: a NaN g fails them
    if ((!is_inf_hi(hi) && !(g <= hi + tol_feas * (size + std::fabs(hi)))) ||
        (!is_inf_lo(lo) && !(g >= lo - tol_feas * (size + std::fabs(lo)))))
      return false;
  }
  return true;
}

template <typename T>
bool HqpCore<T>::higher_equalities_kept(const StackView<T>& s, int e0, const T* x_new, T tol) const {
  const T* x = w_.x;
  T* delta = w_.delta;
  T dmax = T(0);
  for (int j = 0; j < nx_; ++j) {
    delta[j] = x_new[j] - x[j];
    dmax = std::fmax(dmax, std::fabs(delta[j]));
  }
  if (!finite(dmax)) return false;
  // A step this small cannot spill more than tol into any row through rounding in Z and x
  // (|a_j (x_new - x)| <~ n^1.5 eps |a_j| |x_new - x|_inf): the rows need not be evaluated.
  const T n = T(nx_);
  if (n * std::sqrt(n) * std::numeric_limits<T>::epsilon() * eq_norm_max_ * dmax <= tol) return true;
  for (int i = 0; i < e0; ++i) {
    if (s.eq_weight != nullptr && !(s.eq_weight[i] > T(0))) continue;  // counts in no level
    const T* a = s.A + i * s.lda;
    const T change = dot(a, delta, nx_);
    if (!(std::fabs(change) <= tol * (T(1) + std::fabs(s.b[i]) + std::fabs(dot(a, x, nx_))))) return false;
  }
  return true;
}

// The slack QP's active set is (almost always) right, but its x carries the QP's tolerances
// (proximal iterations on a semidefinite Hessian stop at a KKT residual, not at the exact
// point). On the active set the problem is an equality-constrained least-squares problem:
//   min |L d_y|^2 + sum_{active rows of this level} wi (C_i Z d - beta_i)^2
//   s.t. C_j Z d = beta_j for the active higher rows
// (inactive rows of this level have s_i = 0 at the optimum; active ones s_i = C_i Z d - beta_i).
// Solved exactly with the same rank-revealing LQ: constraints first, objective in their null
// space. The caller keeps whichever of the two candidates is feasible and better.
template <typename T>
bool HqpCore<T>::polish_slack_qp(const StackView<T>& s, const Level& lv, T tol_rank, const qp::ActiveState* active,
                                 const T* dq_in) {
  const int m = lv.m;
  const int r = lv.r;
  const int k = lv.k;
  const int nrows = lv.nrows;
  const int i0 = lv.i0;
  const int n = nx_;
  const int ld = w_.nx_max;
  if (active == nullptr) return false;
  polish_active_ = active;
  // objective rows: [L 0] (step 1's factor, kept in F with its scales and pivoting) and the
  // active rows of this level
  int no = 0;
  for (int i = 0; i < m; ++i) {
    const T* lrow = w_.F + (lv.e0 + i) * ld;
    const int last = i < r ? i : r - 1;
    T* g = w_.G + no * ld;
    for (int c = 0; c < k; ++c) g[c] = c <= last ? lrow[c] : T(0);
    w_.rhs2[no] = T(0);
    // step 1's scale of its row: sqrt(w) |a|
    w_.ref_scale[no] = w_.fscale[lv.e0 + w_.fperm[lv.e0 + i]];
    ++no;
  }
  int na = 0;
  // constraint rows go to the M buffer after the factor rows are consumed: use a separate
  // region (rows m.. of M are free: m + nrows <= me_max + mi_max).
  T* Mc = w_.M + m * ld;
  for (int qi = 0; qi < nrows; ++qi) {
    const qp::ActiveState a = active[qi];
    if (a == qp::ActiveState::kInactive) continue;
    const T beta = a == qp::ActiveState::kLower ? w_.l[qi] : w_.u[qi];
    const int i = w_.qp_row[qi];
    const T* cz = CZc() + i * ld;
    if (i >= i0) {
      const T sw = std::sqrt(s.in_weight ? s.in_weight[i] : T(1));
      T* g = w_.G + no * ld;
      for (int c = 0; c < k; ++c) g[c] = sw * cz[c];
      w_.rhs2[no] = sw * beta;
      w_.ref_scale[no] = sw * linalg::scaled_norm2(s.C + i * s.ldc, n);
      ++no;
    } else {
      T* row = Mc + na * ld;
      for (int c = 0; c < k; ++c) row[c] = cz[c];
      w_.rhs[m + na] = beta;
      w_.row_scale[m + na] = linalg::scaled_norm2(s.C + i * s.ldc, n);
      w_.act_row[na] = qi;
      ++na;
    }
  }
  // the QP's step, for the directions the active set leaves free (closest optimal point)
  T* dq = w_.xalt;  // scratch (k entries) until the final candidate is written
  for (int c = 0; c < k; ++c) {
    dq[c] = dq_in != nullptr ? dq_in[c] : T(0);
    w_.d[c] = T(0);
  }
  LqFactor<T> f1;
  f1.m = na;
  f1.k = k;
  f1.rank = 0;
  if (na > 0) {
    f1 = lq_factorize(Mc, na, k, ld, w_.row_scale + m, tol_rank, w_.tau, w_.perm + m, w_.lq_work);
    lq_least_squares(Mc, ld, w_.perm + m, f1, w_.rhs + m, w_.d, w_.lq_work);
    if (f1.rank > 0) {
      lq_apply_q_right(Mc, ld, w_.tau, f1, w_.G, no, ld);
      lq_apply_qt(Mc, ld, w_.tau, f1, dq);
    }
  }
  const int r1 = f1.rank;
  polish_f1_ = f1;  // the certificate below reuses the constraints' factor
  // objective in the null space of the constraints: columns r1..k-1
  for (int i = 0; i < no; ++i) {
    const T* g = w_.G + i * ld;
    w_.rhs2[i] -= dot(g, w_.d, r1);
    // The rank test is relative to the ORIGINAL row, as in step 1: a row (nearly) in the span
    // of the higher equalities has a tiny C Z, and measured against its own norm it would pass
    // as independent and be inverted (a 1e-16 row amplifies its target by 1e16, which wrecks
    // the higher levels through rounding).
    w_.row_scale[i] = w_.ref_scale[i];
  }
  if (k - r1 > 0 && no > 0) {
    T* Gf = w_.G + r1;
    const LqFactor<T> f2 = lq_factorize(Gf, no, k - r1, ld, w_.row_scale, tol_rank, w_.tau2, w_.perm2, w_.lq_work);
    T* d2 = w_.d + r1;
    T* dq2 = dq + r1;
    lq_apply_qt(Gf, ld, w_.tau2, f2, dq2);
    lq_least_squares(Gf, ld, w_.perm2, f2, w_.rhs2, d2, w_.lq_work);
    for (int c = f2.rank; c < k - r1; ++c) d2[c] = dq2[c];
    lq_apply_q(Gf, ld, w_.tau2, f2, d2);
  } else {
    for (int c = r1; c < k; ++c) w_.d[c] = dq[c];
  }
  if (na > 0) lq_apply_q(Mc, ld, w_.tau, f1, w_.d);
  for (int j = 0; j < n; ++j) w_.xalt[j] = w_.xc[j];
  add_basis_combination(w_.xalt, Zc(), n, ld, 0, k, w_.d);
  for (int j = 0; j < n; ++j)
    if (!finite(w_.xalt[j])) return false;
  return true;
}

// A lower bound of level p's objective over the freedom left: |v|^2 >= e2 (its least squares),
// and a row that cannot move there (|C_i Z| <= rank_tolerance |C_i|) keeps its violation at xc.
// A point that attains it is optimal (the closed form's argument); it decides the levels whose
// terms all vanish at the optimum, where a relative certificate compares rounding with rounding.
template <typename T>
T HqpCore<T>::objective_lower_bound(const StackView<T>& s, const Level& lv, T tol_rank) const {
  T lb = lv.e2;
  for (int i = lv.i0; i < lv.i1; ++i) {
    if (!negligible_in_freedom(CZc() + i * w_.nx_max, lv.k, w_.c_norm[i], tol_rank)) continue;
    const T v = signed_violation(w_.g[i], s.lo[i], s.hi[i]);
    lb += (s.in_weight ? s.in_weight[i] : T(1)) * v * v;
  }
  return lb;
}

// What rounding alone can leave of a level objective that is zero: sum over its rows of
// weight * (64 eps (|a||x| + |b|))^2.
template <typename T>
T HqpCore<T>::rounding_of_objective(const StackView<T>& s, int p, const T* x) const {
  const T e = T(64) * std::numeric_limits<T>::epsilon();
  T sum = T(0);
  for (int i = s.eq_begin[p]; i < s.eq_begin[p + 1]; ++i) {
    const T* a = s.A + i * s.lda;
    T t = std::fabs(s.b[i]);
    for (int j = 0; j < nx_; ++j) t += std::fabs(a[j] * x[j]);
    sum += (s.eq_weight ? s.eq_weight[i] : T(1)) * (e * t) * (e * t);
  }
  for (int i = s.in_begin[p]; i < s.in_begin[p + 1]; ++i) {
    const T* c = s.C + i * s.ldc;
    T t = T(0);
    if (!is_inf_hi(s.hi[i])) t = std::fabs(s.hi[i]);
    if (!is_inf_lo(s.lo[i])) t = std::fmax(t, std::fabs(s.lo[i]));
    for (int j = 0; j < nx_; ++j) t += std::fabs(c[j] * x[j]);
    sum += (s.in_weight ? s.in_weight[i] : T(1)) * (e * t) * (e * t);
  }
  return sum;
}

// KKT certificate of the polished point for the slack QP WITHOUT its Tikhonov term (the
// polish is exact for the QP's active set; this says whether that set is the right one). In
// null-space coordinates, with s_i the true violation of this level's row i at the point:
//   (L'L) d + sum_own wi s_i (C_i Z)' + sum_{active higher j} y_j (C_j Z)' = 0,
//   y_j >= 0 at an upper bound, <= 0 at a lower one (any sign for lo == hi).
// The y_j come from the polish's factor of the active higher rows (Pi M Q = [L11 0; L21 ~0]):
// Q' r splits into L11' (Pi y)_1 = -(Q' g0)_1 and the residual (Q' g0)_2. Returns the larger of
// the residual and the wrong-sign part, relative to the size of the terms.
template <typename T>
T HqpCore<T>::polish_certificate(const StackView<T>& s, const Level& lv, T reg) const {
  const int ld = w_.nx_max;
  const int ldq = w_.nq_max;
  const int k = lv.k;
  const T* d = w_.d;
  T* g0 = w_.tau2;  // scratch (k entries): the polish is done with its second factor
  T size = T(0);
  for (int a = 0; a < k; ++a) {
    const T* prow = w_.P + a * ldq;
    g0[a] = dot(prow, d, k) - reg * d[a];  // (L'L + reg I) d - reg d
  }
  size += linalg::scaled_norm2(g0, k);
  for (int i = lv.i0; i < lv.i1; ++i) {
    const T* cz = CZc() + i * ld;
    const T v = signed_violation(w_.g[i] + dot(cz, d, k), s.lo[i], s.hi[i]);
    if (v == T(0)) continue;
    const T ws = (s.in_weight ? s.in_weight[i] : T(1)) * v;
    for (int a = 0; a < k; ++a) g0[a] += ws * cz[a];
    size += std::fabs(ws) * linalg::scaled_norm2(cz, k);
  }
  const LqFactor<T>& f1 = polish_f1_;
  const int r1 = f1.rank;
  T wrong = T(0);
  if (r1 > 0) {
    const T* Mc = w_.M + lv.m * ld;
    lq_apply_qt(Mc, ld, w_.tau, f1, g0);
    T* u = w_.y;  // scratch (r1 <= k entries): multipliers of the pivoted rows
    for (int i = r1 - 1; i >= 0; --i) {
      T acc = -g0[i];
      for (int j = i + 1; j < r1; ++j) acc -= Mc[j * ld + i] * u[j];
      u[i] = acc / Mc[i * ld + i];
    }
    for (int i = 0; i < r1; ++i) {
      const T* row = Mc + i * ld;  // factored: its norm is the row's (Q orthogonal)
      const T term = std::fabs(u[i]) * linalg::scaled_norm2(row, i + 1);
      size += term;
      const qp::ActiveState st = polish_active_[w_.act_row[w_.perm[lv.m + i]]];
      if ((st == qp::ActiveState::kUpper && u[i] < T(0)) || (st == qp::ActiveState::kLower && u[i] > T(0)))
        wrong = std::fmax(wrong, term);
    }
  }
  const T resid = linalg::scaled_norm2(g0 + r1, k - r1);
  if (!(size > T(0))) return resid > T(0) ? T(1) : T(0);
  return std::fmax(resid, wrong) / size;
}

// ---------------------------------------------------------------------------------------------
// Hierarchical mode. Per level p, with x = x_{p-1} and Z (n x k) an orthonormal basis of the
// freedom the higher levels left (x_{p-1} + Z z keeps every higher level's equalities):
//  1. factor_equalities: rank-revealing LQ of M = W^1/2 A_p Z: M Q = Pi' [L 0], r = rank.
//     Rotate Z <- Z Q. Least squares: xc = x + Z[:, :r] y_ls, |v|^2 minimal.
//  2. try_closed_form: if xc meets every inequality (this level's hard, higher levels' with
//     their optimal slacks), it is optimal (|v|^2 minimal, |w|^2 = 0).
//  3. try_feasibility_qp: min 1/2|t|^2 over x = xc + Z[:, r:] t (keeps |v|^2 minimal) with all
//     inequalities hard. Feasible => optimal for the same reason. Its point is verified.
//  4. solve_slack_qp: in (d, s): min 1/2 |L d_y|^2 + 1/2 sum wi s_i^2, x = xc + Z d,
//     this level's rows lo <= C x - s <= hi, higher rows elo <= C x <= ehi. (The linear term
//     vanishes: the least-squares residual is orthogonal to range(L).) take_slack_answer
//     accepts only points that keep every higher row: a QP that stops early or fails leaves x
//     at x_{p-1}, which is optimal for every higher level.
//  5. update_effective_bounds, eliminate_level: Z <- Z[:, r:], then rows with slack != 0
//     become equalities (exact: every optimum of the level has C_i x = bound + s_i) and leave
//     the QPs of the lower levels.
// ---------------------------------------------------------------------------------------------
template <typename T>
Status HqpCore<T>::solve_hierarchical(const StackView<T>& s, const Options& opt) {
  const Tolerances tol = tolerances(opt);
  begin_cascade(s);
  Status overall = Status::kOptimal;
  for (int p = 0; p < s.num_levels; ++p) {
    LevelResult<T>& L = w_.levels[p];
    L.status = Status::kOptimal;
    Level lv;
    lv.p = p;
    lv.e0 = s.eq_begin[p];
    lv.e1 = s.eq_begin[p + 1];
    lv.i0 = s.in_begin[p];
    lv.i1 = s.in_begin[p + 1];
    lv.k = k_;
    lv.reuse = reuse_;
    const int off = z_off_;
    factor_equalities(s, tol, lv, L);
    if (!try_closed_form(s, tol, lv, L)) {
      collect_qp_rows(lv);
      if (!try_feasibility_qp(s, opt, tol, lv, L)) solve_slack_qp(s, opt, tol, lv, L);
    }
    if (L.status != Status::kOptimal && overall == Status::kOptimal) overall = L.status;
    const int newly_fixed = update_effective_bounds(s, tol, lv, L);
    eliminate_level(s, tol, lv, newly_fixed);
    L.fixed_rows = newly_fixed;
    L.nullspace_dim = k_;
    w_.geo[p] = LevelGeometry{lv.e0, lv.e1, lv.i0, lv.i1, off, lv.k, lv.r, z_off_, L.rank_deficient};
    if (p < kMaxTrackedLevels) last_path_[p] = L.path;
  }
  return overall;
}

template <typename T>
void HqpCore<T>::begin_cascade(const StackView<T>& s) {
  const int n = nx_;
  const int ld = w_.nx_max;
  k_ = n;
  z_off_ = 0;
  mi_total_ = s.total_in();
  for (int i = 0; i < mi_total_; ++i) {
    w_.fixed[i] = RowState::kFree;
    w_.elo[i] = s.lo[i];
    w_.ehi[i] = s.hi[i];
  }
  if (reuse_) {
    // Z is the last solve's (every level's columns in place). CZ over all of its columns is
    // formed once per matrices and kept through the reusing solves.
    z_identity_ = geo_z_identity_;
    if (!cz_full_) {
      for (int i = 0; i < mi_total_; ++i) project_row(s.C + i * s.ldc, w_.Z, n, n, ld, w_.CZ + i * ld, z_identity_);
      cz_full_ = true;
    }
    cz_cols_ = n;
    return;
  }
  set_identity(w_.Z, n, ld);
  z_identity_ = true;  // until the first level with rank > 0 rotates Z
  cz_full_ = false;
  // CZ, every inequality row in the current null-space coordinates (C_i Z), is formed only
  // when a level's QP reads it (ensure_cz): in a typical cascade only the first level, which
  // holds the inequalities, needs a QP, and carrying CZ through every lower level's rotation
  // of Z cost ~half of all reflector work (w_.c_norm, |C_i|, was filled by validate).
  cz_cols_ = -1;
}

// CZ_i = C_i Z over the first k columns: a fresh projection of each row (sparse rows, e.g.
// friction, cost only their nonzeros), instead of the reflectors of every level since.
template <typename T>
void HqpCore<T>::ensure_cz(const StackView<T>& s, int k) {
  if (cz_cols_ >= k) return;
  const int ld = w_.nx_max;
  for (int i = 0; i < mi_total_; ++i) {
    project_row(s.C + i * s.ldc, Zc(), nx_, k, ld, CZc() + i * ld, z_identity_);
  }
  cz_cols_ = k;
}

// Step 1: the level's equalities in the current null space; xc = their least-squares point.
template <typename T>
void HqpCore<T>::factor_equalities(const StackView<T>& s, const Tolerances& tol, Level& lv, LevelResult<T>& L) {
  const int n = nx_;
  const int ld = w_.nx_max;
  const int k = lv.k;
  const T* x = w_.x;
  if (lv.reuse) {
    reuse_equalities(s, lv, L);
    return;
  }
  T* F = w_.F + lv.e0 * ld;  // the level's factor, kept for the next solve
  T* fscale = w_.fscale + lv.e0;
  int m = 0;
  int nonzero_rows = 0;
  for (int i = lv.e0; i < lv.e1; ++i) {
    const T wt = s.eq_weight ? s.eq_weight[i] : T(1);
    const T sw = std::sqrt(wt);
    const T* a = s.A + i * s.lda;
    T* row = F + m * ld;
    project_row(a, Zc(), n, k, ld, row, z_identity_);
    for (int c = 0; c < k; ++c) row[c] *= sw;
    w_.rhs[m] = sw * (s.b[i] - dot(a, x, n));
    fscale[m] = sw * linalg::scaled_norm2(a, n);
    if (fscale[m] > T(0)) ++nonzero_rows;
    ++m;
  }
  int r = 0;
  for (int j = 0; j < n; ++j) w_.xc[j] = x[j];
  lv.e2 = T(0);
  for (int i = 0; i < m; ++i) lv.e2 += w_.rhs[i] * w_.rhs[i];  // no freedom used: |r|^2
  if (m > 0 && k > 0) {
    const LqFactor<T> f = lq_factorize(F, m, k, ld, fscale, tol.rank, w_.ftau + lv.e0, w_.fperm + lv.e0, w_.lq_work);
    r = f.rank;
    if (r > 0) {
      lq_apply_q_right(F, ld, w_.ftau + lv.e0, f, Zc(), n, ld);
      z_identity_ = false;
      cz_full_ = false;
      cz_cols_ = -1;  // Z rotated: CZ is formed again when a QP needs it
      // e2: the least |v|^2 over the freedom (a lower bound of the level's objective)
      lv.e2 = lq_least_squares(F, ld, w_.fperm + lv.e0, f, w_.rhs, w_.y, w_.lq_work);
      add_basis_combination(w_.xc, Zc(), n, ld, 0, r, w_.y);
    }
  }
  lv.m = m;
  lv.r = r;
  L.rank = r;
  L.rank_deficient = r < nonzero_rows;
}

// Step 1 on the last solve's factor (same matrices, same Z): the right-hand sides at the new
// x_{p-1} and the least-squares point from the stored L (a QR of L and a triangular solve).
template <typename T>
void HqpCore<T>::reuse_equalities(const StackView<T>& s, Level& lv, LevelResult<T>& L) {
  const int n = nx_;
  const int ld = w_.nx_max;
  const LevelGeometry& g = w_.geo[lv.p];
  const T* x = w_.x;
  const int m = lv.e1 - lv.e0;
  lv.e2 = T(0);
  for (int i = 0; i < m; ++i) {
    const int row = lv.e0 + i;
    const T sw = std::sqrt(s.eq_weight ? s.eq_weight[row] : T(1));
    w_.rhs[i] = sw * (s.b[row] - dot(s.A + row * s.lda, x, n));
    lv.e2 += w_.rhs[i] * w_.rhs[i];
  }
  for (int j = 0; j < n; ++j) w_.xc[j] = x[j];
  if (g.r > 0) {
    LqFactor<T> f;
    f.m = m;
    f.k = lv.k;
    f.rank = g.r;
    lv.e2 = lq_least_squares(w_.F + lv.e0 * ld, ld, w_.fperm + lv.e0, f, w_.rhs, w_.y, w_.lq_work);
    add_basis_combination(w_.xc, Zc(), n, ld, 0, g.r, w_.y);
  }
  lv.m = m;
  lv.r = g.r;
  L.rank = g.r;
  L.rank_deficient = g.rank_deficient;
}

// Step 2: xc is optimal if it meets every inequality. Evaluates C_i xc for every unfixed row
// < i1 either way (the QPs' bounds are shifted by it).
template <typename T>
bool HqpCore<T>::try_closed_form(const StackView<T>& s, const Tolerances& tol, Level& lv, LevelResult<T>& L) {
  const int n = nx_;
  bool all_met = true;
  for (int i = 0; i < lv.i1; ++i) {
    if (w_.fixed[i] != RowState::kFree) continue;
    const T g = dot(s.C + i * s.ldc, w_.xc, n);
    w_.g[i] = g;
    const T lo = i >= lv.i0 ? s.lo[i] : w_.elo[i];
    const T hi = i >= lv.i0 ? s.hi[i] : w_.ehi[i];
    if ((!is_inf_hi(hi) && g > hi + tol.feas * (T(1) + std::fabs(hi))) ||
        (!is_inf_lo(lo) && g < lo - tol.feas * (T(1) + std::fabs(lo)))) {
      all_met = false;
    }
  }
  if (!all_met && lv.k != 0) return false;
  for (int j = 0; j < n; ++j) w_.x[j] = w_.xc[j];
  L.path = lv.k == 0 ? LevelPath::kSkipped : LevelPath::kClosedForm;
  lv.g_of_x = w_.g;  // every unfixed row < i1 was evaluated at this x
  return true;
}

// Rows of the level QPs: every inequality row of levels <= p that is not an equality yet.
template <typename T>
void HqpCore<T>::collect_qp_rows(Level& lv) {
  int nrows = 0;
  for (int i = 0; i < lv.i1; ++i) {
    if (w_.fixed[i] != RowState::kFree) continue;
    w_.qp_row[nrows] = i;
    ++nrows;
  }
  lv.nrows = nrows;
}

// Step 3: feasibility QP in the least-squares solution set. Skipped (warm start) when this
// level needed the slack QP last cycle: the slack QP is exact on its own, the feasibility QP
// is only a shortcut, and proving it infeasible costs a full QP. Any outcome but a verified
// point sends the level on to the slack QP.
template <typename T>
bool HqpCore<T>::try_feasibility_qp(const StackView<T>& s, const Options& opt, const Tolerances& tol, Level& lv,
                                    LevelResult<T>& L) {
  const int n = nx_;
  const int ld = w_.nx_max;
  const int ldq = w_.nq_max;
  const int r = lv.r;
  const int nt = lv.k - r;
  const bool skip = opt.warm_start && lv.p < kMaxTrackedLevels && last_path_[lv.p] == LevelPath::kSlackQp;
  if (nt <= 0 || skip) return false;
  ensure_cz(s, lv.k);
  for (int a = 0; a < nt; ++a) {
    T* prow = w_.P + a * ldq;
    for (int b = 0; b < nt; ++b) prow[b] = T(0);
    prow[a] = T(1);
    w_.q[a] = T(0);
  }
  for (int qi = 0; qi < lv.nrows; ++qi) {
    const int i = w_.qp_row[qi];
    const T* cz = CZc() + i * ld + r;
    T* arow = w_.A + qi * ldq;
    // a row t cannot move is a zero row: feasible iff C_i xc already meets it
    const bool fixed_here = !z_identity_ && negligible_in_freedom(cz, nt, w_.c_norm[i], tol.rank);
    for (int a = 0; a < nt; ++a) arow[a] = fixed_here ? T(0) : cz[a];
    const T lo = i >= lv.i0 ? s.lo[i] : w_.elo[i];
    const T hi = i >= lv.i0 ? s.hi[i] : w_.ehi[i];
    w_.l[qi] = shifted(lo, w_.g[i]);
    w_.u[qi] = shifted(hi, w_.g[i]);
  }
  qp::ProblemView<T> pv;
  pv.n = nt;
  pv.m = lv.nrows;
  pv.P = w_.P;
  pv.ldp = ldq;
  pv.q = w_.q;
  pv.A = w_.A;
  pv.lda = ldq;
  pv.l = w_.l;
  pv.u = w_.u;
  // Warm: the stored active set re-checked first (its KKT conditions); the QP only if they fail
  const qp::ActiveState* ws = stored_working_set(feasibility_slot(lv.p), LevelPath::kFeasibilityQp, pv, opt);
  qp::Status st = qp::Status::kOptimal;
  const T* t = w_.d;
  if (ws == nullptr || !feasibility_from_working_set(pv, ws, tol)) {
    st = run_qp(feasibility_slot(lv.p), LevelPath::kFeasibilityQp, pv, opt, &L.iterations);
    L.prox_iterations += last_prox_;
    t = qp_->result().x;
  }
  L.qp_status = st;
  if (st != qp::Status::kOptimal || t == nullptr) return false;
  // Trust, but verify: the point must meet every row (this level's hard), or the level goes
  // on to the slack QP. Costs one dot product per row.
  for (int j = 0; j < n; ++j) w_.xalt[j] = w_.xc[j];
  add_basis_combination(w_.xalt, Zc(), n, ld, r, nt, t);
  if (!all_finite(w_.xalt, n) || !higher_equalities_kept(s, lv.e0, w_.xalt, T(10) * tol.feas)) return false;
  bool met = higher_rows_met(s, lv.i0, w_.xalt, T(10) * tol.feas, w_.gx);
  for (int i = lv.i0; i < lv.i1 && met; ++i) {
    const T g = dot(s.C + i * s.ldc, w_.xalt, n);
    w_.gx[i] = g;
    const T lo = s.lo[i];
    const T hi = s.hi[i];
    if ((!is_inf_hi(hi) && g > hi + T(10) * tol.feas * (T(1) + std::fabs(hi))) ||
        (!is_inf_lo(lo) && g < lo - T(10) * tol.feas * (T(1) + std::fabs(lo))))
      met = false;
  }
  if (!met) return false;
  for (int j = 0; j < n; ++j) w_.x[j] = w_.xalt[j];
  L.path = LevelPath::kFeasibilityQp;
  lv.g_of_x = w_.gx;  // every unfixed row < i1 was evaluated at this x
  return true;
}

// The feasibility QP min 1/2 |t|^2, l <= A t <= u on a stored working set W: its solution is
// the minimum-norm t with A_W t = beta_W (an LQ of the active rows), and t + A_W' y = 0 holds
// by construction. It is the QP's optimum when every row is within its bounds (to rounding)
// and y_i >= 0 at upper bounds, <= 0 at lower ones (any sign when l == u): the KKT conditions
// of a strictly convex QP. Any doubt (a row no longer bounded, rank loss, a wrong
// sign) returns false and the QP runs, warm-started from W.
template <typename T>
bool HqpCore<T>::feasibility_from_working_set(const qp::ProblemView<T>& p, const qp::ActiveState* ws,
                                              const Tolerances& tol) {
  const int nt = p.n;
  const int ld = w_.nx_max;
  T* t = w_.d;
  int na = 0;
  for (int qi = 0; qi < p.m; ++qi) {
    const qp::ActiveState a = ws[qi];
    if (a == qp::ActiveState::kInactive) continue;
    const bool lower = a == qp::ActiveState::kLower;
    const T beta = lower ? p.l[qi] : p.u[qi];
    if (is_inf_lo(beta) || is_inf_hi(beta)) return false;
    if (a == qp::ActiveState::kEquality && p.l[qi] != p.u[qi]) return false;
    const T* arow = p.A + qi * p.lda;
    T* row = w_.M + na * ld;
    for (int c = 0; c < nt; ++c) row[c] = arow[c];
    w_.rhs[na] = beta;
    w_.row_scale[na] = w_.c_norm[w_.qp_row[qi]];
    w_.act_row[na] = qi;
    ++na;
  }
  for (int c = 0; c < nt; ++c) t[c] = T(0);
  if (na > 0) {
    const LqFactor<T> f = lq_factorize(w_.M, na, nt, ld, w_.row_scale, tol.rank, w_.tau, w_.perm, w_.lq_work);
    lq_least_squares(w_.M, ld, w_.perm, f, w_.rhs, w_.y, w_.lq_work);
    // multipliers of the pivoted rows: L11' u = -(Q' t)_1 = -y (back substitution)
    T* u = w_.xalt;  // scratch (r entries)
    for (int i = f.rank - 1; i >= 0; --i) {
      T acc = -w_.y[i];
      for (int j = i + 1; j < f.rank; ++j) acc -= w_.M[j * ld + i] * u[j];
      u[i] = acc / w_.M[i * ld + i];
      const int qi = w_.act_row[w_.perm[i]];
      if (p.l[qi] == p.u[qi]) continue;
      const qp::ActiveState a = ws[qi];
      if (!((a == qp::ActiveState::kUpper && u[i] >= T(0)) || (a == qp::ActiveState::kLower && u[i] <= T(0))))
        return false;  // also NaN
    }
    for (int c = 0; c < f.rank; ++c) t[c] = w_.y[c];
    lq_apply_q(w_.M, ld, w_.tau, f, t);
  }
  // Rows met to rounding (or feas, if coarser): a row the QP would hold at its bound within its
  // own tolerance sends the level to the QP, not to a point violating it by that tolerance.
  const T ptol = std::fmin(tol.feas, T(1000) * std::numeric_limits<T>::epsilon());
  for (int qi = 0; qi < p.m; ++qi) {
    const T v = dot(p.A + qi * p.lda, t, nt);
    const T lo = p.l[qi];
    const T hi = p.u[qi];
    const T size = T(1) + std::fabs(v);
    if ((!is_inf_hi(hi) && !(v <= hi + ptol * (size + std::fabs(hi)))) ||
        (!is_inf_lo(lo) && !(v >= lo - ptol * (size + std::fabs(lo)))))
      return false;
  }
  return true;
}

// The slack QP on a stored working set: its exact polish (the QP's solution for that set has
// no component in the directions the set leaves free: the Tikhonov term holds them at 0),
// taken when it keeps the higher rows, is no worse than x_{p-1} and passes the certificate
// take_slack_answer requires of a polished point (KKT of the unregularized level problem, or
// its lower bound attained).
template <typename T>
bool HqpCore<T>::slack_from_working_set(const StackView<T>& s, const Options& opt, const Tolerances& tol,
                                        const Level& lv, const qp::ProblemView<T>& p, T reg, LevelResult<T>& L) {
  // Only on the matrices the set was found for (kUnchanged): with another stack's set (a
  // garbage warm start) the certificate alone has accepted a non-optimal polish (campaign
  // seed 1049255), which the cold path rejects by comparing with the QP's answer.
  if (!lv.reuse) return false;
  const qp::ActiveState* ws = stored_working_set(slack_slot(lv.p), LevelPath::kSlackQp, p, opt);
  if (ws == nullptr) return false;
  for (int qi = 0; qi < p.m; ++qi) {  // every active row at a finite bound it still has
    const qp::ActiveState a = ws[qi];
    if (a == qp::ActiveState::kInactive) continue;
    const T beta = a == qp::ActiveState::kLower ? p.l[qi] : p.u[qi];
    if (is_inf_lo(beta) || is_inf_hi(beta)) return false;
    if (a == qp::ActiveState::kEquality && p.l[qi] != p.u[qi]) return false;
  }
  if (!polish_slack_qp(s, lv, tol.rank, ws, nullptr)) return false;
  if (!higher_rows_met(s, lv.i0, w_.xalt, tol.feas, nullptr, w_.g) ||
      !higher_equalities_kept(s, lv.e0, w_.xalt, T(10) * tol.feas))
    return false;
  // x_{p-1} is a feasible point of the level problem: its optimum cannot be worse
  const T obj = level_objective(s, lv.p, w_.xalt);
  const T obj_prev = level_objective(s, lv.p, w_.x);
  if (!(obj <= obj_prev + T(opt.polish_acceptance) * (T(1) + obj_prev))) return false;
  if (!(polish_certificate(s, lv, reg) <= tol.cert ||
        obj <= objective_lower_bound(s, lv, tol.rank) * (T(1) + T(opt.polish_acceptance)) +
                   rounding_of_objective(s, lv.p, w_.xalt)))
    return false;
  for (int j = 0; j < nx_; ++j) w_.x[j] = w_.xalt[j];
  L.path = LevelPath::kSlackQp;
  L.qp_status = qp::Status::kOptimal;
  L.polished = true;
  L.status = Status::kOptimal;
  return true;
}

// Step 4, the QP: P = [L'L + reg I, 0; 0, diag(wi)] in (d, s); rows C_i Z d - s_i for this
// level, C_j Z d for the higher rows, bounds shifted by C xc. Returns the Tikhonov weight.
template <typename T>
T HqpCore<T>::build_slack_qp(const StackView<T>& s, const Tolerances& tol, const Level& lv, qp::ProblemView<T>& pv) {
  const int ld = w_.nx_max;
  const int ldq = w_.nq_max;
  const int k = lv.k;
  const int mc = lv.i1 - lv.i0;  // this level's rows (none of them fixed yet)
  const int nq = k + mc;
  ensure_cz(s, k);
  for (int a = 0; a < nq; ++a) {
    T* prow = w_.P + a * ldq;
    for (int b = 0; b < nq; ++b) prow[b] = T(0);
    w_.q[a] = T(0);
  }
  // L' L from the factor rows (row i of [L11; L21] has entries 0..min(i, r-1)).
  for (int i = 0; i < lv.m; ++i) {
    const T* lrow = w_.F + (lv.e0 + i) * ld;
    const int last = i < lv.r ? i : lv.r - 1;
    for (int a = 0; a <= last; ++a) {
      const T la = lrow[a];
      if (la == T(0)) continue;
      T* prow = w_.P + a * ldq;
      for (int b = 0; b <= last; ++b) prow[b] += la * lrow[b];
    }
  }
  T pmax = T(1);
  for (int a = 0; a < k; ++a) pmax = std::fmax(pmax, w_.P[a * ldq + a]);
  for (int j = 0; j < mc; ++j) {
    const T wt = s.in_weight ? s.in_weight[lv.i0 + j] : T(1);
    w_.P[(k + j) * ldq + (k + j)] = wt;
    pmax = std::fmax(pmax, wt);
  }
  // Tikhonov term on the null-space step: makes the QP positive definite (no proximal
  // iterations); the polish removes its bias exactly.
  const T reg = tol.reg * pmax;
  for (int a = 0; a < k; ++a) w_.P[a * ldq + a] += reg;
  for (int qi = 0; qi < lv.nrows; ++qi) {
    const int i = w_.qp_row[qi];
    const T* cz = CZc() + i * ld;
    T* arow = w_.A + qi * ldq;
    // a row d cannot move keeps its value: its slack (own row) takes the violation, a higher
    // row (met at x_{p-1}, and C_i xc = C_i x_{p-1} up to rounding) constrains nothing
    const bool fixed_here = !z_identity_ && negligible_in_freedom(cz, k, w_.c_norm[i], tol.rank);
    for (int a = 0; a < k; ++a) arow[a] = fixed_here ? T(0) : cz[a];
    for (int a = k; a < nq; ++a) arow[a] = T(0);
    if (i >= lv.i0) arow[k + (i - lv.i0)] = T(-1);
    const T lo = i >= lv.i0 ? s.lo[i] : w_.elo[i];
    const T hi = i >= lv.i0 ? s.hi[i] : w_.ehi[i];
    w_.l[qi] = shifted(lo, w_.g[i]);
    w_.u[qi] = shifted(hi, w_.g[i]);
    if (fixed_here && i < lv.i0) {
      if (w_.l[qi] > T(0)) w_.l[qi] = T(0);
      if (w_.u[qi] < T(0)) w_.u[qi] = T(0);
    }
  }
  pv.n = nq;
  pv.m = lv.nrows;
  pv.P = w_.P;
  pv.ldp = ldq;
  pv.q = w_.q;
  pv.A = w_.A;
  pv.lda = ldq;
  pv.l = w_.l;
  pv.u = w_.u;
  return reg;
}

// Step 4: the slack QP, and what its answer is allowed to become. An answer the polish does
// not make exact still carries the Tikhonov term's bias; when that bias is above
// slack_stationarity_tolerance the term is re-centred at the answer and the QP solved again
// (a proximal step, warm-started from the working set just stored), at most slack_refinements
// times. Only happens when the QP's active set was not the exact problem's.
template <typename T>
void HqpCore<T>::solve_slack_qp(const StackView<T>& s, const Options& opt, const Tolerances& tol, Level& lv,
                                LevelResult<T>& L) {
  const int ldq = w_.nq_max;
  qp::ProblemView<T> pv;
  T reg = build_slack_qp(s, tol, lv, pv);
  if (slack_from_working_set(s, opt, tol, lv, pv, reg, L)) return;
  qp::Status st = run_qp(slack_slot(lv.p), LevelPath::kSlackQp, pv, opt, &L.iterations);
  if (st == qp::Status::kInfeasible) {
    // Cannot be true (x_{p-1} with s = its violation is feasible by construction); it is
    // rounding of nearly dependent higher rows (float). Retry once with the higher rows'
    // bounds widened by 100x the feasibility tolerance and a stronger Tikhonov term (better
    // conditioned); the polish or the refinement removes the bias again, and the answer is
    // checked against the unwidened rows before it is taken.
    for (int a = 0; a < lv.k; ++a) w_.P[a * ldq + a] += T(1e4) * reg;
    reg += T(1e4) * reg;
    for (int qi = 0; qi < lv.nrows; ++qi) {
      if (w_.qp_row[qi] >= lv.i0) continue;
      if (!is_inf_lo(w_.l[qi])) w_.l[qi] -= T(100) * tol.feas * (T(1) + std::fabs(w_.l[qi]));
      if (!is_inf_hi(w_.u[qi])) w_.u[qi] += T(100) * tol.feas * (T(1) + std::fabs(w_.u[qi]));
    }
    st = run_qp(slack_slot(lv.p), LevelPath::kSlackQp, pv, opt, &L.iterations);
  }
  L.path = LevelPath::kSlackQp;
  const int rounds = opt.slack_refinements > 0 ? opt.slack_refinements : 0;
  for (int round = 0;; ++round) {
    L.prox_iterations += last_prox_;
    L.qp_status = st;
    if (take_slack_answer(s, opt, tol, lv, st, reg, round == rounds, L)) return;
    // proximal step: the Tikhonov term centred at this answer, (reg/2)|d - d_prev|^2; only q
    // changes, so the QP reuses its factorization and working set
    const T* d = qp_->result().x;
    for (int a = 0; a < lv.k; ++a) w_.q[a] = -reg * d[a];
    st = resolve_qp(slack_slot(lv.p), LevelPath::kSlackQp, pv, opt, &L.iterations);
  }
}

// Largest component of the Tikhonov term's gradient, reg (d - centre) = reg d + q on the null-
// space step: the stationarity residual of the unregularized slack QP at the answer, relative
// to that QP's own gradient terms of the same component, sum_b |H_ab d_b| + sum_i |A_ia y_i|
// with H = P without the term: measured against the term itself, a Tikhonov term that
// dominates the problem (tiny curvature) would pass as unbiased.
template <typename T>
T HqpCore<T>::tikhonov_bias(const T* d, T reg, int k, int nq, int nrows) const {
  const int ldq = w_.nq_max;
  const T* y = qp_->result().y;
  // componentwise: a direction whose terms are small (a row 1e-4 beside rows 1e2) must be as
  // stationary relative to its own terms; floor: 1e-12 of the largest component's terms
  T size_max = T(0);
  for (int a = 0; a < k; ++a) {  // the step's components (the slacks carry no term)
    const T* prow = w_.P + a * ldq;
    T mag = -reg * std::fabs(d[a]);  // the diagonal's share is the term's own
    for (int b = 0; b < nq; ++b) mag += std::fabs(prow[b] * d[b]);
    if (y != nullptr)
      for (int qi = 0; qi < nrows; ++qi) mag += std::fabs(w_.A[qi * ldq + a] * y[qi]);
    w_.tau2[a] = mag;  // scratch (k entries)
    size_max = std::fmax(size_max, mag);
  }
  const T floor = T(1e-12) * size_max;
  T worst = T(0);
  for (int a = 0; a < k; ++a) {
    const T b = std::fabs(reg * d[a] + w_.q[a]);
    if (b == T(0)) continue;
    const T sz = std::fmax(w_.tau2[a], floor);
    worst = sz > T(0) ? std::fmax(worst, b / sz) : T(1);
  }
  return worst;
}

// A point becomes x only if it keeps every higher level: finite, every higher inequality row
// within 10 feasibility_tolerance (1 + |bound| + |C_i xc|) of its effective bounds (the QP's
// own primal tolerance is relative to its bounds, which are shifted by C_i xc), every higher
// equality row's value kept to the same relative tolerance (true by construction, the point
// moves in Z, unless the step is so large that rounding spills over). In order:
//  - QP optimal: its exact polish (checked, not worse); else its own point, if checked and its
//    Tikhonov bias is below slack_stationarity_tolerance; else (false: refine) or, after the
//    last refinement, kInaccurate with the point if checked and better than x_{p-1};
//  - QP stopped (max iterations, inaccurate): its last point if checked and better for the
//    level than x_{p-1};
//  - otherwise, or if the checks fail: x_{p-1} (path kKeptPrevious).
// The level's status says which outcome it was; the whole stack reports the first such level.
template <typename T>
bool HqpCore<T>::take_slack_answer(const StackView<T>& s, const Options& opt, const Tolerances& tol, const Level& lv,
                                   qp::Status st, T reg, bool last_round, LevelResult<T>& L) {
  const int n = nx_;
  T* x = w_.x;
  const T* d = qp_->result().x;
  const bool optimal = st == qp::Status::kOptimal;
  const bool stopped = st == qp::Status::kMaxIterations || st == qp::Status::kInaccurate;
  Status outcome = Status::kQpFailure;
  if (optimal) outcome = Status::kOptimal;
  if (st == qp::Status::kMaxIterations) outcome = Status::kMaxIterations;
  if (st == qp::Status::kInaccurate) outcome = Status::kInaccurate;
  if ((optimal || stopped) && d != nullptr) {
    T* xq = w_.xqp;
    for (int j = 0; j < n; ++j) xq[j] = w_.xc[j];
    add_basis_combination(xq, Zc(), n, w_.nx_max, 0, lv.k, d);
    const T check = T(10) * tol.feas;
    // the QP's own point is checked only when it is needed (not when the polish is taken)
    auto usable = [&]() {
      return all_finite(xq, n) && higher_rows_met(s, lv.i0, xq, check, nullptr, w_.g) &&
             higher_equalities_kept(s, lv.e0, xq, check);
    };
    bool polish_taken = false;  // a checked polish, not certified: the last resort below
    if (optimal && all_finite(xq, n)) {
      // The polished point is exact for its active set and feasible; the QP's may gain up to
      // its primal tolerance by being slightly infeasible, hence the relative slack. It is the
      // level's optimum if that active set is the unregularized problem's (its certificate).
      if (polish_slack_qp(s, lv, tol.rank, qp_->result().active, d) &&
          higher_rows_met(s, lv.i0, w_.xalt, tol.feas, nullptr, w_.g) &&
          higher_equalities_kept(s, lv.e0, w_.xalt, check)) {
        const T obj_qp = level_objective(s, lv.p, xq);
        const T obj_pol = level_objective(s, lv.p, w_.xalt);
        if (obj_pol <= obj_qp + T(opt.polish_acceptance) * (T(1) + obj_qp)) {
          polish_taken = true;
          // optimal if its KKT certificate holds, or if it attains the level's lower bound
          // (to polish_acceptance relative, or to the rounding of the level's terms at x)
          if (polish_certificate(s, lv, reg) <= tol.cert ||
              obj_pol <= objective_lower_bound(s, lv, tol.rank) * (T(1) + T(opt.polish_acceptance)) +
                             rounding_of_objective(s, lv.p, w_.xalt)) {
            for (int j = 0; j < n; ++j) x[j] = w_.xalt[j];
            L.polished = true;
            L.status = Status::kOptimal;
            return true;
          }
        }
      }
      if (tikhonov_bias(d, reg, lv.k, lv.k + lv.i1 - lv.i0, lv.nrows) <= tol.bias && usable()) {
        for (int j = 0; j < n; ++j) x[j] = xq[j];
        L.status = Status::kOptimal;
        return true;
      }
      if (!last_round) return false;
      outcome = Status::kInaccurate;  // "optimal", but not certified or leaving a higher row
    }
    // not optimal: the better checked point, if it improves on x_{p-1}
    const T obj_prev = level_objective(s, lv.p, x);
    if (polish_taken && level_objective(s, lv.p, w_.xalt) < obj_prev) {
      for (int j = 0; j < n; ++j) x[j] = w_.xalt[j];
      L.polished = true;
      L.status = outcome;
      return true;
    }
    if (usable() && level_objective(s, lv.p, xq) < obj_prev) {
      for (int j = 0; j < n; ++j) x[j] = xq[j];
      L.status = outcome;
      return true;
    }
  }
  L.status = outcome;
  L.path = LevelPath::kKeptPrevious;  // x_{p-1}: optimal for every higher level, and finite
  return true;
}

// Step 5a: effective bounds of this level's rows for the lower levels (a row with a nonzero
// slack becomes an equality); every row's bounds widened to contain x (x was checked: moves of
// at most the check's tolerance) so the lower QPs stay feasible at z = 0.
template <typename T>
int HqpCore<T>::update_effective_bounds(const StackView<T>& s, const Tolerances& tol, const Level& lv,
                                        const LevelResult<T>& L) {
  const T* x = w_.x;
  int newly_fixed = 0;
  for (int i = 0; i < lv.i1; ++i) {
    if (w_.fixed[i] != RowState::kFree) continue;
    const T g = lv.g_of_x != nullptr ? lv.g_of_x[i] : dot(s.C + i * s.ldc, x, nx_);
    if (i >= lv.i0) {
      const T v = signed_violation(g, s.lo[i], s.hi[i]);
      const T bound = v > T(0) ? s.hi[i] : s.lo[i];
      if (v != T(0) && std::fabs(v) > tol.fix * (T(1) + std::fabs(bound)) && L.path != LevelPath::kSkipped) {
        w_.fixed[i] = RowState::kNewlyFixed;
        ++newly_fixed;
      }
    }
    if (!is_inf_lo(w_.elo[i]) && g < w_.elo[i]) w_.elo[i] = g;
    if (!is_inf_hi(w_.ehi[i]) && g > w_.ehi[i]) w_.ehi[i] = g;
  }
  return newly_fixed;
}

// Step 5b, 5c: the null space of this level's equalities, then of its newly fixed rows
// (C_i x = C_i x_p for all lower levels). The dropped columns stay in Z (z_off_ skips them):
// with unchanged matrices and the same fixed rows, the next solve finds them in place.
template <typename T>
void HqpCore<T>::eliminate_level(const StackView<T>& s, const Tolerances& tol, const Level& lv, int newly_fixed) {
  const int n = nx_;
  const int ld = w_.nx_max;
  bool same_fixed = lv.reuse;
  for (int i = lv.i0; i < lv.i1; ++i) {
    const bool fixed_now = w_.fixed[i] == RowState::kNewlyFixed;
    same_fixed = same_fixed && fixed_now == (w_.fixed_by[i] == lv.p);
    w_.fixed_by[i] = fixed_now ? lv.p : -1;
  }
  z_off_ += lv.r;
  k_ = lv.k - lv.r;
  if (same_fixed) {  // the last solve's elimination of these rows: already in Z and CZ
    z_off_ = w_.geo[lv.p].off_next;
    k_ = n - z_off_;
    cz_cols_ = k_;
  } else {
    reuse_ = false;                                  // the geometry below this level is not the last solve's any more
    cz_cols_ = cz_cols_ >= lv.k ? lv.k - lv.r : -1;  // C Z over the columns left, if it was
  }
  if (!same_fixed && newly_fixed > 0 && k_ > 0) {
    ensure_cz(s, k_);
    int mf = 0;
    for (int i = lv.i0; i < lv.i1; ++i) {
      if (w_.fixed[i] != RowState::kNewlyFixed) continue;
      const T* cz = CZc() + i * ld;
      T* row = w_.M + mf * ld;
      for (int c = 0; c < k_; ++c) row[c] = cz[c];
      w_.rhs[mf] = T(0);
      w_.row_scale[mf] = linalg::scaled_norm2(s.C + i * s.ldc, n);
      ++mf;
    }
    const LqFactor<T> f = lq_factorize(w_.M, mf, k_, ld, w_.row_scale, tol.rank, w_.tau, w_.perm, w_.lq_work);
    if (f.rank > 0) {
      lq_apply_q_right(w_.M, ld, w_.tau, f, Zc(), n, ld);
      lq_apply_q_right(w_.M, ld, w_.tau, f, CZc(), mi_total_, ld);  // formed just above: keep it
      z_identity_ = false;
      cz_full_ = false;
      z_off_ += f.rank;
      k_ -= f.rank;
      cz_cols_ = k_;
    }
  }
  for (int i = lv.i0; i < lv.i1; ++i)
    if (w_.fixed[i] == RowState::kNewlyFixed) w_.fixed[i] = RowState::kFixed;
}

// ---------------------------------------------------------------------------------------------
// Weighted mode: one QP in (x, s): min sum_p lw^p (1/2 |W^1/2 (A_p x - b_p)|^2 + 1/2 sum wi s^2)
// subject to lo <= C x - s <= hi for every inequality row.
// ---------------------------------------------------------------------------------------------
template <typename T>
Status HqpCore<T>::solve_weighted(const StackView<T>& s, const Options& opt) {
  const int n = nx_;
  const int ns = s.total_in();
  const int nq = n + ns;
  const int ldq = w_.nq_max;
  for (int a = 0; a < nq; ++a) {
    T* prow = w_.P + a * ldq;
    for (int b = 0; b < nq; ++b) prow[b] = T(0);
    w_.q[a] = T(0);
  }
  T lw = T(1);
  for (int p = 0; p < s.num_levels; ++p) {
    for (int i = s.eq_begin[p]; i < s.eq_begin[p + 1]; ++i) {
      const T wt = lw * (s.eq_weight ? s.eq_weight[i] : T(1));
      const T* a = s.A + i * s.lda;
      for (int r = 0; r < n; ++r) {
        if (a[r] == T(0)) continue;
        const T war = wt * a[r];
        T* prow = w_.P + r * ldq;
        for (int c = 0; c < n; ++c) prow[c] += war * a[c];
        w_.q[r] -= war * s.b[i];
      }
    }
    for (int i = s.in_begin[p]; i < s.in_begin[p + 1]; ++i) {
      const T wt = lw * (s.in_weight ? s.in_weight[i] : T(1));
      w_.P[(n + i) * ldq + (n + i)] = wt;
      T* arow = w_.A + i * ldq;
      const T* c = s.C + i * s.ldc;
      for (int j = 0; j < n; ++j) arow[j] = c[j];
      for (int j = n; j < nq; ++j) arow[j] = T(0);
      arow[n + i] = T(-1);
      w_.l[i] = is_inf_lo(s.lo[i]) ? T(-kInfinity) : s.lo[i];
      w_.u[i] = is_inf_hi(s.hi[i]) ? T(kInfinity) : s.hi[i];
    }
    lw *= T(opt.level_weight);
  }
  qp::ProblemView<T> pv;
  pv.n = nq;
  pv.m = ns;
  pv.P = w_.P;
  pv.ldp = ldq;
  pv.q = w_.q;
  pv.A = w_.A;
  pv.lda = ldq;
  pv.l = w_.l;
  pv.u = w_.u;
  int iters = 0;
  const qp::Status st = run_qp(weighted_slot(), LevelPath::kWeighted, pv, opt, &iters);
  // One soft QP, no priorities to protect: a stopped QP's last point is the answer, said so.
  Status result = Status::kQpFailure;
  if (st == qp::Status::kOptimal) result = Status::kOptimal;
  if (st == qp::Status::kMaxIterations) result = Status::kMaxIterations;
  if (st == qp::Status::kInaccurate) result = Status::kInaccurate;
  const T* xq = qp_->result().x;
  if (result != Status::kQpFailure && xq != nullptr && all_finite(xq, n)) {
    for (int j = 0; j < n; ++j) w_.x[j] = xq[j];
  } else {
    result = Status::kQpFailure;
  }
  for (int p = 0; p < s.num_levels; ++p) {
    LevelResult<T>& L = w_.levels[p];
    L.status = result;
    L.path = LevelPath::kWeighted;
    L.qp_status = st;
    L.iterations = p == 0 ? iters : 0;
  }
  return result;
}

// ---------------------------------------------------------------------------------------------
// Null-space projection (equality-only closed form): x_p = x_{p-1} + Z_{p-1} z_p with z_p the
// minimum-norm least-squares solution of A_p Z_{p-1} z = b_p - A_p x_{p-1}; Z_p = Z_{p-1} N_p.
// The same rank-revealing step as the hierarchical mode, without any inequality.
// ---------------------------------------------------------------------------------------------
template <typename T>
Status HqpCore<T>::solve_nullspace(const StackView<T>& s, const Options& opt) {
  const Tolerances tol = tolerances(opt);
  const int n = nx_;
  const int ld = w_.nx_max;
  T* Z = w_.Z;
  T* x = w_.x;
  set_identity(Z, n, ld);
  k_ = n;
  bool z_identity = true;  // until the first level with rank > 0 rotates Z
  for (int p = 0; p < s.num_levels; ++p) {
    LevelResult<T>& L = w_.levels[p];
    L.status = Status::kOptimal;
    L.path = LevelPath::kClosedForm;
    const int k = k_;
    int m = 0;
    int nonzero_rows = 0;
    for (int i = s.eq_begin[p]; i < s.eq_begin[p + 1]; ++i) {
      const T sw = std::sqrt(s.eq_weight ? s.eq_weight[i] : T(1));
      const T* a = s.A + i * s.lda;
      T* row = w_.M + m * ld;
      project_row(a, Z, n, k, ld, row, z_identity);
      for (int c = 0; c < k; ++c) row[c] *= sw;
      w_.rhs[m] = sw * (s.b[i] - dot(a, x, n));
      w_.row_scale[m] = sw * linalg::scaled_norm2(a, n);
      if (w_.row_scale[m] > T(0)) ++nonzero_rows;
      ++m;
    }
    int r = 0;
    if (m > 0 && k > 0) {
      const LqFactor<T> f = lq_factorize(w_.M, m, k, ld, w_.row_scale, tol.rank, w_.tau, w_.perm, w_.lq_work);
      r = f.rank;
      if (r > 0) {
        lq_apply_q_right(w_.M, ld, w_.tau, f, Z, n, ld);
        z_identity = false;
        lq_least_squares(w_.M, ld, w_.perm, f, w_.rhs, w_.y, w_.lq_work);
        add_basis_combination(x, Z, n, ld, 0, r, w_.y);
        drop_columns(Z, n, k, ld, r);
      }
    } else if (k == 0) {
      L.path = LevelPath::kSkipped;
    }
    k_ = k - r;
    L.rank = r;
    L.rank_deficient = r < nonzero_rows;
    L.nullspace_dim = k_;
  }
  return s.total_in() > 0 ? Status::kInequalitiesIgnored : Status::kOptimal;
}

template class HqpCore<float>;
template class HqpCore<double>;

}  // namespace hqpctl::hqp
