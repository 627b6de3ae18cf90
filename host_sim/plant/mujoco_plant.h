// The physics plant of the simulation: a MuJoCo 2.2.2 model of a floating-base legged robot.
//
// Host only (heap, std::string). The plant knows nothing about CAN or the controller: it is
// driven by joint torques (what the simulated drives apply) and by external pushes, and it
// reports the joint states the drives sense, the base state that stands in for an
// IMU/estimator, and the true contact forces per leg for the log.
#pragma once

#include <array>
#include <string>
#include <vector>

struct mjModel_;
struct mjData_;

namespace hqpctl::sim {

enum class PlantStatus : int {
  ok = 0,
  load_failed = 1,    // file missing or MJCF rejected by MuJoCo (message in error())
  bad_model = 2,      // no free joint as the first joint, or joints that are not hinges
  unstable = 3,       // NaN/Inf in the state or MuJoCo warned (contact buffer full, bad qacc)
  invalid_input = 4,  // NaN/Inf torque or an index out of range
};

// Base state as an IMU + state estimator would deliver it. Here it is read straight from the
// simulator: there is no estimator yet, and README says so.
struct BaseState {
  std::array<double, 3> position{};  // world frame, m
  std::array<double, 4> quat_wxyz{1, 0, 0, 0};
  std::array<double, 3> linear_vel_world{};  // MuJoCo's free joint convention: world frame
  std::array<double, 3> angular_vel_body{};  // MuJoCo's free joint convention: body frame
};

class MujocoPlant {
 public:
  MujocoPlant();
  ~MujocoPlant();
  MujocoPlant(const MujocoPlant&) = delete;
  MujocoPlant& operator=(const MujocoPlant&) = delete;

  // Loads an MJCF file. Installs a MuJoCo error handler so a bad model is a status, not exit().
  PlantStatus load(const std::string& mjcf_path);
  const std::string& error() const { return error_; }

  int num_joints() const { return static_cast<int>(joint_qpos_.size()); }
  int num_legs() const { return static_cast<int>(legs_.size()); }
  const std::string& joint_name(int i) const { return joint_names_[static_cast<size_t>(i)]; }
  double timestep() const;
  double time() const;
  double total_mass() const { return total_mass_; }
  // Lower and upper position limit of joint i (rad), or -inf/+inf if the joint is unlimited.
  double joint_lower(int i) const;
  double joint_upper(int i) const;

  // Joint angles of the model's keyframe `name` (e.g. "stand", "crouch"); false if absent.
  bool keyframe_joints(const std::string& name, std::vector<double>* q) const;
  // Torque limit of joint i from its actuator's ctrlrange × gear (N m); +inf without one.
  double joint_torque_limit(int i) const;
  // True when a base (non-leg) geom touched the floor during the last step: the robot fell.
  bool base_ground_contact() const { return base_contact_; }

  // Resets to rest at time 0 with the given joint angles, level base at (0, 0, z) where z puts
  // the lowest foot exactly on the floor (plus `clearance`, m).
  PlantStatus reset(const double* joint_q, double clearance = 0.0);

  double joint_q(int i) const;
  double joint_qd(int i) const;
  BaseState base() const;

  // Torque the drive of joint i applies during the next step (N·m). Held until changed.
  PlantStatus set_joint_torque(int i, double tau);
  // An external force on the base body at its center of mass (world frame, N) applied during
  // the next steps until cleared with zeros: a push.
  void set_base_push(const std::array<double, 3>& force_world);

  // One physics step (timestep() seconds).
  PlantStatus step();

  // The MuJoCo model and data, for the offscreen renderer (read-only use).
  const mjModel_* mj_model() const { return m_; }
  mjData_* mj_data() const { return d_; }
  int base_body() const { return base_body_; }

  // Contact force of the ground on each leg (world frame, N), for the contacts of the step
  // just taken. Legs are the base's children that carry joints, in model order.
  std::array<double, 3> leg_contact_force(int leg) const { return leg_force_[static_cast<size_t>(leg)]; }

 private:
  void compute_leg_forces();

  mjModel_* m_ = nullptr;
  mjData_* d_ = nullptr;
  std::string error_;
  int base_body_ = -1;
  std::vector<int> joint_qpos_;
  std::vector<int> joint_dof_;
  std::vector<std::string> joint_names_;
  std::vector<int> legs_;      // body id of each leg's first body
  std::vector<int> body_leg_;  // leg index of every body (-1: not a leg)
  std::vector<std::array<double, 3>> leg_force_;
  double total_mass_ = 0.0;
  bool base_contact_ = false;
};

// Tilt of the base: angle between its z axis and the world's z axis (rad).
double base_tilt(const BaseState& b);

}  // namespace hqpctl::sim
