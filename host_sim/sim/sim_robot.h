#pragma once
// The robot side of the simulation: the MuJoCo plant, one simulated MIT-mode drive per joint
// (hal/sim: protocol, quantization, drive law tau = kp (q_des - q) + kd (qd_des - qd) + tau_ff,
// saturation; evaluated at the physics rate, the finest time the plant sees),
// and the IMU/estimator stand-in, all speaking CAN. It serves one lockstep cycle at a time
// (lockstep.h): answer every command with a reply, send the base state, step the physics with
// the drives' torques, send STEP_DONE. Used in-process by hqp_sim and as its own process by
// sim_drives. Host only.
#include <array>
#include <cstdint>
#include <deque>
#include <random>
#include <vector>

#include "hal/can/can_bus.h"
#include "hal/mit/mit_limits.h"
#include "host_sim/plant/mujoco_plant.h"
#include "host_sim/sim/lockstep.h"
#include "hal/sim/sim_mit_drive.h"

namespace hqpctl::sim {

struct SimRobotOptions {
  std::uint64_t seed = 1;
  double noise_q = 0.0;              // rad, std of the reported position (encoder noise)
  double noise_qd = 0.0;             // rad/s, std of the reported velocity
  std::uint32_t reply_can_id = 0;    // MIT master id
  std::uint32_t first_motor_id = 1;  // joint i has motor id first_motor_id + i
  std::uint32_t imu_base_id = 0x090;
  // Extra latency of the drives' replies, in control cycles: a reply to the command of cycle k
  // reaches the bus in cycle k + reply_delay_cycles (a slow or congested bus). 0 = at once.
  std::uint32_t reply_delay_cycles = 0;
  // An IMU sensor (gyroscope + accelerometer at the base origin, base axes) on CAN, sampled with
  // the base state (firmware/control_loop/can_imu.h, 4 frames from imu_sensor_base_id): the
  // gyroscope reads the true angular velocity + gyro_bias + white noise, the accelerometer the
  // specific force R^T (a + g0) from the base velocity's backward difference + white noise.
  bool imu_sensor = false;
  std::uint32_t imu_sensor_base_id = 0x0A0;
  std::array<double, 3> gyro_bias{0.004, -0.003, 0.002};  // rad/s
  double gyro_noise = 2e-3;                               // rad/s, per sample
  double accel_noise = 0.05;                              // m/s^2, per sample
};

// Drives of the bundled quadruped: AK80-6 V2 on the hips; on the knees the AK80-6 V2 behind a
// 1.5:1 belt with its torque range set to +-18 N m at the joint (hal::MitDriveModel). The DBC
// (hal/dbc/quadruped_mit.dbc) declares the same type per motor id (joint + 1).
hal::MitDriveModel drive_model_for_joint(int joint);
hal::MitLimits limits_for_joint(int joint);

class SimRobot {
 public:
  SimRobot(MujocoPlant& plant, const SimRobotOptions& options);

  // Serves cycle k (see lockstep.h). wall_timeout_us bounds each wait for a frame.
  LockstepStatus serve_cycle(hal::CanBus& bus, std::uint32_t wall_timeout_us);

  // Fault injection: a silent drive stops answering (hal's set_silent); it still hears and
  // applies commands, as a drive whose reply path broke would.
  void set_drive_silent(int joint, bool silent);
  void set_push(const std::array<double, 3>& force_world) { plant_.set_base_push(force_world); }

  double applied_torque(int joint) const { return tau_[static_cast<std::size_t>(joint)]; }
  const hal::SimMitDrive& drive(int joint) const { return drives_[static_cast<std::size_t>(joint)]; }
  std::uint32_t cycle() const { return cycle_; }
  PlantStatus plant_status() const { return plant_status_; }
  // Frames the robot side received that were neither commands, specials nor SYNC.
  std::uint32_t foreign_frames() const { return foreign_; }

 private:
  double noise(std::normal_distribution<double>& d);
  hal::TxStatus send_imu_sensor(hal::CanBus& bus, const BaseState& b, std::uint32_t sample);

  // Collects the drives' replies for later release (reply_delay_cycles > 0).
  class DelayBus final : public hal::CanBus {
   public:
    hal::TxStatus send(const hal::CanFrame& f) override {
      held.push_back({release, f});
      return hal::TxStatus::kOk;
    }
    hal::RxStatus receive(hal::CanFrame&, std::uint32_t) override { return hal::RxStatus::kTimeout; }
    hal::BusState state() const override { return hal::BusState::kErrorActive; }
    hal::BusCounters counters() const override { return {}; }
    struct Held {
      std::uint32_t release_cycle;
      hal::CanFrame frame;
    };
    std::deque<Held> held;
    std::uint32_t release = 0;
  };
  DelayBus delay_bus_;

  MujocoPlant& plant_;
  SimRobotOptions opt_;
  std::vector<hal::SimMitDrive> drives_;
  std::vector<double> tau_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> nq_;
  std::normal_distribution<double> nqd_;
  std::uint32_t cycle_ = 0;
  std::uint32_t imu_counter_ = 0;
  std::mt19937_64 imu_rng_;  // its own stream: the joints' noise stays the same with or without it
  std::normal_distribution<double> unit_{0.0, 1.0};
  std::array<double, 3> last_vel_{};
  bool have_last_vel_ = false;
  std::uint32_t foreign_ = 0;
  PlantStatus plant_status_ = PlantStatus::ok;
};

}  // namespace hqpctl::sim
