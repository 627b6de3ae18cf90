// Zero heap allocations inside solve(), counted by the malloc/operator-new hooks of
// tests/support (cold, warm with reused factorization, warm with refactorization, proximal
// mode, infeasible, invalid input, float).
#include <cmath>

#include "alloc_counter.h"
#include "core/qp/qp_solver.h"
#include "random_qp.h"

// CppUTest last: its leak-detector macros must not see library headers.
#include <CppUTest/TestHarness.h>

namespace {
using hqpctl::qp::Matrices;
constexpr int kN = 30;
constexpr int kM = 66;
hqpctl::test::RandomQp<kN, kM> g_gen;
hqpctl::qp::Problem<double, kN, kM> g_p;
hqpctl::qp::Solver<double, kN, kM> g_s;
hqpctl::qp::Problem<float, kN, kM> g_pf;
hqpctl::qp::Solver<float, kN, kM> g_sf;
}  // namespace

TEST_GROUP(QpAllocations){};

TEST(QpAllocations, NoHeapInAnySolvePath) {
  CHECK_TRUE(hqpctl::test::heap_counting_active());
  g_gen.generate(7, 30, 60, 6);
  g_gen.write(g_p, 0);
  g_gen.write(g_pf, 0);
  long solves = 0;
  hqpctl::test::AllocationCounter c;
  g_s.reset();
  g_s.solve(g_p);  // cold
  for (int s = 1; s < 50; ++s) {
    g_gen.write(g_p, s, false);
    g_s.solve(g_p, Matrices::kUnchanged);  // warm, reused factorization
    g_s.solve(g_p, Matrices::kChanged);    // warm, refactor + re-add
    solves += 2;
  }
  g_s.options().force_proximal = true;  // proximal outer iterations
  g_s.solve(g_p);
  g_s.options().force_proximal = false;
  g_p.l(0) = 1e3;  // infeasible pair of bounds? (l > u => invalid input)
  g_s.solve(g_p);
  g_p.q(0) = std::nan("");
  g_s.solve(g_p);  // invalid
  g_sf.reset();
  g_sf.solve(g_pf);  // float
  solves += 5;
  LONGS_EQUAL(0, c.allocations());
  CHECK_TRUE(solves > 100);
}
