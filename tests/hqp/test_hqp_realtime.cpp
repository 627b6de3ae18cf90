// Real-time properties on the quadruped-shaped stack (30 variables, 4 levels): zero heap
// allocations in every mode (counted), and a worst-case thread-CPU-time assertion.
#include <algorithm>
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
  for (hqp::Mode mode : {hqp::Mode::kHierarchical, hqp::Mode::kWeighted,
                         hqp::Mode::kNullspaceProjection}) {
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
      CHECK(stf == hqp::Status::kOptimal || stf == hqp::Status::kInequalitiesIgnored ||
            stf == hqp::Status::kMaxIterations);
    }
  }
  g_solver.options().mode = hqp::Mode::kHierarchical;
}

TEST(HqpRealtime, WorstCaseSolveTimeOfTheQuadrupedStack) {
  // Budget: 1 ms control period; the HQP may take at most 600 us of it in the worst case
  // (the rest: model, tasks, CAN). Measured on these 2-core machines (hqp_bench): cold max
  // ~0.2-0.5 ms, warm max ~0.15-0.2 ms with other builds running, so the budget has >= 1.2x
  // margin on the cold worst case and ~3x on the warm one. Thread CPU time, so other
  // processes do not count; cache misses and frequency changes do.
  QuadrupedData data;
  g_solver.options() = hqp::Options{};
  std::int64_t worst_warm = 0, worst_cold = 0;
  QuadrupedGenerator warm_gen(4242u);
  for (int i = 0; i < 400; ++i) {
    warm_gen.data(0.002 * i, data);
    QuadrupedGenerator::fill(data, g_stack);
    const std::int64_t t0 = thread_cpu_time_ns();
    g_solver.solve(g_stack);
    const std::int64_t dt = thread_cpu_time_ns() - t0;
    if (i >= 5) worst_warm = std::max(worst_warm, dt);
    LONGS_EQUAL(static_cast<int>(hqp::Status::kOptimal), static_cast<int>(g_solver.status()));
  }
  for (int i = 0; i < 100; ++i) {
    QuadrupedGenerator gen(static_cast<std::uint32_t>(1000 + i));
    gen.data(0.0, data);
    QuadrupedGenerator::fill(data, g_stack);
    g_solver.forget_warm_start();
    const std::int64_t t0 = thread_cpu_time_ns();
    g_solver.solve(g_stack);
    worst_cold = std::max(worst_cold, thread_cpu_time_ns() - t0);
    LONGS_EQUAL(static_cast<int>(hqp::Status::kOptimal), static_cast<int>(g_solver.status()));
  }
  std::printf("\n[hqp realtime] worst warm %.1f us, worst cold %.1f us (budget 600 us)\n",
              worst_warm * 1e-3, worst_cold * 1e-3);
  CHECK(worst_warm < 600000);
  CHECK(worst_cold < 600000);
}
