#pragma once
// The bundled quadruped as the target firmware configures it: which MIT drive sits at which
// joint, the bus ids, the control loop's options and the whole-body controller's options. The
// host simulation (host_sim) configures its controller side the same way from the MJCF through
// MuJoCo; tests/host_sim checks that both agree field by field, and the replay test fails if
// the recording's stand height differs from kStandHeight (the replayed commands would differ).
// Host and target (header only).
#include <cstdint>

#include "core/model/robots/quadruped.h"
#include "firmware/control_loop/can_imu.h"
#include "firmware/control_loop/control_loop.h"
#include "firmware/control_loop/joint_feedback_limits.h"
#include "firmware/control_loop/wbc_stand_controller.h"
#include "hal/mit/mit_joint_driver.h"
#include "hal/mit/mit_limits.h"

namespace hqpctl::firmware::quadruped {

using Robot = model::robots::Quadruped;

// Base height of the stand keyframe with the lowest foot sphere on the floor, as the plant
// computes it at reset (MuJoCo's forward kinematics of host_sim/models/quadruped.xml; the foot
// spheres' radius is not part of the robot description the target has). 17 digits: exact.
inline constexpr double kStandHeight = 0.29999999433945884;

// Motor ids 1..12 in model joint order (FL, FR, RL, RR x hip abduction, hip flexion, knee);
// every drive replies on the master id 0 with its motor id in byte 0.
inline constexpr std::uint32_t kReplyCanId = 0;
inline constexpr std::uint8_t motor_id(int joint) { return static_cast<std::uint8_t>(1 + joint); }

// Hips: AK80-6 V2; knees: the same drive behind the 1.5:1 belt.
inline hal::MitDriveModel drive_model(int joint) {
  return joint % 3 == 2 ? hal::MitDriveModel::kAk80_6_V2_Belt1_5 : hal::MitDriveModel::kAk80_6_V2;
}

inline hal::MitDriverConfig driver_config(int joint) {
  hal::MitDriverConfig c;
  c.motor_id = motor_id(joint);
  c.reply_can_id = kReplyCanId;
  c.limits = hal::mit_limits_for(drive_model(joint));
  return c;
}

template <typename Scalar>
ControlLoopOptions<Scalar> loop_options() {
  ControlLoopOptions<Scalar> o;
  o.period = static_cast<Scalar>(Robot::kTimestep);
  o.supervision.reply_deadline_cycles = 3;
  for (int j = 0; j < kNumJoints; ++j) {
    o.joint_limits[static_cast<std::size_t>(j)] = joint_feedback_limits<Robot>(j, hal::mit_limits_for(drive_model(j)));
  }
  return o;
}

template <typename Scalar>
WbcStandOptions<Scalar> wbc_options() {
  WbcStandOptions<Scalar> o;
  for (int j = 0; j < kNumJoints; ++j)
    o.stand_q[static_cast<std::size_t>(j)] = static_cast<Scalar>(Robot::kKey_stand[7 + j]);
  o.stand_height = static_cast<Scalar>(kStandHeight);
  return o;
}

// Frames per control cycle on the bus, from the robot: one reply per drive and the IMU's set
// (received), one command per drive (sent). The MCU bus's rings hold one cycle's frames
// (rounded up to a power of two, as SpscRing needs); the SLCAN link adds its lockstep frame.
inline constexpr std::uint32_t kFramesReceivedPerCycle = kNumJoints + kImuFrames;
inline constexpr std::uint32_t kFramesSentPerCycle = kNumJoints;
constexpr std::uint32_t ring_capacity(std::uint32_t frames) {
  std::uint32_t n = 2;
  while (n < frames) n *= 2;
  return n;
}
inline constexpr std::uint32_t kRxRingFrames = ring_capacity(kFramesReceivedPerCycle + 1);
inline constexpr std::uint32_t kTxRingFrames = ring_capacity(kFramesSentPerCycle + 1);

}  // namespace hqpctl::firmware::quadruped
