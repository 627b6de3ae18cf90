// qp_bench: solve times of core/qp (thread CPU time, microseconds) on the reproducible random
// family of tests/qp/random_qp.h at (variables, inequalities, equalities) = (12,24,6),
// (30,60,6), (60,120,12):
//   cold          solver.reset() before each solve (factorization + full active-set run)
//   warm          a drifting sequence (q and bounds move slowly, P and A fixed), solved in order
//                 with Matrices::kUnchanged: the factorization of the last working set is reused
//   warm-refactor the same sequence with Matrices::kChanged: refactor, re-add the working set
// and heap allocations per solve (counted by hqpctl_alloc_counter's malloc hooks).
//
// Two ways of timing, both thread CPU time: per solve (median, max; each sample carries the
// cost of one clock_gettime pair, a real system call here, reported as "timer overhead"), and
// "batch": the same solves run again back to back under one clock pair, total / count (a mean
// per solve with no timer cost in it; warm batches include copying the step's q, l, u).
// Cold also: "rep median", each problem solved kRepeat times back to back under one clock pair
// (time / kRepeat, the same warm-cache protocol as the per-solve samples), median over the
// problems: a median without the timer's cost, measured rather than subtracted.
//
//   qp_bench [--problems N] [--steps S] [--only cold|warm|refactor]
#include <time.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "tests/support/alloc_counter.h"
#include "core/qp/qp_solver.h"
#include "tests/qp/random_qp.h"

namespace {

double now_us() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e6 + static_cast<double>(ts.tv_nsec) * 1e-3;
}

// Cost of one now_us() pair (CLOCK_THREAD_CPUTIME_ID is a real system call, ~1-2 us here):
// measured once at start-up, reported, and subtracted from every sample ("net").
double g_timer_overhead_us = 0.0;

struct Stats {
  double median = 0, max = 0, net_median = 0, batch_mean = 0, rep_median = 0;
  double it_median = 0, it_max = 0;
  double allocs_per_solve = 0;
  int failures = 0;
};

double median_of(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t k = v.size() / 2;
  return v.size() % 2 ? v[k] : 0.5 * (v[k - 1] + v[k]);
}

Stats summarize(const std::vector<double>& t, const std::vector<double>& it, long allocs, int fails) {
  Stats s;
  s.median = median_of(t);
  s.net_median = std::max(0.0, s.median - g_timer_overhead_us);
  s.max = *std::max_element(t.begin(), t.end());
  s.it_median = median_of(it);
  s.it_max = *std::max_element(it.begin(), it.end());
  s.allocs_per_solve = static_cast<double>(allocs) / static_cast<double>(t.size());
  s.failures = fails;
  return s;
}

int g_only = -1;  // -1 all, 0 cold, 1 warm, 2 warm-refactor

template <int N, int MI, int ME>
void bench(int problems, int steps) {
  constexpr int M = MI + ME;
  static hqpctl::test::RandomQp<N, M> gen;
  static hqpctl::qp::Problem<double, N, M> prob;
  static hqpctl::qp::Solver<double, N, M> solver;
  std::vector<double> t, it;
  t.reserve(static_cast<size_t>(std::max(problems, steps)));
  it.reserve(t.capacity());

  // Cold.
  long allocs = 0;
  int fails = 0;
  using Prob = hqpctl::qp::Problem<double, N, M>;
  std::vector<Prob> cold_set;  // kept for the batch timing
  if (g_only < 0 || g_only == 0) cold_set.resize(static_cast<size_t>(problems));
  for (int p = 0; p < problems && (g_only < 0 || g_only == 0); ++p) {
    gen.generate(1000 + static_cast<std::uint64_t>(p), N, MI, ME);
    gen.write(prob, 0);
    gen.write(cold_set[static_cast<size_t>(p)], 0);
    solver.reset();
    solver.solve(prob);  // warm the caches / page in, untimed
    solver.reset();
    hqpctl::test::AllocationCounter c;
    const double t0 = now_us();
    const auto st = solver.solve(prob);
    const double dt = now_us() - t0;
    allocs += c.allocations();
    if (st != hqpctl::qp::Status::kOptimal) ++fails;
    t.push_back(dt);
    it.push_back(solver.iterations());
  }
  if (t.empty()) {
    t.push_back(0);
    it.push_back(0);
  }
  Stats cold = summarize(t, it, allocs, fails);
  if (!cold_set.empty()) {  // batch: all problems under one clock pair, median of 5 rounds
    std::vector<double> rounds;
    for (int round = 0; round < 5; ++round) {
      const double t0 = now_us();
      for (const Prob& pr : cold_set) {
        solver.reset();
        solver.solve(pr);
      }
      rounds.push_back((now_us() - t0) / static_cast<double>(cold_set.size()));
    }
    cold.batch_mean = median_of(rounds);
    constexpr int kRepeat = 10;
    std::vector<double> per_problem;
    for (const Prob& pr : cold_set) {
      solver.reset();
      solver.solve(pr);  // warm the caches, as for the per-solve samples
      const double t0 = now_us();
      for (int r = 0; r < kRepeat; ++r) {
        solver.reset();
        solver.solve(pr);
      }
      per_problem.push_back((now_us() - t0) / kRepeat);
    }
    cold.rep_median = median_of(per_problem);
  }

  // Warm, drifting sequence, matrices unchanged; and the same with refactorization.
  Stats warm[2];
  for (int mode = 0; mode < 2; ++mode) {
    if (g_only >= 0 && g_only != mode + 1) continue;
    t.clear();
    it.clear();
    allocs = 0;
    fails = 0;
    const int seqs = std::max(1, problems / 20);
    for (int sq = 0; sq < seqs; ++sq) {
      gen.generate(5000 + static_cast<std::uint64_t>(sq), N, MI, ME);
      gen.write(prob, 0);
      solver.reset();
      solver.solve(prob);
      for (int s = 1; s <= steps; ++s) {
        gen.write(prob, s, false);
        hqpctl::test::AllocationCounter c;
        const double t0 = now_us();
        const auto st =
            solver.solve(prob, mode == 0 ? hqpctl::qp::Matrices::kUnchanged : hqpctl::qp::Matrices::kChanged);
        const double dt = now_us() - t0;
        allocs += c.allocations();
        if (st != hqpctl::qp::Status::kOptimal) ++fails;
        t.push_back(dt);
        it.push_back(solver.iterations());
      }
    }
    warm[mode] = summarize(t, it, allocs, fails);
    // batch: the same sequences again, each step's q, l, u precomputed and copied in
    std::vector<double> q_l_u(static_cast<size_t>(steps) * (N + 2 * M));
    double total = 0.0;
    for (int sq = 0; sq < seqs; ++sq) {
      gen.generate(5000 + static_cast<std::uint64_t>(sq), N, MI, ME);
      for (int s = 1; s <= steps; ++s) {
        gen.write(prob, s, false);
        double* dst = q_l_u.data() + static_cast<size_t>(s - 1) * (N + 2 * M);
        for (int i = 0; i < prob.n(); ++i) dst[i] = prob.q(i);
        for (int r = 0; r < prob.m(); ++r) {
          dst[N + r] = prob.l(r);
          dst[N + M + r] = prob.u(r);
        }
      }
      gen.write(prob, 0);
      solver.reset();
      solver.solve(prob);
      const double t0 = now_us();
      for (int s = 1; s <= steps; ++s) {
        const double* src = q_l_u.data() + static_cast<size_t>(s - 1) * (N + 2 * M);
        for (int i = 0; i < prob.n(); ++i) prob.q(i) = src[i];
        for (int r = 0; r < prob.m(); ++r) {
          prob.l(r) = src[N + r];
          prob.u(r) = src[N + M + r];
        }
        solver.solve(prob, mode == 0 ? hqpctl::qp::Matrices::kUnchanged : hqpctl::qp::Matrices::kChanged);
      }
      total += now_us() - t0;
    }
    warm[mode].batch_mean = total / (static_cast<double>(seqs) * steps);
  }
  const Stats* rows[3] = {&cold, &warm[0], &warm[1]};
  const char* names[3] = {"cold", "warm", "warm-refactor"};
  for (int r = 0; r < 3; ++r) {
    if (g_only >= 0 && g_only != r) continue;
    const Stats& s = *rows[r];
    char rep[16] = "        -";
    if (r == 0) std::snprintf(rep, sizeof rep, "%9.2f", s.rep_median);
    std::printf("| (%d,%d,%d) | %-13s | %9.2f | %9.2f | %s | %9.2f | %9.2f | %5.0f | %5.0f | %6.2f | %4d |\n", N, MI,
                ME, names[r], s.median, s.net_median, rep, s.batch_mean, s.max, s.it_median, s.it_max,
                s.allocs_per_solve, s.failures);
  }
}

}  // namespace

int main(int argc, char** argv) {
  int problems = 200;
  int steps = 1000;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (std::strcmp(argv[i], "--problems") == 0) problems = std::max(1, std::atoi(argv[i + 1]));
    if (std::strcmp(argv[i], "--steps") == 0) steps = std::max(1, std::atoi(argv[i + 1]));
    if (std::strcmp(argv[i], "--only") == 0) {
      const char* v = argv[i + 1];
      g_only = std::strcmp(v, "cold") == 0       ? 0
               : std::strcmp(v, "warm") == 0     ? 1
               : std::strcmp(v, "refactor") == 0 ? 2
                                                 : -1;
    }
  }
  if (!hqpctl::test::heap_counting_active()) std::printf("warning: heap counting inactive in this build\n");
  std::printf("qp_bench: %d cold problems per size; warm: %d sequences x %d steps (thread CPU time, us)\n", problems,
              std::max(1, problems / 20), steps);
  {
    std::vector<double> ov;
    for (int i = 0; i < 5001; ++i) {
      const double a = now_us();
      ov.push_back(now_us() - a);
    }
    g_timer_overhead_us = median_of(ov);
  }
  std::printf("timer overhead (one clock_gettime pair, median): %.2f us; net = median - overhead\n",
              g_timer_overhead_us);
  std::printf(
      "| size | mode | median us | net median us | rep median us | batch mean us | max us | it med | it max | "
      "allocs/solve | not optimal |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|\n");
  bench<12, 24, 6>(problems, steps);
  bench<30, 60, 6>(problems, steps);
  bench<60, 120, 12>(problems, steps);
  return 0;
}
