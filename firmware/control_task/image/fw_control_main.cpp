// fw_control: the whole control step on the Cortex-M target, driven by a 1 kHz timer interrupt.
//
//   CMSDK timer 0 (IRQ 8)  -> ControlTask::on_tick: the link's receive side (held robot /
//                             recording), overrun check, PendSV
//   PendSV (lowest)        -> ControlTask::run_step: ControlLoop::step (CAN receive ring ->
//                             drivers, IMU -> state -> whole-body controller -> supervision ->
//                             CAN transmit ring), instructions per phase, overrun policy
//   main (idle)            -> the link's service: checks, the recording, the profile file
//   UART 0 RX/TX (pil)     -> SLCAN to and from the host's simulation (serial_link.h); there
//                             the step is triggered by the link, not by the running timer
//
// Run options come on the emulator's command line (-append "mode=... key=value"; image_args.h).
// Exit status: 0 pass, else exit_codes.h (1 fault, 3 heap from the runtime). See
// firmware/README.md, "The control step on the target".
#include "firmware/control_task/image/exit_codes.h"
#include "firmware/control_task/image/held_link.h"
#include "firmware/control_task/image/image_args.h"
#include "firmware/control_task/image/pc_sampler.h"
#include "firmware/control_task/image/replay_link.h"
#include "firmware/control_task/image/serial_link.h"
#include "firmware/control_task/image/step_stats.h"
#include "firmware/control_task/image/system.h"
#include "firmware/control_task/mps2.h"
#include "firmware/target/console.h"
#include "firmware/target/semihosting.h"
#include "firmware/target/vectors.h"

using namespace hqpctl::firmware;
using namespace hqpctl::firmware::image;

namespace {

HeldRobotLink g_held;
ReplayLink g_replay;
SerialLink g_serial;

Link* select_link(const ImageArgs& args, int* error) {
  *error = 0;
  switch (args.mode) {
    case RunMode::kHeld:
      if (!g_held.begin(args)) *error = static_cast<int>(ImageExit::kBadArguments);
      return &g_held;
    case RunMode::kReplay:
      *error = g_replay.begin(args);
      return &g_replay;
    case RunMode::kPil:
      *error = g_serial.begin(args);
      return &g_serial;
  }
  *error = static_cast<int>(ImageExit::kBadArguments);
  return nullptr;
}

// The tick in 25 MHz timer clocks (40 ns): period_us, or tick_instructions at 2^shift ns each.
std::uint32_t timer_clocks(const ImageArgs& args, unsigned shift) {
  if (args.tick_instructions == 0) return args.period_us * (mps2::Timer::kClockHz / 1000000u);
  const std::uint64_t ns = static_cast<std::uint64_t>(args.tick_instructions) << shift;
  return static_cast<std::uint32_t>(ns / 40u);
}

void start_timer(std::uint32_t clocks) {
  mps2::set_system_priorities(mps2::kPriorityStep, mps2::kPrioritySysTick);
  mps2::irq_set_priority(mps2::Irq::kTimer0, mps2::kPriorityTimer);
  mps2::irq_enable(mps2::Irq::kTimer0);
  mps2::Timer::start(clocks);
}

// The processor-in-the-loop mode steps on the link's trigger: the timer's interrupt and the
// step's priorities as in the timed modes, the timer itself not running.
void start_step_interrupt() {
  mps2::set_system_priorities(mps2::kPriorityStep, mps2::kPrioritySysTick);
  mps2::irq_set_priority(mps2::Irq::kTimer0, mps2::kPriorityTimer);
  mps2::irq_enable(mps2::Irq::kTimer0);
}

}  // namespace

// UART 0 (the processor-in-the-loop link; the other modes leave its interrupts off).
extern "C" void UART0RX_IRQHandler() { g_serial.on_rx(); }
extern "C" void UART0TX_IRQHandler() { g_serial.on_tx(); }

int main() {
  char line[512] = {};
  if (!semihost_command_line(line, sizeof(line))) line[0] = '\0';
  ImageArgs args;
  const char* bad = nullptr;
  if (!parse_args(line, &args, &bad)) {
    Console().text("fw_control: bad option: ").text(bad).newline();
    return static_cast<int>(ImageExit::kBadArguments);
  }
  unsigned shift = 0;
  if (!calibrate_clock(&shift)) {
    // The processor-in-the-loop mode steps on the link, not on the timer: without -icount it
    // still runs (faster: QEMU's -icount re-translates the code around every UART register
    // access), but its instruction counts are then host time and mean nothing.
    if (args.mode != RunMode::kPil) {
      Console().text("fw_control: run under -icount (instruction counts and virtual time)").newline();
      return static_cast<int>(ImageExit::kNoIcount);
    }
    Console().text("fw_control: not under -icount: the instructions per step below are not counts").newline();
  }
  const std::uint32_t clocks = timer_clocks(args, shift);
  print_run_header(shift, clocks);
  int error = 0;
  Link* link = select_link(args, &error);
  if (error != 0) return error;
  active_link() = link;
  system().controller.set_extra_instructions(0);
  if (args.pcprof[0] != '\0' && !start_pc_sampler(args.pcprof, args.pcprof_ticks)) {
    return static_cast<int>(ImageExit::kBadArguments);
  }
  if (args.mode == RunMode::kPil) {
    start_step_interrupt();  // the link pends the timer's interrupt once per STEP_DONE
  } else {
    start_timer(clocks);
  }
  while (link->service()) mps2::wait_for_interrupt();
  mps2::Timer::stop();
  if (args.pcprof[0] != '\0') stop_pc_sampler();
  mps2::irq_disable(mps2::Irq::kTimer0);
  print_task_counters();
  return link->finish();
}
