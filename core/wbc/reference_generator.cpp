#include "core/wbc/reference_generator.h"

#include "core/wbc/min_jerk.h"
#include "core/wbc/so3.h"

namespace hqpctl::wbc {

template <typename Scalar>
void ReferenceGenerator<Scalar>::reset(Scalar t, const Eigen::Matrix<Scalar, kNq, 1>& q,
                                       const std::array<Vec3, kNumFeet>& foot_pos) {
  stand_pos_ = q.template head<3>();
  z0_ = z1_ = stand_pos_.z();
  q0_ = q1_ = Quat(q(3), q(4), q(5), q(6)).normalized();
  rise_t0_ = t;
  rise_T_ = Scalar(0);
  xy0_ = xy1_ = stand_pos_.template head<2>();
  shift_t0_ = t;
  shift_T_ = Scalar(0);
  feet_ = foot_pos;
  posture_ = q.template tail<kNumJoints>();
  foot_ = -1;
  lower_pending_ = false;
  enter(Phase::kStand, t);
}

template <typename Scalar>
void ReferenceGenerator<Scalar>::base_now(Scalar t, BaseReference<Scalar>& b) const {
  // Horizontal channel.
  const MinJerk<Scalar> h = min_jerk<Scalar>(t - shift_t0_, shift_T_);
  const Eigen::Matrix<Scalar, 2, 1> dxy = xy1_ - xy0_;
  // Height + orientation channel.
  const MinJerk<Scalar> s = min_jerk<Scalar>(t - rise_t0_, rise_T_);
  const Scalar dz = z1_ - z0_;
  b.position = Vec3(xy0_.x() + h.s * dxy.x(), xy0_.y() + h.s * dxy.y(), z0_ + s.s * dz);
  b.velocity = Vec3(h.sd * dxy.x(), h.sd * dxy.y(), s.sd * dz);
  b.acceleration = Vec3(h.sdd * dxy.x(), h.sdd * dxy.y(), s.sdd * dz);
  // Rotation about a fixed world axis: R(t) = exp(s(t) theta [a]x) R0, so w = sd theta a.
  const Vec3 rot = quaternion_log<Scalar>(q1_ * q0_.conjugate());
  const Scalar angle = rot.norm();
  if (angle > Scalar(1e-9)) {
    b.orientation = Quat(Eigen::AngleAxis<Scalar>(s.s * angle, rot / angle)) * q0_;
  } else {
    b.orientation = q1_;
  }
  b.angular_velocity = s.sd * rot;
  b.angular_acceleration = s.sdd * rot;
}

template <typename Scalar>
void ReferenceGenerator<Scalar>::move_base(Scalar t, Scalar height, const Quat& orientation, Scalar duration) {
  BaseReference<Scalar> now;
  base_now(t, now);
  z0_ = now.position.z();
  q0_ = now.orientation;
  z1_ = height;
  q1_ = orientation.normalized();
  rise_t0_ = t;
  rise_T_ = duration;
}

template <typename Scalar>
void ReferenceGenerator<Scalar>::shift_weight(Scalar t, Scalar dx, Scalar dy, Scalar duration) {
  BaseReference<Scalar> now;
  base_now(t, now);
  xy0_ = now.position.template head<2>();
  xy1_ = Eigen::Matrix<Scalar, 2, 1>(stand_pos_.x() + dx, stand_pos_.y() + dy);
  shift_t0_ = t;
  shift_T_ = duration;
}

template <typename Scalar>
bool ReferenceGenerator<Scalar>::lift_foot(Scalar t, int foot) {
  if (foot < 0 || foot >= kNumFeet || phase_ != Phase::kStand) return false;
  foot_ = foot;
  lower_pending_ = false;
  // Centroid of the three support feet, relative to the centre of all four.
  Vec3 all = Vec3::Zero();
  Vec3 three = Vec3::Zero();
  for (int k = 0; k < kNumFeet; ++k) {
    all += feet_[k];
    if (k != foot) three += feet_[k];
  }
  const Vec3 d = options_.shift_fraction * (three / Scalar(3) - all / Scalar(4));
  shift_weight(t, d.x(), d.y(), options_.shift_duration);
  enter(Phase::kShift, t);
  return true;
}

template <typename Scalar>
bool ReferenceGenerator<Scalar>::lower_foot(Scalar t) {
  switch (phase_) {
    case Phase::kStand:
      return false;
    case Phase::kHold:
      enter(Phase::kLower, t);
      return true;
    case Phase::kShift:
    case Phase::kUnload:
    case Phase::kLift:
      lower_pending_ = true;
      return true;  // reversed at the end of the phase
    case Phase::kLower:
    case Phase::kReload:
    case Phase::kShiftBack:
      return true;  // already on the way back
  }
  return false;
}

template <typename Scalar>
void ReferenceGenerator<Scalar>::advance_phase(Scalar t) {
  const Options& o = options_;
  const Scalar tp = t - phase_t0_;
  switch (phase_) {
    case Phase::kShift:
      // Unload only over the support centroid and at the final height (both channels at rest).
      if (tp >= o.shift_duration && base_at_rest(t)) {
        if (lower_pending_) {
          shift_weight(t, Scalar(0), Scalar(0), o.shift_duration);  // the foot never left
          enter(Phase::kShiftBack, t);
        } else {
          enter(Phase::kUnload, t);
        }
      }
      break;
    case Phase::kUnload:
      if (tp >= o.unload_duration) enter(lower_pending_ ? Phase::kReload : Phase::kLift, t);
      break;
    case Phase::kLift:
      if (tp >= o.swing_duration) enter(lower_pending_ ? Phase::kLower : Phase::kHold, t);
      break;
    case Phase::kLower:
      if (tp >= o.swing_duration) enter(Phase::kReload, t);
      break;
    case Phase::kReload:
      if (tp >= o.unload_duration) {
        shift_weight(t, Scalar(0), Scalar(0), o.shift_duration);
        enter(Phase::kShiftBack, t);
      }
      break;
    case Phase::kShiftBack:
      if (tp >= o.shift_duration) {
        foot_ = -1;
        lower_pending_ = false;
        enter(Phase::kStand, t);
      }
      break;
    case Phase::kStand:
    case Phase::kHold:
      break;
  }
}

template <typename Scalar>
void ReferenceGenerator<Scalar>::foot_references(Scalar tph, WbcReferences<Scalar>& refs,
                                                 ContactSchedule<Scalar>& contacts) const {
  const Options& o = options_;
  FootReference<Scalar>& f = refs.feet[foot_];
  const Vec3 up = Vec3::UnitZ() * o.lift_height;
  switch (phase_) {
    case Phase::kUnload: {
      const MinJerk<Scalar> s = min_jerk<Scalar>(tph, o.unload_duration);
      contacts.load_scale[foot_] = Scalar(1) - s.s;
      break;
    }
    case Phase::kReload: {
      const MinJerk<Scalar> s = min_jerk<Scalar>(tph, o.unload_duration);
      // The load is 0 when a reload starts: after a lift, and after an unload (which always
      // completes before it is reversed).
      contacts.load_scale[foot_] = s.s;
      break;
    }
    case Phase::kLift:
    case Phase::kHold:
    case Phase::kLower: {
      MinJerk<Scalar> s;
      if (phase_ == Phase::kLift) {
        s = min_jerk<Scalar>(tph, o.swing_duration);
      } else if (phase_ == Phase::kLower) {
        s = min_jerk<Scalar>(tph, o.swing_duration);
        s.s = Scalar(1) - s.s;
        s.sd = -s.sd;
        s.sdd = -s.sdd;
      } else {
        s.s = Scalar(1);
      }
      contacts.stance[foot_] = false;
      contacts.load_scale[foot_] = Scalar(0);
      f.position = feet_[foot_] + s.s * up;
      f.velocity = s.sd * up;
      f.acceleration = s.sdd * up;
      break;
    }
    case Phase::kStand:
    case Phase::kShift:
    case Phase::kShiftBack:
      break;
  }
}

template <typename Scalar>
void ReferenceGenerator<Scalar>::update(Scalar t, WbcReferences<Scalar>& refs, ContactSchedule<Scalar>& contacts) {
  advance_phase(t);  // phase transitions driven by time
  base_now(t, refs.base);
  refs.joint_position = posture_;
  refs.joint_velocity.setZero();
  for (int k = 0; k < kNumFeet; ++k) {
    refs.feet[k].position = feet_[k];
    refs.feet[k].velocity.setZero();
    refs.feet[k].acceleration.setZero();
    contacts.stance[k] = true;
    contacts.load_scale[k] = Scalar(1);
  }
  if (foot_ >= 0) foot_references(t - phase_t0_, refs, contacts);
}

template class ReferenceGenerator<float>;
template class ReferenceGenerator<double>;

}  // namespace hqpctl::wbc
