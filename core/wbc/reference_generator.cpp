#include "core/wbc/reference_generator.h"

#include "core/wbc/min_jerk.h"
#include "core/wbc/so3.h"

namespace hqpctl::wbc {

template <typename Scalar>
void ReferenceGenerator<Scalar>::reset(Scalar t, const Eigen::Matrix<Scalar, kNq, 1>& q,
                                       const std::array<Vec3, kNumFeet>& foot_pos) {
  stand_pos_ = q.template head<3>();
  p0_ = p1_ = stand_pos_;
  q0_ = q1_ = Quat(q(3), q(4), q(5), q(6)).normalized();
  move_t0_ = t;
  move_T_ = Scalar(0);
  feet_ = foot_pos;
  posture_ = q.template tail<kNumJoints>();
  foot_ = -1;
  enter(Phase::kStand, t);
}

template <typename Scalar>
void ReferenceGenerator<Scalar>::base_now(Scalar t, BaseReference<Scalar>& b) const {
  const MinJerk<Scalar> s = min_jerk<Scalar>(t - move_t0_, move_T_);
  const Vec3 dp = p1_ - p0_;
  b.position = p0_ + s.s * dp;
  b.velocity = s.sd * dp;
  b.acceleration = s.sdd * dp;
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
void ReferenceGenerator<Scalar>::move_base(Scalar t, Scalar height, const Quat& orientation,
                                           Scalar duration) {
  BaseReference<Scalar> now;
  base_now(t, now);
  p0_ = now.position;
  q0_ = now.orientation;
  p1_ = Vec3(p0_.x(), p0_.y(), height);
  q1_ = orientation.normalized();
  move_t0_ = t;
  move_T_ = duration;
}

template <typename Scalar>
void ReferenceGenerator<Scalar>::shift_weight(Scalar t, Scalar dx, Scalar dy, Scalar duration) {
  BaseReference<Scalar> now;
  base_now(t, now);
  p0_ = now.position;
  q0_ = now.orientation;
  p1_ = Vec3(stand_pos_.x() + dx, stand_pos_.y() + dy, p0_.z());
  q1_ = q0_;
  move_t0_ = t;
  move_T_ = duration;
}

template <typename Scalar>
bool ReferenceGenerator<Scalar>::lift_foot(Scalar t, int foot) {
  if (foot < 0 || foot >= kNumFeet || phase_ != Phase::kStand) return false;
  foot_ = foot;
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
  if (phase_ != Phase::kHold) return false;
  enter(Phase::kLower, t);
  return true;
}

template <typename Scalar>
void ReferenceGenerator<Scalar>::update(Scalar t, WbcReferences<Scalar>& refs,
                                        ContactSchedule<Scalar>& contacts) {
  const Options& o = options_;
  const Scalar tp = t - phase_t0_;
  // Phase transitions driven by time.
  switch (phase_) {
    case Phase::kShift:
      if (tp >= o.shift_duration) enter(Phase::kUnload, t);
      break;
    case Phase::kUnload:
      if (tp >= o.unload_duration) enter(Phase::kLift, t);
      break;
    case Phase::kLift:
      if (tp >= o.swing_duration) enter(Phase::kHold, t);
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
        enter(Phase::kStand, t);
      }
      break;
    case Phase::kStand:
    case Phase::kHold:
      break;
  }
  const Scalar tph = t - phase_t0_;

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
  if (foot_ < 0) return;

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

template class ReferenceGenerator<float>;
template class ReferenceGenerator<double>;

}  // namespace hqpctl::wbc
