#pragma once
// The 1 kHz control step, the same code on the target and on the host. It reads top to bottom:
//
//   read drives  : drain the bus; replies go to the joint drivers, IMU frames to the receiver
//   state        : assemble RobotState from the drivers' states and the base measurement
//   WBC step     : the controller (whole-body controller or joint-PD stand) → setpoints
//   supervise    : reply deadlines, drive error codes, bus-off, non-finite commands,
//                  implausible joint feedback (hal/supervision) → per joint: command, damp,
//                  enable or disable
//   write drives : one frame per drive
//
// No heap, no host headers: the bus, the drivers, the controller and the clock are passed in.
// Start-up: "enter motor mode" to every drive; once all have answered (the supervisor's
// kRunning) the controller starts from the measured state. A stop is latched: re-enabling
// after a fault is an explicit request on the robot, never automatic.
// The joints' feedback limits (ControlLoopOptions::joint_limits) are required: without a valid
// set the loop enables nothing and reports kLoopFaultConfig.
#include <array>
#include <cstdint>

#include "firmware/control_loop/can_imu.h"
#include "firmware/control_loop/controller.h"
#include "firmware/control_loop/phase_hook.h"
#include "firmware/control_loop/robot_state.h"
#include "hal/can/can_bus.h"
#include "hal/joint/joint_driver.h"
#include "hal/supervision/supervised_action.h"
#include "hal/supervision/supervisor.h"

namespace hqpctl::firmware {

enum class LoopPhase : std::uint8_t {
  enabling = 0,  // enable frames sent, waiting for every drive's first reply
  running = 1,   // controller in charge
  damping = 2,   // stopping: drives get kp = 0, kd = damping_kd, tau = 0, then disable frames
  disabled = 3,  // every drive told to leave motor mode (latched after a fault)
};

enum class BaseSource : std::uint8_t { kBaseStateFrames = 0, kImuSensor = 1 };

template <typename Scalar>
struct ControlLoopOptions {
  Scalar period = Scalar(1e-3);  // s
  // Joint supervision (hal/supervision): a drive without a reply for reply_deadline_cycles
  // cycles, a drive error code, bus-off or link down, or a non-finite command stops the robot:
  // every drive gets damping for damping_cycles cycles, then disable_repeats disable frames.
  // At 1 kHz with the defaults: damping 3 cycles after a drive's last reply, disabled 206.
  // Implausible feedback (supervision.feedback: range, jump, velocity, torque, duplicate,
  // non-finite) stops the robot after supervision.feedback.implausible_cycles cycles (3).
  // supervision.feedback.period_s is set from `period`.
  hal::SupervisorOptions supervision{};
  // What each joint can report (range from the robot's description, velocity and torque from
  // its drive): joint_feedback_limits.h builds them. Default-constructed = not configured.
  std::array<hal::JointFeedbackLimits, kNumJoints> joint_limits{};
  Scalar damping_kd = Scalar(1.0);          // N m s / rad: slows the fall without fighting it
  std::uint32_t max_frames_per_cycle = 64;  // bounded read loop
  // Cycles without a base measurement before the loop stops the robot (an IMU stand-in that
  // went silent). 3, as for the drives. Before that a late sample holds the last command.
  std::uint32_t imu_deadline_cycles = 3;
  // Which sample makes the base state fresh: the base-state frames (an estimator node, the
  // simulation's truth), or the IMU sensor's (set_imu_sensor(); the controller estimates the
  // base itself from RobotState::imu, e.g. WbcStandOptions::estimate_base).
  BaseSource base_source = BaseSource::kBaseStateFrames;
};

// Why the loop stopped the robot: hal's supervision bits (hal::FaultBit, bits 0..15) and the
// loop's own (bits 16..).
enum LoopFaultBits : std::uint32_t {
  kLoopFaultController = 1u << 16,  // the controller reported invalid input / solver failure
  kLoopFaultImu = 1u << 17,         // no base measurement for imu_deadline_cycles
  kLoopFaultConfig = 1u << 18,      // joint_limits or supervision.feedback invalid: nothing enabled
  kLoopFaultOverrun = 1u << 19,     // the driver's deadline: steps kept overrunning their period
};
inline constexpr std::uint32_t kLoopFaultMask = 0xFFFF0000u;

template <typename Scalar>
struct CycleReport {
  LoopPhase phase = LoopPhase::enabling;
  std::uint32_t faults = 0;         // latched: hal::FaultBit | LoopFaultBits
  std::int32_t faulted_joint = -1;  // first joint that faulted (hal's first_faulted_joint)
  std::uint32_t frames_read = 0;
  std::uint32_t frames_unclaimed = 0;
  std::int64_t controller_ns = 0;  // CPU time of the controller step (if a clock is set)
  ControllerStatus controller_status = ControllerStatus::ok;
  std::uint16_t solver_iterations = 0;
  // True when this cycle re-sent the last command because the base sample was late (inside
  // imu_deadline_cycles): holding is smoother than a millisecond of damping with zero torque.
  bool command_held = false;
};

template <typename Scalar>
class ControlLoop {
 public:
  using CpuClock = std::int64_t (*)();

  ControlLoop(hal::CanBus& bus, hal::JointDriver* const (&drives)[kNumJoints], Controller<Scalar>& controller,
              CanImuReceiver<Scalar>& imu, const ControlLoopOptions<Scalar>& options = ControlLoopOptions<Scalar>(),
              CpuClock cpu_clock = nullptr);

  // One control cycle. Time is the loop's own count of periods (never a wall clock).
  const CycleReport<Scalar>& step(Mode mode);

  // Stops the robot from the next step on through the same bounded path as a controller fault
  // (damping, then disable frames), latching `loop_faults` (bits of kLoopFaultMask, e.g.
  // kLoopFaultOverrun): for what only the code around the loop sees, such as a timer-driven
  // task's overruns (firmware/control_task). Latched like every stop.
  void request_stop(std::uint32_t loop_faults) { requested_faults_ |= loop_faults & kLoopFaultMask; }
  // Optional: marks the end of decode, supervision and encode in every step (the controller
  // marks its own phases). Profiling; default none.
  void set_phase_hook(const PhaseHook& hook) { hook_ = hook; }
  // Optional: the IMU sensor's frames on the same bus (RobotState::imu); required for
  // BaseSource::kImuSensor (without it the base is never fresh and the robot stays damped).
  void set_imu_sensor(CanImuSensorReceiver<Scalar>* receiver) { imu_sensor_ = receiver; }

  const RobotState<Scalar>& state() const { return state_; }
  const ControllerOutput<Scalar>& output() const { return out_; }
  // What each drive was sent this cycle, as a setpoint (damping and disable frames included:
  // a disable frame shows as all zeros).
  const JointSetpoints<Scalar>& sent() const { return sent_; }
  const CycleReport<Scalar>& report() const { return report_; }
  const hal::RobotStatus& supervision() const { return sup_.status(); }
  const hal::SupervisorBase& supervisor() const { return sup_; }
  // kOk unless the constructor refused the configuration (then kLoopFaultConfig is reported).
  hal::SupervisorConfigStatus config_status() const { return config_status_; }
  std::uint64_t cycles() const { return cycle_; }

 private:
  // The phases of step(), in order.
  std::uint32_t base_samples() const;  // the count of the sample that makes the base fresh
  void read_bus();
  void assemble_state();
  void decode();
  bool run_controller(Mode mode);
  void supervise(bool have_command, hal::JointCommand (&cmd)[kNumJoints], hal::JointAction (&act)[kNumJoints]);
  void write_drives(const hal::JointCommand (&cmd)[kNumJoints], const hal::JointAction (&act)[kNumJoints],
                    bool* any_damp, bool* all_disabled);
  void update_phase(bool any_damp, bool all_disabled);

  hal::CanBus& bus_;
  hal::JointDriver* drives_[kNumJoints];
  Controller<Scalar>& controller_;
  CanImuReceiver<Scalar>& imu_;
  CanImuSensorReceiver<Scalar>* imu_sensor_ = nullptr;
  ControlLoopOptions<Scalar> opt_;
  CpuClock cpu_clock_;
  hal::Supervisor<kNumJoints> sup_;
  hal::ObservationCursor seen_[kNumJoints] = {};
  RobotState<Scalar> state_{};
  ControllerOutput<Scalar> out_{};
  JointSetpoints<Scalar> sent_{};
  CycleReport<Scalar> report_{};
  std::uint64_t cycle_ = 0;
  std::uint32_t imu_samples_seen_ = 0;
  bool last_command_ok_ = false;  // the controller's last output is a valid command to hold
  std::uint32_t cycles_without_imu_ = 0;
  bool started_ = false;
  bool stop_requested_ = false;
  hal::SupervisorConfigStatus config_status_ = hal::SupervisorConfigStatus::kOk;
  std::uint32_t requested_faults_ = 0;
  PhaseHook hook_{};
};

extern template class ControlLoop<float>;
extern template class ControlLoop<double>;

}  // namespace hqpctl::firmware
