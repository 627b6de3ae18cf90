#pragma once
// Orientation error on SO(3): log map of a unit quaternion, as a rotation vector. Used instead of
// Euler-angle differences (singular, frame dependent, wrong for large errors).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

namespace hqpctl::wbc {

/// Rotation vector theta * axis of unit quaternion qe (|theta| <= pi: the short way round).
template <typename Scalar>
Eigen::Matrix<Scalar, 3, 1> quaternion_log(const Eigen::Quaternion<Scalar>& qe) {
  Scalar w = qe.w();
  Eigen::Matrix<Scalar, 3, 1> v = qe.vec();
  if (w < Scalar(0)) {  // q and -q are the same rotation: take the one with angle <= pi
    w = -w;
    v = -v;
  }
  const Scalar n = v.norm();
  // Small angles: atan2(n, w)/n -> 1/w; this series keeps the derivative smooth near identity.
  if (n < Scalar(1e-6)) return (Scalar(2) / w) * v;
  return (Scalar(2) * std::atan2(n, w) / n) * v;
}

/// Orientation error of `current` relative to `desired`, expressed in the CURRENT body frame:
/// log(R^T R_des). Driving w_B with kp * this rotates the body towards the desired orientation.
template <typename Scalar>
Eigen::Matrix<Scalar, 3, 1> orientation_error_body(const Eigen::Quaternion<Scalar>& current,
                                                   const Eigen::Quaternion<Scalar>& desired) {
  return quaternion_log<Scalar>(current.conjugate() * desired);
}

}  // namespace hqpctl::wbc
