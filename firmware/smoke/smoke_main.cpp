#include "firmware/target/console.h"
#include "firmware/target/instruction_counter.h"
#include "firmware/target/stack_usage.h"

using Scalar = HQPCTL_SCALAR;

namespace {
volatile Scalar g_in = Scalar(1.5);
}

int main() {
  using hqpctl::firmware::InstructionCounter;
  const auto t0 = InstructionCounter::now();
  Scalar s = 0;
  for (int i = 0; i < 1000; ++i) s = s + g_in * Scalar(i);
  const auto t1 = InstructionCounter::now();
  hqpctl::firmware::Console out;
  out.text("sum = ").scalar(s).text(" instructions = ").unsigned_integer(t1 - t0)
      .text(" overhead = ").unsigned_integer(InstructionCounter::overhead())
      .text(" stack = ").unsigned_integer(hqpctl::firmware::stack_high_water()).newline();
  return s == Scalar(749250) ? 0 : 16;
}
