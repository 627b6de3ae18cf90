#pragma once
// IdHqpCore<T>: the size-erased algorithm of the inverse-dynamics HQP controller (compiled once
// per scalar in id_hqp_core.cpp). It sees the robot only through core/model's ModelView/DataView
// and its storage only through pointers and capacities (CoreStorage), so one object code serves
// every robot and contact/task set; IdHqpController<T, Robot, Setup> (id_hqp_controller.h) owns
// the fixed-size storage and the HQP solver.
//
// Decision variables x = [u_dot (nv); F (the components of every engaged contact, in contact
// axes, contact order)]. Level 0: the base rows of the dynamics (6 eq), the contact motion rows
// (one per force component, eq), the torque limits (n ineq) and the contact model (6) (ineq, from
// core/wbc/balance). Levels 1...: the configured tasks. Equations in README.md.
#include <cstdint>

#include "core/hqp/stack_view.h"
#include "core/model/data.h"
#include "core/model/model.h"
#include "core/wbc/id_hqp/id_hqp_config.h"

namespace hqpctl::wbc::id_hqp {

/// Pointers into the controller's fixed-size storage, with their capacities.
template <class T>
struct CoreStorage {
  int nx_max = 0;                 ///< leading dimension of A and C (row-major)
  int nl_max = 0;                 ///< levels
  int me_max = 0;                 ///< equality rows
  int mi_max = 0;                 ///< inequality rows
  int force_max = 0;              ///< force columns
  int n = 0;                      ///< actuated joints
  const int* joint_iv = nullptr;  ///< n: velocity index of actuated joint j
  const int* joint_iq = nullptr;  ///< n: position index of actuated joint j
  T* A = nullptr;                 ///< me_max x nx_max
  T* b = nullptr;
  T* C = nullptr;  ///< mi_max x nx_max
  T* lo = nullptr;
  T* hi = nullptr;
  int* eq_begin = nullptr;  ///< nl_max + 1
  int* in_begin = nullptr;
  T* Jc = nullptr;             ///< force_max x nv, row-major: the contact Jacobians in contact axes
  T* cbias = nullptr;          ///< force_max: Jdot_c v of the contact rows (contact axes)
  T* J6 = nullptr;             ///< 6 x nv, column-major scratch (frame Jacobians)
  int* contact_col = nullptr;  ///< per configured contact: first force column in F, -1 released
};

/// What one step reads (all pointers owned by the caller, valid during the call).
template <class T>
struct CoreInput {
  const T* q = nullptr;  ///< nq, core/model coordinates
  const T* v = nullptr;  ///< nv
  const Contact<T>* contacts = nullptr;
  const T* activation = nullptr;  ///< per contact, [0, 1]; 0 = released (no columns, no rows)
  int num_contacts = 0;
  const Task<T>* tasks = nullptr;
  const TaskReference<T>* refs = nullptr;  ///< one per task (posture and regularization: unused)
  int num_tasks = 0;
  const T* posture_ref = nullptr;  ///< n joint positions (the posture task)
  const T* tau_max = nullptr;      ///< n, >= 0 (+inf: no limit)
  const IdHqpOptions<T>* options = nullptr;
};

/// What a task writer sees: the model at the step's state and the column layout.
template <class T>
struct TaskContext {
  model::ModelView<T> m;
  model::DataView<T> d;
  const CoreInput<T>* in = nullptr;
  int nv = 0;
  int n = 0;
  int nx = 0;
  T force_unit = T(1);  ///< x holds F / force_unit: force columns are multiplied by it
  const int* joint_iv = nullptr;
  const int* joint_iq = nullptr;
  const int* contact_col = nullptr;
  T* J6 = nullptr;  ///< 6 x nv column-major scratch
};

/// A task writes task_rows(kind) zeroed equality rows sqrt(w) (a x - b) = 0: row i at
/// A + i * lda (nx active columns), right-hand side b[i], already scaled by sqrt_w.
template <class T>
using TaskWriter = IdHqpStatus (*)(const TaskContext<T>& ctx, const Task<T>& task, const TaskReference<T>& ref,
                                   T sqrt_w, T* A, int lda, T* b);

/// The registry (tasks/registry.cpp): the writer of a kind (nullptr for an unknown kind).
template <class T>
TaskWriter<T> task_writer(TaskKind kind);

template <class T>
class IdHqpCore {
 public:
  IdHqpCore(const model::ModelView<T>& m, const model::DataView<T>& d, const CoreStorage<T>& s) : m_(m), d_(d), s_(s) {}

  /// Validates the input, runs core/model at (q, v), writes every level's rows and fills *view.
  IdHqpStatus assemble(const CoreInput<T>& in, hqp::StackView<T>* view);
  /// From the solution x (nx values): u_dot, F, tau (tau_out: n values, unclamped).
  IdHqpStatus finish(const T* x, T* u_dot_out, T* force_out, T* tau_out) const;

  int nx() const { return nx_; }
  /// N per unit of a force variable in the last assembly (IdHqpOptions::force_unit).
  T force_unit() const { return sigma_; }
  int num_forces() const { return nf_; }
  int num_levels() const { return num_levels_; }

 private:
  IdHqpStatus check_input(const CoreInput<T>& in) const;
  IdHqpStatus run_model(const CoreInput<T>& in);
  IdHqpStatus layout(const CoreInput<T>& in);
  IdHqpStatus contact_jacobians(const CoreInput<T>& in);
  IdHqpStatus write_level0(const CoreInput<T>& in);
  IdHqpStatus write_tasks(const CoreInput<T>& in);
  T* eq_row(T b);
  T* in_row(T lo, T hi);

  model::ModelView<T> m_;
  model::DataView<T> d_;
  CoreStorage<T> s_;
  int nx_ = 0;
  int nf_ = 0;
  int num_eq_ = 0;
  int num_in_ = 0;
  int num_levels_ = 0;
  T sigma_ = T(1);
};

extern template class IdHqpCore<float>;
extern template class IdHqpCore<double>;

}  // namespace hqpctl::wbc::id_hqp
