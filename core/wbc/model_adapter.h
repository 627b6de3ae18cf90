#pragma once
// ModelAdapter: fills WbcModelQuantities from core/model (the controller's own rigid-body
// dynamics, generated from the MJCF), so the task library never depends on core/model itself.
//
//   wbc::ModelAdapter<double, model::robots::Quadruped> adapter;   // owns Model + Data
//   adapter.apply_limits(options);                // tau_max from the MJCF's actuators
//   WbcStatus s = adapter.fill(state, quantities);    // FK + CRBA + RNEA + foot J, J̇u
//
// Per call: forward kinematics with velocities, M (CRBA, with armature), h (RNEA at qdd = 0,
// plus the modelled joint damping, so that M u_dot + h = S^T tau + J^T f holds for the MJCF's
// passive forces too), and for each contact frame (the MJCF's group-3 sites, the sphere
// centres) its world-aligned translational Jacobian, classical bias acceleration and position.
#include "core/model/data.h"
#include "core/model/dynamics.h"
#include "core/model/kinematics.h"
#include "core/model/model.h"
#include "core/wbc/wbc_model_quantities.h"
#include "core/wbc/wbc_options.h"
#include "core/wbc/wbc_state.h"
#include "core/wbc/wbc_status.h"

namespace hqpctl::wbc {

template <typename Scalar, typename Robot>
class ModelAdapter {
  static_assert(Robot::kNv == kNv && Robot::kNq == kNq, "the WBC is sized for a 12-joint quadruped");
  static_assert(Robot::kNumContactFrames == kNumFeet, "one contact frame per foot");
  static_assert(Robot::kNumJoints == kNumJoints, "12 actuated joints");

 public:
  model::Model<Scalar, Robot>& model() { return model_; }
  model::Data<Scalar, Robot>& data() { return data_; }

  /// Torque limits from the robot description (actuator ctrlrange x gear).
  void apply_limits(WbcOptions<Scalar>& o) const {
    for (int i = 0; i < kNumJoints; ++i) o.tau_max(i) = static_cast<Scalar>(Robot::kJoints[i].torque_limit);
  }

  /// Fills every field of `out` at `state`. kInvalidInput if core/model rejects the state.
  WbcStatus fill(const WbcState<Scalar>& state, WbcModelQuantities<Scalar>& out) {
    using model::Status;
    if (model::forward_kinematics(model_, data_, state.q, state.u) != Status::kOk) return WbcStatus::kInvalidInput;
    if (model::crba(model_, data_) != Status::kOk) return WbcStatus::kInvalidInput;
    if (model::nonlinear_effects(model_, data_) != Status::kOk) return WbcStatus::kInvalidInput;
    out.M = data_.M;
    out.h = data_.h;
    for (int i = 0; i < kNv; ++i) out.h(i) += static_cast<Scalar>(Robot::kDamping[i]) * state.u(i);
    out.total_mass = model_.mass();
    for (int k = 0; k < kNumFeet; ++k) {
      const int frame = Robot::kContactFrames[k];
      if (model::frame_jacobian(model_, data_, frame, model::Ref::kWorldAligned, J6_) != Status::kOk)
        return WbcStatus::kInvalidInput;
      out.J_foot[k] = J6_.template topRows<3>();
      model::Motion<Scalar> a;
      if (model::frame_bias_acceleration(model_, data_, frame, model::Ref::kWorldAligned, a) != Status::kOk)
        return WbcStatus::kInvalidInput;
      out.Jdot_u_foot[k] = a.lin;
      model::Transform<Scalar> X;
      if (model::frame_placement(model_, data_, frame, X) != Status::kOk) return WbcStatus::kInvalidInput;
      out.foot_pos[k] = X.p;
    }
    return WbcStatus::kOk;
  }

 private:
  model::Model<Scalar, Robot> model_;
  model::Data<Scalar, Robot> data_;
  Eigen::Matrix<Scalar, 6, kNv> J6_;
};

}  // namespace hqpctl::wbc
