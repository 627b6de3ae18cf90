#pragma once
// The joints' feedback limits for hal's plausibility checks, from configuration: the joint's
// position range from the robot's description (core/model: the MJCF joint range, as the
// whole-body controller uses it) and velocity/torque from the drive's ranges (what the drive
// can report). Here because firmware/ is where core and hal meet: hal takes plain numbers.
//
//   ControlLoopOptions<double> o;
//   for (int j = 0; j < kNumJoints; ++j)
//     o.joint_limits[j] = joint_feedback_limits<model::robots::Quadruped>(j, drive_limits[j]);
#include <array>
#include <cmath>

#include "core/model/description.h"
#include "hal/mit/mit_limits.h"
#include "hal/supervision/feedback_check.h"

namespace hqpctl::firmware {

/// From a joint range [lower, upper] (rad; +-inf = unlimited) and the MIT drive's ranges: the
/// position range is the intersection with the drive's (an MIT reply cannot report beyond
/// p_min..p_max; an unlimited joint gets the drive's range), velocity and torque the drive's
/// largest magnitudes. The result is checked by the supervisor (check_feedback_limits): an
/// empty intersection or an invalid drive range ends up as kLoopFaultConfig, never as a guess.
inline hal::JointFeedbackLimits joint_feedback_limits(double lower, double upper, const hal::MitLimits& drive) {
  hal::JointFeedbackLimits l;
  const double p_min = static_cast<double>(drive.p_min), p_max = static_cast<double>(drive.p_max);
  l.q_min = static_cast<float>(std::isnan(lower) ? lower : (lower > p_min ? lower : p_min));
  l.q_max = static_cast<float>(std::isnan(upper) ? upper : (upper < p_max ? upper : p_max));
  l.qd_max = std::fmax(std::fabs(drive.v_min), std::fabs(drive.v_max));
  l.tau_max = std::fmax(std::fabs(drive.t_min), std::fabs(drive.t_max));
  return l;
}

/// The same for actuated joint `joint` of a compile-time robot description (core/model).
template <class Robot>
hal::JointFeedbackLimits joint_feedback_limits(int joint, const hal::MitLimits& drive) {
  const model::JointDesc& d = Robot::kJoints[joint];
  return joint_feedback_limits(d.lower, d.upper, drive);
}

}  // namespace hqpctl::firmware
