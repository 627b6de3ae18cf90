#pragma once
// The phases of one control step, as the loop and the controller report them to an optional
// hook: the target's control task counts instructions per phase with it (firmware/control_task).
// Each mark says "this phase ended now"; the cost of a phase is the time since the previous
// mark. Phases the step does not reach (no controller while enabling or damping) are not marked.
#include <cstdint>

namespace hqpctl::firmware {

enum class StepPhase : std::uint8_t {
  kDecode = 0,       // drain the bus, decode replies and IMU frames, assemble the state
  kModel = 1,        // controller: state conversion, rigid-body model (M, h, feet), references
  kAssembly = 2,     // controller: the task rows of every level
  kSolve = 3,        // controller: the hierarchical QP and the torque map
  kSupervision = 4,  // observations, hal::Supervisor, the action per joint
  kEncode = 5,       // commands encoded and queued on the bus
};
inline constexpr int kNumStepPhases = 6;

inline const char* to_string(StepPhase p) {
  switch (p) {
    case StepPhase::kDecode:
      return "decode";
    case StepPhase::kModel:
      return "model";
    case StepPhase::kAssembly:
      return "assembly";
    case StepPhase::kSolve:
      return "solve";
    case StepPhase::kSupervision:
      return "supervision";
    case StepPhase::kEncode:
      return "encode";
  }
  return "?";
}

struct PhaseHook {
  void (*mark)(void* ctx, StepPhase phase) = nullptr;  // null: no hook
  void* ctx = nullptr;
  void operator()(StepPhase p) const {
    if (mark != nullptr) mark(ctx, p);
  }
};

}  // namespace hqpctl::firmware
