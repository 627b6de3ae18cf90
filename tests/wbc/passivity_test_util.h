#pragma once
// Helpers of the passivity-controller tests (host only, heap allowed): random humanoid states,
// the free-base integration, and the dense CoM-base coordinate change built from its definition
// (a second formulation of what the controller does row by row).
#include <Eigen/Dense>
#include <random>

#include "core/model/centroidal.h"
#include "core/model/kinematics.h"
#include "core/model/robots/humanoid.h"

namespace hqpctl::wbc::test {

using Humanoid = hqpctl::model::robots::Humanoid;
constexpr int kHNq = Humanoid::kNq;
constexpr int kHNv = Humanoid::kNv;
constexpr int kHN = Humanoid::kNumJoints;
using HConfig = Eigen::Matrix<double, kHNq, 1>;
using HTangent = Eigen::Matrix<double, kHNv, 1>;
using HMat = Eigen::Matrix<double, kHNv, kHNv>;

inline HConfig humanoid_stand() {
  HConfig q;
  for (int i = 0; i < kHNq; ++i) q(i) = Humanoid::kKey_stand[i];
  return q;
}

/// q advanced by v dt on the manifold: base position += v_world dt, quaternion *= exp(omega_body dt).
template <class Vq, class Vv>
HConfig integrate(const Vq& q, const Vv& v, double dt) {
  HConfig out = q;
  out.head<3>() += v.template head<3>() * dt;
  Eigen::Quaterniond r(q(3), q(4), q(5), q(6));
  const Eigen::Vector3d w = v.template segment<3>(3) * dt;
  if (w.norm() > 0) r = r * Eigen::Quaterniond(Eigen::AngleAxisd(w.norm(), w.normalized()));
  out.segment<4>(3) << r.w(), r.x(), r.y(), r.z();
  out.tail<kHN>() += v.template tail<kHN>() * dt;
  return out;
}

/// A random configuration around the stand keyframe (joints +-amp rad, any base pose).
inline HConfig random_config(std::mt19937& rng, double amp) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  HConfig q = humanoid_stand();
  q.head<3>() += Eigen::Vector3d(u(rng), u(rng), u(rng)) * 0.3;
  Eigen::Quaterniond r(Eigen::AngleAxisd(u(rng) * 3.0, Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized()));
  q.segment<4>(3) << r.w(), r.x(), r.y(), r.z();
  for (int j = 0; j < kHN; ++j) q(7 + j) += amp * u(rng);
  return q;
}

inline HTangent random_velocity(std::mt19937& rng, double amp) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  HTangent v;
  for (int i = 0; i < kHNv; ++i) v(i) = amp * u(rng);
  return v;
}

/// T^{-1} of the CoM-base change v = T^{-1} nu, dense, from its definition
/// (xdot_c = Jcom v, omega_c = R omega_b): needs centroidal_map on d.
template <class D>
HMat dense_tinv(const D& d) {
  const Eigen::Matrix3d R = d.nodes[0].oMi.R;
  HMat T = HMat::Identity();
  T.topRows<3>() = d.Jcom;
  T.block<3, 3>(3, 3) = R;
  return T.inverse();  // dense LU: a second formulation of the block inverse
}

}  // namespace hqpctl::wbc::test
