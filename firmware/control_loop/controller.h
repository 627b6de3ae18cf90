#pragma once
// The controller behind the control step: the whole-body controller (wbc_stand_controller.h)
// or the joint-PD standing controller (stand_controller.h). A virtual interface because the
// choice is made once at start-up and costs one indirect call per cycle; no RTTI is needed.
#include <cstdint>

#include "firmware/control_loop/robot_state.h"

namespace hqpctl::firmware {

enum class ControllerStatus : std::uint8_t {
  ok = 0,
  invalid_input = 1,  // NaN/Inf in the state: the step falls back to damping
  solver_failed = 2,  // the controller had no valid solution: damping
};

// Phase of the operator's request. The scenario (host) or the operator (target) sets it.
enum class Mode : std::uint8_t {
  stand = 0,       // rise from wherever the joints are to the standing posture, then hold
  three_legs = 1,  // stand, shift the weight, lift one foot and hold on three legs
};

template <typename Scalar>
struct ControllerOutput {
  JointSetpoints<Scalar> setpoints{};
  ControllerStatus status = ControllerStatus::ok;
  std::uint16_t solver_iterations = 0;                          // 0 for controllers without a solver
  std::array<std::array<Scalar, 3>, kNumLegs> contact_force{};  // planned, world frame, N
};

template <typename Scalar>
class Controller {
 public:
  // Called once before the first step with the first measured state.
  virtual void start(const RobotState<Scalar>& state) = 0;
  virtual void step(const RobotState<Scalar>& state, Mode mode, ControllerOutput<Scalar>& out) = 0;
  virtual const char* name() const = 0;

 protected:
  // Not virtual on purpose: controllers are owned by value, never deleted through this
  // interface; a virtual destructor would pull operator delete into heap-free targets.
  Controller() = default;
  Controller(const Controller&) = default;
  Controller& operator=(const Controller&) = default;
  ~Controller() = default;
};

}  // namespace hqpctl::firmware
