#include "firmware/control_task/control_task.h"

namespace hqpctl::firmware {

template <typename Scalar>
ControlTask<Scalar>::ControlTask(ControlLoop<Scalar>& loop, Clock clock, const ControlTaskOptions& options,
                                 const Hooks& hooks)
    : loop_(loop), clock_(clock), opt_(options), hooks_(hooks) {}

template <typename Scalar>
void ControlTask<Scalar>::mark_thunk(void* ctx, StepPhase phase) {
  auto* t = static_cast<ControlTask*>(ctx);
  const auto p = static_cast<std::size_t>(phase);
  if (p >= static_cast<std::size_t>(kNumStepPhases)) return;
  t->phase_end_[p] = t->clock_ != nullptr ? t->clock_() : 0;
  t->phase_marked_[p] = true;
}

template <typename Scalar>
void ControlTask<Scalar>::on_tick() {
  ticks_.fetch_add(1, std::memory_order_relaxed);
  if (running_.load(std::memory_order_acquire)) {
    // The step of an earlier tick is still running: overrun. This tick gets no step.
    late_.store(true, std::memory_order_release);
    missed_ticks_.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  running_.store(true, std::memory_order_release);
  if (hooks_.before_step != nullptr) hooks_.before_step(hooks_.ctx, steps_.load(std::memory_order_relaxed));
  if (hooks_.pend_step != nullptr) {
    hooks_.pend_step(hooks_.ctx);
  } else {
    run_step();
  }
}

template <typename Scalar>
void ControlTask<Scalar>::run_step() {
  for (bool& m : phase_marked_) m = false;
  const std::uint64_t t0 = clock_ != nullptr ? clock_() : 0;
  loop_.step(static_cast<Mode>(mode_.load(std::memory_order_relaxed)));
  const std::uint64_t t1 = clock_ != nullptr ? clock_() : 0;

  // Per phase: time since the previous mark (or the start of the step).
  StepProfile p;
  p.total = t1 - t0;
  std::uint64_t prev = t0;
  for (int i = 0; i < kNumStepPhases; ++i) {
    if (!phase_marked_[i]) continue;
    p.phase[i] = phase_end_[i] - prev;
    prev = phase_end_[i];
  }
  p.controller_ran = phase_marked_[static_cast<int>(StepPhase::kModel)];
  const std::uint32_t k = steps_.load(std::memory_order_relaxed);
  if (hooks_.after_step != nullptr) hooks_.after_step(hooks_.ctx, k, p);

  // Overrun policy (see the header): decided at the very end, so a tick that came at any point
  // of this step's work (after_step included) makes it late.
  p.late = late_.exchange(false, std::memory_order_acq_rel);
  if (p.late) {
    ++late_steps_;
    ++consecutive_late_;
    if (consecutive_late_ > max_consecutive_late_) max_consecutive_late_ = consecutive_late_;
    if (consecutive_late_ >= opt_.overrun_limit && overrun_stop_step_ < 0) {
      loop_.request_stop(kLoopFaultOverrun);
      overrun_stop_step_ = k;
    }
  } else {
    consecutive_late_ = 0;
  }
  history_[k % kProfileHistory] = p;
  steps_.store(k + 1, std::memory_order_release);
  running_.store(false, std::memory_order_release);
}

template <typename Scalar>
bool ControlTask<Scalar>::profile(std::uint32_t step, StepProfile* out) const {
  const std::uint32_t done = steps_.load(std::memory_order_acquire);
  if (step >= done || done - step > kProfileHistory) return false;
  *out = history_[step % kProfileHistory];
  // Overwritten while copying (the reader was starved for kProfileHistory - 1 steps)?
  return steps_.load(std::memory_order_acquire) - step <= kProfileHistory;
}

template class ControlTask<float>;
template class ControlTask<double>;

}  // namespace hqpctl::firmware
