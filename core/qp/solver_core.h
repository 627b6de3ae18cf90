#pragma once
// The algorithm, size-erased: one compiled copy per scalar (explicit instantiation for float
// and double in solver_core.cpp). Goldfarb-Idnani dual active set with proximal-point outer
// iterations for semidefinite P; see README.md.
#include "core/qp/options.h"
#include "core/qp/problem.h"
#include "core/qp/result.h"
#include "core/qp/status.h"
#include "core/qp/workspace.h"

#include <limits>

// x86-64 Linux hosts built with GCC (optimized builds): solve() runs a second, AVX2-compiled
// copy of the algorithm when the CPU has AVX2 (runtime check, bit-identical results; see
// solver_core_avx2.cpp). Nothing of it exists on the Cortex-M targets, with other compilers, in
// unoptimized builds, or with HQPCTL_QP_NO_HOST_SIMD defined.
#if defined(__x86_64__) && defined(__linux__) && defined(__GNUC__) && !defined(__clang__) && defined(__OPTIMIZE__) && \
    !defined(HQPCTL_QP_NO_HOST_SIMD)
#define HQPCTL_QP_HOST_SIMD 1
#else
#define HQPCTL_QP_HOST_SIMD 0
#endif

namespace hqpctl::qp {

/// Host SIMD dispatch (see above). set_host_simd(false) forces the baseline copy (tests, A/B
/// benchmarks; not synchronized: call it while no solve runs). host_simd_active(): the AVX2
/// copy is in use. No-ops returning false where HQPCTL_QP_HOST_SIMD is 0.
void set_host_simd(bool enabled);
bool host_simd_active();

/// What changed since the previous solve on the same solver instance.
enum class Matrices : std::uint8_t {
  kChanged = 0,    ///< P and/or A may differ: refactor, re-add the previous working set
  kUnchanged = 1,  ///< caller guarantees P, A, n, m are bit-identical to the previous solve:
                   ///< reuse the factorization of the previous working set (fast warm start)
};

template <typename T>
class SolverCore {
 public:
  /// Out of line (solver_core.cpp): its member set-up is compiled once per scalar, not into
  /// every capacity's Solver<T, N, M> constructor.
  explicit SolverCore(const Workspace<T>& ws);

  Status solve(const ProblemView<T>& p, const Options& opt, Matrices matrices);

  /// Forget the working set and the factorization (next solve is cold).
  void reset();

  /// Explicit warm start: the rows marked kLower/kUpper/kEquality form the initial working
  /// set of the next solve (dependent rows are skipped). active has m entries.
  void set_working_set(const ActiveState* active, int m);

  /// Working set guessed from a primal point: rows within tol of a finite bound.
  void set_working_set_from_point(const ProblemView<T>& p, const T* x, T tol);

  ResultView<T> result() const;

 private:
  Workspace<T> w_;
  // persistent state between solves
  int n_ = 0;
  int m_ = 0;
  int k_ = 0;                        ///< working-set size
  bool factor_valid_ = false;        ///< J, R valid for (P [+ rho I], A) of the last solve
  bool prox_ = false;                ///< last factorization was of P + rho I
  bool have_x_ = false;              ///< w_.x_out holds the previous solution (proximal centre start)
  bool pending_ws_ = false;          ///< set_working_set() called: use ws_row list on next solve
  bool s_fresh_ = false;             ///< w_.s == A x for the current x (skip recomputing it)
  bool uniform_prox_ = false;        ///< proximal weights rho * max(1, max P_ii) for every column
  bool solve_jacobi_again_ = false;  ///< inside the safety net's third solve
  // last result
  Status status_ = Status::kNotSolved;
  int iterations_ = 0;
  int prox_iterations_ = 0;
  T objective_ = T(0);
  KktResiduals<T> kkt_;

  // --- algorithm pieces (solver_core.cpp) ---
  /// Tolerances in the solver's scalar (Options are double; see solve()).
  struct Tols {
    T primal = T(0);  ///< relative: violation <= primal (|b_i| + sum_j |a_ij x_j|)
    T cert = T(0);    ///< Farkas certificate: |A'y| <= cert * (size of its terms)
    T dual = T(0);
    T dep = T(0);
    T stat = T(0);
    T r_tiny = T(0);
    T pivot_rel = T(0);  ///< Cholesky pivot test, relative to the pivot's diagonal
  };
  Options tols_for_{};  ///< the Options tols_ was derived from (compared bytewise)
  Tols tols_{};
  bool tols_set_ = false;
  // The algorithm's members take the instruction-set copy I as a template argument: 0 the
  // baseline, 1 the AVX2 copy of x86-64 hosts (solver_core_avx2.cpp; see HQPCTL_QP_HOST_SIMD).
  template <int I>
  Status solve_impl(const ProblemView<T>& p, const Options& opt, Matrices matrices);
  T gscale_ = T(0);  ///< finalize: max_i |P x|_i + |q_i| (certificate_tight's reference)
  bool certificate_tight(const ProblemView<T>& p, const Tols& t) const;
  /// Relative KKT residuals of the last finalize() (upper bounds, see README "Statuses").
  bool accepted(const Tols& t) const;
  // infeasibility certificate of the last kInfeasible: the violated row, its side, and
  // r = R^-1 J1' n_p of the k_ members at detection (in w_.r)
  int infeas_row_ = -1;
  int infeas_sign_ = 0;
  void ensure_scales(const ProblemView<T>& p);
  bool scales_valid_ = false;  ///< dv, er, amax, pmax, acol are those of the current P, A
  T multiplier_size(const ProblemView<T>& p, T zx) const;
  T natural_size(const T* v, int n) const;
  static T noise_eps(int n);  ///< c n eps, the rounding allowance (solver_core_impl.h)
  T grad_floor(const ProblemView<T>& p, int i) const;
  void multiplier_noise();
  T aug_mu_ = T(0);  ///< > 0: the factor is of P + mu A_E'A_E (equality_augmentation)
  template <typename Cholesky>
  bool equality_augmentation(const ProblemView<T>& p, const Tols& t, Cholesky& cholesky);
  bool convexified_ = false;  ///< P not PSD: proximal weights raised until P + D is definite
  int boost_ = 0;             ///< how far (100^boost_, or Gershgorin past kMaxBoost)
  template <typename Weights, typename Cholesky>
  bool convexify(const ProblemView<T>& p, const Tols& t, double rho_d, Weights& weights, Cholesky& cholesky);
  template <int I>
  bool negative_curvature(const ProblemView<T>& p);
  template <int I>
  Status escape_along_direction(const ProblemView<T>& p, T cap, bool need_row);
  bool face_definite_ = false;  ///< negative_curvature: every pivot of Z'PZ above its threshold
  int flat_col_ = -1;           ///< negative_curvature: the first flat pivot of Z'PZ (-1: none)
  template <int I>
  bool face_newton(const ProblemView<T>& p);
  template <int I>
  bool flat_face_step(const ProblemView<T>& p);
  template <int I>
  bool extrapolate_step(const ProblemView<T>& p);
  template <int I>
  void face_direction(int col);
  int n_implied_ = 0;         ///< rows marked kImplied in ws_pos (reset when a member drops)
  int n_eq_rows_ = 0;         ///< rows with l == u (validate, every solve)
  int n_zero_rows_ = 0;       ///< rows with a_i = 0 (check_matrices_and_row_norms, per P and A)
  int budget_ = 0;            ///< the one step budget of this solve (all paths, see README)
  int budget_override_ = -1;  ///< >= 0: the remaining budget, for the safety net's re-solves
  bool implied_reset_ = false;
  int blocking_member(const Tols& t, T norm_p, T& t1) const;       // add_row's ratio test
  T gap_scale(const ProblemView<T>& p, int pr, T b, T gsc) const;  // add_row: a dependent row's gap scale
  template <int I>
  T representation_error(const ProblemView<T>& p, int pr, int sign);
  template <int I>
  bool farkas_certificate(const ProblemView<T>& p, int row, int sign, const Tols& t);
  void write_farkas(const ProblemView<T>& p);
  template <int I>
  void relative_residuals(const ProblemView<T>& p, const T* px, const T* aty);
  Status validate(const ProblemView<T>& p);      // sizes, pointers, q, bounds; counts n_eq_rows_
  bool p_finite(const ProblemView<T>& p) const;  // only after a failed factorization
  template <int I>
  Status check_matrices_and_row_norms(const ProblemView<T>& p);  // finite A; |a_i|
  template <int I>
  Status factorize(const ProblemView<T>& p, const Options& opt, const Tols& t, int prox_level);
  template <int I>
  void readd_working_set(const ProblemView<T>& p, int old_k, const Tols& t);
  template <int I>
  T collapse_d2();
  template <int I>
  bool add_to_working_set(int row, int sign, bool eq);
  template <int I>
  void drop_from_working_set(int pos);
  template <int I>
  void normal_times_J(const ProblemView<T>& p, int row, int sign);  // d = J' n
  template <int I>
  T row_dot(const ProblemView<T>& p, int row, const T* v) const;  // a_row' v
  template <int I>
  void recompute_primal_dual(const ProblemView<T>& p, const T* q_eff, bool with_x = true);
  template <int I>
  void recompute_x(const T* v, const T* c);
  template <int I>
  void refine_kkt(const ProblemView<T>& p, const T* q_eff);
  template <int I>
  bool drop_negative_multipliers(const ProblemView<T>& p, const T* q_eff, T tol);
  template <int I>
  Status run_active_set(const ProblemView<T>& p, const T* q_eff, const Tols& t, int budget);
  template <int I, typename Violated>
  int full_pricing_pass(const ProblemView<T>& p, Violated& violated, int* cand, int& ncand, int& sign);
  template <int I>
  Status add_row(const ProblemView<T>& p, const Tols& t, int pr, int sign, int budget);
  bool unbounded_direction(const ProblemView<T>& p, const T* dir) const;
  void derive_tolerances(const Options& opt);
  template <int I>
  Status prepare(const ProblemView<T>& p, const Options& opt, bool reuse);
  template <int I>
  Status refine(const ProblemView<T>& p, const T* qv);
  template <int I>
  Status subproblem(const ProblemView<T>& p, const T* qv, bool defer);
  T prox_residual(const ProblemView<T>& p);
  template <int I>
  bool reduce_prox_weights(const ProblemView<T>& p, const Options& opt, int& level);
  template <int I>
  Status run_proximal(const ProblemView<T>& p, const Options& opt, bool start_from_x, int budget);
  template <int I>
  void polish(const ProblemView<T>& p, const T* q_eff);
  template <int I>
  void safety_net(const ProblemView<T>& p, const Options& opt);
  template <int I>
  void finalize(const ProblemView<T>& p, Status st);
  void write_zero_result(int n, int m, Status st);
  T bound_of(const ProblemView<T>& p, int row, int sign) const;
};

extern template class SolverCore<float>;
extern template class SolverCore<double>;

}  // namespace hqpctl::qp
