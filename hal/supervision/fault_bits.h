#pragma once
// Why a joint was stopped: one bit per cause, latched in JointSupervision::faults until a
// successful recovery, and their union in RobotStatus::faults. Bits 0..15 are hal's; the
// control loop (firmware/control_loop) keeps its own causes above them.
#include <cstdint>

namespace hqpctl::hal {

enum FaultBit : std::uint16_t {
  kFaultNone = 0,
  kFaultDeadline = 1u << 0,          // no valid reply for reply_deadline_cycles
  kFaultDriveError = 1u << 1,        // the drive reported an error code
  kFaultBusOff = 1u << 2,            // the joint's bus is bus-off
  kFaultLinkDown = 1u << 3,          // the joint's bus interface is down
  kFaultNonFiniteCommand = 1u << 4,  // the controller's command had NaN/Inf
  kFaultRobotStop = 1u << 5,         // another joint faulted
  // Implausible feedback (feedback_check.h), latched after implausible_cycles consecutive
  // cycles with feedback that failed a check; every check that failed during that run is set.
  kFaultFeedbackRange = 1u << 6,       // q outside [q_min - margin, q_max + margin]
  kFaultFeedbackJump = 1u << 7,        // q moved further than qd_max allows since the last plausible q
  kFaultFeedbackVelocity = 1u << 8,    // |qd| > qd_max (1 + margin)
  kFaultFeedbackTorque = 1u << 9,      // |tau| > tau_max (1 + margin)
  kFaultFeedbackDuplicate = 1u << 10,  // more replies from this drive in one cycle than it sends
  kFaultFeedbackNonFinite = 1u << 11,  // NaN/Inf in q, qd or tau, or the driver refused a reply
                                       // whose values were non-finite/absurd after conversion
  kFaultFeedbackStale = 1u << 12,      // the same reply, bit for bit, while the command moved
};

/// Every feedback bit, for masks.
inline constexpr std::uint16_t kFaultFeedbackAny = kFaultFeedbackRange | kFaultFeedbackJump | kFaultFeedbackVelocity |
                                                   kFaultFeedbackTorque | kFaultFeedbackDuplicate |
                                                   kFaultFeedbackNonFinite | kFaultFeedbackStale;

}  // namespace hqpctl::hal
