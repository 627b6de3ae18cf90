#pragma once
// What the controller sends to each drive: MIT-mode style
//   tau = tau_ff + kp (q_des - q) + kd (qd_des - qd).
// The project's one setpoint type (core/common/joint_setpoint.h), shared with firmware and hal.
#include <array>

#include "core/common/joint_setpoint.h"

#include "core/wbc/wbc_dims.h"
#include "core/wbc/wbc_status.h"

namespace hqpctl::wbc {

template <typename Scalar>
using JointCommand = ::hqpctl::JointSetpoint<Scalar>;

template <typename Scalar>
struct JointCommands {
  std::array<JointCommand<Scalar>, kNumJoints> joint{};
  WbcStatus status = WbcStatus::kNotConfigured;
};

}  // namespace hqpctl::wbc
