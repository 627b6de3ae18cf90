#pragma once
// The balancing-wrench distribution QP (5)-(7) of Henze et al. in a robot-independent form.
//
// Variables F_bal: the stacked components of the balancing contacts, in contact order
// (m_bal = sum of contact_dim). Xi_bal are the columns of Xi that multiply F_bal ((6+n) x m_bal)
// and xi_rest = Xi_rest F_rest the already known compliance wrenches mapped by their columns of
// Xi (a (6+n) vector):
//    min  (F_bal - F_def)' Q (F_bal - F_def)
//    s.t. Xi_bal.topRows(6) F_bal + xi_rest.head(6) = wrench_u                    (5)
//         contact model (6) of every contact, scaled by its activation a in [0, 1]  (contact.h)
//         -tau_max <= Xi_bal.bottomRows(n) F_bal + xi_rest.tail(n) <= tau_max      (7)
// tau = -(Xi_l F) is the caller's business. A rank-deficient Xi_bal (redundant contacts,
// Sec. III-B.1) is fine: Q > 0 makes the QP strictly convex, its solution unique.
//
// WrenchDistribution<T, MaxContacts, MaxJoints> only sizes storage; the algorithm
// (WrenchDistributionCore<T>, wrench_distribution.cpp) is compiled once per scalar. Zero heap.
// Keep one instance per control loop: core/qp's working set is reused between calls (warm
// start), and its factorization too when the QP matrices are bit-identical to the last call.
#include <cstdint>

#include "core/qp/options.h"
#include "core/qp/qp_solver.h"
#include "core/qp/status.h"
#include "core/wbc/balance/contact.h"

namespace hqpctl::wbc {

template <class T>
struct DistributionInput {
  const ContactSpec<T>* contacts = nullptr;
  int num_contacts = 0;           ///< >= 1
  const T* activation = nullptr;  ///< num_contacts values in [0, 1]; nullptr = all 1
  const T* xi_bal = nullptr;      ///< (6+n) x m_bal, column-major, leading dimension 6+n
  const T* xi_rest = nullptr;     ///< 6+n values (nullptr = zeros)
  const T* wrench_u = nullptr;    ///< 6 values: what the top 6 rows must equal (m g0 in the paper)
  const T* tau_max = nullptr;     ///< n values, >= 0 (+inf = no limit); may be null when n == 0
  int n = 0;                      ///< actuated joints (rows of (7)), >= 0
};

enum class DistributionStatus : std::uint8_t {
  kOk = 0,                ///< core/qp optimal (KKT to its documented relative tolerance)
  kInvalidInput = 1,      ///< null pointer, NaN/Inf, invalid spec, activation outside [0, 1] ...
  kCapacityExceeded = 2,  ///< num_contacts > MaxContacts or n > MaxJoints
  kInfeasible = 3,        ///< only on core/qp's checked infeasibility certificate
  kSolverFailed = 4,      ///< any other core/qp status (max iterations, inaccurate, ...)
};

/// Lower-case name: "ok", "invalid_input", ...
const char* to_string(DistributionStatus s);

/// m_bal of a contact set (sum of contact_dim; -1 if a kind is unknown).
template <class T>
int balancing_dim(const ContactSpec<T>* contacts, int num_contacts);

/// Size-erased storage the algorithm works on (pointers into WrenchDistribution).
template <class T>
struct DistributionStorage {
  int max_contacts = 0;
  int max_joints = 0;
  int max_vars = 0;  ///< leading dimension of P and A (row-major, as core/qp)
  int max_rows = 0;
  T* P = nullptr;          ///< max_vars x max_vars
  T* q = nullptr;          ///< max_vars
  T* A = nullptr;          ///< max_rows x max_vars
  T* l = nullptr;          ///< max_rows
  T* u = nullptr;          ///< max_rows
  int* var_map = nullptr;  ///< max_vars: F_bal index of each QP variable (released contacts have none)
};

/// The algorithm: builds the QP (build), maps core/qp's result back (finish).
template <class T>
class WrenchDistributionCore {
 public:
  explicit WrenchDistributionCore(const DistributionStorage<T>& s) : s_(s) {}

  /// Validates the input and writes P, q, A, l, u. On success returns kOk, sets *view and
  /// *matrices (kUnchanged only when P, A and the sizes are bit-identical to the last build).
  /// Released contacts (a = 0) have no QP variables: their wrench is exactly 0. With every
  /// contact released view->n is 0 and no QP runs: kOk if (5) and (7) hold at F_bal = 0 (to
  /// the relative tolerance max(1e-9, 64 eps)), else kInfeasible (no variable can change the
  /// residual: it is its own certificate).
  DistributionStatus build(const DistributionInput<T>& in, qp::ProblemView<T>* view, qp::Matrices* matrices);
  /// Maps the QP status; writes the m_bal solution (zeros unless kOk; released contacts 0).
  DistributionStatus finish(qp::Status qp_status, const T* x, T* f_bal_out);
  /// Writes m zeros; m = the last build's m_bal (used after a failed build).
  void zero_output(T* f_bal_out, int m) const;

  int num_vars() const { return nv_; }  ///< QP variables (components of unreleased contacts)
  int num_rows() const { return nr_; }
  /// Forget the last matrices (the next build reports kChanged).
  void invalidate() { have_prev_ = false; }

 private:
  DistributionStatus validate_input(const DistributionInput<T>& in, int* m_bal) const;
  bool write_matrices(const DistributionInput<T>& in);
  DistributionStatus check_zero_solution(const DistributionInput<T>& in) const;
  void write_bounds(const DistributionInput<T>& in);
  DistributionStorage<T> s_;
  int nv_ = 0;
  int nr_ = 0;
  int m_bal_ = 0;
  bool have_prev_ = false;
};

extern template class WrenchDistributionCore<float>;
extern template class WrenchDistributionCore<double>;

template <class T, int MaxContacts, int MaxJoints>
class WrenchDistribution {
  static_assert(MaxContacts > 0 && MaxJoints >= 0, "capacity");

 public:
  static constexpr int kMaxContacts = MaxContacts;
  static constexpr int kMaxJoints = MaxJoints;
  static constexpr int kMaxVars = 6 * MaxContacts;
  static constexpr int kMaxRows = 6 + kMaxContactRows * MaxContacts + MaxJoints;
  using Solver = qp::Solver<T, kMaxVars, kMaxRows>;

  WrenchDistribution() : core_(storage()) {}
  explicit WrenchDistribution(const qp::Options& opt) : solver_(opt), core_(storage()) {}
  WrenchDistribution(const WrenchDistribution&) = delete;  // core_ points into this object
  WrenchDistribution& operator=(const WrenchDistribution&) = delete;

  /// Solves (5)-(7). f_bal_out: m_bal values (balancing_dim of the contacts), written on every
  /// status: zeros unless kOk (a contact of unknown kind counts 0 components; f_bal_out null
  /// gives kInvalidInput).
  DistributionStatus solve(const DistributionInput<T>& in, T* f_bal_out) {
    qp::ProblemView<T> view;
    qp::Matrices matrices = qp::Matrices::kChanged;
    status_ = f_bal_out == nullptr ? DistributionStatus::kInvalidInput : core_.build(in, &view, &matrices);
    // Not built, or built with every contact released (view.n == 0: F_bal = 0, status from
    // build): no QP runs.
    if (status_ != DistributionStatus::kOk || view.n == 0) {
      qp_status_ = qp::Status::kNotSolved;
      iterations_ = 0;
      if (f_bal_out != nullptr) core_.zero_output(f_bal_out, in_dim(in));
      return status_;
    }
    qp_status_ = solver_.solve(view, matrices);
    iterations_ = solver_.iterations();
    status_ = core_.finish(qp_status_, solver_.x(), f_bal_out);
    return status_;
  }

  DistributionStatus status() const { return status_; }
  qp::Status qp_status() const { return qp_status_; }  ///< kNotSolved if the QP did not run
  int iterations() const { return iterations_; }       ///< core/qp active-set steps
  /// core/qp's objective 1/2 x'Px + q'x of the last QP that ran (P = Q, q = -Q F_def: half of
  /// (5)'s objective minus the constant 1/2 F_def'Q F_def).
  T qp_objective() const { return solver_.objective(); }
  int num_vars() const { return core_.num_vars(); }
  int num_rows() const { return core_.num_rows(); }
  qp::Options& qp_options() { return solver_.options(); }
  const Solver& solver() const { return solver_; }
  /// Cold start on the next solve (forgets core/qp's working set and factorization).
  void reset() {
    solver_.reset();
    core_.invalidate();
  }

 private:
  /// m_bal as far as it is defined: contacts of unknown kind count 0.
  static int in_dim(const DistributionInput<T>& in) {
    if (in.contacts == nullptr || in.num_contacts <= 0) return 0;
    int m = 0;
    for (int k = 0; k < in.num_contacts; ++k) m += contact_dim(in.contacts[k].kind);
    return m;
  }
  DistributionStorage<T> storage() {
    DistributionStorage<T> s;
    s.max_contacts = MaxContacts;
    s.max_joints = MaxJoints;
    s.max_vars = kMaxVars;
    s.max_rows = kMaxRows;
    s.P = P_;
    s.q = q_;
    s.A = A_;
    s.l = l_;
    s.u = u_;
    s.var_map = var_map_;
    return s;
  }

  T P_[kMaxVars * kMaxVars] = {};
  T q_[kMaxVars] = {};
  T A_[kMaxRows * kMaxVars] = {};
  T l_[kMaxRows] = {};
  T u_[kMaxRows] = {};
  int var_map_[kMaxVars] = {};
  Solver solver_;
  WrenchDistributionCore<T> core_;
  DistributionStatus status_ = DistributionStatus::kInvalidInput;
  qp::Status qp_status_ = qp::Status::kNotSolved;
  int iterations_ = 0;
};

}  // namespace hqpctl::wbc
