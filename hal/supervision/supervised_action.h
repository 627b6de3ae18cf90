#pragma once
// Executes a supervisor action on a joint driver, and builds the observation from it.
#include <cmath>

#include "hal/joint/joint_driver.h"
#include "hal/supervision/supervisor.h"

namespace hqpctl::hal {

/// The safe command: no stiffness, no torque, only damping (kd > 0) towards zero velocity.
inline JointCommand damping_command(float kd) {
  JointCommand c;
  c.kd = kd;
  return c;
}

inline bool command_finite(const JointCommand& c) {
  return std::isfinite(c.q_des) && std::isfinite(c.qd_des) && std::isfinite(c.kp) && std::isfinite(c.kd) &&
         std::isfinite(c.tau_ff);
}

/// Sends what `action` asks for. Returns the bus status of the frame sent (kOk for kNone).
inline TxStatus apply_action(JointDriver& d, JointAction action, const JointCommand& cmd, float damping_kd) {
  switch (action) {
    case JointAction::kNone:
      return TxStatus::kOk;
    case JointAction::kEnable:
      return d.enable();
    case JointAction::kCommand:
      // A non-finite command was already turned into a fault by the supervisor; if one still
      // arrives here, the driver refuses it and the drive gets damping instead.
      if (d.command(cmd) == CommandStatus::kNonFinite) d.command(damping_command(damping_kd));
      return d.last_tx_status();
    case JointAction::kDamp:
      d.command(damping_command(damping_kd));
      return d.last_tx_status();
    case JointAction::kDisable:
    case JointAction::kProbe:
      return d.disable();
  }
  return TxStatus::kOk;
}

/// The driver's counts at the last step: what observe() compares against (one per joint).
struct ObservationCursor {
  std::uint32_t replies = 0;          // state().replies
  std::uint32_t rejected_values = 0;  // counters().rejected_values
};

/// Observation of one joint for this cycle; advances `last` to the driver's current counts.
inline JointObservation observe(const JointDriver& d, ObservationCursor& last, BusState bus, const JointCommand& cmd) {
  const JointState& st = d.state();
  const std::uint32_t rejected = d.counters().rejected_values;
  JointObservation o;
  o.replies = st.replies - last.replies;  // unsigned: correct across wrap-around
  o.reply = o.replies != 0;
  o.rejected_values = rejected - last.rejected_values;
  o.q = st.q;
  o.qd = st.qd;
  o.tau = st.tau;
  o.fault = st.fault;
  o.bus = bus;
  o.command_finite = command_finite(cmd);
  // What the drive's torque loop is asked for at the state it reported (NaN for a non-finite
  // command, which the stale check skips).
  o.tau_command = cmd.tau_ff + cmd.kp * (cmd.q_des - st.q) + cmd.kd * (cmd.qd_des - st.qd);
  last.replies = st.replies;
  last.rejected_values = rejected;
  return o;
}

}  // namespace hqpctl::hal
