#include "firmware/control_task/image/system.h"

#include "firmware/control_task/mps2.h"
#include "firmware/target/instruction_counter.h"
#include "firmware/target/vectors.h"

namespace hqpctl::firmware::image {
namespace {

unsigned g_shift = 0;

void before_step_thunk(void*, std::uint32_t step) { active_link()->before_step(step); }
void pend_step_thunk(void*) { mps2::pend_pendsv(); }
void after_step_thunk(void*, std::uint32_t step, const StepProfile& p) { active_link()->after_step(step, p); }
void kick_tx_thunk(void*) { active_link()->kick_tx(); }

ControlTask<Scalar>::Hooks task_hooks() {
  ControlTask<Scalar>::Hooks h;
  h.before_step = &before_step_thunk;
  h.pend_step = &pend_step_thunk;
  h.after_step = &after_step_thunk;
  return h;
}

}  // namespace

System::System()
    : wbc(quadruped::wbc_options<Scalar>()),
      controller(wbc),
      loop(bus, drivers.ptr, controller, imu, quadruped::loop_options<Scalar>()),
      task(loop, &instructions, ControlTaskOptions{}, task_hooks()) {
  hal::McuCanHooks h;
  h.kick_tx = &kick_tx_thunk;
  bus.set_hooks(h);
  loop.set_phase_hook(task.phase_hook());
  wbc.set_phase_hook(task.phase_hook());
}

namespace {
System g_system;  // constructed by the reset sequence's static constructors
Link* g_link = nullptr;
}  // namespace

System& system() { return g_system; }
Link*& active_link() { return g_link; }

std::uint64_t instructions() { return InstructionCounter::now() >> g_shift; }

void spin_instructions(std::uint32_t n) {
  std::uint32_t i = n / 2;  // subs + bne: two instructions per iteration
  if (i == 0) return;
  __asm__ volatile(
      "1: subs %0, %0, #1\n"
      "   bne 1b\n"
      : "+r"(i)
      :
      : "cc");
}

bool calibrate_clock(unsigned* shift) {
  // The counter assumes 1 ns per instruction (-icount shift=0); with shift s an instruction
  // takes 2^s ns and the counter reads 2^s times the instructions.
  constexpr std::uint32_t kLoop = 1000000;
  const std::uint64_t a = InstructionCounter::now();
  spin_instructions(kLoop);
  const std::uint64_t d = InstructionCounter::now() - a;
  for (unsigned s = 0; s <= 8; ++s) {
    const std::uint64_t want = static_cast<std::uint64_t>(kLoop) << s;
    const std::uint64_t slack = (400u + 2u * InstructionCounter::kInstructionsPerTick) << s;
    if (d + slack >= want && d <= want + slack) {
      g_shift = s;
      *shift = s;
      return true;
    }
  }
  return false;
}

}  // namespace hqpctl::firmware::image

// The control tick and the step (priorities: mps2.h).
extern "C" void TIMER0_IRQHandler() {
  hqpctl::firmware::mps2::Timer::clear();
  hqpctl::firmware::image::system().task.on_tick();
}

extern "C" void PendSV_Handler() { hqpctl::firmware::image::system().task.run_step(); }
