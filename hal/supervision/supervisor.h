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
// Faults (detected in kEnabling/kActive): no valid reply for D = reply_deadline_cycles
// consecutive cycles (kEnabling: D cycles after the enable frame), a drive error code, the
// joint's bus bus-off or link down, a non-finite command. A fault of ANY joint stops the robot:
// in the same step every other enabling/active joint enters kDamping too (fault kRobotStop).
//
// Bounds (1 step = 1 control cycle; D, K, R from Options). If the fault is detected in step n
// (for a deadline: n = last step with a reply + D):
//   steps n .. n+K-1      every stopping joint gets a damping command (kp 0, kd > 0, tau 0)
//   steps n+K .. n+K+R-1  it gets a disable frame (R repeats: one lost frame must not leave a
//                         drive enabled)
//   step  n+K+R           mode kFaulted (kDisabled for request_disable); nothing more is sent.
// So a silent drive is commanded to disable at most D+K cycles after its last reply and the
// robot reports kStopping from step n on. Defaults at 1 kHz: D 3, K 200, R 3 -> 206 ms.
// Re-enabling after a fault needs request_recovery() and then request_enable(): never automatic.
#include <cstddef>
#include <cstdint>

#include "hal/can/can_status.h"
#include "hal/joint/joint_types.h"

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

/// Fault bits (latched in JointSupervision::faults until a successful recovery).
enum FaultBit : std::uint16_t {
  kFaultNone = 0,
  kFaultDeadline = 1u << 0,
  kFaultDriveError = 1u << 1,
  kFaultBusOff = 1u << 2,
  kFaultLinkDown = 1u << 3,
  kFaultNonFiniteCommand = 1u << 4,
  kFaultRobotStop = 1u << 5,  // another joint faulted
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
  kStopping = 3,    // some joint damping/disabling
  kFaulted = 4,     // latched fault; needs request_recovery()
  kRecovering = 5,
};

enum class RequestStatus : std::uint8_t {
  kAccepted = 0,
  kRejectedFaulted = 1,  // latched fault: request_recovery() first
  kRejectedBusy = 2,     // not in a mode where the request applies
};

struct JointObservation {
  bool reply = false;                    // a valid reply arrived since the last step
  DriveFault fault = DriveFault::kNone;  // drive's latest error code
  BusState bus = BusState::kErrorActive; // state of the joint's bus
  bool command_finite = true;            // this cycle's command has no NaN/Inf
};

struct JointSupervision {
  JointMode mode = JointMode::kDisabled;
  std::uint16_t faults = kFaultNone;
  std::uint32_t cycles_in_mode = 0;     // steps already spent in `mode`
  std::uint32_t cycles_since_reply = 0; // saturating
};

struct RobotStatus {
  RobotMode mode = RobotMode::kDisabled;
  std::uint16_t faults = kFaultNone;  // union of all joints' latched faults
  std::int32_t first_faulted_joint = -1;
  std::uint16_t first_fault = kFaultNone;
  std::uint64_t fault_step = 0;       // step in which first_fault was detected
  std::uint64_t step = 0;             // steps so far
};

struct SupervisorOptions {
  std::uint32_t reply_deadline_cycles = 3;      // D
  std::uint32_t damping_cycles = 200;           // K: long enough to brake a swinging leg
  std::uint32_t disable_repeats = 3;            // R
  std::uint32_t recovery_timeout_cycles = 100;  // give up a recovery attempt after this
};

/// Size-erased supervisor; use Supervisor<N>.
class SupervisorBase {
 public:
  SupervisorBase(const SupervisorBase&) = delete;
  SupervisorBase& operator=(const SupervisorBase&) = delete;

  std::size_t joints() const { return count_; }
  const SupervisorOptions& options() const { return options_; }
  const JointSupervision& joint(std::size_t i) const { return joints_[i]; }
  const RobotStatus& status() const { return status_; }

  RequestStatus request_enable();
  RequestStatus request_disable();
  RequestStatus request_recovery();

  /// One control cycle: obs[0..joints()) in, actions[0..joints()) out.
  void step(const JointObservation* obs, JointAction* actions);

 protected:
  SupervisorBase(JointSupervision* storage, std::size_t capacity, std::size_t count,
                 const SupervisorOptions& options)
      : joints_(storage), count_(count < capacity ? count : capacity), options_(options) {}
  ~SupervisorBase() = default;

 private:
  std::uint16_t detect(const JointSupervision& s, const JointObservation& o) const;
  JointAction act(JointSupervision& s, const JointObservation& o);
  void update_status();

  JointSupervision* joints_;
  std::size_t count_;
  SupervisorOptions options_;
  RobotStatus status_{};
};

template <std::size_t N>
class Supervisor final : public SupervisorBase {
  static_assert(N > 0, "at least one joint");

 public:
  explicit Supervisor(std::size_t count = N, const SupervisorOptions& options = SupervisorOptions{})
      : SupervisorBase(storage_, N, count, options) {}

 private:
  JointSupervision storage_[N];
};

}  // namespace hqpctl::hal
