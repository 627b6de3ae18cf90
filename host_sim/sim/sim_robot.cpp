#include "host_sim/sim/sim_robot.h"

#include <Eigen/Geometry>

#include "firmware/control_loop/can_imu.h"

namespace hqpctl::sim {

hal::MitDriveModel drive_model_for_joint(int joint) {
  return joint % 3 == 2 ? hal::MitDriveModel::kAk80_6_V2_Belt1_5 : hal::MitDriveModel::kAk80_6_V2;
}

hal::MitLimits limits_for_joint(int joint) { return hal::mit_limits_for(drive_model_for_joint(joint)); }

SimRobot::SimRobot(MujocoPlant& plant, const SimRobotOptions& options)
    : plant_(plant),
      opt_(options),
      rng_(options.seed),
      nq_(0.0, 1.0),
      nqd_(0.0, 1.0),
      imu_rng_(options.seed ^ 0x9E3779B97F4A7C15ull) {
  for (int j = 0; j < plant.num_joints(); ++j) {
    hal::SimMitDriveConfig c;
    c.motor_id = static_cast<std::uint8_t>(opt_.first_motor_id + static_cast<std::uint32_t>(j));
    c.reply_can_id = opt_.reply_can_id;
    c.limits = limits_for_joint(j);
    drives_.emplace_back(c);
  }
  tau_.assign(drives_.size(), 0.0);
}

void SimRobot::set_drive_silent(int joint, bool silent) { drives_[static_cast<std::size_t>(joint)].set_silent(silent); }

LockstepStatus SimRobot::serve_cycle(hal::CanBus& bus, std::uint32_t wall_timeout_us) {
  // 1. Commands until SYNC(k): each drive answers at once with the state it senses now.
  for (;;) {
    hal::CanFrame f;
    const hal::RxStatus s = bus.receive(f, wall_timeout_us);
    if (s == hal::RxStatus::kTimeout) return LockstepStatus::timeout;
    if (s != hal::RxStatus::kOk) return LockstepStatus::bus_error;
    std::uint32_t k = 0;
    if (is_lockstep_frame(f, kSyncId, &k)) {
      if (k != cycle_) return LockstepStatus::out_of_step;
      break;
    }
    bool mine = false;
    for (std::size_t j = 0; j < drives_.size() && !mine; ++j) {
      if (f.extended() || f.id != drives_[j].config().motor_id) continue;
      const int ji = static_cast<int>(j);
      // The drive senses the plant with encoder noise. Noise draws happen only for frames a
      // drive answers, in bus order: deterministic.
      const double q = plant_.joint_q(ji) + (opt_.noise_q > 0.0 ? opt_.noise_q * noise(nq_) : 0.0);
      const double qd = plant_.joint_qd(ji) + (opt_.noise_qd > 0.0 ? opt_.noise_qd * noise(nqd_) : 0.0);
      drives_[j].set_plant_state(static_cast<float>(q), static_cast<float>(qd));
      if (opt_.reply_delay_cycles > 0) {
        delay_bus_.release = cycle_ + opt_.reply_delay_cycles;
        mine = drives_[j].handle(f, delay_bus_);
      } else {
        mine = drives_[j].handle(f, bus);
      }
      if (drives_[j].counters().reply_failures != 0) return LockstepStatus::bus_error;
    }
    if (!mine) ++foreign_;
  }
  // Delayed replies whose time has come.
  while (!delay_bus_.held.empty() && delay_bus_.held.front().release_cycle <= cycle_) {
    if (bus.send(delay_bus_.held.front().frame) != hal::TxStatus::kOk) return LockstepStatus::bus_error;
    delay_bus_.held.pop_front();
  }
  // 2. The base state, as an IMU/estimator node would send it (read from the simulator).
  const BaseState b = plant_.base();
  firmware::BaseMeasurement<double> m;
  m.position = b.position;
  m.quat_wxyz = b.quat_wxyz;
  m.linear_vel_world = b.linear_vel_world;
  m.angular_vel_body = b.angular_vel_body;
  hal::CanFrame imu[firmware::kImuFrames];
  const std::uint32_t sample = imu_counter_++;  // both sets of one instant carry its number
  firmware::encode_imu(m, sample, opt_.imu_base_id, imu);
  for (const hal::CanFrame& f : imu) {
    if (bus.send(f) != hal::TxStatus::kOk) return LockstepStatus::bus_error;
  }
  if (opt_.imu_sensor && send_imu_sensor(bus, b, sample) != hal::TxStatus::kOk) return LockstepStatus::bus_error;
  // 3. One physics period under the drives' torque laws.
  for (std::size_t j = 0; j < drives_.size(); ++j) {
    const int ji = static_cast<int>(j);
    tau_[j] = static_cast<double>(
        drives_[j].torque(static_cast<float>(plant_.joint_q(ji)), static_cast<float>(plant_.joint_qd(ji))));
    plant_.set_joint_torque(ji, tau_[j]);
  }
  plant_status_ = plant_.step();
  // 4. Done: the controller may read this cycle's frames.
  if (bus.send(make_lockstep_frame(kStepDoneId, cycle_)) != hal::TxStatus::kOk) return LockstepStatus::bus_error;
  ++cycle_;
  return plant_status_ == PlantStatus::ok ? LockstepStatus::ok : LockstepStatus::plant_failed;
}

double SimRobot::noise(std::normal_distribution<double>& d) { return d(rng_); }

hal::TxStatus SimRobot::send_imu_sensor(hal::CanBus& bus, const BaseState& b, std::uint32_t sample) {
  const double dt = plant_.timestep();
  const Eigen::Quaterniond q(b.quat_wxyz[0], b.quat_wxyz[1], b.quat_wxyz[2], b.quat_wxyz[3]);
  Eigen::Vector3d a = Eigen::Vector3d::Zero();
  for (int k = 0; k < 3; ++k) {
    const std::size_t i = static_cast<std::size_t>(k);
    if (have_last_vel_) a(k) = (b.linear_vel_world[i] - last_vel_[i]) / dt;
    last_vel_[i] = b.linear_vel_world[i];
  }
  have_last_vel_ = true;
  const Eigen::Vector3d f = q.normalized().conjugate() * (a + Eigen::Vector3d(0.0, 0.0, 9.81));
  firmware::ImuSample<double> s;
  for (int k = 0; k < 3; ++k) {
    const std::size_t i = static_cast<std::size_t>(k);
    s.gyro[i] = b.angular_vel_body[i] + opt_.gyro_bias[i] + opt_.gyro_noise * unit_(imu_rng_);
    s.accel[i] = f(k) + opt_.accel_noise * unit_(imu_rng_);
  }
  hal::CanFrame frames[firmware::kImuSensorFrames];
  firmware::encode_imu_sensor(s, sample, opt_.imu_sensor_base_id, frames);
  for (const hal::CanFrame& fr : frames) {
    const hal::TxStatus st = bus.send(fr);
    if (st != hal::TxStatus::kOk) return st;
  }
  return hal::TxStatus::kOk;
}

}  // namespace hqpctl::sim
