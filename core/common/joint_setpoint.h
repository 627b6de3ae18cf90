#pragma once
// One joint's setpoint in MIT-mode form, the one type every layer passes on:
//   tau = tau_ff + kp (q_des - q) + kd (qd_des - qd).
// core/wbc writes it (JointCommand), firmware's controllers return it (JointSetpoint), hal's
// drivers encode it (JointCommand = JointSetpoint<float>, the precision of every drive
// protocol). Fields in the order of the MIT command frame.
//
// Not an aggregate on purpose: `{a, b, c, d, e}` would depend silently on the field order (the
// layers once had three structs with three orders). Set fields by name, convert with cast<>().
//
// Project infrastructure like assert.h: core/common is the part of core/ that hal/ includes.
namespace hqpctl {

template <typename Scalar>
struct JointSetpoint {
  constexpr JointSetpoint() {}  // user-provided: no positional initialization

  Scalar q_des = Scalar(0);   ///< rad (m for a prismatic joint)
  Scalar qd_des = Scalar(0);  ///< rad/s
  Scalar kp = Scalar(0);      ///< N m / rad
  Scalar kd = Scalar(0);      ///< N m s / rad
  Scalar tau_ff = Scalar(0);  ///< N m

  /// The same setpoint in another scalar (e.g. the controller's double to the drive's float).
  template <typename To>
  constexpr JointSetpoint<To> cast() const {
    JointSetpoint<To> s;
    s.q_des = static_cast<To>(q_des);
    s.qd_des = static_cast<To>(qd_des);
    s.kp = static_cast<To>(kp);
    s.kd = static_cast<To>(kd);
    s.tau_ff = static_cast<To>(tau_ff);
    return s;
  }
};

}  // namespace hqpctl
