#pragma once
// PassivityAssembly<T, Robot, MaxContacts, MaxInteractions>: fixed-size storage for the
// size-erased assembly (passivity_core.h) of one robot: core/model's Model and Data, the task
// rows, the null-space bases Z_l, the projected inertias and Xi's pieces. Capacities follow
// from the robot (nv) and the template parameters; nothing is allocated.
#include "core/model/data.h"
#include "core/model/model.h"
#include "core/wbc/passivity/passivity_core.h"

namespace hqpctl::wbc::passivity {

/// True when actuated joint j of the robot's table is dof 6 + j (free base first, then the
/// joints in table order): the controller's joint vectors are indexed that way.
template <class Robot>
constexpr bool joints_in_dof_order() {
  if (Robot::kNodes[0].joint != model::JointType::kFree || Robot::kNodes[0].iv != 0) return false;
  for (int j = 0; j < Robot::kNumJoints; ++j)
    if (Robot::kJoints[j].iv != 6 + j || Robot::kJoints[j].iq != 7 + j) return false;
  return true;
}

template <class T, class Robot, int MaxContacts, int MaxInteractions>
class PassivityAssembly {
 public:
  static constexpr int kNv = Robot::kNv;
  static constexpr int kNq = Robot::kNq;
  static constexpr int kN = Robot::kNv - 6;  ///< actuated joints (free base + 1-dof joints)
  static constexpr int kMaxBal = 6 * MaxContacts;
  /// One level holds at most every task: all balancing rows, CoM, interactions, posture.
  static constexpr int kMaxRows = kMaxBal + 6 + 6 * MaxInteractions + kN;
  static constexpr int kLevels = Hierarchy::kMaxLevels;
  static_assert(Robot::kNumJoints == kN, "the passivity controller needs a free base and 1-dof joints");
  static_assert(joints_in_dof_order<Robot>(), "free base first, then 1-dof joints in table order");
  static_assert(MaxContacts >= 1 && MaxInteractions >= 0, "capacities");
  static_assert(kMaxRows >= kNv, "the M_nu change of coordinates uses B (kMaxRows x nv) as nv x nv scratch");
  using ConfigVector = Eigen::Matrix<T, kNq, 1>;
  using TangentVector = Eigen::Matrix<T, kNv, 1>;

  PassivityAssembly() {
    ws_.nv = kNv;
    ws_.max_rows = kMaxRows;
    ws_.max_bal = kMaxBal;
    ws_.Jf = Jf_;
    ws_.Mnu = Mnu_;
    ws_.rows = rows_;
    ws_.wrench = wrench_;
    ws_.row_scale = row_scale_;
    ws_.B = B_;
    ws_.lq_tau = lq_tau_;
    ws_.lq_perm = lq_perm_;
    ws_.lq_work = lq_work_;
    ws_.Zt = Zt_;
    ws_.MZ = MZ_;
    ws_.L = L_;
    ws_.xi_bal = xi_bal_;
    ws_.xi_rest = xi_rest_;
    ws_.nu = nu_;
    ws_.pose = pose_;
    ws_.tmp = tmp_;
  }
  PassivityAssembly(const PassivityAssembly&) = delete;
  PassivityAssembly& operator=(const PassivityAssembly&) = delete;

  PassivityStatus assemble(const CoreInput<T>& in) {
    info_ = CoreInfo<T>{};
    return passivity::assemble<T>(model_.view(), data_.view(), ws_, in, &info_);
  }
  /// out = N_l w after assemble (level 0: identity).
  void project(int level, const T* w, T* out) const { apply_projector<T>(ws_, info_, level, w, out); }

  const CoreInfo<T>& info() const { return info_; }
  const model::Model<T, Robot>& model() const { return model_; }
  model::Model<T, Robot>& model() { return model_; }
  model::Data<T, Robot>& data() { return data_; }
  const CoreWorkspace<T>& workspace() const { return ws_; }
  /// M in CoM-base coordinates (column-major nv x nv).
  const T* mass_matrix_nu() const { return Mnu_; }
  const T* xi_bal() const { return xi_bal_; }
  const T* xi_rest() const { return xi_rest_; }
  const T* nu() const { return nu_; }

 private:
  model::Model<T, Robot> model_;
  model::Data<T, Robot> data_;
  CoreWorkspace<T> ws_;
  CoreInfo<T> info_;
  T Jf_[6 * kNv];
  T Mnu_[kNv * kNv];
  T rows_[kMaxRows * kNv];
  T wrench_[kMaxRows];
  T row_scale_[kMaxRows];
  T B_[kMaxRows * kNv];
  T lq_tau_[kNv];
  int lq_perm_[kMaxRows];
  T lq_work_[kMaxRows];
  T Zt_[kLevels * kNv * kNv];
  T MZ_[kLevels * kNv * kNv];
  T L_[kLevels * kNv * kNv];
  T xi_bal_[kNv * kMaxBal];
  T xi_rest_[kNv];
  T nu_[kNv];
  T pose_[kN];
  T tmp_[3 * kNv];
};

}  // namespace hqpctl::wbc::passivity
