// Checks the SysTick instruction counter (run with -icount shift=0) against the ISA: a
// `subs; bne` loop executes exactly 2 instructions per iteration, so n iterations must
// count 2n instructions, within the counter's resolution (40) plus the cost of the two
// reads and the loop set-up. Also checks it across many wraps with a short SysTick period,
// and that it never runs backwards. Exit 0 = all good, 16 + k = check k failed.
#include <cstdint>

#include "firmware/target/console.h"
#include "firmware/target/instruction_counter.h"

namespace {

using hqpctl::firmware::Console;
using hqpctl::firmware::InstructionCounter;

__attribute__((noinline)) std::uint64_t count_loop(std::uint32_t iterations) {
  const std::uint64_t t0 = InstructionCounter::now();
  __asm__ volatile(
      "1:\n"
      "subs %0, %0, #1\n"
      "bne 1b\n"
      : "+r"(iterations)
      :
      : "cc");
  const std::uint64_t t1 = InstructionCounter::now();
  return t1 - t0;
}

// |measured - 2 n| within the resolution plus a fixed allowance for the reads (each now()
// is ~20-40 instructions; stated here rather than measured by the code under test).
constexpr std::int64_t kTolerance = 2 * InstructionCounter::kInstructionsPerTick + 120;

// The counter counts every executed instruction, including the SysTick handler's own
// (a handful per wrap): allow up to 8 per period elapsed.
constexpr std::int64_t kHandlerAllowance = 8;

bool check_loop(Console& out, const char* what, std::uint32_t iterations, std::uint32_t period_ticks) {
  const std::uint64_t measured = count_loop(iterations);
  const std::int64_t expected = 2 * static_cast<std::int64_t>(iterations);
  const std::int64_t period = static_cast<std::int64_t>(period_ticks) * InstructionCounter::kInstructionsPerTick;
  const std::int64_t wraps = expected / period + 1;
  const std::int64_t tolerance = kTolerance + kHandlerAllowance * wraps;
  const std::int64_t error = static_cast<std::int64_t>(measured) - expected;
  const bool ok = error >= -tolerance && error <= tolerance;
  out.text(what)
      .text(": ")
      .unsigned_integer(iterations)
      .text(" iterations, expected ")
      .integer(expected)
      .text(" instructions, measured ")
      .unsigned_integer(measured)
      .text(ok ? "  ok" : "  WRONG")
      .newline();
  return ok;
}

}  // namespace

int main() {
  Console out;
  int failures = 0;
  int first_failure = 0;
  auto record = [&](bool ok, int id) {
    if (!ok && failures++ == 0) first_failure = id;
  };
  constexpr std::uint32_t kFull = 1u << 24;
  constexpr std::uint32_t kShort = 1024u;
  record(check_loop(out, "full period", 100000u, kFull), 1);
  record(check_loop(out, "full period", 1000u, kFull), 2);

  // Short period: 1024 ticks = 40,960 instructions, so 2,000,000 instructions wrap ~49 times.
  InstructionCounter::restart(kShort - 1u);
  record(check_loop(out, "short period", 1000000u, kShort), 3);
  record(check_loop(out, "short period", 5000u, kShort), 4);

  // Monotonic over many reads spanning many wraps.
  std::uint64_t previous = InstructionCounter::now();
  bool monotonic = true;
  for (int i = 0; i < 50000; ++i) {
    const std::uint64_t t = InstructionCounter::now();
    if (t < previous) monotonic = false;
    previous = t;
  }
  out.text("monotonic over 50000 reads: ").text(monotonic ? "ok" : "WRONG").newline();
  record(monotonic, 5);

  InstructionCounter::restart(0x00FFFFFFu);
  return failures == 0 ? 0 : 15 + first_failure;
}
