#pragma once
// The whole-body controller (core/wbc) behind firmware::Controller: every cycle the measured
// state goes through core/model (M, h, foot Jacobians; model_adapter.h), the reference
// generator gives the base pose, posture and contact schedule, and one hierarchical QP gives
// the joint torques (tau_ff) plus small joint damping for the drives.
//
// Behaviour per Mode:
//   stand      : rise from the start pose to the stand height (min-jerk over rise_time) and
//                hold the base pose over the four feet; posture = the stand keyframe.
//   three_legs : on entering, shift the base over the other three feet, unload and lift the
//                front-left foot, hold (the reference generator's lift sequence; requested
//                during the rise, the shift runs while the base finishes rising).
//   back to stand from three_legs: the foot is lowered, reloaded and the base shifted back
//                (the generator's lower_foot, from whichever phase the lift is in).
// Big (the WBC's fixed-size working storage: core/wbc/README.md gives its sizeof, checked by
// WbcDocFigures): make it static or a member.
#include <array>

#include "core/estimation/base_estimator.h"
#include "core/model/robots/quadruped.h"
#include "core/wbc/model_adapter.h"
#include "core/wbc/reference_generator.h"
#include "core/wbc/wbc_controller.h"
#include "firmware/control_loop/controller.h"
#include "firmware/control_loop/phase_hook.h"

namespace hqpctl::firmware {

template <typename Scalar>
struct WbcStandOptions {
  std::array<Scalar, kNumJoints> stand_q{};  // posture reference (the model's stand keyframe)
  Scalar stand_height = Scalar(0.30);        // base height when standing [m]
  Scalar rise_time = Scalar(1.0);            // crouch -> stand [s]
  int lift_foot = 0;                         // three_legs: which foot (0 = FL)
  wbc::WbcOptions<Scalar> wbc{};             // gains, friction, limits (tau_max from the model)
  // Estimate the base from RobotState::imu and the legs (core/estimation) instead of taking
  // RobotState::base; the loop then runs on the IMU sensor's samples (BaseSource::kImuSensor).
  bool estimate_base = false;
  estimation::EstimatorOptions<Scalar> estimator{};  // ground_height: the feet points' z on the ground
};

template <typename Scalar>
class WbcStandController final : public Controller<Scalar> {
 public:
  explicit WbcStandController(const WbcStandOptions<Scalar>& options);

  void start(const RobotState<Scalar>& state) override;
  void step(const RobotState<Scalar>& state, Mode mode, ControllerOutput<Scalar>& out) override;
  const char* name() const override { return "wbc"; }

  const wbc::WbcController<Scalar>& wbc() const { return wbc_; }
  wbc::WbcStatus last_status() const { return last_status_; }
  // Steps whose lower levels did not reach their optimum (commands still valid).
  std::uint32_t degraded_steps() const { return degraded_; }
  // Optional: marks the end of the model, assembly and solve phases of every step (profiling).
  void set_phase_hook(const PhaseHook& hook);
  // With estimate_base: the base state the controller ran on in the last step, and the status.
  const BaseMeasurement<Scalar>& estimated_base() const { return est_base_; }
  estimation::EstimatorStatus estimator_status() const { return est_status_; }

 private:
  void to_wbc_state(const RobotState<Scalar>& s);
  bool foot_kinematics(const RobotState<Scalar>& s, estimation::EstimatorInput<Scalar, kNumLegs>& in);
  bool estimate(const RobotState<Scalar>& s, bool first);

  WbcStandOptions<Scalar> opt_;
  wbc::ModelAdapter<Scalar, model::robots::Quadruped> adapter_;
  wbc::WbcController<Scalar> wbc_;
  wbc::ReferenceGenerator<Scalar> gen_;
  wbc::WbcState<Scalar> ws_;
  wbc::WbcModelQuantities<Scalar> mq_;
  wbc::WbcReferences<Scalar> refs_;
  wbc::ContactSchedule<Scalar> contacts_;
  wbc::JointCommands<Scalar> cmd_;
  wbc::WbcStatus last_status_ = wbc::WbcStatus::kNotConfigured;
  bool lifting_ = false;
  std::uint32_t degraded_ = 0;
  estimation::BaseEstimator<Scalar, kNumLegs> est_;
  BaseMeasurement<Scalar> est_base_{};
  estimation::EstimatorStatus est_status_ = estimation::EstimatorStatus::kNotInitialized;
  PhaseHook hook_{};
};

extern template class WbcStandController<float>;
extern template class WbcStandController<double>;

}  // namespace hqpctl::firmware
