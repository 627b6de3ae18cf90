#pragma once
// IdHqpController<T, Setup>: the inverse-dynamics HQP whole-body controller (the slides'
// formulation, x = [u_dot; F]) for any robot core/model describes and any set of contacts of
// core/wbc/balance (README.md "Inverse-dynamics HQP for any robot").
//
// Setup is a type with the robot and the compile-time kinds of the contacts and tasks the
// controller is sized for:
//   struct MySetup {
//     using Robot = hqpctl::model::robots::Humanoid;
//     static constexpr ContactKind kContacts[] = {ContactKind::kSurface, ContactKind::kSurface};
//     static constexpr id_hqp::TaskKind kTasks[] = {TaskKind::kCom, TaskKind::kFrameOrientation,
//                                                   TaskKind::kPosture, TaskKind::kRegularization};
//   };
// Every capacity (variables, levels, rows) is a constexpr result of these (capacity() in
// id_hqp_config.h). The run-time contacts and tasks (values: Table II rows, frames, levels,
// gains) must fit those capacities; set_contacts / set_tasks check it.
//
// The algorithm (IdHqpCore<T>, core/hqp's HqpCore<T>, core/model) is compiled once per scalar;
// this template only sizes storage. Zero heap in step(). On any failure step() writes the safe
// damping command (tau_ff = 0, kp = 0, kd = options().fallback_kd).
#include <array>
#include <cmath>

#include "core/hqp/hqp_solver.h"
#include "core/model/data.h"
#include "core/model/model.h"
#include "core/wbc/id_hqp/id_hqp_config.h"
#include "core/wbc/id_hqp/id_hqp_core.h"
#include "core/wbc/joint_command.h"

namespace hqpctl::wbc::id_hqp {

template <class T, int NumJoints>
struct Commands {
  std::array<JointCommand<T>, NumJoints> joint{};
  IdHqpStatus status = IdHqpStatus::kNotConfigured;
};

template <class T, class Setup>
class IdHqpController {
 public:
  using Robot = typename Setup::Robot;
  static constexpr Capacity kCap = capacity(Robot::kNv, Robot::kNumJoints, Setup::kContacts, Setup::kTasks);
  static_assert(kCap.valid, "Setup: free-base robot (nv = n + 6), known contact and task kinds");
  static constexpr int kNv = Robot::kNv;
  static constexpr int kNq = Robot::kNq;
  static constexpr int kN = Robot::kNumJoints;
  static constexpr int kNx = kCap.nx;
  static constexpr int kMaxContacts = kCap.contacts > 0 ? kCap.contacts : 1;
  static constexpr int kMaxTasks = kCap.tasks > 0 ? kCap.tasks : 1;
  static constexpr int kMaxForces = kCap.force_cols > 0 ? kCap.force_cols : 1;
  using Hqp = hqp::HqpSolver<T, kCap.nx, kCap.levels, kCap.eq_rows, kCap.ineq_rows>;
  using ConfigVector = Eigen::Matrix<T, kNq, 1>;
  using TangentVector = Eigen::Matrix<T, kNv, 1>;
  using JointVector = Eigen::Matrix<T, kN, 1>;
  using CommandsType = Commands<T, kN>;

  IdHqpController() : core_(model_.view(), data_.view(), storage()) {
    for (int j = 0; j < kN; ++j) {
      tau_max_(j) = static_cast<T>(Robot::kJoints[j].torque_limit);
      posture_ref_(j) = T(0);
    }
    for (int k = 0; k < kMaxContacts; ++k) activation_[k] = T(0);
  }
  IdHqpController(const IdHqpController&) = delete;  // the core points into this object
  IdHqpController& operator=(const IdHqpController&) = delete;

  /// Contacts (Table II rows + axes); all start released (activation 0). kCapacityExceeded when
  /// their columns or rows exceed what Setup::kContacts sizes; kInvalidInput for a spec failing
  /// balance's validate() or a frame the robot does not have. On error nothing changes.
  IdHqpStatus set_contacts(const Contact<T>* contacts, int num) {
    if (num < 0 || num > kCap.contacts) return IdHqpStatus::kCapacityExceeded;
    int cols = 0, rows = 0;
    for (int k = 0; k < num; ++k) {
      const ContactSpec<T>& s = contacts[k].spec;
      if (validate(s) != ContactSpecStatus::kOk || s.frame >= Robot::kNumFrames) return IdHqpStatus::kInvalidInput;
      cols += contact_dim(s.kind);
      rows += contact_num_rows(s.kind);
    }
    if (cols > kCap.force_cols || rows > kCap.contact_rows) return IdHqpStatus::kCapacityExceeded;
    for (int k = 0; k < num; ++k) {
      contacts_[k] = contacts[k];
      activation_[k] = T(0);
    }
    num_contacts_ = num;
    hqp_.forget_warm_start();
    return IdHqpStatus::kOk;
  }
  /// Activation a of contact k, clamped to [0, 1] (ContactActivation gives a ramp): 0 = released
  /// (no force columns, no rows), 0 < a: its f_z bounds and F_def are scaled by a.
  void set_activation(int k, T a) {
    if (k >= 0 && k < num_contacts_) activation_[k] = a > T(0) ? (a < T(1) ? a : T(1)) : T(0);
  }
  T activation(int k) const { return activation_[k]; }

  /// Tasks; their rows must fit Setup::kTasks' (kCapacityExceeded), levels in [1, tasks],
  /// weights > 0, frames of the robot (kInvalidInput). References reset to zero.
  IdHqpStatus set_tasks(const Task<T>* tasks, int num) {
    if (num < 0 || num > kCap.tasks) return IdHqpStatus::kCapacityExceeded;
    int rows = 0;
    for (int t = 0; t < num; ++t) {
      const Task<T>& k = tasks[t];
      const int r = task_rows(k.kind, kN, kNx);
      const bool frame_task =
          k.kind == TaskKind::kFramePosition || k.kind == TaskKind::kFrameOrientation || k.kind == TaskKind::kFramePose;
      if (r < 0 || k.level < 1 || k.level >= kCap.levels || !(k.weight > T(0)) ||
          (frame_task && (k.frame < 0 || k.frame >= Robot::kNumFrames)))
        return IdHqpStatus::kInvalidInput;
      rows += r;
    }
    if (rows > kCap.task_rows) return IdHqpStatus::kCapacityExceeded;
    for (int t = 0; t < num; ++t) {
      tasks_[t] = tasks[t];
      refs_[t] = TaskReference<T>{};
    }
    num_tasks_ = num;
    hqp_.forget_warm_start();
    return IdHqpStatus::kOk;
  }

  IdHqpOptions<T>& options() { return options_; }
  TaskReference<T>& reference(int t) { return refs_[t]; }
  const Task<T>& task(int t) const { return tasks_[t]; }
  Task<T>& task(int t) { return tasks_[t]; }
  int num_tasks() const { return num_tasks_; }
  JointVector& posture_reference() { return posture_ref_; }
  JointVector& torque_limits() { return tau_max_; }
  /// The level QPs' solver (options, warm start).
  Hqp& hqp() { return hqp_; }

  /// One control period at (q, v) (core/model coordinates = MuJoCo qpos/qvel). Always writes out.
  IdHqpStatus step(const ConfigVector& q, const TangentVector& v, CommandsType& out) {
    const IdHqpStatus s = compute(q, v);
    out.status = s;
    const bool ok = s == IdHqpStatus::kOk || s == IdHqpStatus::kLowerLevelNotOptimal;
    for (int j = 0; j < kN; ++j) {
      JointCommand<T>& c = out.joint[static_cast<std::size_t>(j)];
      const int iq = Robot::kJoints[j].iq, iv = Robot::kJoints[j].iv;
      const T qj = std::isfinite(q(iq)) ? q(iq) : T(0);
      if (!ok) {
        c.tau_ff = T(0);
        c.q_des = qj;
        c.qd_des = T(0);
        c.kp = T(0);
        c.kd = options_.fallback_kd;
        continue;
      }
      const T lim = tau_max_(j);
      c.tau_ff = tau_(j) > lim ? lim : (tau_(j) < -lim ? -lim : tau_(j));
      const T qdd = u_dot_(iv), qd = v(iv), dt = options_.dt;
      c.qd_des = qd + qdd * dt;
      c.q_des = qj + qd * dt + T(0.5) * qdd * dt * dt;
      c.kp = options_.joint_kp;
      c.kd = options_.joint_kd;
    }
    return s;
  }

  // ---- results of the last step ----
  IdHqpStatus status() const { return status_; }
  const TangentVector& u_dot() const { return u_dot_; }
  const JointVector& torques() const { return tau_; }  ///< before the clamp to tau_max
  /// Wrench of contact k in its contact axes (contact_dim components; zeros when released or
  /// after a failed step).
  const T* contact_wrench(int k) const { return wrench_[k]; }
  int num_contacts() const { return num_contacts_; }
  const Contact<T>& contact(int k) const { return contacts_[k]; }
  /// The stack of the last step (level 0 first), as handed to core/hqp.
  const hqp::StackView<T>& stack() const { return view_; }
  const Hqp& solver() const { return hqp_; }
  const model::Model<T, Robot>& model() const { return model_; }
  model::Data<T, Robot>& data() { return data_; }

 private:
  IdHqpStatus compute(const ConfigVector& q, const TangentVector& v) {
    for (int k = 0; k < kMaxContacts; ++k)
      for (int i = 0; i < 6; ++i) wrench_[k][i] = T(0);
    status_ = compute_solution(q, v);
    return status_;
  }

  IdHqpStatus compute_solution(const ConfigVector& q, const TangentVector& v) {
    if (num_tasks_ == 0 && num_contacts_ == 0) return IdHqpStatus::kNotConfigured;
    CoreInput<T> in;
    in.q = q.data();
    in.v = v.data();
    in.contacts = contacts_;
    in.activation = activation_;
    in.num_contacts = num_contacts_;
    in.tasks = tasks_;
    in.refs = refs_;
    in.num_tasks = num_tasks_;
    in.posture_ref = posture_ref_.data();
    in.tau_max = tau_max_.data();
    in.options = &options_;
    IdHqpStatus s = core_.assemble(in, &view_);
    if (s != IdHqpStatus::kOk) return s;
    if (view_.nx != last_nx_) hqp_.forget_warm_start();  // a contact switch changes the columns
    last_nx_ = view_.nx;
    const hqp::Status st = hqp_.solve(view_);
    IdHqpStatus result = IdHqpStatus::kOk;
    if (st != hqp::Status::kOptimal) {
      // As core/wbc's quadruped controller: a level below the first that fails leaves x at the
      // optimum of the levels above it; level 0 must be optimal.
      if (st != hqp::Status::kMaxIterations && st != hqp::Status::kQpFailure && st != hqp::Status::kInaccurate)
        return IdHqpStatus::kSolverFailed;
      if (hqp_.num_levels() < 1 || hqp_.level(0).status != hqp::Status::kOptimal) return IdHqpStatus::kSolverFailed;
      result = IdHqpStatus::kLowerLevelNotOptimal;
    }
    s = core_.finish(hqp_.x(), u_dot_.data(), force_, tau_.data());
    if (s != IdHqpStatus::kOk) return s;
    for (int k = 0; k < num_contacts_; ++k) {
      if (contact_col_[k] < 0) continue;
      for (int i = 0; i < contact_dim(contacts_[k].spec.kind); ++i) wrench_[k][i] = force_[contact_col_[k] + i];
    }
    return result;
  }

  CoreStorage<T> storage() {
    for (int j = 0; j < kN; ++j) {
      joint_iv_[j] = Robot::kJoints[j].iv;
      joint_iq_[j] = Robot::kJoints[j].iq;
    }
    CoreStorage<T> s;
    s.nx_max = kCap.nx;
    s.nl_max = kCap.levels;
    s.me_max = kCap.eq_rows;
    s.mi_max = kCap.ineq_rows;
    s.force_max = kCap.force_cols;
    s.n = kN;
    s.joint_iv = joint_iv_;
    s.joint_iq = joint_iq_;
    s.A = A_;
    s.b = b_;
    s.C = C_;
    s.lo = lo_;
    s.hi = hi_;
    s.eq_begin = eq_begin_;
    s.in_begin = in_begin_;
    s.Jc = Jc_;
    s.cbias = cbias_;
    s.J6 = J6_;
    s.contact_col = contact_col_;
    return s;
  }

  model::Model<T, Robot> model_;
  model::Data<T, Robot> data_;
  int joint_iv_[kN] = {};
  int joint_iq_[kN] = {};
  T A_[kCap.eq_rows * kCap.nx] = {};
  T b_[kCap.eq_rows] = {};
  T C_[kCap.ineq_rows * kCap.nx] = {};
  T lo_[kCap.ineq_rows] = {};
  T hi_[kCap.ineq_rows] = {};
  int eq_begin_[kCap.levels + 1] = {};
  int in_begin_[kCap.levels + 1] = {};
  T Jc_[kMaxForces * kNv] = {};
  T cbias_[kMaxForces] = {};
  T J6_[6 * kNv] = {};
  int contact_col_[kMaxContacts] = {};
  IdHqpCore<T> core_;
  Hqp hqp_;
  hqp::StackView<T> view_{};
  int last_nx_ = -1;
  IdHqpOptions<T> options_;
  Contact<T> contacts_[kMaxContacts];
  T activation_[kMaxContacts];
  int num_contacts_ = 0;
  Task<T> tasks_[kMaxTasks];
  TaskReference<T> refs_[kMaxTasks];
  int num_tasks_ = 0;
  JointVector posture_ref_;
  JointVector tau_max_;
  TangentVector u_dot_ = TangentVector::Zero();
  JointVector tau_ = JointVector::Zero();
  T force_[kMaxForces] = {};
  T wrench_[kMaxContacts][6] = {};
  IdHqpStatus status_ = IdHqpStatus::kNotConfigured;
};

}  // namespace hqpctl::wbc::id_hqp
