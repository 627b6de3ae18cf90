#pragma once
// Shared helpers of the wbc tests: references that hold the current pose, checks of the
// physical inequalities on a solution (computed from the solution, not from the rows).
#include <cmath>

#include "core/wbc/contact_schedule.h"
#include "core/wbc/tasks/tasks.h"
#include "core/wbc/wbc_model_quantities.h"
#include "core/wbc/wbc_options.h"
#include "core/wbc/wbc_references.h"
#include "core/wbc/wbc_solution.h"
#include "core/wbc/wbc_state.h"

namespace hqpctl::wbc::test {

/// References that ask to stay exactly where the robot is (base pose, feet, posture).
inline WbcReferences<double> hold_pose(const WbcState<double>& s, const WbcModelQuantities<double>& m) {
  WbcReferences<double> r;
  r.base.position = s.q.head<3>();
  r.base.orientation = Eigen::Quaterniond(s.q(3), s.q(4), s.q(5), s.q(6)).normalized();
  for (int k = 0; k < kNumFeet; ++k) r.feet[k].position = m.foot_pos[k];
  r.joint_position = s.q.tail<kNumJoints>();
  return r;
}

/// Largest violation (>= 0) of friction pyramid, normal-force bounds and torque limits by the
/// solution, in N or N m. Swing feet must carry exactly zero force.
inline double max_inequality_violation(const WbcSolution<double>& sol, const ContactSchedule<double>& c,
                                       const WbcOptions<double>& o) {
  double worst = 0;
  auto bump = [&worst](double v) { worst = v > worst ? v : worst; };
  for (int k = 0; k < kNumFeet; ++k) {
    if (!c.stance[k]) {
      bump(sol.force[k].norm() * 1e12);  // any nonzero swing force is a failure
      continue;
    }
    const Eigen::Matrix3d F = contact_frame<double>(c.normal[k]);
    const Eigen::Vector3d l = F.transpose() * sol.force[k];
    bump(std::abs(l.x()) - o.mu * l.z());
    bump(std::abs(l.y()) - o.mu * l.z());
    const double scale = c.load_scale[k];
    const double fmax = scale * o.f_max;
    bump(std::min(o.f_min, fmax) - l.z());
    bump(l.z() - fmax);
  }
  for (int i = 0; i < kNumJoints; ++i) bump(std::abs(sol.tau(i)) - o.tau_max(i));
  return worst;
}

}  // namespace hqpctl::wbc::test

namespace hqpctl::wbc::test {

/// Options for the MJCF quadruped: its actuator ctrlrange (+-12 N m hips, +-18 N m knees).
inline WbcOptions<double> quadruped_options() {
  WbcOptions<double> o;
  for (int leg = 0; leg < 4; ++leg) {
    o.tau_max(3 * leg + 0) = 12;
    o.tau_max(3 * leg + 1) = 12;
    o.tau_max(3 * leg + 2) = 18;
  }
  return o;
}

}  // namespace hqpctl::wbc::test
