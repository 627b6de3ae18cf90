#pragma once
// Joint and robot supervision: turns every bus or drive fault into a bounded, documented
// reaction, and reports it in a status the controller reads each cycle. Pure logic on cycle
// counts (no clock, no bus): the control loop feeds one observation per joint per cycle and
// executes the action it gets back (apply_action in supervised_action.h).
//
// Per-joint modes:
//   kDisabled --request_enable--> kEnabling --first reply--> kActive
//   kEnabling/kActive --fault--> kDamping --K cycles--> kDisabling --R cycles--> kFaulted
//   kFaulted --request_recovery--> kRecovering --fresh, fault-free reply--> kDisabled
//   kRecovering --no such reply within recovery_timeout_cycles--> kFaulted
//   request_disable: kEnabling/kActive -> kDamping -> kDisabling -> kDisabled (no fault)
//
// Faults (detected in kEnabling/kActive; bits in fault_bits.h): no valid reply for
// D = reply_deadline_cycles consecutive cycles (kEnabling: D cycles after the enable frame), a
// drive error code, the joint's bus bus-off or link down, a non-finite command (kActive), and
// implausible feedback: N = feedback.implausible_cycles consecutive cycles whose feedback fails
// a check of feedback_check.h (range, jump, velocity, torque with the joint limits given to
// configure_feedback(); duplicate replies and non-finite values always). A fault of ANY joint
// stops the robot: in the same step every other enabling/active joint enters kDamping too
// (fault kRobotStop).
//
// Bounds (1 step = 1 control cycle; D, K, R from Options). If the fault is detected in step n
// (for a deadline: n = last step with a reply + D):
//   steps n .. n+K-1      every stopping joint gets a damping command (kp 0, kd > 0, tau 0)
//   steps n+K .. n+K+R-1  it gets a disable frame (R repeats: one lost frame must not leave a
//                         drive enabled)
//   step  n+K+R           mode kFaulted (kDisabled for request_disable); nothing more is sent.
// So a silent drive is commanded to disable at most D+K cycles after its last reply and the
// robot reports kStopping from step n on. Defaults at 1 kHz: D 3, K 200, R 3 -> 206 ms.
// Implausible feedback from step m on (every cycle): n = m + N - 1, i.e. damping in the N-th
// implausible cycle; default N 3.
// Re-enabling after a fault needs request_recovery() and then request_enable(): never automatic.
#include <cstddef>
#include <cstdint>

#include "core/common/assert.h"
#include "hal/can/can_status.h"
#include "hal/joint/joint_types.h"
#include "hal/supervision/fault_bits.h"
#include "hal/supervision/feedback_check.h"

namespace hqpctl::hal {

enum class JointMode : std::uint8_t {
  kDisabled = 0,
  kEnabling = 1,
  kActive = 2,
  kDamping = 3,
  kDisabling = 4,
  kFaulted = 5,
  kRecovering = 6,
};

/// What the control loop must send for a joint this cycle.
enum class JointAction : std::uint8_t {
  kNone = 0,
  kEnable = 1,   // enter motor mode / closed loop
  kCommand = 2,  // the controller's command
  kDamp = 3,     // kp 0, kd > 0, tau 0
  kDisable = 4,  // leave motor mode
  kProbe = 5,    // a harmless frame that makes the drive answer (recovery): a disable frame
};

enum class RobotMode : std::uint8_t {
  kDisabled = 0,
  kEnabling = 1,
  kRunning = 2,
  kStopping = 3,  // some joint damping/disabling
  kFaulted = 4,   // latched fault; needs request_recovery()
  kRecovering = 5,
};

enum class RequestStatus : std::uint8_t {
  kAccepted = 0,
  kRejectedFaulted = 1,  // latched fault: request_recovery() first
  kRejectedBusy = 2,     // not in a mode where the request applies
};

struct JointObservation {
  bool reply = false;                     // a valid reply arrived since the last step
  DriveFault fault = DriveFault::kNone;   // drive's latest error code
  BusState bus = BusState::kErrorActive;  // state of the joint's bus
  bool command_finite = true;             // this cycle's command has no NaN/Inf
  // Feedback for the plausibility checks (observe() fills them from the driver).
  std::uint32_t replies = 0;              // valid replies since the last step; 0 with reply = true counts as 1
  std::uint32_t rejected_values = 0;      // replies the driver refused for their decoded values
  float q = 0.0f, qd = 0.0f, tau = 0.0f;  // driver state after this cycle's replies
  float tau_command = 0.0f;               // torque the command asks at that state (stale check)
};

struct JointSupervision {
  JointMode mode = JointMode::kDisabled;
  std::uint16_t faults = kFaultNone;
  std::uint32_t cycles_in_mode = 0;      // steps already spent in `mode`
  std::uint32_t cycles_since_reply = 0;  // saturating
  FeedbackCheckState feedback{};         // plausibility state and per-check counters
};

struct RobotStatus {
  RobotMode mode = RobotMode::kDisabled;
  std::uint16_t faults = kFaultNone;  // union of all joints' latched faults
  std::int32_t first_faulted_joint = -1;
  std::uint16_t first_fault = kFaultNone;
  std::uint64_t fault_step = 0;  // step in which first_fault was detected
  std::uint64_t step = 0;        // steps so far
};

struct SupervisorOptions {
  std::uint32_t reply_deadline_cycles = 3;      // D
  std::uint32_t damping_cycles = 200;           // K: long enough to brake a swinging leg
  std::uint32_t disable_repeats = 3;            // R
  std::uint32_t recovery_timeout_cycles = 100;  // give up a recovery attempt after this
  FeedbackCheckOptions feedback{};              // plausibility of joint feedback (N and margins)
};

enum class SupervisorConfigStatus : std::uint8_t {
  kOk = 0,
  kWrongCount = 1,  // not one JointFeedbackLimits per joint
  kBadLimits = 2,   // a joint's limits fail check_feedback_limits (config_error_joint() says which)
  kBadOptions = 3,  // options().feedback fails check_feedback_options
  kBusy = 4,        // some joint is not disabled: limits change only while nothing runs
};

/// Size-erased supervisor; use Supervisor<N>.
class SupervisorBase {
 public:
  SupervisorBase(const SupervisorBase&) = delete;
  SupervisorBase& operator=(const SupervisorBase&) = delete;

  std::size_t joints() const { return count_; }
  const SupervisorOptions& options() const { return options_; }
  const JointSupervision& joint(std::size_t i) const {
    HQPCTL_ASSERT(i < count_);
    return joints_[i];
  }
  const RobotStatus& status() const { return status_; }

  /// The joints' limits for the range/jump/velocity/torque checks (copied). Until it returned
  /// kOk only the duplicate and non-finite checks run. Anything but kOk leaves the previous
  /// configuration in place.
  SupervisorConfigStatus configure_feedback(const JointFeedbackLimits* limits, std::size_t n);
  bool feedback_configured() const { return limits_configured_; }
  /// Joint whose limits made the last configure_feedback fail with kBadLimits (else -1).
  std::int32_t config_error_joint() const { return config_error_joint_; }
  const JointFeedbackLimits& feedback_limits(std::size_t i) const {
    HQPCTL_ASSERT(i < count_);
    return limits_[i];
  }

  RequestStatus request_enable();
  RequestStatus request_disable();
  RequestStatus request_recovery();

  /// One control cycle: obs[0..joints()) in, actions[0..joints()) out.
  void step(const JointObservation* obs, JointAction* actions);

 protected:
  SupervisorBase(JointSupervision* storage, JointFeedbackLimits* limits, std::size_t capacity, std::size_t count,
                 const SupervisorOptions& options)
      : joints_(storage), limits_(limits), count_(count < capacity ? count : capacity), options_(options) {
    // more joints than storage is a programmer error; a release build runs the first `capacity`
    HQPCTL_ASSERT(count <= capacity);
  }
  ~SupervisorBase() = default;

 private:
  std::uint16_t detect(std::size_t i, const JointObservation& o);
  JointAction act(JointSupervision& s, const JointObservation& o);
  void update_status();

  JointSupervision* joints_;
  JointFeedbackLimits* limits_;
  std::size_t count_;
  SupervisorOptions options_;
  RobotStatus status_{};
  bool limits_configured_ = false;
  std::int32_t config_error_joint_ = -1;
};

template <std::size_t N>
class Supervisor final : public SupervisorBase {
  static_assert(N > 0, "at least one joint");

 public:
  explicit Supervisor(std::size_t count = N, const SupervisorOptions& options = SupervisorOptions{})
      : SupervisorBase(storage_, limits_storage_, N, count, options) {}

 private:
  JointSupervision storage_[N];
  JointFeedbackLimits limits_storage_[N];
};

}  // namespace hqpctl::hal
