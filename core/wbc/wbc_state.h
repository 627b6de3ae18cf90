#pragma once
// The measured state the controller consumes, in MuJoCo's (and the slides') convention:
// q = [p_W (3), quaternion w,x,y,z (4), q_j (12)], u = [v_W (3, world frame), w_B (3, base
// frame), qd_j (12)].
#include <Eigen/Core>

#include "core/wbc/wbc_dims.h"

namespace hqpctl::wbc {

template <typename Scalar>
struct WbcState {
  Eigen::Matrix<Scalar, kNq, 1> q = Eigen::Matrix<Scalar, kNq, 1>::Zero();
  Eigen::Matrix<Scalar, kNv, 1> u = Eigen::Matrix<Scalar, kNv, 1>::Zero();
};

}  // namespace hqpctl::wbc
