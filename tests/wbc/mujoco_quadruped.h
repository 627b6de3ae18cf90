#pragma once
// Host-test helper: the quadruped MJCF in MuJoCo 2.2.2, used (1) as the plant of closed-loop
// tests and (2) as an independent source of model quantities (M, h, foot Jacobians, J̇v) and of
// physical facts (mass, CoM, contact forces). Host only; may allocate (outside the timed step).
#include <mujoco/mujoco.h>

#include <array>
#include <string>

#include "core/wbc/joint_command.h"
#include "core/wbc/wbc_model_quantities.h"
#include "core/wbc/wbc_state.h"

namespace hqpctl::wbc::test {

class MujocoQuadruped {
 public:
  /// Loads the MJCF; ok() tells whether it worked (error() says why).
  explicit MujocoQuadruped(const std::string& xml_path);
  /// Loads the MJCF once per process (later constructions copy it). Call it from a static
  /// initializer: MuJoCo's XML compiler allocates through operator new and keeps some of it,
  /// which CppUTest's leak detector would otherwise blame on the first test.
  static bool preload(const std::string& xml_path);
  ~MujocoQuadruped();
  MujocoQuadruped(const MujocoQuadruped&) = delete;
  MujocoQuadruped& operator=(const MujocoQuadruped&) = delete;

  bool ok() const { return m_ != nullptr; }
  const std::string& error() const { return error_; }
  mjModel* model() { return m_; }
  mjData* data() { return d_; }

  /// Resets to a keyframe by name ("stand", "crouch") and runs mj_forward.
  bool reset_keyframe(const char* name);
  /// The state in the controller's convention (MuJoCo's own).
  WbcState<double> state() const;
  /// Sets qpos/qvel and runs mj_forward.
  void set_state(const WbcState<double>& s);

  /// Model quantities at the current state, from MuJoCo (mj_forward must have run):
  /// M = mj_fullM (with armature), h = qfrc_bias - qfrc_passive, J and positions of the foot
  /// sites (sphere centres), J̇u by a central difference of J along u (step 1e-6 s).
  void fill_quantities(WbcModelQuantities<double>& out);

  /// One physics step with MIT-mode drives: tau = tau_ff + kp (q_des - q) + kd (qd_des - qd),
  /// clipped by the actuators' ctrlrange; then mj_forward so quantities match the new state.
  void step(const JointCommands<double>& cmd);

  /// Sum of contact forces on each foot in the world frame (from mj_contactForce).
  std::array<Eigen::Vector3d, kNumFeet> foot_contact_forces() const;
  /// Whether foot k touches anything.
  bool foot_in_contact(int k) const;

  /// Centroidal momentum matrix about the CoM, [linear; angular] (6 x 18), built body by body
  /// from MuJoCo's body Jacobians and inertias: independent of M and h.
  Eigen::Matrix<double, 6, kNv> centroidal_matrix() const;

  double total_mass() const;
  Eigen::Vector3d com() const;  // subtree CoM of the trunk (= whole robot)
  double time() const { return d_->time; }
  int foot_site(int k) const { return foot_site_[k]; }

 private:
  void site_jacobian(const mjData* d, int site, Eigen::Matrix<double, 3, kNv>& J) const;

  mjModel* m_ = nullptr;
  mjData* d_ = nullptr;
  mjData* scratch_ = nullptr;
  std::string error_;
  std::array<int, kNumFeet> foot_site_{{-1, -1, -1, -1}};
  std::array<int, kNumFeet> foot_geom_{{-1, -1, -1, -1}};
  int trunk_body_ = -1;
};

}  // namespace hqpctl::wbc::test
