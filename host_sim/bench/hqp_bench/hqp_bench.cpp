// hqp_bench: the quadruped-shaped stack of tests/hqp/quadruped_stack.h (30 variables; level 1: 6 dynamics
// equalities + 12 two-sided torque limits (24 inequalities) + 20 friction rows; level 2: 12 foot
// equalities; level 3: 6 base equalities; level 4: 18 posture equalities), solved
//   cold: a fresh robot/configuration per solve, no warm start;
//   warm: one robot, data drifting slowly (a 1 kHz control loop), working sets kept per level;
//   warm same: the same stack solved again; warm rhs: only the right-hand sides drift.
// Prints median and max thread-CPU microseconds, iterations per level, the path each level
// took, heap allocations per solve.
// Usage: hqp_bench [--solves N] [--mode hierarchical|weighted] [--case all|cold|drift|same|rhs]
#include <time.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <vector>

#include "tests/support/alloc_counter.h"
#include "core/hqp/hqp_solver.h"
#include "tests/hqp/quadruped_stack.h"

using namespace hqpctl;

namespace {

using QStack = hqp::Stack<double, 30, 4, 48, 44>;
using QSolver = hqp::HqpSolver<double, 30, 4, 48, 44>;
using QStackF = hqp::Stack<float, 30, 4, 48, 44>;
using QSolverF = hqp::HqpSolver<float, 30, 4, 48, 44>;

double now_us() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e6 + ts.tv_nsec * 1e-3;
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const size_t i = std::min(v.size() - 1, static_cast<size_t>(q * (v.size() - 1) + 0.5));
  return v[i];
}

struct Stats {
  std::vector<double> us;
  std::vector<double> iters[4];
  long path_count[4][6] = {};  // by hqp::LevelPath value
  long allocations = 0;
  long failures = 0;
};

template <typename Solver>
void record(const Solver& s, double us, Stats& st) {
  st.us.push_back(us);
  for (int p = 0; p < 4 && p < s.num_levels(); ++p) {
    st.iters[p].push_back(s.level(p).iterations);
    st.path_count[p][static_cast<int>(s.level(p).path)]++;
  }
  if (s.status() != hqp::Status::kOptimal) st.failures++;
}

void print(const char* name, const Stats& st) {
  std::printf(
      "%-22s median %7.1f us  p99 %7.1f us  max %7.1f us  (%zu solves, %ld not optimal, "
      "%.2f allocations/solve)\n",
      name, percentile(st.us, 0.5), percentile(st.us, 0.99), percentile(st.us, 1.0), st.us.size(), st.failures,
      st.us.empty() ? 0.0 : static_cast<double>(st.allocations) / st.us.size());
  for (int p = 0; p < 4; ++p) {
    if (st.iters[p].empty()) continue;
    std::printf(
        "    level %d: iterations median %4.0f max %4.0f | paths: closed %ld, feas-QP %ld, "
        "slack-QP %ld, skipped %ld, weighted %ld, kept previous %ld\n",
        p + 1, percentile(st.iters[p], 0.5), percentile(st.iters[p], 1.0), st.path_count[p][1], st.path_count[p][2],
        st.path_count[p][3], st.path_count[p][0], st.path_count[p][4], st.path_count[p][5]);
  }
}

// The data of `base` with the right-hand sides (h, Jdot u, references) of `d`: the matrices
// (M, J) stay those of `base`.
void rhs_only(const test::QuadrupedData& base, test::QuadrupedData& d) {
  std::memcpy(d.M, base.M, sizeof d.M);
  std::memcpy(d.J, base.J, sizeof d.J);
}

// A solve where the caller knows whether the stack's matrices changed since the last solve.
template <typename Solver, typename Stack>
void solve_known(Solver& solver, const Stack& stack, bool matrices_unchanged) {
  solver.solve(stack, matrices_unchanged ? hqp::Matrices::kUnchanged : hqp::Matrices::kChanged);
}

/// Which cases run (--case): all, or one of them (e.g. for callgrind).
enum class Case : unsigned char { kAll = 0, kCold = 1, kDrift = 2, kSame = 3, kRhs = 4 };

struct Bench {
  int solves = 2000;
  Case only = Case::kAll;
  bool wants(Case c) const { return only == Case::kAll || only == c; }
};

// A timed solve; `unchanged`: the caller states the matrices did not change.
template <typename Solver, typename Stack>
void timed(Solver& solver, const Stack& stack, bool unchanged, Stats* st) {
  test::AllocationCounter c;
  const double t0 = now_us();
  solve_known(solver, stack, unchanged);
  const double t1 = now_us();
  if (st == nullptr) return;
  st->allocations += c.allocations();
  record(solver, t1 - t0, *st);
}

// cold: a new robot configuration every solve, no warm start
template <typename Stack, typename Solver>
void cold_case(Stack& stack, Solver& solver, int solves, Stats& st) {
  test::QuadrupedData data;
  for (int i = 0; i < solves; ++i) {
    test::QuadrupedGenerator gen(static_cast<std::uint32_t>(i + 1));
    gen.data(0.0, data);
    test::QuadrupedGenerator::fill(data, stack);
    solver.forget_warm_start();
    timed(solver, stack, false, &st);
  }
}

// warm: one robot, slowly drifting data (phase step 0.002 per 1 ms cycle); rhs_only: the
// matrices stay at phase 0, only the right-hand sides drift. The first 10 cycles are not kept.
template <typename Stack, typename Solver>
void drift_case(Stack& stack, Solver& solver, int solves, bool rhs, Stats& st) {
  test::QuadrupedGenerator gen(12345u);
  test::QuadrupedData base, data;
  gen.data(0.0, base);
  solver.forget_warm_start();
  for (int i = 0; i < solves; ++i) {
    gen.data(0.002 * i, data);
    if (rhs) rhs_only(base, data);
    test::QuadrupedGenerator::fill(data, stack);
    timed(solver, stack, rhs && i > 0, i >= 10 ? &st : nullptr);
  }
}

// warm, unchanged stack: the same data solved again and again
template <typename Stack, typename Solver>
void same_case(Stack& stack, Solver& solver, int solves, Stats& st) {
  test::QuadrupedGenerator gen(12345u);
  test::QuadrupedData data;
  gen.data(0.0, data);
  test::QuadrupedGenerator::fill(data, stack);
  solver.forget_warm_start();
  solver.solve(stack);
  for (int i = 0; i < solves; ++i) timed(solver, stack, true, &st);
}

// Replayed: every case re-run 3 times from the same state, minimum kept (the work is
// deterministic; the minimum is its cost, the spread is interference of other processes).
template <typename Stack, typename Solver>
void replay(Stack& stack, Solver& solver, int solves, std::vector<double>& cold, std::vector<double>& warm) {
  test::QuadrupedData prev, data;
  for (int i = 0; i < solves / 4; ++i) {
    test::QuadrupedGenerator g(static_cast<std::uint32_t>(i + 1));
    g.data(0.0, data);
    test::QuadrupedGenerator::fill(data, stack);
    double best = 1e30;
    for (int rep = 0; rep < 3; ++rep) {
      solver.forget_warm_start();
      const double t0 = now_us();
      solver.solve(stack);
      best = std::min(best, now_us() - t0);
    }
    cold.push_back(best);
  }
  test::QuadrupedGenerator gen(12345u);
  for (int i = 1; i <= solves / 4; ++i) {
    gen.data(0.002 * (i - 1), prev);
    gen.data(0.002 * i, data);
    double best = 1e30;
    for (int rep = 0; rep < 3; ++rep) {
      solver.forget_warm_start();
      test::QuadrupedGenerator::fill(prev, stack);
      solver.solve(stack);
      test::QuadrupedGenerator::fill(data, stack);
      const double t0 = now_us();
      solver.solve(stack);
      best = std::min(best, now_us() - t0);
    }
    warm.push_back(best);
  }
}

template <typename Stack, typename Solver>
void run(const char* label, hqp::Mode mode, const Bench& b) {
  auto stack = std::make_unique<Stack>();
  auto solver = std::make_unique<Solver>();
  solver->options().mode = mode;
  Stats cold, warm, same, rhs;
  if (b.wants(Case::kCold)) cold_case(*stack, *solver, b.solves, cold);
  if (b.wants(Case::kDrift)) drift_case(*stack, *solver, b.solves, false, warm);
  if (b.wants(Case::kSame)) same_case(*stack, *solver, b.solves, same);
  if (b.wants(Case::kRhs)) drift_case(*stack, *solver, b.solves, true, rhs);
  char name[64];
  if (b.only == Case::kAll) {
    std::vector<double> replay_cold, replay_warm;
    replay(*stack, *solver, b.solves, replay_cold, replay_warm);
    std::printf(
        "%-22s replayed (min of 3 per case): cold median %.1f max %.1f us, warm median "
        "%.1f max %.1f us\n",
        label, percentile(replay_cold, 0.5), percentile(replay_cold, 1.0), percentile(replay_warm, 0.5),
        percentile(replay_warm, 1.0));
  }
  const struct {
    const char* what;
    const Stats* st;
  } rows[] = {{"cold", &cold}, {"warm", &warm}, {"warm same", &same}, {"warm rhs", &rhs}};
  for (const auto& r : rows) {
    if (r.st->us.empty()) continue;
    std::snprintf(name, sizeof name, "%s %s", label, r.what);
    print(name, *r.st);
  }
}

}  // namespace

int main(int argc, char** argv) {
  Bench b;
  bool only_weighted = false, only_hier = false;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--solves") && i + 1 < argc) {
      b.solves = std::atoi(argv[++i]);
    } else if (!std::strcmp(argv[i], "--mode") && i + 1 < argc) {
      ++i;
      only_weighted = !std::strcmp(argv[i], "weighted");
      only_hier = !std::strcmp(argv[i], "hierarchical");
    } else if (!std::strcmp(argv[i], "--case") && i + 1 < argc) {
      ++i;
      const char* names[] = {"all", "cold", "drift", "same", "rhs"};
      bool known = false;
      for (int c = 0; c < 5; ++c)
        if (!std::strcmp(argv[i], names[c])) {
          b.only = static_cast<Case>(c);
          known = true;
        }
      if (!known) return 2;
    } else {
      std::fprintf(stderr,
                   "usage: hqp_bench [--solves N] [--mode hierarchical|weighted] "
                   "[--case all|cold|drift|same|rhs]\n");
      return 2;
    }
  }
  if (b.solves < 20) b.solves = 20;
  std::printf("hqp_bench: quadruped-shaped stack, 30 variables, 4 levels (thread CPU time)\n");
  if (!only_weighted) run<QStack, QSolver>("hierarchical double", hqp::Mode::kHierarchical, b);
  if (!only_weighted && !only_hier) run<QStackF, QSolverF>("hierarchical float", hqp::Mode::kHierarchical, b);
  if (!only_hier) run<QStack, QSolver>("weighted double", hqp::Mode::kWeighted, b);
  return 0;
}
