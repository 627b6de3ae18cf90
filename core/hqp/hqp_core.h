#pragma once
// The cascade, size-erased: one compiled copy per scalar (explicit instantiation for float and
// double in hqp_core.cpp). See README.md for the derivation of the level QPs.
#include "core/common/assert.h"
#include "core/hqp/level_result.h"
#include "core/hqp/options.h"
#include "core/hqp/qp_backend.h"
#include "core/hqp/rank_revealing_lq.h"
#include "core/hqp/stack_view.h"
#include "core/hqp/status.h"
#include "core/hqp/workspace.h"
#include "core/qp/problem.h"

namespace hqpctl::hqp {

/// Whether the stack's matrices (A, C, weights, layout) changed since the previous solve
/// (core/qp's enum: the same promise, for a stack).
using Matrices = qp::Matrices;

template <typename T>
class HqpCore {
 public:
  HqpCore(const Workspace<T>& w, QpBackend<T>* qp) : w_(w), qp_(qp) { forget_warm_start(); }

  /// Solves the stack in opt.mode. x() has s.nx entries afterwards (finite, also on errors).
  /// m = kUnchanged (trusted): A, C, the weights, nx and the layout equal the previous solve's;
  /// every level's factor and Z are reused (hierarchical mode, when the last solve ran it).
  Status solve(const StackView<T>& s, const Options& opt, Matrices m = Matrices::kChanged);

  /// Drops the stored working sets (next solve is cold).
  void forget_warm_start();

  /// The QP the levels call from the next solve on (never null).
  void set_qp_backend(QpBackend<T>* qp) { qp_ = qp; }

  const T* x() const { return w_.x; }
  /// p in [0, capacity): levels past num_levels() hold a reset result.
  const LevelResult<T>& level(int p) const {
    HQPCTL_ASSERT(p >= 0 && p < w_.nl_max);
    return w_.levels[p];
  }
  int num_levels() const { return num_levels_; }
  Status status() const { return status_; }
  int total_iterations() const;

 private:
  /// Tolerances of one solve: the options, raised to what the scalar resolves.
  struct Tolerances {
    T rank;  ///< rank decision: relative norm of a row outside the span
    T feas;  ///< a row is met when violated by at most feas (1 + |bound|)
    T fix;   ///< a slack above fix (1 + |bound|) makes its row an equality below its level
    T reg;   ///< slack-QP Tikhonov weight (relative)
    T bias;  ///< largest accepted relative Tikhonov bias of an unpolished slack-QP answer
    T cert;  ///< largest accepted relative KKT residual of a polished slack-QP answer
  };
  /// One level of the cascade in progress (hierarchical mode).
  struct Level {
    int p = 0;                  ///< level index
    int e0 = 0, e1 = 0;         ///< its equality rows [e0, e1)
    int i0 = 0, i1 = 0;         ///< its inequality rows [i0, i1); rows < i0 are the higher levels'
    int k = 0;                  ///< columns of Z on entry (the freedom the higher levels left)
    int m = 0;                  ///< equality rows factored
    int r = 0;                  ///< their rank in that freedom
    int nrows = 0;              ///< rows of the level QPs (the unfixed inequality rows < i1)
    T e2 = T(0);                ///< least |v|^2 over the freedom (its least-squares residual)
    bool reuse = false;         ///< the last solve's factor and Z are valid for this level
    const T* g_of_x = nullptr;  ///< C_i x of the final x, when the check that accepted it has it
  };

  static Tolerances tolerances(const Options& opt);
  /// kOptimal if the stack is valid input; records |C_i| (w_.c_norm) and max |A_i| on the way.
  /// matrices_known: A, C and the weights are the last solve's (kUnchanged, trusted): only
  /// the layout and b, lo, hi are checked; |C_i| and max |A_i| are kept.
  Status validate(const StackView<T>& s, bool matrices_known);
  /// Whether the last solve's geometry (factors, Z, fixed rows) fits this stack and options.
  bool geometry_reusable(const StackView<T>& s, const Options& opt) const;
  Status solve_hierarchical(const StackView<T>& s, const Options& opt);
  Status solve_weighted(const StackView<T>& s, const Options& opt);
  Status solve_nullspace(const StackView<T>& s, const Options& opt);

  // Hierarchical mode, one function per step of a level (hqp_core.cpp has the derivation).
  void begin_cascade(const StackView<T>& s);
  /// CZ (every inequality row) in the first k columns of the current Z, if it is not.
  void ensure_cz(const StackView<T>& s, int k);
  void factor_equalities(const StackView<T>& s, const Tolerances& tol, Level& lv, LevelResult<T>& L);
  /// factor_equalities with the stored factor: only the right-hand sides and xc.
  void reuse_equalities(const StackView<T>& s, Level& lv, LevelResult<T>& L);
  bool try_closed_form(const StackView<T>& s, const Tolerances& tol, Level& lv, LevelResult<T>& L);
  void collect_qp_rows(Level& lv);
  bool try_feasibility_qp(const StackView<T>& s, const Options& opt, const Tolerances& tol, Level& lv,
                          LevelResult<T>& L);
  void solve_slack_qp(const StackView<T>& s, const Options& opt, const Tolerances& tol, Level& lv, LevelResult<T>& L);
  T build_slack_qp(const StackView<T>& s, const Tolerances& tol, const Level& lv, qp::ProblemView<T>& pv);
  /// Takes the slack QP's answer as x, or keeps x_{p-1}; false: refine it first (not on the
  /// last round).
  bool take_slack_answer(const StackView<T>& s, const Options& opt, const Tolerances& tol, const Level& lv,
                         qp::Status st, T reg, bool last_round, LevelResult<T>& L);
  T tikhonov_bias(const T* d, T reg, int k, int nq, int nrows) const;
  int update_effective_bounds(const StackView<T>& s, const Tolerances& tol, const Level& lv, const LevelResult<T>& L);
  void eliminate_level(const StackView<T>& s, const Tolerances& tol, const Level& lv, int newly_fixed);
  /// The current freedom Z[:, z_off_:] and C Z over it (row i at CZc() + i * nx_max).
  T* Zc() const { return w_.Z + z_off_; }
  T* CZc() const { return w_.CZ + z_off_; }

  /// QP solve with per-slot warm start (slot: feasibility_slot, slack_slot, weighted_slot).
  qp::Status run_qp(int slot, LevelPath path, const qp::ProblemView<T>& p, const Options& opt, int* iterations);
  /// The same QP again with only q changed (refinement): factorization and working set reused.
  qp::Status resolve_qp(int slot, LevelPath path, const qp::ProblemView<T>& p, const Options& opt, int* iterations);
  void store_working_set(int slot, LevelPath path, const qp::ProblemView<T>& p, qp::Status st,
                         const qp::ResultView<T>& r);
  static int feasibility_slot(int p) { return 2 * p; }
  static int slack_slot(int p) { return 2 * p + 1; }
  int weighted_slot() const { return 2 * w_.nl_max; }
  /// Exact re-solve of the slack QP on an active set (the QP's final one, or the stored one;
  /// equality-constrained least squares by two rank-revealing LQs); directions it leaves free
  /// take dq (null: 0). Writes the candidate to w_.xalt. False if unusable.
  bool polish_slack_qp(const StackView<T>& s, const Level& lv, T tol_rank, const qp::ActiveState* active, const T* dq);
  /// The level QPs' stored working set for slot if it belongs to this QP (rows, variables,
  /// path) and warm start is on, else null.
  const qp::ActiveState* stored_working_set(int slot, LevelPath path, const qp::ProblemView<T>& p,
                                            const Options& opt) const;
  /// Feasibility QP without the QP: the minimum-norm point on the stored active rows, written
  /// to w_.d, if it meets the QP's KKT conditions (every row within its bounds, multiplier
  /// signs). False: run the QP.
  bool feasibility_from_working_set(const qp::ProblemView<T>& p, const qp::ActiveState* ws, const Tolerances& tol);
  /// Slack QP without the QP: the polish on the stored active set, taken as x when it passes
  /// the checks and the certificate of take_slack_answer. False: run the QP.
  bool slack_from_working_set(const StackView<T>& s, const Options& opt, const Tolerances& tol, const Level& lv,
                              const qp::ProblemView<T>& p, T reg, LevelResult<T>& L);
  /// e2 + the violation of this level's rows that cannot move in the freedom: a lower bound.
  T objective_lower_bound(const StackView<T>& s, const Level& lv, T tol_rank) const;
  T rounding_of_objective(const StackView<T>& s, int p, const T* x) const;
  /// Relative KKT residual of the polished point for the unregularized slack QP (0 = exact).
  T polish_certificate(const StackView<T>& s, const Level& lv, T reg) const;
  /// Level objective |v|^2 + |w|^2 of level p at x.
  T level_objective(const StackView<T>& s, int p, const T* x) const;
  /// Whether every unfixed higher row (< i0) is within its effective bounds at x, to
  /// tol_feas (1 + |bound|), or tol_feas (1 + |bound| + |g_ref_i|) with g_ref (C_i xc). NaN
  /// fails. g_out: C_i x per row (complete only if met).
  bool higher_rows_met(const StackView<T>& s, int i0, const T* x, T tol_feas, T* g_out = nullptr,
                       const T* g_ref = nullptr) const;
  /// Whether moving from x to x_new keeps every weighted higher equality row (< e0):
  /// |a_j (x_new - x)| <= tol (1 + |b_j| + |a_j x|). True by construction (x_new - x lies in
  /// Z); it fails when a QP's step is so large that rounding in Z spills into those rows.
  bool higher_equalities_kept(const StackView<T>& s, int e0, const T* x_new, T tol) const;
  void finish_residuals(const StackView<T>& s);

  Workspace<T> w_;
  QpBackend<T>* qp_;
  int nx_ = 0;
  int k_ = 0;      ///< columns of Z (dimension of the remaining freedom)
  int z_off_ = 0;  ///< first column of the remaining freedom in w_.Z (k_ = nx_ - z_off_)
  /// The geometry of the last hierarchical solve (w_.geo, w_.F, w_.fixed_by, Z) is valid for
  /// its matrices; geo_* are what it was computed for.
  bool geometry_valid_ = false;
  int geo_nx_ = 0;
  int geo_levels_ = 0;
  T geo_rank_tol_ = T(0);
  bool geo_z_identity_ = true;
  bool cz_full_ = false;    ///< CZ = C Z over all columns of the final Z (reuse solves set it)
  bool reuse_ = false;      ///< this solve reuses the geometry (until a level's fixed rows differ)
  int mi_total_ = 0;        ///< inequality rows of the stack being solved
  bool z_identity_ = true;  ///< Z is still I (no level has rotated it yet)
  /// CZ = C Z holds for the first cz_cols_ columns of the current Z (-1: stale). CZ is formed
  /// when a QP needs it (ensure_cz), not carried through every level's rotation of Z.
  int cz_cols_ = -1;
  LqFactor<T> polish_f1_;                           ///< the last polish's factor of its active higher rows
  const qp::ActiveState* polish_active_ = nullptr;  ///< the active set the last polish used
  T eq_norm_max_ = T(0);                            ///< largest |A_i| of the stack (validate)
  int num_levels_ = 0;
  int last_prox_ = 0;
  static constexpr int kMaxTrackedLevels = 32;  ///< levels whose last path is remembered
  LevelPath last_path_[kMaxTrackedLevels] = {};
  Status status_ = Status::kNotSolved;
};

extern template class HqpCore<float>;
extern template class HqpCore<double>;

}  // namespace hqpctl::hqp
