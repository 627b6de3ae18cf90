#include "core/hqp/hqp_core.h"

#include <cmath>
#include <cstring>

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
template <typename T>
bool row_sane(const T* a, int n) {
  const T lim = max_magnitude<T>();
  const T ss = dot(a, a, n);
  if (ss <= lim * lim) return true;
  for (int j = 0; j < n; ++j)
    if (!sane(a[j])) return false;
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

template <typename T>
struct Tolerances {
  T rank;
  T feas;
  T fix;
  T reg;  ///< slack-QP Tikhonov weight (relative)
};

template <typename T>
Tolerances<T> tolerances(const Options& opt) {
  Tolerances<T> t{T(opt.rank_tolerance), T(opt.feasibility_tolerance),
                  T(opt.slack_fix_tolerance), T(opt.slack_regularization)};
  if (sizeof(T) < sizeof(double)) {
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

}  // namespace

template <typename T>
void HqpCore<T>::forget_warm_start() {
  for (int i = 0; i <= 2 * w_.nl_max; ++i) {
    w_.ws_m[i] = -1;
    w_.ws_n[i] = -1;
    w_.ws_path[i] = 0;
  }
  for (int p = 0; p < kMaxTrackedLevels; ++p) last_path_[p] = LevelPath::kSkipped;
}

template <typename T>
int HqpCore<T>::total_iterations() const {
  int s = 0;
  for (int p = 0; p < num_levels_; ++p) s += w_.levels[p].iterations;
  return s;
}

template <typename T>
Status HqpCore<T>::validate(const StackView<T>& s) const {
  if (s.nx < 1 || s.nx > w_.nx_max || s.num_levels < 0 || s.num_levels > w_.nl_max)
    return Status::kInvalidInput;
  if (s.num_levels == 0) return Status::kOptimal;
  if (s.eq_begin == nullptr || s.in_begin == nullptr) return Status::kInvalidInput;
  if (s.eq_begin[0] != 0 || s.in_begin[0] != 0) return Status::kInvalidInput;
  for (int p = 0; p < s.num_levels; ++p) {
    if (s.eq_begin[p + 1] < s.eq_begin[p] || s.in_begin[p + 1] < s.in_begin[p])
      return Status::kInvalidInput;
  }
  const int me = s.total_eq();
  const int mi = s.total_in();
  if (me > w_.me_max || mi > w_.mi_max) return Status::kInvalidInput;
  if ((me > 0 && (s.A == nullptr || s.b == nullptr || s.lda < s.nx)) ||
      (mi > 0 && (s.C == nullptr || s.lo == nullptr || s.hi == nullptr || s.ldc < s.nx)))
    return Status::kInvalidInput;
  for (int i = 0; i < me; ++i) {
    if (!row_sane(s.A + i * s.lda, s.nx)) return Status::kInvalidInput;
    if (!sane(s.b[i])) return Status::kInvalidInput;
    if (s.eq_weight != nullptr && !(finite(s.eq_weight[i]) && s.eq_weight[i] >= T(0)))
      return Status::kInvalidInput;
  }
  for (int i = 0; i < mi; ++i) {
    if (!row_sane(s.C + i * s.ldc, s.nx)) return Status::kInvalidInput;
    const T lo = s.lo[i];
    const T hi = s.hi[i];
    if (std::isnan(lo) || std::isnan(hi)) return Status::kInvalidInput;
    if ((!is_inf_lo(lo) && !sane(lo)) || (!is_inf_hi(hi) && !sane(hi)))
      return Status::kInvalidInput;
    if (lo >= T(kInfinity) || hi <= T(-kInfinity) || lo > hi) return Status::kInvalidInput;
    if (s.in_weight != nullptr && !(finite(s.in_weight[i]) && s.in_weight[i] > T(0)))
      return Status::kInvalidInput;
  }
  return Status::kOptimal;
}

template <typename T>
qp::Status HqpCore<T>::run_qp(int slot, int path, const qp::ProblemView<T>& p,
                              const Options& opt, int* iterations) {
  qp_->options().max_iterations = opt.max_qp_iterations;
  qp_->reset();
  qp::ActiveState* ws = w_.ws + slot * w_.mi_max;
  if (opt.warm_start && w_.ws_m[slot] == p.m && w_.ws_n[slot] == p.n &&
      w_.ws_path[slot] == path && p.m > 0) {
    qp_->set_working_set(ws, p.m);
  }
  const qp::Status st = qp_->solve(p);
  const qp::ResultView<T> r = qp_->result();
  *iterations += r.iterations;
  last_prox_ = r.prox_iterations;
  if (st == qp::Status::kOptimal && r.active != nullptr) {
    for (int i = 0; i < p.m; ++i) ws[i] = r.active[i];
    w_.ws_m[slot] = p.m;
    w_.ws_n[slot] = p.n;
    w_.ws_path[slot] = static_cast<std::uint8_t>(path);
  } else {
    w_.ws_m[slot] = -1;
  }
  return st;
}

template <typename T>
Status HqpCore<T>::solve(const StackView<T>& s, const Options& opt) {
  num_levels_ = 0;
  nx_ = 0;
  for (int i = 0; i < w_.nx_max; ++i) w_.x[i] = T(0);
  for (int p = 0; p < w_.nl_max; ++p) w_.levels[p] = LevelResult<T>{};
  status_ = validate(s);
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
      break;
  }
  // Never hand out a non-finite x (a QP that failed numerically could leave one).
  for (int j = 0; j < nx_; ++j) {
    if (!finite(w_.x[j])) {
      for (int i = 0; i < nx_; ++i) w_.x[i] = T(0);
      status_ = Status::kQpFailure;
      break;
    }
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
bool HqpCore<T>::higher_rows_met(const StackView<T>& s, int i0, const T* x, T tol_feas,
                                 T* g_out) const {
  for (int i = 0; i < i0; ++i) {
    if (w_.fixed[i]) continue;
    const T g = dot(s.C + i * s.ldc, x, nx_);
    if (g_out != nullptr) g_out[i] = g;
    const T lo = w_.elo[i];
    const T hi = w_.ehi[i];
    if ((!is_inf_hi(hi) && g > hi + tol_feas * (T(1) + std::fabs(hi))) ||
        (!is_inf_lo(lo) && g < lo - tol_feas * (T(1) + std::fabs(lo))))
      return false;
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
bool HqpCore<T>::polish_slack_qp(const StackView<T>& s, int m, int r, int k, int nrows, int i0,
                                 T tol_rank) {
  const int n = nx_;
  const int ld = w_.nx_max;
  const qp::ResultView<T> res = qp_->result();
  if (res.active == nullptr) return false;
  // objective rows: [L 0] and the active rows of this level
  int no = 0;
  for (int i = 0; i < m; ++i) {
    const T* lrow = w_.M + i * ld;
    const int last = i < r ? i : r - 1;
    T* g = w_.G + no * ld;
    for (int c = 0; c < k; ++c) g[c] = c <= last ? lrow[c] : T(0);
    w_.rhs2[no] = T(0);
    ++no;
  }
  int na = 0;
  // constraint rows go to the M buffer after the factor rows are consumed: use a separate
  // region (rows m.. of M are free: m + nrows <= me_max + mi_max).
  T* Mc = w_.M + m * ld;
  for (int qi = 0; qi < nrows; ++qi) {
    const qp::ActiveState a = res.active[qi];
    if (a == qp::ActiveState::kInactive) continue;
    const T beta = a == qp::ActiveState::kLower ? w_.l[qi] : w_.u[qi];
    const int i = w_.qp_row[qi];
    const T* cz = w_.CZ + i * ld;
    if (i >= i0) {
      const T sw = std::sqrt(s.in_weight ? s.in_weight[i] : T(1));
      T* g = w_.G + no * ld;
      for (int c = 0; c < k; ++c) g[c] = sw * cz[c];
      w_.rhs2[no] = sw * beta;
      ++no;
    } else {
      T* row = Mc + na * ld;
      for (int c = 0; c < k; ++c) row[c] = cz[c];
      w_.rhs[m + na] = beta;
      w_.row_scale[m + na] = linalg::scaled_norm2(s.C + i * s.ldc, n);
      ++na;
    }
  }
  // the QP's step, for the directions the active set leaves free (closest optimal point)
  T* dq = w_.xalt;  // scratch (k entries) until the final candidate is written
  for (int c = 0; c < k; ++c) {
    dq[c] = res.x[c];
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
  // objective in the null space of the constraints: columns r1..k-1
  for (int i = 0; i < no; ++i) {
    const T* g = w_.G + i * ld;
    w_.rhs2[i] -= dot(g, w_.d, r1);
    w_.row_scale[i] = linalg::scaled_norm2(g, k);
  }
  if (k - r1 > 0 && no > 0) {
    T* Gf = w_.G + r1;
    const LqFactor<T> f2 =
        lq_factorize(Gf, no, k - r1, ld, w_.row_scale, tol_rank, w_.tau2, w_.perm2, w_.lq_work);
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
  add_basis_combination(w_.xalt, w_.Z, n, ld, 0, k, w_.d);
  for (int j = 0; j < n; ++j)
    if (!finite(w_.xalt[j])) return false;
  return true;
}

// ---------------------------------------------------------------------------------------------
// Hierarchical mode. Per level p, with x = x_{p-1} and Z (n x k) an orthonormal basis of the
// freedom the higher levels left (x_{p-1} + Z z keeps every higher level optimal):
//  1. Rank-revealing LQ of M = W^1/2 A_p Z: M Q = Pi' [L 0], r = rank. Rotate Z <- Z Q.
//     Least squares: xc = x + Z[:, :r] y_ls, |v|^2 minimal = e2.
//  2. Closed form: if xc meets every inequality (this level's hard, higher levels' with their
//     optimal slacks), it is optimal (|v|^2 = e2 is the lower bound, |w|^2 = 0).
//  3. Feasibility QP: min 1/2|t|^2 over x = xc + Z[:, r:] t (keeps |v|^2 = e2) with all
//     inequalities hard. Feasible => optimal for the same reason.
//  4. Slack QP in (d, s): min 1/2 |L d_y|^2 + 1/2 sum wi s_i^2, x = xc + Z d,
//     this level's rows lo <= C x - s <= hi, higher rows elo <= C x <= ehi. (The linear term
//     vanishes: the least-squares residual is orthogonal to range(L).)
//  5. Z <- Z[:, r:], then rows with slack != 0 become equalities (exact: every optimum of the
//     level has C_i x = bound + s_i) and leave the QPs of the lower levels.
// ---------------------------------------------------------------------------------------------
template <typename T>
Status HqpCore<T>::solve_hierarchical(const StackView<T>& s, const Options& opt) {
  const Tolerances<T> tol = tolerances<T>(opt);
  const int n = nx_;
  const int ld = w_.nx_max;
  const int ldq = w_.nq_max;
  T* Z = w_.Z;
  T* x = w_.x;
  set_identity(Z, n, ld);
  k_ = n;
  bool z_identity = true;  // until the first level with rank > 0 rotates Z
  const int mi_total = s.total_in();
  // CZ holds every inequality row in the current null-space coordinates, C_i Z, updated with
  // the same reflectors as Z (r k per row and level instead of a fresh n k projection).
  T* CZ = w_.CZ;
  for (int i = 0; i < mi_total; ++i) {
    w_.fixed[i] = 0;
    w_.elo[i] = s.lo[i];
    w_.ehi[i] = s.hi[i];
    const T* c = s.C + i * s.ldc;
    for (int j = 0; j < n; ++j) CZ[i * ld + j] = c[j];
  }
  Status overall = Status::kOptimal;

  for (int p = 0; p < s.num_levels; ++p) {
    LevelResult<T>& L = w_.levels[p];
    L.status = Status::kOptimal;
    const int e0 = s.eq_begin[p];
    const int e1 = s.eq_begin[p + 1];
    const int i0 = s.in_begin[p];
    const int i1 = s.in_begin[p + 1];
    const int k = k_;

    // ---- 1. equalities: rank-revealing LQ in the current null space
    int m = 0;
    int nonzero_rows = 0;
    for (int i = e0; i < e1; ++i) {
      const T wt = s.eq_weight ? s.eq_weight[i] : T(1);
      const T sw = std::sqrt(wt);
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
    T e2 = T(0);
    for (int j = 0; j < n; ++j) w_.xc[j] = x[j];
    if (m > 0 && k > 0) {
      const LqFactor<T> f =
          lq_factorize(w_.M, m, k, ld, w_.row_scale, tol.rank, w_.tau, w_.perm, w_.lq_work);
      r = f.rank;
      if (r > 0) {
        lq_apply_q_right(w_.M, ld, w_.tau, f, Z, n, ld);
        lq_apply_q_right(w_.M, ld, w_.tau, f, CZ, mi_total, ld);
        z_identity = false;
      }
      e2 = lq_least_squares(w_.M, ld, w_.perm, f, w_.rhs, w_.y, w_.lq_work);
      if (r > 0) add_basis_combination(w_.xc, Z, n, ld, 0, r, w_.y);
    }
    L.rank = r;
    L.rank_deficient = r < nonzero_rows;
    (void)e2;

    // ---- 2. closed form: does xc meet every inequality?
    bool all_met = true;
    for (int i = 0; i < i1; ++i) {
      if (w_.fixed[i]) continue;
      const T g = dot(s.C + i * s.ldc, w_.xc, n);
      w_.g[i] = g;
      const T lo = i >= i0 ? s.lo[i] : w_.elo[i];
      const T hi = i >= i0 ? s.hi[i] : w_.ehi[i];
      if ((!is_inf_hi(hi) && g > hi + tol.feas * (T(1) + std::fabs(hi))) ||
          (!is_inf_lo(lo) && g < lo - tol.feas * (T(1) + std::fabs(lo)))) {
        all_met = false;
      }
    }

    bool done = false;
    // C_i x of the level's final x for 5a when a check already computed it (closed form: the
    // loop above, over every non-fixed row < i1; feasibility QP: its verification)
    const T* g_of_x = nullptr;
    if (all_met || k == 0) {
      for (int j = 0; j < n; ++j) x[j] = w_.xc[j];
      L.path = k == 0 ? LevelPath::kSkipped : LevelPath::kClosedForm;
      done = true;
      g_of_x = w_.g;
    }

    int nrows = 0;
    if (!done) {
      // rows of the level QPs: every inequality row of levels <= p that is not an equality yet
      for (int i = 0; i < i1; ++i) {
        if (w_.fixed[i]) continue;
        w_.qp_row[nrows] = i;
        ++nrows;
      }
    }

    // ---- 3. feasibility QP in the least-squares solution set. Skipped (warm start) when this
    //      level needed the slack QP last cycle: the slack QP is exact on its own, the
    //      feasibility QP is only a shortcut, and proving it infeasible costs a full QP.
    const int nt = k - r;
    const bool skip_feasibility =
        opt.warm_start && p < kMaxTrackedLevels && last_path_[p] == LevelPath::kSlackQp;
    if (!done && nt > 0 && !skip_feasibility) {
      for (int a = 0; a < nt; ++a) {
        T* prow = w_.P + a * ldq;
        for (int b = 0; b < nt; ++b) prow[b] = T(0);
        prow[a] = T(1);
        w_.q[a] = T(0);
      }
      for (int qi = 0; qi < nrows; ++qi) {
        const int i = w_.qp_row[qi];
        const T* cz = CZ + i * ld + r;
        T* arow = w_.A + qi * ldq;
        for (int a = 0; a < nt; ++a) arow[a] = cz[a];
        const T lo = i >= i0 ? s.lo[i] : w_.elo[i];
        const T hi = i >= i0 ? s.hi[i] : w_.ehi[i];
        w_.l[qi] = shifted(lo, w_.g[i]);
        w_.u[qi] = shifted(hi, w_.g[i]);
      }
      qp::ProblemView<T> pv;
      pv.n = nt;
      pv.m = nrows;
      pv.P = w_.P;
      pv.ldp = ldq;
      pv.q = w_.q;
      pv.A = w_.A;
      pv.lda = ldq;
      pv.l = w_.l;
      pv.u = w_.u;
      const qp::Status st = run_qp(2 * p, 2, pv, opt, &L.iterations);
      L.prox_iterations += last_prox_;
      L.qp_status = st;
      if (st == qp::Status::kOptimal) {
        // Trust, but verify: the point must meet every row (this level's hard), or the
        // level goes on to the slack QP. Costs one dot product per row.
        const T* t = qp_->result().x;
        for (int j = 0; j < n; ++j) w_.xalt[j] = w_.xc[j];
        add_basis_combination(w_.xalt, Z, n, ld, r, nt, t);
        bool met = higher_rows_met(s, i0, w_.xalt, T(10) * tol.feas, w_.gx);
        for (int i = i0; i < i1 && met; ++i) {
          const T g = dot(s.C + i * s.ldc, w_.xalt, n);
          w_.gx[i] = g;
          const T lo = s.lo[i];
          const T hi = s.hi[i];
          if ((!is_inf_hi(hi) && g > hi + T(10) * tol.feas * (T(1) + std::fabs(hi))) ||
              (!is_inf_lo(lo) && g < lo - T(10) * tol.feas * (T(1) + std::fabs(lo))))
            met = false;
        }
        if (met) {
          for (int j = 0; j < n; ++j) x[j] = w_.xalt[j];
          L.path = LevelPath::kFeasibilityQp;
          done = true;
          g_of_x = w_.gx;  // every non-fixed row < i1 was evaluated at this x
        }
      }
    }

    // ---- 4. slack QP
    if (!done) {
      const int mc = i1 - i0;  // this level's rows (none of them fixed yet)
      const int nq = k + mc;
      for (int a = 0; a < nq; ++a) {
        T* prow = w_.P + a * ldq;
        for (int b = 0; b < nq; ++b) prow[b] = T(0);
        w_.q[a] = T(0);
      }
      // L' L from the factor rows (row i of [L11; L21] has entries 0..min(i, r-1)).
      for (int i = 0; i < m; ++i) {
        const T* lrow = w_.M + i * ld;
        const int last = i < r ? i : r - 1;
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
        const T wt = s.in_weight ? s.in_weight[i0 + j] : T(1);
        w_.P[(k + j) * ldq + (k + j)] = wt;
        pmax = std::fmax(pmax, wt);
      }
      // Tikhonov term on the null-space step: makes the QP positive definite (no proximal
      // iterations); the polish below removes its bias exactly.
      const T reg = tol.reg * pmax;
      for (int a = 0; a < k; ++a) w_.P[a * ldq + a] += reg;
      for (int qi = 0; qi < nrows; ++qi) {
        const int i = w_.qp_row[qi];
        const T* cz = CZ + i * ld;
        T* arow = w_.A + qi * ldq;
        for (int a = 0; a < k; ++a) arow[a] = cz[a];
        for (int a = k; a < nq; ++a) arow[a] = T(0);
        if (i >= i0) arow[k + (i - i0)] = T(-1);
        const T lo = i >= i0 ? s.lo[i] : w_.elo[i];
        const T hi = i >= i0 ? s.hi[i] : w_.ehi[i];
        w_.l[qi] = shifted(lo, w_.g[i]);
        w_.u[qi] = shifted(hi, w_.g[i]);
      }
      qp::ProblemView<T> pv;
      pv.n = nq;
      pv.m = nrows;
      pv.P = w_.P;
      pv.ldp = ldq;
      pv.q = w_.q;
      pv.A = w_.A;
      pv.lda = ldq;
      pv.l = w_.l;
      pv.u = w_.u;
      qp::Status st = run_qp(2 * p + 1, 3, pv, opt, &L.iterations);
      if (st == qp::Status::kInfeasible) {
        // Cannot be true (d = 0, s = violation is feasible by construction); it is rounding of
        // nearly dependent higher rows (float). Retry once with the higher rows' bounds widened
        // by 100x the feasibility tolerance and a stronger Tikhonov term (better conditioned);
        // the polish below removes the bias again.
        for (int a = 0; a < k; ++a) w_.P[a * ldq + a] += T(1e4) * reg;
        for (int qi = 0; qi < nrows; ++qi) {
          if (w_.qp_row[qi] >= i0) continue;
          if (!is_inf_lo(w_.l[qi])) w_.l[qi] -= T(100) * tol.feas * (T(1) + std::fabs(w_.l[qi]));
          if (!is_inf_hi(w_.u[qi])) w_.u[qi] += T(100) * tol.feas * (T(1) + std::fabs(w_.u[qi]));
        }
        st = run_qp(2 * p + 1, 3, pv, opt, &L.iterations);
      }
      L.prox_iterations += last_prox_;
      L.qp_status = st;
      L.path = LevelPath::kSlackQp;
      if (st == qp::Status::kOptimal || st == qp::Status::kMaxIterations) {
        const T* d = qp_->result().x;
        for (int j = 0; j < n; ++j) x[j] = w_.xc[j];
        add_basis_combination(x, Z, n, ld, 0, k, d);
        if (st == qp::Status::kMaxIterations) L.status = Status::kMaxIterations;
        // The polished point is exact for its active set and feasible; the QP's may gain up
        // to its primal tolerance by being slightly infeasible, hence the relative slack.
        if (st == qp::Status::kOptimal && polish_slack_qp(s, m, r, k, nrows, i0, tol.rank) &&
            higher_rows_met(s, i0, w_.xalt, tol.feas)) {
          const T obj_qp = level_objective(s, p, x);
          const T obj_pol = level_objective(s, p, w_.xalt);
          if (obj_pol <= obj_qp + T(opt.polish_acceptance) * (T(1) + obj_qp)) {
            for (int j = 0; j < n; ++j) x[j] = w_.xalt[j];
            L.polished = true;
          }
        }
      } else {
        // keep x_{p-1}: still optimal for every higher level, and finite
        L.status = Status::kQpFailure;
      }
      if (L.status != Status::kOptimal && overall == Status::kOptimal) overall = L.status;
    }

    // ---- 5a. effective bounds of this level's rows for the lower levels; widen every row's
    //      bounds to contain x (rounding-level moves) so the lower QPs stay feasible at z = 0.
    int newly_fixed = 0;
    for (int i = 0; i < i1; ++i) {
      if (w_.fixed[i]) continue;
      const T g = g_of_x != nullptr ? g_of_x[i] : dot(s.C + i * s.ldc, x, n);
      if (i >= i0) {
        const T v = signed_violation(g, s.lo[i], s.hi[i]);
        const T bound = v > T(0) ? s.hi[i] : s.lo[i];
        if (v != T(0) && std::fabs(v) > tol.fix * (T(1) + std::fabs(bound)) && L.path != LevelPath::kSkipped) {
          w_.fixed[i] = 2;  // new equality, eliminated below
          ++newly_fixed;
        }
      }
      if (!is_inf_lo(w_.elo[i]) && g < w_.elo[i]) w_.elo[i] = g;
      if (!is_inf_hi(w_.ehi[i]) && g > w_.ehi[i]) w_.ehi[i] = g;
    }

    // ---- 5b. null space of this level's equalities
    drop_columns(Z, n, k, ld, r);
    drop_columns(CZ, mi_total, k, ld, r);
    k_ = k - r;

    // ---- 5c. rows whose slack is nonzero: equalities C_i x = C_i x_p for all lower levels
    if (newly_fixed > 0 && k_ > 0) {
      int mf = 0;
      for (int i = i0; i < i1; ++i) {
        if (w_.fixed[i] != 2) continue;
        const T* cz = CZ + i * ld;
        T* row = w_.M + mf * ld;
        for (int c = 0; c < k_; ++c) row[c] = cz[c];
        w_.rhs[mf] = T(0);
        w_.row_scale[mf] = linalg::scaled_norm2(s.C + i * s.ldc, n);
        ++mf;
      }
      const LqFactor<T> f =
          lq_factorize(w_.M, mf, k_, ld, w_.row_scale, tol.rank, w_.tau, w_.perm, w_.lq_work);
      if (f.rank > 0) {
        lq_apply_q_right(w_.M, ld, w_.tau, f, Z, n, ld);
        lq_apply_q_right(w_.M, ld, w_.tau, f, CZ, mi_total, ld);
        z_identity = false;
        drop_columns(Z, n, k_, ld, f.rank);
        drop_columns(CZ, mi_total, k_, ld, f.rank);
        k_ -= f.rank;
      }
    }
    for (int i = i0; i < i1; ++i)
      if (w_.fixed[i] == 2) w_.fixed[i] = 1;
    L.fixed_rows = newly_fixed;
    L.nullspace_dim = k_;
    if (p < kMaxTrackedLevels) last_path_[p] = L.path;
  }
  return overall;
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
  const qp::Status st = run_qp(2 * w_.nl_max, 4, pv, opt, &iters);
  Status result = Status::kOptimal;
  if (st == qp::Status::kOptimal || st == qp::Status::kMaxIterations) {
    const T* xq = qp_->result().x;
    for (int j = 0; j < n; ++j) w_.x[j] = xq[j];
    if (st == qp::Status::kMaxIterations) result = Status::kMaxIterations;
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
  const Tolerances<T> tol = tolerances<T>(opt);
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
      const LqFactor<T> f =
          lq_factorize(w_.M, m, k, ld, w_.row_scale, tol.rank, w_.tau, w_.perm, w_.lq_work);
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
