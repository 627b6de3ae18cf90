#pragma once
// Per-step bookkeeping of the fw_control image, done in the idle context: what the loop
// reported after each step (copied in the step context into a short ring), the instruction
// counts per phase (ControlTask::profile), their maxima, and a text line per step in the
// profile file (semihosting) from which the ctest driver takes the medians:
//
//   step total decode model assembly solve supervision encode late controller
//
// Target only.
#include <cstdint>

#include "firmware/control_loop/control_loop.h"
#include "firmware/control_task/control_task.h"
#include "firmware/control_task/image/system.h"

namespace hqpctl::firmware::image {

struct StepOutcome {
  LoopPhase phase = LoopPhase::enabling;
  std::uint32_t faults = 0;
  ControllerStatus controller_status = ControllerStatus::ok;
};

// Written by after_step (step context), read by the idle context; kProfileHistory deep, like
// the task's own profile history.
class OutcomeRing {
 public:
  void put(std::uint32_t step, const CycleReport<Scalar>& r) {
    StepOutcome& o = ring_[step % ControlTask<Scalar>::kProfileHistory];
    o.phase = r.phase;
    o.faults = r.faults;
    o.controller_status = r.controller_status;
  }
  StepOutcome get(std::uint32_t step) const { return ring_[step % ControlTask<Scalar>::kProfileHistory]; }

 private:
  StepOutcome ring_[ControlTask<Scalar>::kProfileHistory];
};

// Whether a run reached running and stayed there cleanly: the first step running with the
// controller, and the first step after it that is not (or reports a fault).
struct RunVerdict {
  std::int64_t first_running = -1;
  std::int64_t first_bad = -1;
  std::uint32_t bad_faults = 0;

  void observe(std::uint32_t k, const StepOutcome& o) {
    const bool running = o.phase == LoopPhase::running && o.controller_status == ControllerStatus::ok;
    if (first_running < 0 && running) first_running = k;
    if (first_running >= 0 && first_bad < 0 && (!running || o.faults != 0)) {
      first_bad = k;
      bad_faults = o.faults;
    }
  }
};

class StepStats {
 public:
  // Opens the profile file (if a path is given). False when it cannot be created.
  bool open(const char* profile_path);
  // Takes step k's profile (copied to *out if given); false when it was lost (the idle
  // context fell behind).
  bool add(std::uint32_t step, StepProfile* out = nullptr);
  void close();
  void print() const;

  std::uint32_t steps() const { return steps_; }
  std::uint32_t controller_steps() const { return controller_steps_; }
  std::uint64_t max_total() const { return max_total_; }
  std::uint32_t max_total_step() const { return max_total_step_; }
  std::uint32_t lost() const { return lost_; }
  std::uint32_t late() const { return late_; }

 private:
  int file_ = -1;
  std::uint32_t steps_ = 0;
  std::uint32_t controller_steps_ = 0;
  std::uint32_t lost_ = 0;
  std::uint32_t late_ = 0;
  std::uint64_t max_total_ = 0;
  std::uint32_t max_total_step_ = 0;
  std::uint64_t max_phase_[kNumStepPhases] = {};
};

// The run's header lines (core, scalar, icount shift, sizes of the big objects) and its tail
// (stack high-water mark, counters of the task).
void print_run_header(unsigned shift, std::uint32_t timer_clocks);
void print_task_counters();

}  // namespace hqpctl::firmware::image
