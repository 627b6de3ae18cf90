// The warm paths of core/hqp: a solve told the matrices are unchanged (Matrices::kUnchanged,
// trusted) reuses every level's factor and null-space basis; any warm solve re-checks the
// stored active sets before running a level QP. Checked against a cold solve of the same data
// on a second solver (residuals, x, statuses) and against the independent certificate
// (tests/hqp/hqp_certificate.h: KKT per level in long double, no core/hqp or core/qp code);
// zero heap on the warm paths (counted); misuse and bad input give a status and a finite x.
#include <Eigen/Dense>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "alloc_counter.h"
#include "dense_stack.h"
#include "hqp_certificate.h"
#include "quadruped_stack.h"
#include "solver_fixture.h"

#include <CppUTest/TestHarness.h>

using namespace hqpctl;
using namespace hqpctl::test;

namespace {

// Unoptimized / sanitizer builds (host-debug) run a quarter of the cases: same families.
#if defined(__OPTIMIZE__) && !defined(__SANITIZE_ADDRESS__)
constexpr int kShare = 4;
#else
constexpr int kShare = 1;
#endif

using QStack = hqp::Stack<double, 30, 4, 48, 44>;
using QSolver = hqp::HqpSolver<double, 30, 4, 48, 44>;
QStack g_qstack;
QSolver g_qwarm;
QSolver g_qcold;
BigStack g_stack;
BigSolver g_warm;
BigSolver g_cold;

struct Outcome {
  hqp::Status status = hqp::Status::kNotSolved;
  std::vector<hqp::Status> level_status;
  std::vector<double> v2, w2;
  Eigen::VectorXd x;
};

// allocations (optional): heap allocations of the solve call itself
template <typename Solver, typename Stack>
Outcome solve(Solver& solver, const Stack& stack, hqp::Matrices m, bool cold, std::int64_t* allocations = nullptr) {
  if (cold) solver.forget_warm_start();
  Outcome o;
  AllocationCounter c;
  o.status = solver.solve(stack, m);
  if (allocations != nullptr) *allocations = c.allocations();
  o.x = Eigen::Map<const Eigen::VectorXd>(solver.x(), stack.nx());
  for (int p = 0; p < stack.num_levels(); ++p) {
    o.level_status.push_back(solver.level(p).status);
    o.v2.push_back(solver.level(p).eq_residual_sq);
    o.w2.push_back(solver.level(p).ineq_violation_sq);
  }
  return o;
}

double max_rel_diff(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  if (a.size() != b.size()) return 1e300;
  double m = 0.0;
  for (int i = 0; i < a.size(); ++i) m = std::fmax(m, std::fabs(a(i) - b(i)) / (1.0 + std::fabs(b(i))));
  return m;
}

// warm equals cold: statuses, per-level residuals (unique at the optimum) to 1e-7 relative;
// x to x_tol (x is unique only when the stack leaves no freedom); every level the warm solve
// reports optimal passes the independent certificate.
void check_same(const DenseStack& d, const Outcome& warm, const Outcome& cold, double x_tol) {
  LONGS_EQUAL(static_cast<int>(cold.status), static_cast<int>(warm.status));
  for (size_t p = 0; p < cold.level_status.size(); ++p)
    LONGS_EQUAL(static_cast<int>(cold.level_status[p]), static_cast<int>(warm.level_status[p]));
  CHECK(max_scaled_diff(warm.v2, cold.v2) <= 1e-7);
  CHECK(max_scaled_diff(warm.w2, cold.w2) <= 1e-7);
  if (x_tol > 0.0) CHECK(max_rel_diff(warm.x, cold.x) <= x_tol);
  for (size_t p = 0; p < warm.level_status.size(); ++p) {
    if (warm.level_status[p] != hqp::Status::kOptimal) break;
    CHECK(certify_level(d, warm.x, static_cast<int>(p)).stationarity <= 1e-7);
  }
}

// The right-hand sides of d moved by t times those of `dir` (matrices untouched).
DenseStack rhs_moved(const DenseStack& d, const DenseStack& dir, double t) {
  DenseStack out = d;
  for (size_t p = 0; p < out.levels.size(); ++p) {
    DenseLevel& L = out.levels[p];
    L.b += t * dir.levels[p].b;
    for (int i = 0; i < L.lo.size(); ++i) {
      if (L.lo(i) > -1e20) L.lo(i) += t * dir.levels[p].lo(i);
      if (L.hi(i) < 1e20) L.hi(i) += t * dir.levels[p].hi(i);
      if (L.lo(i) > L.hi(i)) L.hi(i) = L.lo(i);
    }
  }
  return out;
}

DenseStack random_direction(std::mt19937& rng, const DenseStack& d) {
  std::normal_distribution<double> N(0.0, 1.0);
  DenseStack dir = d;
  for (DenseLevel& L : dir.levels) {
    for (int i = 0; i < L.b.size(); ++i) L.b(i) = N(rng);
    for (int i = 0; i < L.lo.size(); ++i) {
      L.lo(i) = 0.3 * N(rng);
      L.hi(i) = 0.3 * N(rng);
    }
  }
  return dir;
}

RandomStackSpec random_spec(std::mt19937& rng) {
  RandomStackSpec spec;
  spec.n = std::uniform_int_distribution<int>(4, 30)(rng);
  spec.levels = std::uniform_int_distribution<int>(2, 6)(rng);
  spec.max_eq = std::max(2, spec.n / 4);
  spec.max_in = std::max(2, spec.n / 5);
  return spec;
}

}  // namespace

TEST_GROUP(HqpWarm){};

TEST(HqpWarm, UnchangedRandomStacksEqualColdSolves) {
  std::mt19937 rng(19);
  int checked = 0;
  for (int trial = 0; trial < 50 * kShare; ++trial) {
    const DenseStack d = random_stack(rng, random_spec(rng));
    if (!to_stack(d, g_stack)) continue;
    const Outcome cold = solve(g_cold, g_stack, hqp::Matrices::kChanged, true);
    solve(g_warm, g_stack, hqp::Matrices::kChanged, true);
    // the same stack again, and again (the second reuse starts from a reusing solve)
    for (int rep = 0; rep < 2; ++rep) {
      const Outcome warm = solve(g_warm, g_stack, hqp::Matrices::kUnchanged, false);
      check_same(d, warm, cold, 0.0);
    }
    ++checked;
  }
  CHECK(checked > 35 * kShare);
}

TEST(HqpWarm, RightHandSideDriftOnRandomStacksEqualsColdSolves) {
  std::mt19937 rng(20);
  int checked = 0;
  for (int trial = 0; trial < 15 * kShare; ++trial) {
    const DenseStack d0 = random_stack(rng, random_spec(rng));
    const DenseStack dir = random_direction(rng, d0);
    if (!to_stack(d0, g_stack)) continue;
    solve(g_warm, g_stack, hqp::Matrices::kChanged, true);
    for (int step = 1; step <= 20; ++step) {
      const DenseStack d = rhs_moved(d0, dir, 0.01 * step);
      CHECK_TRUE(to_stack(d, g_stack));
      const Outcome warm = solve(g_warm, g_stack, hqp::Matrices::kUnchanged, false);
      const Outcome cold = solve(g_cold, g_stack, hqp::Matrices::kChanged, true);
      check_same(d, warm, cold, 0.0);
      ++checked;
    }
  }
  CHECK(checked > 250 * kShare);
}

TEST(HqpWarm, QuadrupedWarmPathsEqualColdSolvesWithoutHeap) {
  CHECK_TRUE(heap_counting_active());
  QuadrupedData base, data;
  for (std::uint32_t seed = 1; seed <= static_cast<std::uint32_t>(kShare); ++seed) {
    QuadrupedGenerator gen(seed);
    gen.data(0.0, base);
    g_qwarm.forget_warm_start();
    for (int step = 0; step < 60; ++step) {
      // steps 0-19: the same stack; 20-39: right-hand sides drift; 40-59: everything drifts
      gen.data(0.002 * step, data);
      if (step < 20) data = base;
      if (step < 40) {
        std::copy(&base.M[0][0], &base.M[0][0] + 18 * 18, &data.M[0][0]);
        std::copy(&base.J[0][0], &base.J[0][0] + 12 * 18, &data.J[0][0]);
      }
      CHECK_TRUE(QuadrupedGenerator::fill(data, g_qstack));
      const hqp::Matrices m = step > 0 && step < 40 ? hqp::Matrices::kUnchanged : hqp::Matrices::kChanged;
      std::int64_t allocations = -1;
      const Outcome warm = solve(g_qwarm, g_qstack, m, false, &allocations);
      LONGS_EQUAL(0, allocations);
      const Outcome cold = solve(g_qcold, g_qstack, hqp::Matrices::kChanged, true);
      LONGS_EQUAL(static_cast<int>(hqp::Status::kOptimal), static_cast<int>(warm.status));
      // the stack leaves no freedom: x is unique
      check_same(from_stack(g_qstack), warm, cold, 1e-8);
    }
  }
}

TEST(HqpWarm, UnchangedFallsBackWhenItCannotReuse) {
  std::mt19937 rng(21);
  const DenseStack d = random_stack(rng, random_spec(rng));
  CHECK_TRUE(to_stack(d, g_stack));
  const Outcome cold = solve(g_cold, g_stack, hqp::Matrices::kChanged, true);
  // no previous solve (forgotten), after another mode, after a different layout
  check_same(d, solve(g_warm, g_stack, hqp::Matrices::kUnchanged, true), cold, 1e-9);
  g_warm.options().mode = hqp::Mode::kWeighted;
  g_warm.solve(g_stack);
  g_warm.options().mode = hqp::Mode::kHierarchical;
  check_same(d, solve(g_warm, g_stack, hqp::Matrices::kUnchanged, false), cold, 1e-9);
  DenseStack shorter = d;
  shorter.levels.pop_back();
  CHECK_TRUE(to_stack(shorter, g_stack));
  const Outcome cold_short = solve(g_cold, g_stack, hqp::Matrices::kChanged, true);
  check_same(shorter, solve(g_warm, g_stack, hqp::Matrices::kUnchanged, false), cold_short, 1e-9);
}

TEST(HqpWarm, MisuseAndBadInputGiveAStatusNeverNaN) {
  QuadrupedData data;
  QuadrupedGenerator gen(7);
  gen.data(0.0, data);
  CHECK_TRUE(QuadrupedGenerator::fill(data, g_qstack));
  g_qwarm.forget_warm_start();
  g_qwarm.solve(g_qstack);
  auto finite_x = [] {
    for (int j = 0; j < 30; ++j)
      if (!std::isfinite(g_qwarm.x()[j])) return false;
    return true;
  };
  // the caller's contract broken: the matrices changed, the flag says unchanged. The answer
  // is then the caller's problem, but it is finite and has a status; kChanged repairs it.
  gen.data(1.0, data);
  CHECK_TRUE(QuadrupedGenerator::fill(data, g_qstack));
  const hqp::Status lied = g_qwarm.solve(g_qstack, hqp::Matrices::kUnchanged);
  CHECK(static_cast<int>(lied) <= static_cast<int>(hqp::Status::kInaccurate));
  CHECK_TRUE(finite_x());
  const Outcome cold = solve(g_qcold, g_qstack, hqp::Matrices::kChanged, true);
  check_same(from_stack(g_qstack), solve(g_qwarm, g_qstack, hqp::Matrices::kChanged, false), cold, 1e-8);
  // a NaN right-hand side or bound is still invalid input
  const double b0 = g_qstack.eq_rhs(0, 0);
  g_qstack.eq_rhs(0, 0) = std::nan("");
  LONGS_EQUAL(static_cast<int>(hqp::Status::kInvalidInput),
              static_cast<int>(g_qwarm.solve(g_qstack, hqp::Matrices::kUnchanged)));
  CHECK_TRUE(finite_x());
  g_qstack.eq_rhs(0, 0) = b0;
  g_qstack.in_hi(0, 3) = std::nan("");
  LONGS_EQUAL(static_cast<int>(hqp::Status::kInvalidInput),
              static_cast<int>(g_qwarm.solve(g_qstack, hqp::Matrices::kUnchanged)));
  CHECK_TRUE(QuadrupedGenerator::fill(data, g_qstack));
  g_qwarm.solve(g_qstack);
  // NaN or 1e300 in a matrix under the (broken) promise: not checked, but never a NaN x
  for (double bad : {std::nan(""), 1e300}) {
    g_qstack.eq_row(0, 0)[3] = bad;
    g_qstack.in_row(0, 2)[5] = bad;
    const hqp::Status st = g_qwarm.solve(g_qstack, hqp::Matrices::kUnchanged);
    CHECK(static_cast<int>(st) <= static_cast<int>(hqp::Status::kInaccurate));
    CHECK_TRUE(finite_x());
    // kChanged checks the matrices again
    LONGS_EQUAL(static_cast<int>(hqp::Status::kInvalidInput),
                static_cast<int>(g_qwarm.solve(g_qstack, hqp::Matrices::kChanged)));
    CHECK_TRUE(QuadrupedGenerator::fill(data, g_qstack));
    g_qwarm.solve(g_qstack);
  }
}
