#include "firmware/control_task/image/step_stats.h"

#include "firmware/target/console.h"
#include "firmware/target/semihosting.h"
#include "firmware/target/stack_usage.h"

namespace hqpctl::firmware::image {
namespace {

// Appends the decimal digits of v to buf at *n.
void put_number(char* buf, std::size_t* n, std::uint64_t v) {
  char tmp[24];
  std::size_t k = 0;
  do {
    tmp[k++] = static_cast<char>('0' + v % 10u);
    v /= 10u;
  } while (v != 0u);
  while (k > 0) buf[(*n)++] = tmp[--k];
}

}  // namespace

bool StepStats::open(const char* path) {
  if (path == nullptr || path[0] == '\0') return true;
  file_ = semihost_create(path);
  if (file_ < 0) return false;
  const char head[] = "step total decode model assembly solve supervision encode late controller\n";
  return semihost_write_file(file_, head, sizeof(head) - 1);
}

bool StepStats::add(std::uint32_t step, StepProfile* out) {
  StepProfile p;
  if (!system().task.profile(step, &p)) {
    ++lost_;
    return false;
  }
  if (out != nullptr) *out = p;
  ++steps_;
  if (p.controller_ran) ++controller_steps_;
  if (p.late) ++late_;
  if (p.total > max_total_) {
    max_total_ = p.total;
    max_total_step_ = step;
  }
  for (int i = 0; i < kNumStepPhases; ++i) {
    if (p.phase[i] > max_phase_[i]) max_phase_[i] = p.phase[i];
  }
  if (file_ >= 0) {
    char line[160];
    std::size_t n = 0;
    put_number(line, &n, step);
    line[n++] = ' ';
    put_number(line, &n, p.total);
    for (std::uint64_t v : p.phase) {
      line[n++] = ' ';
      put_number(line, &n, v);
    }
    line[n++] = ' ';
    line[n++] = p.late ? '1' : '0';
    line[n++] = ' ';
    line[n++] = p.controller_ran ? '1' : '0';
    line[n++] = '\n';
    semihost_write_file(file_, line, n);
  }
  return true;
}

void StepStats::close() {
  if (file_ >= 0) semihost_close(file_);
  file_ = -1;
}

void StepStats::print() const {
  Console out;
  out.text("steps ")
      .unsigned_integer(steps_)
      .text(", controller steps ")
      .unsigned_integer(controller_steps_)
      .text(", late ")
      .unsigned_integer(late_)
      .text(", profiles lost ")
      .unsigned_integer(lost_)
      .newline();
  out.text("max instructions per step: ")
      .unsigned_integer(max_total_)
      .text(" (step ")
      .unsigned_integer(max_total_step_)
      .text(")")
      .newline();
  out.text("max per phase:");
  for (int i = 0; i < kNumStepPhases; ++i) {
    out.text(" ").text(to_string(static_cast<StepPhase>(i))).text(" ").unsigned_integer(max_phase_[i]);
  }
  out.newline();
}

void print_run_header(unsigned shift, std::uint32_t timer_clocks) {
  Console out;
  const std::uint64_t ns = static_cast<std::uint64_t>(timer_clocks) * 40u;
  out.text("fw_control: ")
      .text(HQPCTL_CORE_NAME)
      .text(", ")
      .text(sizeof(Scalar) == 8 ? "double" : "float")
      .text(", -icount shift=")
      .unsigned_integer(shift)
      .text(" (")
      .unsigned_integer(1000u >> shift)
      .text(" M instructions per virtual second), tick every ")
      .unsigned_integer(ns / 1000u)
      .text(" us = ")
      .unsigned_integer(ns >> shift)
      .text(" instructions")
      .newline();
  out.text("sizeof: system ")
      .unsigned_integer(sizeof(System))
      .text(", wbc controller ")
      .unsigned_integer(sizeof(WbcStandController<Scalar>))
      .text(", control loop ")
      .unsigned_integer(sizeof(ControlLoop<Scalar>))
      .text(", bus ")
      .unsigned_integer(sizeof(Bus))
      .newline();
}

void print_task_counters() {
  const ControlTask<Scalar>& t = system().task;
  Console out;
  out.text("ticks ")
      .unsigned_integer(t.ticks())
      .text(", steps ")
      .unsigned_integer(t.steps())
      .text(", missed ticks (overruns) ")
      .unsigned_integer(t.missed_ticks())
      .text(", late steps ")
      .unsigned_integer(t.late_steps())
      .text(", most consecutive late ")
      .unsigned_integer(t.max_consecutive_late())
      .text(", overrun stop at step ")
      .integer(t.overrun_stop_step())
      .newline();
  out.text("stack high-water mark ")
      .unsigned_integer(stack_high_water())
      .text(" of ")
      .unsigned_integer(stack_size())
      .text(" bytes")
      .newline();
}

}  // namespace hqpctl::firmware::image
