#pragma once
// A joint-space PD standing controller: the fallback behind the same Controller interface as
// the whole-body controller, so the drives, bus, lockstep, logging and scenarios work without
// the WBC, and a test bench for them. It ramps every joint from its measured angle at start()
// to the standing posture with a smooth (cosine) profile, then holds it with the drives' own
// PD (the MIT-mode law runs in the drive at its own rate, which is why the gains go there and
// not into tau_ff). It has no notion of balance: pushes are absorbed by joint stiffness only.
#include <cmath>

#include "firmware/control_loop/controller.h"

namespace hqpctl::firmware {

template <typename Scalar>
struct StandControllerOptions {
  std::array<Scalar, kNumJoints> stand_q{};  // rad, the standing posture
  Scalar rise_time = Scalar(1.0);            // s, crouch -> stand
  // Gains of an AK80-6-class drive on a ~13 kg quadruped: stiff enough that the legs sag
  // < 1 cm under the robot's weight, damped near critically for the leg's inertia.
  Scalar kp = Scalar(80);  // N m / rad
  Scalar kd = Scalar(2);   // N m s / rad
};

template <typename Scalar>
class StandController final : public Controller<Scalar> {
 public:
  explicit StandController(const StandControllerOptions<Scalar>& options) : opt_(options) {}

  void start(const RobotState<Scalar>& state) override {
    t0_ = state.time;
    start_q_ = state.q;
  }

  void step(const RobotState<Scalar>& state, Mode /*mode*/, ControllerOutput<Scalar>& out) override {
    out.status = ControllerStatus::ok;
    out.solver_iterations = 0;
    for (auto& f : out.contact_force) f = {Scalar(0), Scalar(0), Scalar(0)};
    const Scalar kPi = Scalar(3.14159265358979323846);
    Scalar s = opt_.rise_time > Scalar(0) ? (state.time - t0_) / opt_.rise_time : Scalar(1);
    s = s < Scalar(0) ? Scalar(0) : (s > Scalar(1) ? Scalar(1) : s);
    // Cosine blend: zero velocity at both ends of the rise.
    const Scalar w = (Scalar(1) - std::cos(kPi * s)) / Scalar(2);
    const Scalar dw = s < Scalar(1) && opt_.rise_time > Scalar(0)
                          ? kPi * std::sin(kPi * s) / (Scalar(2) * opt_.rise_time)
                          : Scalar(0);
    for (int j = 0; j < kNumJoints; ++j) {
      const auto i = static_cast<std::size_t>(j);
      if (!std::isfinite(state.q[i]) || !std::isfinite(state.qd[i])) out.status = ControllerStatus::invalid_input;
      JointSetpoint<Scalar>& sp = out.setpoints[i];
      sp.q_des = start_q_[i] + w * (opt_.stand_q[i] - start_q_[i]);
      sp.qd_des = dw * (opt_.stand_q[i] - start_q_[i]);
      sp.kp = opt_.kp;
      sp.kd = opt_.kd;
      sp.tau_ff = Scalar(0);
    }
  }

  const char* name() const override { return "joint-pd-stand"; }

 private:
  StandControllerOptions<Scalar> opt_;
  Scalar t0_ = Scalar(0);
  std::array<Scalar, kNumJoints> start_q_{};
};

}  // namespace hqpctl::firmware
