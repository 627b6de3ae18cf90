#pragma once
// What the control step knows about the robot at the start of a cycle: the base state (from an
// IMU/estimator; in the simulation straight from the simulator) and the joint states (from the
// drives' replies). Conventions are MuJoCo's and core/wbc's: base linear velocity in the WORLD
// frame, angular velocity in the BASE frame, quaternion w, x, y, z.
#include <array>
#include <cstdint>

#include "core/common/joint_setpoint.h"
#include "core/model/robots/quadruped.h"

namespace hqpctl::firmware {

// The robot this control loop drives: its description (core/model/robots) is the one source.
inline constexpr int kNumJoints = model::robots::Quadruped::kNumJoints;
inline constexpr int kNumLegs = 4;

template <typename Scalar>
struct BaseMeasurement {
  std::array<Scalar, 3> position{};  // world, m
  std::array<Scalar, 4> quat_wxyz{Scalar(1), Scalar(0), Scalar(0), Scalar(0)};
  std::array<Scalar, 3> linear_vel_world{};  // m/s
  std::array<Scalar, 3> angular_vel_body{};  // rad/s
};

// An IMU's raw sample: what core/estimation's base estimator runs on.
template <typename Scalar>
struct ImuSample {
  std::array<Scalar, 3> gyro{};   // rad/s, base axes
  std::array<Scalar, 3> accel{};  // specific force, m/s^2, base axes (+9.81 up at rest)
};

template <typename Scalar>
struct RobotState {
  Scalar time = Scalar(0);               // s since start (control cycles x period, never wall clock)
  BaseMeasurement<Scalar> base{};        // the base-state frames (or the estimate, see ControlLoopOptions)
  ImuSample<Scalar> imu{};               // the IMU sensor's last sample (when the loop reads one)
  std::array<Scalar, kNumJoints> q{};    // rad, from the drives' replies
  std::array<Scalar, kNumJoints> qd{};   // rad/s
  std::array<Scalar, kNumJoints> tau{};  // N m the drives report
};

// One MIT-mode setpoint per joint (core/common/joint_setpoint.h: the type hal and core/wbc use).
template <typename Scalar>
using JointSetpoint = ::hqpctl::JointSetpoint<Scalar>;

template <typename Scalar>
using JointSetpoints = std::array<JointSetpoint<Scalar>, kNumJoints>;

}  // namespace hqpctl::firmware
