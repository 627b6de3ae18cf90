#include "firmware/control_task/image/pc_sampler.h"

#include "firmware/control_task/mps2.h"
#include "firmware/target/semihosting.h"
#include "firmware/target/vectors.h"

namespace hqpctl::firmware::image {
namespace {

constexpr std::uint32_t kTimer1 = 0x40001000u;
int g_file = -1;
std::uint32_t g_buffer[256];
std::uint32_t g_count = 0;

void flush() {
  if (g_file >= 0 && g_count > 0) semihost_write_file(g_file, g_buffer, g_count * 4u);
  g_count = 0;
}

}  // namespace

bool start_pc_sampler(const char* path, std::uint32_t period_ticks) {
  g_file = semihost_create(path);
  if (g_file < 0 || period_ticks < 2) return false;
  mps2::reg(kTimer1 + 0x00u) = 0u;
  mps2::reg(kTimer1 + 0x08u) = period_ticks - 1u;
  mps2::reg(kTimer1 + 0x04u) = period_ticks - 1u;
  mps2::reg(kTimer1 + 0x0Cu) = 1u;
  mps2::irq_set_priority(mps2::Irq::kTimer1, mps2::kPriorityUart - 0x20);  // above everything but SysTick
  mps2::irq_enable(mps2::Irq::kTimer1);
  mps2::reg(kTimer1 + 0x00u) = (1u << 0) | (1u << 3);
  return true;
}

void stop_pc_sampler() {
  mps2::reg(kTimer1 + 0x00u) = 0u;
  mps2::irq_disable(mps2::Irq::kTimer1);
  flush();
  if (g_file >= 0) semihost_close(g_file);
  g_file = -1;
}

}  // namespace hqpctl::firmware::image

extern "C" void hqpctl_pc_sample(const std::uint32_t* frame);
extern "C" void hqpctl_pc_sample(const std::uint32_t* frame) {
  using namespace hqpctl::firmware::image;
  hqpctl::firmware::mps2::reg(kTimer1 + 0x0Cu) = 1u;
  g_buffer[g_count++] = frame[6];  // stacked PC
  g_buffer[g_count++] = frame[5];  // stacked LR: the caller, when the PC is in a leaf function
  if (g_count == sizeof(g_buffer) / sizeof(g_buffer[0])) flush();
}

// The exception frame is on the main stack (nothing here runs on the process stack).
extern "C" __attribute__((naked)) void TIMER1_IRQHandler() {
  __asm__ volatile(
      "mrs r0, msp\n"
      "b hqpctl_pc_sample\n");
}
