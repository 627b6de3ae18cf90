// Real-time properties on the quadruped-shaped stack (30 variables, 4 levels): zero heap
// allocations in every mode (counted), and a worst-case thread-CPU-time assertion.
#include <algorithm>
#include <cstdint>
#include <cstdio>

#include "alloc_counter.h"
#include "core/hqp/hqp_solver.h"
#include "cpu_time.h"
#include "quadruped_stack.h"

#include <CppUTest/TestHarness.h>

using namespace hqpctl;
using namespace hqpctl::test;

namespace {
using QStack = hqp::Stack<double, 30, 4, 48, 44>;
using QSolver = hqp::HqpSolver<double, 30, 4, 48, 44>;
using QStackF = hqp::Stack<float, 30, 4, 48, 44>;
using QSolverF = hqp::HqpSolver<float, 30, 4, 48, 44>;
QStack g_stack;
QSolver g_solver;
QStackF g_stack_f;
QSolverF g_solver_f;
}  // namespace

TEST_GROUP(HqpRealtime){};

TEST(HqpRealtime, ZeroHeapAllocationsInEveryMode) {
  CHECK_TRUE(heap_counting_active());
  QuadrupedData data;
  for (hqp::Mode mode : {hqp::Mode::kHierarchical, hqp::Mode::kWeighted, hqp::Mode::kNullspaceProjection}) {
    g_solver.options().mode = mode;
    g_solver_f.options().mode = mode;
    for (int i = 0; i < 20; ++i) {
      QuadrupedGenerator gen(static_cast<std::uint32_t>(i % 3 + 1));
      gen.data(0.01 * i, data);
      CHECK_TRUE(QuadrupedGenerator::fill(data, g_stack));
      CHECK_TRUE(QuadrupedGenerator::fill(data, g_stack_f));
      if (i % 5 == 0) g_solver.forget_warm_start();
      AllocationCounter c;
      const hqp::Status st = g_solver.solve(g_stack);
      const hqp::Status stf = g_solver_f.solve(g_stack_f);
      LONGS_EQUAL(0, c.allocations());
      CHECK(st == hqp::Status::kOptimal || st == hqp::Status::kInequalitiesIgnored);
      // float: a level QP may stop at its cap or end without float's accuracy (it says so)
      CHECK(stf == hqp::Status::kOptimal || stf == hqp::Status::kInequalitiesIgnored ||
            stf == hqp::Status::kMaxIterations || stf == hqp::Status::kInaccurate);
    }
  }
  g_solver.options().mode = hqp::Mode::kHierarchical;
}

TEST(HqpRealtime, WorstCaseSolveTimeOfTheQuadrupedStack) {
  // Budget: 300 us of the 1 ms control period in the worst case (the rest: model, tasks, CAN). Worst case over data:
  // 200 warm transitions of a drifting stack and 100 cold configurations. Each case is replayed 3 times and its minimum
  // kept: the work is deterministic, so the minimum is its cost and the other two absorb interference of other
  // processes on this shared 2-core machine (thread CPU time still counts cache pollution and HT contention; single
  // samples spiked to ~1.2 ms under load). Measured here with builds running: replayed worst cases 55-75 us warm, 82-95
  // us cold, so the budget has a margin of >= 3x (for slower machines and sanitizer-free CI noise).
  QuadrupedData prev, data;
  g_solver.options() = hqp::Options{};
  std::int64_t worst_warm = 0, worst_cold = 0;
  QuadrupedGenerator warm_gen(4242u);
  for (int i = 1; i <= 200; ++i) {
    warm_gen.data(0.002 * (i - 1), prev);
    warm_gen.data(0.002 * i, data);
    std::int64_t best = INT64_MAX;
    for (int rep = 0; rep < 3; ++rep) {
      g_solver.forget_warm_start();
      QuadrupedGenerator::fill(prev, g_stack);
      g_solver.solve(g_stack);  // the previous cycle: leaves its working sets
      QuadrupedGenerator::fill(data, g_stack);
      const std::int64_t t0 = thread_cpu_time_ns();
      g_solver.solve(g_stack);
      best = std::min(best, thread_cpu_time_ns() - t0);
      LONGS_EQUAL(static_cast<int>(hqp::Status::kOptimal), static_cast<int>(g_solver.status()));
    }
    worst_warm = std::max(worst_warm, best);
  }
  for (int i = 0; i < 100; ++i) {
    QuadrupedGenerator gen(static_cast<std::uint32_t>(1000 + i));
    gen.data(0.0, data);
    QuadrupedGenerator::fill(data, g_stack);
    std::int64_t best = INT64_MAX;
    for (int rep = 0; rep < 3; ++rep) {
      g_solver.forget_warm_start();
      const std::int64_t t0 = thread_cpu_time_ns();
      g_solver.solve(g_stack);
      best = std::min(best, thread_cpu_time_ns() - t0);
      LONGS_EQUAL(static_cast<int>(hqp::Status::kOptimal), static_cast<int>(g_solver.status()));
    }
    worst_cold = std::max(worst_cold, best);
  }
  std::printf("\n[hqp realtime] worst warm %.1f us, worst cold %.1f us (budget 300 us)\n", worst_warm * 1e-3,
              worst_cold * 1e-3);
#if defined(__OPTIMIZE__) && !defined(__SANITIZE_ADDRESS__)
  CHECK(worst_warm < 300000);
  CHECK(worst_cold < 300000);
#else
  // Debug / sanitizer builds (host-debug preset) are 5-10x slower: the budget is about the
  // optimized build; here only the solves' correctness above is asserted.
  std::printf("[hqp realtime] unoptimized or sanitized build: budget not asserted\n");
#endif
}
