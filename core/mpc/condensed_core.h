#pragma once
// The condensed linear MPC, size-erased: one compiled copy per scalar (explicit instantiation
// for float and double in condensed_core.cpp). build() turns a ModelView into the QP
//     min 1/2 z'Hz + q(theta)'z   s.t.   l(theta) <= A z <= u(theta),   theta = (x0, u_prev)
// whose matrices do not depend on theta; solve() shifts the bounds (and, in the input form, q)
// for the measured state and calls core/qp, warm-started. Derivations: README.md.
#include <cstdint>

#include "core/mpc/condensed_workspace.h"
#include "core/mpc/model_view.h"
#include "core/mpc/options.h"
#include "core/mpc/qp_engine.h"
#include "core/mpc/status.h"

namespace hqpctl::mpc {

/// What a QP row constrains.
enum class RowKind : std::uint8_t {
  kInput = 0,       ///< u_lo <= u_k,i <= u_hi
  kRate = 1,        ///< du_lo <= u_k,i - u_{k-1},i <= du_hi
  kStateHard = 2,   ///< x_lo <= x_k,j <= x_hi
  kStateLower = 3,  ///< x_k,j + s_j >= x_lo (soft)
  kStateUpper = 4,  ///< x_k,j - s_j <= x_hi (soft)
  kSlack = 5,       ///< s_j >= 0
};

/// Row tag: group << 28 | stage << 16 | component << 3 | kind, groups 0 inputs, 1 rates,
/// 2 states, 3 slacks. Rows are laid out in increasing tag order, so the receding-horizon
/// shift (stage k+1 -> k) is one merge pass over the previous and the new rows.
inline constexpr int kMaxTaggedStage = 4095;
inline constexpr int kMaxTaggedComponent = 8191;
inline constexpr int row_group(RowKind kind) {
  return kind == RowKind::kInput ? 0 : kind == RowKind::kRate ? 1 : kind == RowKind::kSlack ? 3 : 2;
}
inline constexpr std::int32_t row_tag(RowKind kind, int stage, int comp) {
  return (row_group(kind) << 28) | (stage << 16) | (comp << 3) | static_cast<int>(kind);
}
inline constexpr RowKind tag_kind(std::int32_t t) { return static_cast<RowKind>(t & 7); }
inline constexpr int tag_stage(std::int32_t t) { return (t >> 16) & 0xFFF; }
inline constexpr int tag_comp(std::int32_t t) { return (t >> 3) & 0x1FFF; }

template <typename T>
class CondensedCore {
 public:
  CondensedCore(const CondensedWorkspace<T>& w, QpEngine<T>* qp) : w_(w), qp_(qp) {}

  /// Builds H, F, G (= A), W, S (= row bounds and N) for the model and the references.
  /// LTI: once; LTV: every period (the QP is then refactored, warm-started from the previous
  /// active set shifted by one stage).
  Status build(const ModelView<T>& m, const ReferenceView<T>& r, const Options& opt);

  /// New references for the same matrices (no rebuild of H and A): O(P (nx^2 + nx nu) + m n_theta).
  Status set_references(const ReferenceView<T>& r);

  /// One MPC step for the measured state x0 (nx) and the previous input u_prev (nu; null = 0,
  /// read only when the problem has a rate weight or rate bounds).
  Status solve(const T* x0, const T* u_prev);

  /// Predicted trajectory of the last solve: x_k (k = 0..P, x_k at x + k * ldx), u_k
  /// (k = 0..P-1, at u + k * ldu), and the MPC cost with its constant (slack cost included).
  /// O(P (nx^2 + nx nu)). Either pointer may be null.
  T predict(T* x, int ldx, T* u, int ldu);

  const T* u0() const { return w_.u0; }
  const T* z() const { return w_.z; }
  int num_variables() const { return n_; }
  int num_rows() const { return m_; }
  int num_slacks() const { return ns_; }
  int iterations() const { return iterations_; }
  bool shortcut() const { return shortcut_; }  ///< last step: unconstrained optimum, no QP
  /// Options::clock ticks spent in the last step's QP call (0 without a clock or a QP call).
  std::uint64_t qp_ticks() const { return qp_ticks_; }
  qp::Status qp_status() const { return qp_status_; }
  Status status() const { return status_; }
  bool built() const { return built_; }
  /// The QP of the last step (for tests, tools and benchmarks).
  qp::ProblemView<T> qp_view() const;
  /// Parameters of the condensed form: theta has nx (+ nu when u_prev is used) entries.
  int num_parameters() const { return ntheta_; }

 private:
  Status validate(const ModelView<T>& m, const Options& opt) const;
  bool references_valid(const ReferenceView<T>& r) const;
  bool layout_rows(const ModelView<T>& m, const Options& opt);
  Status riccati();
  void stage_matrices(int k, T* Ah, T* Qh) const;
  bool input_stage(int k, const T* Pn, const T* Ah, T* Pk, T* T1, T* Bh, T* PB, T* G, T* D);
  void feedforward();
  void fill_decision_columns();
  void fill_parameter_columns();
  void fill_offsets();
  void hessian_input_form();
  void rollout(int s, const T* x_s, const T* u_prev, const T* z, int unit_col, bool drive);
  void rows_from_trajectory(int s, T* dst, int ld, int col) const;
  void gradient(int s, bool drive, T* g);
  T cost_of_trajectory(const T* z) const;
  void shift_working_set();
  void prefactor();
  void write_zero_result();
  const T* A_(int k) const { return m_view_.A + k * m_view_.A_stride; }
  const T* B_(int k) const { return m_view_.B + k * m_view_.B_stride; }
  const T* C_(int k) const { return m_view_.C + k * m_view_.C_stride; }
  const T* c_(int k) const { return m_view_.c ? m_view_.c + k * m_view_.c_stride : nullptr; }
  T sym(const T* W, int ld, int i, int j) const { return T(0.5) * (W[i * ld + j] + W[j * ld + i]); }

  CondensedWorkspace<T> w_;
  QpEngine<T>* qp_;
  ModelView<T> m_view_{};
  ReferenceView<T> ref_{};
  Options opt_{};
  int nx_ = 0, nu_ = 0, ny_ = 0, P_ = 0, M_ = 0;
  int nxi_ = 0;     ///< Riccati state: nx, or nx + nu when augmented
  int ntheta_ = 0;  ///< nx, or nx + nu when u_prev is used
  int nU_ = 0;      ///< M nu decision inputs
  int ns_ = 0;      ///< slacks
  int n_ = 0, m_ = 0;
  bool augmented_ = false;
  bool uses_u_prev_ = false;
  bool has_rate_weight_ = false;
  bool factored_ = true;
  bool built_ = false;
  bool drive_ = false;      ///< affine terms or references present (feedforward nonzero)
  bool qp_fresh_ = true;    ///< next QP solve must refactor (matrices changed)
  bool have_prev_ = false;  ///< prev_tag / prev_active hold the last QP's active set
  int prev_m_ = 0;
  int iterations_ = 0;
  std::uint64_t qp_ticks_ = 0;
  bool shortcut_ = false;
  qp::Status qp_status_ = qp::Status::kNotSolved;
  Status status_ = Status::kNotBuilt;
};

extern template class CondensedCore<float>;
extern template class CondensedCore<double>;

}  // namespace hqpctl::mpc
