#pragma once
// What the controller sends to each drive: MIT-mode style
//   tau = tau_ff + kp (q_des - q) + kd (qd_des - qd).
// core/wbc defines its own struct (core never includes hal/); firmware/ maps it onto the drives.
#include <array>

#include "core/wbc/wbc_dims.h"
#include "core/wbc/wbc_status.h"

namespace hqpctl::wbc {

template <typename Scalar>
struct JointCommand {
  Scalar tau_ff = Scalar(0);  // N m, from the inverse dynamics of the HQP solution
  Scalar q_des = Scalar(0);   // rad
  Scalar qd_des = Scalar(0);  // rad/s
  Scalar kp = Scalar(0);      // N m / rad
  Scalar kd = Scalar(0);      // N m s / rad
};

template <typename Scalar>
struct JointCommands {
  std::array<JointCommand<Scalar>, kNumJoints> joint{};
  WbcStatus status = WbcStatus::kNotConfigured;
};

}  // namespace hqpctl::wbc
