#pragma once
// What the controller tracks this cycle: base pose trajectory, swing-foot trajectories, posture.
// Produced by ReferenceGenerator (reference_generator.h) or by a user/planner.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>

#include "core/wbc/wbc_dims.h"

namespace hqpctl::wbc {

template <typename Scalar>
struct BaseReference {
  using Vec3 = Eigen::Matrix<Scalar, 3, 1>;
  Vec3 position = Vec3::Zero();                                                   // world frame
  Vec3 velocity = Vec3::Zero();                                                   // world frame
  Vec3 acceleration = Vec3::Zero();                                               // world frame, feed-forward
  Eigen::Quaternion<Scalar> orientation = Eigen::Quaternion<Scalar>::Identity();  // world<-base
  Vec3 angular_velocity = Vec3::Zero();                                           // world frame
  Vec3 angular_acceleration = Vec3::Zero();                                       // world frame, feed-forward
};

template <typename Scalar>
struct FootReference {
  using Vec3 = Eigen::Matrix<Scalar, 3, 1>;
  Vec3 position = Vec3::Zero();  // world frame; tracked only while the foot swings
  Vec3 velocity = Vec3::Zero();
  Vec3 acceleration = Vec3::Zero();
};

template <typename Scalar>
struct WbcReferences {
  BaseReference<Scalar> base;
  std::array<FootReference<Scalar>, kNumFeet> feet{};
  Eigen::Matrix<Scalar, kNumJoints, 1> joint_position = Eigen::Matrix<Scalar, kNumJoints, 1>::Zero();
  Eigen::Matrix<Scalar, kNumJoints, 1> joint_velocity = Eigen::Matrix<Scalar, kNumJoints, 1>::Zero();
};

}  // namespace hqpctl::wbc
