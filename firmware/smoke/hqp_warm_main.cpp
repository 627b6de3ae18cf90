// HQP warm-path image: the quadruped-shaped stack of tests/hqp/quadruped_stack.h (30
// variables, 4 levels) solved by core/hqp on the target, instructions per solve (SysTick under
// -icount shift=0) for the cases of host_sim/bench/hqp_bench:
//   cold   a new robot configuration per solve, no warm start
//   drift  one robot, every quantity drifting (matrices move: Matrices::kChanged)
//   same   the same stack again (Matrices::kUnchanged)
//   rhs    matrices fixed, right-hand sides drifting (Matrices::kUnchanged)
// Prints median and max per case. Exit code: 0 if every solve reached an accepted status
// (double: kOptimal; float: also kInaccurate or kMaxIterations, which the float build reports
// on a few cold stacks, see core/hqp/README.md), else 16 + the first other hqp::Status value.
#include <cstdint>

#include "core/hqp/hqp_solver.h"
#include "firmware/target/console.h"
#include "firmware/target/instruction_counter.h"
#include "tests/hqp/quadruped_stack.h"

namespace {

using hqpctl::firmware::Console;
using hqpctl::firmware::InstructionCounter;
namespace hqp = hqpctl::hqp;
namespace test = hqpctl::test;
using Scalar = HQPCTL_SCALAR;

constexpr int kSolves = 16;  // per case
constexpr bool kIsDouble = sizeof(Scalar) == sizeof(double);

// Static: the solver is ~270 KiB (double), the stack and data a few KiB.
hqp::Stack<Scalar, 30, 4, 48, 44> g_stack;
hqp::HqpSolver<Scalar, 30, 4, 48, 44> g_solver;
test::QuadrupedData g_base;
test::QuadrupedData g_data;
int g_bad_status = -1;  // first status not accepted, -1 = none

bool accepted(hqp::Status s) {
  if (s == hqp::Status::kOptimal) return true;
  return !kIsDouble && (s == hqp::Status::kInaccurate || s == hqp::Status::kMaxIterations);
}

std::uint64_t timed_solve(hqp::Matrices m) {
  const std::uint64_t t0 = InstructionCounter::now();
  const hqp::Status st = g_solver.solve(g_stack, m);
  const std::uint64_t t1 = InstructionCounter::now();
  if (!accepted(st) && g_bad_status < 0) g_bad_status = static_cast<int>(st);
  return t1 - t0 - InstructionCounter::overhead();
}

// The matrices of g_base, the right-hand sides of g_data.
void keep_base_matrices() {
  for (int i = 0; i < 18; ++i)
    for (int j = 0; j < 18; ++j) g_data.M[i][j] = g_base.M[i][j];
  for (int i = 0; i < 12; ++i)
    for (int j = 0; j < 18; ++j) g_data.J[i][j] = g_base.J[i][j];
}

void report(Console& out, const char* name, std::uint64_t* v, int n) {
  for (int i = 1; i < n; ++i)  // insertion sort: n is small
    for (int j = i; j > 0 && v[j - 1] > v[j]; --j) {
      const std::uint64_t t = v[j];
      v[j] = v[j - 1];
      v[j - 1] = t;
    }
  out.text("hqp ")
      .text(name)
      .text(": instructions median=")
      .unsigned_integer(v[n / 2])
      .text(" max=")
      .unsigned_integer(v[n - 1])
      .text(" (")
      .integer(n)
      .text(" solves)")
      .newline();
}

}  // namespace

int main() {
  Console out;
  std::uint64_t t[kSolves];
  for (int i = 0; i < kSolves; ++i) {  // cold
    test::QuadrupedGenerator gen(static_cast<std::uint32_t>(i + 1));
    gen.data(0.0, g_data);
    test::QuadrupedGenerator::fill(g_data, g_stack);
    g_solver.forget_warm_start();
    t[i] = timed_solve(hqp::Matrices::kChanged);
  }
  report(out, "cold", t, kSolves);
  const test::QuadrupedGenerator gen(12345u);
  gen.data(0.0, g_base);
  for (int pass = 0; pass < 2; ++pass) {  // drift, then rhs (matrices fixed)
    g_solver.forget_warm_start();
    for (int i = 0; i <= kSolves; ++i) {
      gen.data(0.002 * i, g_data);
      if (pass == 1) keep_base_matrices();
      test::QuadrupedGenerator::fill(g_data, g_stack);
      const std::uint64_t n = timed_solve(pass == 1 && i > 0 ? hqp::Matrices::kUnchanged : hqp::Matrices::kChanged);
      if (i > 0) t[i - 1] = n;  // the first solve of a pass is cold
    }
    report(out, pass == 0 ? "drift" : "rhs", t, kSolves);
  }
  for (int i = 0; i < kSolves; ++i) t[i] = timed_solve(hqp::Matrices::kUnchanged);  // same
  report(out, "same", t, kSolves);
  if (g_bad_status >= 0) {
    out.text("hqp: status ").text(hqp::to_string(static_cast<hqp::Status>(g_bad_status))).newline();
    return 16 + g_bad_status;
  }
  out.text("hqp warm: all solves accepted").newline();
  return 0;
}
