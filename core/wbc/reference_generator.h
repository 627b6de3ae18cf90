#pragma once
// ReferenceGenerator: what a user needs to try the controller, without a planner. From a
// captured standing pose it produces WbcReferences and a ContactSchedule for
//   - standing (hold the captured pose),
//   - body height and orientation changes (min-jerk moves of the base pose),
//   - weight shift (move the base horizontally, e.g. over three feet),
//   - lifting one foot: shift the base over the centroid of the other three feet, unload the
//     foot (ramp its f_max to zero), switch it to swing and raise it; lowering reverses this.
// All motions are min-jerk (min_jerk.h): references have continuous velocity and acceleration.
// Allocation-free; call update() once per control period with the current time.
//
// The base pose has two independent channels, each one min-jerk segment from rest to rest:
// height + orientation (move_base) and horizontal position (shift_weight). They move different
// coordinates, so a weight shift started while the base is still rising (three legs requested
// during the rise) superposes on the rise without a jump in any reference, and the rise still
// ends at its height; restarting one segment from a moving state would jump its velocity
// reference (a min-jerk segment starts at rest). The foot is unloaded only once both channels
// are at rest: three legs always start from the final height, over the support centroid.
//
// lower_foot() (back to four feet) is accepted in every phase of a lift and takes effect at the
// end of the phase in progress, so every reference stays continuous: during the shift the base
// shifts back once it arrived (the foot was never unloaded), during the unload the load ramps
// back, during the lift the foot goes down once up, in the hold it goes down at once. The foot
// is a stance foot again only after the min-jerk descent put it on its ground position.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>

#include "core/wbc/contact_schedule.h"
#include "core/wbc/wbc_dims.h"
#include "core/wbc/wbc_references.h"

namespace hqpctl::wbc {

template <typename Scalar>
class ReferenceGenerator {
 public:
  using Vec3 = Eigen::Matrix<Scalar, 3, 1>;
  using Quat = Eigen::Quaternion<Scalar>;

  struct Options {
    Scalar shift_duration = Scalar(1.0);   // base move over the support triangle [s]
    Scalar unload_duration = Scalar(0.3);  // ramp of the lifted foot's f_max to zero [s]
    Scalar swing_duration = Scalar(0.5);   // foot up (or down) [s]
    Scalar lift_height = Scalar(0.06);     // how high the foot goes [m]
    /// Fraction of the way from the 4-foot centre to the 3-foot centroid the base moves
    /// (1 = all the way; the centroid is ~8 cm inside the support triangle of this robot).
    Scalar shift_fraction = Scalar(1.0);
  };

  enum class Phase : unsigned char {
    kStand = 0,      // holding (possibly moving the base pose)
    kShift = 1,      // moving the base before a lift
    kUnload = 2,     // ramping the foot's load to zero
    kLift = 3,       // foot going up
    kHold = 4,       // three legs, foot in the air
    kLower = 5,      // foot going down
    kReload = 6,     // ramping the foot's load back
    kShiftBack = 7,  // base back to the 4-foot pose
  };

  ReferenceGenerator() = default;
  explicit ReferenceGenerator(const Options& o) : options_(o) {}
  Options& options() { return options_; }

  /// Captures the standing pose: base pose from q, foot positions, joint posture. t = now.
  void reset(Scalar t, const Eigen::Matrix<Scalar, kNq, 1>& q, const std::array<Vec3, kNumFeet>& foot_pos);

  /// Min-jerk move of the base to a new height (world z) and orientation over `duration`.
  void move_base(Scalar t, Scalar height, const Quat& orientation, Scalar duration);
  /// Min-jerk horizontal shift of the base by (dx, dy) from the captured stand [m].
  void shift_weight(Scalar t, Scalar dx, Scalar dy, Scalar duration);
  /// Starts the lift sequence of foot `foot` (0..3); false if busy or bad index.
  bool lift_foot(Scalar t, int foot);
  /// Back to four feet: lowers the lifted foot (see the file comment for each phase). True when
  /// a return to four feet is now under way or already was; false in kStand (nothing lifted).
  bool lower_foot(Scalar t);

  /// References and contacts for time t.
  void update(Scalar t, WbcReferences<Scalar>& refs, ContactSchedule<Scalar>& contacts);

  Phase phase() const { return phase_; }
  int lifted_foot() const { return foot_; }
  /// A return to four feet was requested and waits for the end of the current phase.
  bool lower_pending() const { return lower_pending_; }

 private:
  void base_now(Scalar t, BaseReference<Scalar>& b) const;
  bool base_at_rest(Scalar t) const { return t >= rise_t0_ + rise_T_ && t >= shift_t0_ + shift_T_; }
  void advance_phase(Scalar t);
  void foot_references(Scalar tph, WbcReferences<Scalar>& refs, ContactSchedule<Scalar>& contacts) const;
  void enter(Phase p, Scalar t) {
    phase_ = p;
    phase_t0_ = t;
  }

  Options options_{};
  Phase phase_ = Phase::kStand;
  Scalar phase_t0_ = Scalar(0);
  int foot_ = -1;
  bool lower_pending_ = false;
  // Height + orientation channel: (z0, q0) at rise_t0 to (z1, q1) over rise_T.
  Scalar z0_ = Scalar(0);
  Scalar z1_ = Scalar(0);
  Quat q0_ = Quat::Identity();
  Quat q1_ = Quat::Identity();
  Scalar rise_t0_ = Scalar(0);
  Scalar rise_T_ = Scalar(0);
  // Horizontal channel: xy0 at shift_t0 to xy1 over shift_T.
  Eigen::Matrix<Scalar, 2, 1> xy0_ = Eigen::Matrix<Scalar, 2, 1>::Zero();
  Eigen::Matrix<Scalar, 2, 1> xy1_ = Eigen::Matrix<Scalar, 2, 1>::Zero();
  Scalar shift_t0_ = Scalar(0);
  Scalar shift_T_ = Scalar(0);
  Vec3 stand_pos_ = Vec3::Zero();
  std::array<Vec3, kNumFeet> feet_{};
  Eigen::Matrix<Scalar, kNumJoints, 1> posture_ = Eigen::Matrix<Scalar, kNumJoints, 1>::Zero();
};

extern template class ReferenceGenerator<float>;
extern template class ReferenceGenerator<double>;

}  // namespace hqpctl::wbc
