#pragma once
// ControlTask: the control loop as firmware runs it, driven by a periodic timer interrupt.
//
//   timer interrupt (every period)  -> on_tick(): counts the tick; if the previous step is still
//                                      running, that is an overrun: the tick is counted as missed
//                                      and gets no step of its own (no catch-up: a second step
//                                      right behind a late one would only be later); otherwise
//                                      hooks.before_step (e.g. the replay's receive interrupt),
//                                      then hooks.pend_step (on the target: PendSV)
//   step context (lowest priority)  -> run_step(): ControlLoop::step (reads the receive ring,
//                                      steps, fills the transmit ring), per-phase costs, the
//                                      overrun policy, hooks.after_step
//
// Overrun policy: a step that is still running at the next tick is late. overrun_limit (3)
// consecutive late steps stop the robot: ControlLoop::request_stop(kLoopFaultOverrun), so the
// next step sends damping to every drive and the loop's bounded stop path follows (damping for
// the supervisor's K cycles, then disable frames). Why 3, not 1: one late command is what a
// drive sees when one command frame is lost, and the supervision tolerates D - 1 = 2 of those
// (reply deadline D = 3); a controller late three periods in a row cannot keep up. A step that
// ends before the next tick resets the count. Damping steps run without the controller and are
// short, so the stop itself is not late.
//
// Hardware-agnostic: the clock and the way a step is started are passed in (on the target:
// firmware/control_task/image/fw_control_main.cpp, CMSDK timer + PendSV, instruction counter
// as the clock). The overrun policy is checked under QEMU by ctest fw_control_overrun.
#include <atomic>
#include <cstdint>

#include "firmware/control_loop/control_loop.h"
#include "firmware/control_loop/phase_hook.h"

namespace hqpctl::firmware {

struct ControlTaskOptions {
  std::uint32_t overrun_limit = 3;  // consecutive late steps before the robot is stopped
};

// Cost of one step in clock units (on the target: executed instructions), per phase.
struct StepProfile {
  std::uint64_t total = 0;                   // ControlLoop::step, whole
  std::uint64_t phase[kNumStepPhases] = {};  // 0 for phases the step did not reach
  bool controller_ran = false;               // the controller's phases were marked
  bool late = false;                         // a tick came while this step was running
};

template <typename Scalar>
class ControlTask {
 public:
  using Clock = std::uint64_t (*)();
  struct Hooks {
    // In the tick, before the step is started: the bus side of a simulated link (replay).
    void (*before_step)(void* ctx, std::uint32_t step) = nullptr;
    // Starts run_step() (target: pend PendSV). Null: on_tick() calls run_step() itself.
    void (*pend_step)(void* ctx) = nullptr;
    // In the step context, after ControlLoop::step (profile.late is not decided yet).
    void (*after_step)(void* ctx, std::uint32_t step, const StepProfile& profile) = nullptr;
    void* ctx = nullptr;
  };

  ControlTask(ControlLoop<Scalar>& loop, Clock clock, const ControlTaskOptions& options, const Hooks& hooks);
  ControlTask(const ControlTask&) = delete;
  ControlTask& operator=(const ControlTask&) = delete;

  // The phase hook the loop and the controller report to (install it on both).
  PhaseHook phase_hook() { return PhaseHook{&ControlTask::mark_thunk, this}; }

  // The operator's request; read by the next step.
  void set_mode(Mode mode) { mode_.store(static_cast<std::uint8_t>(mode), std::memory_order_relaxed); }

  // Timer interrupt. Must not be re-entered (one timer, one priority).
  void on_tick();
  // The step (the context hooks.pend_step starts).
  void run_step();

  std::uint32_t ticks() const { return ticks_.load(std::memory_order_relaxed); }
  std::uint32_t steps() const { return steps_.load(std::memory_order_relaxed); }
  // Ticks that found the step of an earlier tick still running (each got no step).
  std::uint32_t missed_ticks() const { return missed_ticks_.load(std::memory_order_relaxed); }
  std::uint32_t late_steps() const { return late_steps_; }
  std::uint32_t max_consecutive_late() const { return max_consecutive_late_; }
  // Step index at which the overrun policy stopped the robot; -1 while it has not.
  std::int64_t overrun_stop_step() const { return overrun_stop_step_; }
  bool step_running() const { return running_.load(std::memory_order_acquire); }
  // The profile of a finished step, while it is among the last kProfileHistory (false: not
  // finished yet, or already overwritten). The lowest-priority context reads them from here.
  static constexpr std::uint32_t kProfileHistory = 8;
  bool profile(std::uint32_t step, StepProfile* out) const;
  const ControlTaskOptions& options() const { return opt_; }

 private:
  static void mark_thunk(void* ctx, StepPhase phase);

  ControlLoop<Scalar>& loop_;
  Clock clock_;
  ControlTaskOptions opt_;
  Hooks hooks_;
  std::atomic<std::uint8_t> mode_{static_cast<std::uint8_t>(Mode::stand)};
  std::atomic<bool> running_{false};
  std::atomic<bool> late_{false};
  std::atomic<std::uint32_t> ticks_{0};
  std::atomic<std::uint32_t> steps_{0};
  std::atomic<std::uint32_t> missed_ticks_{0};
  std::uint32_t late_steps_ = 0;
  std::uint32_t consecutive_late_ = 0;
  std::uint32_t max_consecutive_late_ = 0;
  std::int64_t overrun_stop_step_ = -1;
  std::uint64_t phase_end_[kNumStepPhases] = {};
  bool phase_marked_[kNumStepPhases] = {};
  StepProfile history_[kProfileHistory] = {};
};

extern template class ControlTask<float>;
extern template class ControlTask<double>;

}  // namespace hqpctl::firmware
