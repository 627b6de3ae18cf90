#pragma once
// The 1 kHz control step, the same code on the target and on the host. It reads top to bottom:
//
//   read drives  : drain the bus; replies go to the joint drivers, IMU frames to the receiver
//   state        : assemble RobotState from the drivers' states and the base measurement
//   supervise    : reply deadlines, drive error codes, bus-off (hal/supervision)
//   WBC step     : the controller (whole-body controller or joint-PD stand) → setpoints
//   commands     : supervised setpoints (damping where a fault demands it)
//   write drives : one frame per drive
//
// No heap, no host headers: the bus, the drivers, the controller and the clock are passed in.
// Start-up: the first cycles send "enter motor mode" to every drive until each has answered
// (at most Options::max_enable_cycles), then the controller starts from the measured state.
#include <cstdint>

#include "firmware/control_loop/can_imu.h"
#include "firmware/control_loop/controller.h"
#include "firmware/control_loop/robot_state.h"
#include "hal/can/can_bus.h"
#include "hal/joint/joint_driver.h"

namespace hqpctl::firmware {

enum class LoopPhase : std::uint8_t {
  enabling = 0,  // waiting for every drive's first reply
  running = 1,   // controller in charge
  damping = 2,   // a fault: every drive gets kp = 0, kd = damping_kd, tau = 0
  disabled = 3,  // damping held long enough: drives told to exit motor mode
};

template <typename Scalar>
struct ControlLoopOptions {
  Scalar period = Scalar(1e-3);           // s
  // A drive whose last reply is older than this is faulted. 3 periods: one late reply is
  // tolerated (a busy bus), a drive that stopped answering is caught within 4 cycles.
  std::int64_t reply_deadline_ns = 3000000;
  int max_enable_cycles = 20;             // drives that never answer: fault after this
  Scalar damping_kd = Scalar(1.0);        // N m s / rad: slows the fall without fighting it
  int damping_cycles_before_disable = 2000;  // 2 s of damping, then exit motor mode
  std::uint32_t max_frames_per_cycle = 64;   // bounded read loop
};

// Why the loop left `running` (bit set).
enum FaultBits : std::uint32_t {
  kFaultNone = 0,
  kFaultReplyDeadline = 1u << 0,  // a drive stopped answering
  kFaultDriveError = 1u << 1,     // a drive reported an error code
  kFaultBus = 1u << 2,            // bus-off or link down
  kFaultController = 1u << 3,     // the controller reported invalid input / solver failure
  kFaultEnable = 1u << 4,         // a drive never answered the enable request
  kFaultImu = 1u << 5,            // no base measurement arrived this cycle
};

template <typename Scalar>
struct CycleReport {
  LoopPhase phase = LoopPhase::enabling;
  std::uint32_t faults = kFaultNone;        // sticky since the fault
  std::int32_t faulted_joint = -1;          // first joint that missed its deadline / erred
  std::uint32_t frames_read = 0;
  std::uint32_t frames_unclaimed = 0;
  std::int64_t controller_ns = 0;           // CPU time of the controller step (if a clock is set)
  ControllerStatus controller_status = ControllerStatus::ok;
  std::uint16_t solver_iterations = 0;
};

template <typename Scalar>
class ControlLoop {
 public:
  using CpuClock = std::int64_t (*)();

  ControlLoop(hal::CanBus& bus, hal::JointDriver* const (&drives)[kNumJoints], Controller<Scalar>& controller,
              CanImuReceiver<Scalar>& imu, const ControlLoopOptions<Scalar>& options = ControlLoopOptions<Scalar>(),
              CpuClock cpu_clock = nullptr);

  // One cycle at time now_ns on the bus's clock (the drivers' reply timestamps use it too).
  const CycleReport<Scalar>& step(std::int64_t now_ns, Mode mode);

  const RobotState<Scalar>& state() const { return state_; }
  const ControllerOutput<Scalar>& output() const { return out_; }
  const JointSetpoints<Scalar>& sent() const { return sent_; }
  const CycleReport<Scalar>& report() const { return report_; }
  std::uint64_t cycles() const { return cycle_; }
  // Cycles spent in damping or disabled so far (the reaction time after a fault is the cycle
  // of the fault's detection minus the injection; see README).
  std::uint64_t fault_cycle() const { return fault_cycle_; }

 private:
  void read_bus();
  void assemble_state(std::int64_t now_ns);
  void supervise(std::int64_t now_ns);
  void write_drives();
  void enter_damping(std::uint32_t why, int joint);

  hal::CanBus& bus_;
  hal::JointDriver* drives_[kNumJoints];
  Controller<Scalar>& controller_;
  CanImuReceiver<Scalar>& imu_;
  ControlLoopOptions<Scalar> opt_;
  CpuClock cpu_clock_;
  RobotState<Scalar> state_{};
  ControllerOutput<Scalar> out_{};
  JointSetpoints<Scalar> sent_{};
  CycleReport<Scalar> report_{};
  std::uint64_t cycle_ = 0;
  std::uint64_t fault_cycle_ = 0;
  std::uint32_t imu_samples_seen_ = 0;
  int damping_cycles_ = 0;
};

extern template class ControlLoop<float>;
extern template class ControlLoop<double>;

}  // namespace hqpctl::firmware
