#pragma once
// PassivityController<T, Robot, MaxContacts, MaxInteractions>: the paper's passivity-based
// multi-contact balancing controller (Henze et al., Sec. II, III-A) for any robot core/model
// describes (free base + 1-dof joints). Each step:
//   1. core/model at q (FK, CRBA, CoM, Jcom), the CoM-base coordinates nu = (xdot_c, omega_c, qdot);
//   2. the task compliances as wrenches, the hierarchy's null-space bases and projectors, Xi's
//      columns (passivity_core.h);
//   3. the balancing wrenches F_bal^cmd from the distribution QP (5)-(7) (core/wbc/balance);
//   4. tau = -Xi_l F (eq. (4)).
// Output: one core/wbc JointCommand per joint (tau_ff = tau, kp = kd = 0). On any failure the
// safe damping command (tau_ff = 0, kd = options().fallback_kd), as core/wbc's HQP controller.
// Storage is fixed-size (capacities from Robot and the template parameters); zero heap.
#include <array>
#include <cmath>

#include "core/wbc/balance/contact.h"
#include "core/wbc/balance/wrench_distribution.h"
#include "core/wbc/joint_command.h"
#include "core/wbc/passivity/passivity_assembly.h"

namespace hqpctl::wbc::passivity {

static_assert(static_cast<int>(ContactKind::kPoint) == 0 && static_cast<int>(ContactKind::kSurface) == 1 &&
                  static_cast<int>(ContactKind::kNormal) == 2,
              "passivity_core's contact_rows() uses the contract's ContactKind values");

template <class T, int NumJoints>
struct PassivityCommands {
  std::array<JointCommand<T>, NumJoints> joint{};
  PassivityStatus status = PassivityStatus::kNotConfigured;
};

template <class T, class Robot, int MaxContacts, int MaxInteractions>
class PassivityController {
 public:
  using Assembly = PassivityAssembly<T, Robot, MaxContacts, MaxInteractions>;
  static constexpr int kN = Assembly::kN;
  static constexpr int kNv = Assembly::kNv;
  static constexpr int kNq = Assembly::kNq;
  using Commands = PassivityCommands<T, kN>;
  using ConfigVector = typename Assembly::ConfigVector;
  using TangentVector = typename Assembly::TangentVector;
  using JointVector = Eigen::Matrix<T, kN, 1>;
  using Distribution = WrenchDistribution<T, MaxContacts, kN>;

  PassivityController() {
    for (int j = 0; j < kN; ++j) {
      const double lim = Robot::kJoints[j].torque_limit;
      tau_max_[j] = static_cast<T>(lim);
    }
    posture_ref_.setZero();
    posture_scale_.setOnes();
    for (int k = 0; k < MaxContacts; ++k) activation_[k] = T(0);
  }
  PassivityController(const PassivityController&) = delete;
  PassivityController& operator=(const PassivityController&) = delete;

  /// The balancing contacts (the paper's Table II rows). All start released (activation 0).
  PassivityStatus set_contacts(const ContactSpec<T>* specs, int num) {
    if (num < 0 || num > MaxContacts) return PassivityStatus::kCapacityExceeded;
    for (int k = 0; k < num; ++k)
      if (validate(specs[k]) != ContactSpecStatus::kOk || specs[k].frame >= Robot::kNumFrames)
        return PassivityStatus::kInvalidInput;
    for (int k = 0; k < num; ++k) {
      contacts_[k] = specs[k];
      activation_[k] = T(0);
    }
    num_contacts_ = num;
    return PassivityStatus::kOk;
  }
  /// Activation a in [0, 1] of configured contact k (a = 0: not a balancing contact: neither in
  /// J_bal nor in the QP; 0 < a: in both, the QP's bounds scaled by a; see ContactActivation).
  void set_activation(int k, T a) {
    if (k >= 0 && k < num_contacts_) activation_[k] = a < T(0) ? T(0) : (a > T(1) ? T(1) : a);
  }
  T activation(int k) const { return activation_[k]; }

  /// Interaction end effectors (frames with a 6-D pose compliance).
  PassivityStatus set_interactions(const InteractionSpec<T>* specs, int num) {
    if (num < 0 || num > MaxInteractions) return PassivityStatus::kCapacityExceeded;
    for (int k = 0; k < num; ++k)
      if (specs[k].frame < 0 || specs[k].frame >= Robot::kNumFrames) return PassivityStatus::kInvalidInput;
    for (int k = 0; k < num; ++k) interactions_[k] = specs[k];
    num_interactions_ = num;
    return PassivityStatus::kOk;
  }
  void set_hierarchy(const Hierarchy& h) { hierarchy_ = h; }
  const Hierarchy& hierarchy() const { return hierarchy_; }

  PassivityOptions<T>& options() { return options_; }
  CartesianReference<T>& com_reference() { return com_ref_; }
  CartesianReference<T>& interaction_reference(int k) { return interaction_refs_[k]; }
  JointVector& posture_reference() { return posture_ref_; }
  JointVector& posture_scale() { return posture_scale_; }
  JointVector& torque_limits() { return tau_max_; }

  /// One control period. Always writes `out` (the safe damping command on failure).
  PassivityStatus step(const ConfigVector& q, const TangentVector& v, Commands& out) {
    const PassivityStatus s = compute(q, v);
    out.status = s;
    for (int j = 0; j < kN; ++j) {
      JointCommand<T>& c = out.joint[static_cast<std::size_t>(j)];
      c.q_des = T(0);
      c.qd_des = T(0);
      c.kp = T(0);
      c.kd = s == PassivityStatus::kOk ? T(0) : options_.fallback_kd;
      c.tau_ff = s == PassivityStatus::kOk ? tau_[j] : T(0);
    }
    return s;
  }

  // ---- diagnostics of the last step ----
  const Assembly& assembly() const { return assembly_; }
  Assembly& assembly() { return assembly_; }
  const Distribution& distribution() const { return distribution_; }
  Distribution& distribution() { return distribution_; }
  const JointVector& torques() const { return tau_; }
  /// Balancing wrench of configured contact k (contact_dim components, contact frame); zeros
  /// for a released contact or after a failed step.
  const T* contact_wrench(int k) const { return wrench_[k]; }
  int num_contacts() const { return num_contacts_; }
  const ContactSpec<T>& contact(int k) const { return contacts_[k]; }

 private:
  PassivityStatus compute(const ConfigVector& q, const TangentVector& v) {
    for (int k = 0; k < MaxContacts; ++k)
      for (int i = 0; i < 6; ++i) wrench_[k][i] = T(0);
    int ne = 0;
    for (int k = 0; k < num_contacts_; ++k) {
      if (!(activation_[k] > T(0))) continue;
      engaged_[ne] = k;
      engaged_spec_[ne] = contacts_[k];
      engaged_act_[ne] = activation_[k];
      engaged_frame_[ne] = contacts_[k].frame;
      engaged_kind_[ne] = static_cast<std::uint8_t>(contacts_[k].kind);
      ++ne;
    }
    if (ne == 0) return PassivityStatus::kNotConfigured;
    CoreInput<T> in;
    in.q = q.data();
    in.v = v.data();
    in.num_contacts = ne;
    in.contact_frame = engaged_frame_;
    in.contact_kind = engaged_kind_;
    in.num_interactions = num_interactions_;
    in.interactions = interactions_;
    in.interaction_refs = interaction_refs_;
    in.com_ref = &com_ref_;
    in.q_posture = posture_ref_.data();
    in.posture_scale = posture_scale_.data();
    in.options = &options_;
    in.hierarchy = hierarchy_;
    PassivityStatus s = assembly_.assemble(in);
    if (s != PassivityStatus::kOk) return s;
    DistributionInput<T> din;
    din.contacts = engaged_spec_;
    din.num_contacts = ne;
    din.activation = engaged_act_;
    din.xi_bal = assembly_.xi_bal();
    din.xi_rest = assembly_.xi_rest();
    din.wrench_u = assembly_.info().wrench_u;
    din.tau_max = tau_max_.data();
    din.n = kN;
    if (distribution_.solve(din, f_bal_) != DistributionStatus::kOk) return PassivityStatus::kDistributionFailed;
    return torques_from(ne);
  }

  /// tau = -Xi_l F = -(J_bal,l^T F_bal + xi_rest_l); scatters F_bal to the configured contacts.
  PassivityStatus torques_from(int ne) {
    const int m_bal = assembly_.info().m_bal;
    const T* xb = assembly_.xi_bal();
    const T* xr = assembly_.xi_rest();
    for (int j = 0; j < kN; ++j) {
      T s = xr[6 + j];
      for (int c = 0; c < m_bal; ++c) s += xb[6 + j + c * kNv] * f_bal_[c];
      tau_[j] = -s;
      if (!std::isfinite(tau_[j])) return PassivityStatus::kDistributionFailed;
    }
    int off = 0;
    for (int e = 0; e < ne; ++e) {
      const int dim = contact_dim(engaged_spec_[e].kind);
      for (int i = 0; i < dim; ++i) wrench_[engaged_[e]][i] = f_bal_[off + i];
      off += dim;
    }
    return PassivityStatus::kOk;
  }

  Assembly assembly_;
  Distribution distribution_;
  PassivityOptions<T> options_;
  Hierarchy hierarchy_ = Hierarchy::preset(HierarchyPreset::kIntOverCom);
  ContactSpec<T> contacts_[MaxContacts];
  T activation_[MaxContacts];
  int num_contacts_ = 0;
  InteractionSpec<T> interactions_[MaxInteractions > 0 ? MaxInteractions : 1];
  CartesianReference<T> interaction_refs_[MaxInteractions > 0 ? MaxInteractions : 1];
  int num_interactions_ = 0;
  CartesianReference<T> com_ref_;
  JointVector posture_ref_;
  JointVector posture_scale_;
  JointVector tau_max_;
  JointVector tau_ = JointVector::Zero();
  // engaged (activation > 0) contacts of this step, in configured order
  int engaged_[MaxContacts] = {};
  ContactSpec<T> engaged_spec_[MaxContacts];
  T engaged_act_[MaxContacts] = {};
  int engaged_frame_[MaxContacts] = {};
  std::uint8_t engaged_kind_[MaxContacts] = {};
  T f_bal_[6 * MaxContacts] = {};
  T wrench_[MaxContacts][6] = {};
};

}  // namespace hqpctl::wbc::passivity
