// mpc_bench: per-step times of core/mpc, thread CPU time (microseconds), heap allocations per
// step (hqpctl_alloc_counter's hooks):
//  1. the embedded-MPC benchmark (tests/data/mpc_quadrotor): its 100 measured states in order,
//     warm-started, step 0 cold, at NH = 10, 20, 30 knot points, factored form; beside the
//     host figures the benchmark's README gives for DAQP, TinyMPC and OSQP;
//  2. the quadrotor against the horizon (P = 5, 10, 20, 40): the closed loop of the linear model
//     from X0 over 100 steps, plus the cost of a build (what an LTV problem pays every period);
//  3. the unicycle fleet (HQP-MPC, horizon 10) for N = 2, 5, 10 unicycles, 100 steps.
// Each closed loop runs --reps times (default 20); per step the minimum over the repetitions
// is its cost ("replayed": the work is deterministic, the excess is interference), and the
// table gives the median and the maximum over the steps of those, and the raw maximum of all
// samples. Each sample includes one clock_gettime pair (reported as "timer").
//
//   mpc_bench [--reps N] [--only benchmark|horizon|fleet]
#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "tests/support/alloc_counter.h"
#include "core/mpc/linear_mpc.h"
#include "core/mpc/riccati_mpc.h"
#include "core/mpc/unicycle_fleet.h"
#include "tests/mpc/quadrotor_data.h"

namespace {
using namespace hqpctl;

double now_us() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e6 + static_cast<double>(ts.tv_nsec) * 1e-3;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t k = v.size() / 2;
  return v.size() % 2 ? v[k] : 0.5 * (v[k - 1] + v[k]);
}

struct Stats {
  double med = 0, max_replayed = 0, max_raw = 0, it_med = 0, it_max = 0, allocs = 0, extra = 0;
};

// per_step[s][r]: time of step s in repetition r.
Stats summarize(const std::vector<std::vector<double>>& per_step, const std::vector<double>& iterations, long allocs,
                size_t first) {
  Stats st;
  std::vector<double> best;
  for (size_t s = first; s < per_step.size(); ++s) {
    best.push_back(*std::min_element(per_step[s].begin(), per_step[s].end()));
    st.max_raw = std::max(st.max_raw, *std::max_element(per_step[s].begin(), per_step[s].end()));
  }
  st.med = median(best);
  st.max_replayed = *std::max_element(best.begin(), best.end());
  std::vector<double> it(iterations.begin() + static_cast<long>(first), iterations.end());
  st.it_med = median(it);
  st.it_max = *std::max_element(it.begin(), it.end());
  st.allocs = static_cast<double>(allocs);
  return st;
}

int g_reps = 20;

template <int NH>
void benchmark_row() {
  using Size = mpc::MpcSize<12, 4, 12, NH - 1>;
  auto m = std::make_unique<mpc::LinearMpc<double, Size>>();
  const test::QuadrotorBenchmark b = test::load_quadrotor(HQPCTL_MPC_DATA, NH);
  if (!b.ok) {
    std::printf("| %d | (data missing) |\n", NH);
    return;
  }
  std::vector<std::vector<double>> t(100);
  std::vector<double> it(100);
  double err = 0;
  long allocs = 0;
  int shortcuts = 0;
  for (int r = 0; r < g_reps; ++r) {
    test::load_quadrotor_model(b, *m);
    m->qp().reset();
    m->build();
    for (int s = 0; s < 100; ++s) {
      double x[12];
      for (int i = 0; i < 12; ++i) x[i] = b.states[static_cast<size_t>(s)][static_cast<size_t>(i)];
      test::AllocationCounter c;
      const double t0 = now_us();
      m->solve(x);
      const double dt = now_us() - t0;
      allocs += c.allocations();
      t[static_cast<size_t>(s)].push_back(dt);
      it[static_cast<size_t>(s)] = m->iterations();
      if (r == 0) {
        shortcuts += m->shortcut();
        for (int i = 0; i < 4; ++i)
          err = std::max(err, std::fabs(m->u0()[i] - b.u0_exact[static_cast<size_t>(s)][static_cast<size_t>(i)]));
      }
    }
  }
  const Stats warm = summarize(t, it, allocs, 1);
  const double cold = *std::min_element(t[0].begin(), t[0].end());
  const double daqp[3] = {2.8, 7.0, 14.7}, tiny[3] = {15.7, 27.2, 31.3}, osqp[3] = {148, 317, 476};
  const int k = NH == 10 ? 0 : NH == 20 ? 1 : 2;
  std::printf("| %d | %d | %.2f | %.1f | %.1f | %.1f | %.0f / %.0f | %d | %.1e | %g | %.1f / %.1f / %.0f |\n", NH,
              4 * (NH - 1), warm.med, warm.max_replayed, warm.max_raw, cold, warm.it_med, warm.it_max, shortcuts, err,
              warm.allocs / (100.0 * g_reps), daqp[k], tiny[k], osqp[k]);
}

// The same benchmark by the multiple-shooting path with linear memory (RiccatiMpc).
template <int NH>
void ipm_row() {
  auto m = std::make_unique<mpc::RiccatiMpc<double, 12, 4, NH - 1>>();
  const test::QuadrotorBenchmark b = test::load_quadrotor(HQPCTL_MPC_DATA, NH);
  m->resize(12, 4, NH - 1);
  for (int i = 0; i < 12; ++i)
    for (int j = 0; j < 12; ++j) {
      m->A(i, j) = b.A[i][j];
      m->Q(i, j) = b.Q[i][j];
      m->Pf(i, j) = b.Pf[i][j];
    }
  for (int i = 0; i < 12; ++i)
    for (int j = 0; j < 4; ++j) m->B(i, j) = b.B[i][j];
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) m->R(i, j) = b.R[i][j];
    m->u_lo(i) = b.umin;
    m->u_hi(i) = b.umax;
  }
  const int reps = std::max(1, g_reps / 4);
  std::vector<std::vector<double>> t(100);
  std::vector<double> it(100);
  double err = 0;
  long allocs = 0;
  for (int r = 0; r < reps; ++r)
    for (int s = 0; s < 100; ++s) {
      test::AllocationCounter c;
      const double t0 = now_us();
      m->solve(b.states[static_cast<size_t>(s)].data());
      const double dt = now_us() - t0;
      allocs += c.allocations();
      t[static_cast<size_t>(s)].push_back(dt);
      it[static_cast<size_t>(s)] = m->iterations();
      for (int i = 0; i < 4; ++i)
        err = std::max(err, std::fabs(m->u0()[i] - b.u0_exact[static_cast<size_t>(s)][static_cast<size_t>(i)]));
    }
  const Stats st = summarize(t, it, allocs, 0);
  std::printf("| %d | %.1f | %.1f | %.0f / %.0f | %.1e | %zu | %g |\n", NH, st.med, st.max_replayed, st.it_med,
              st.it_max, err, sizeof(*m), st.allocs / (100.0 * reps));
}

template <int P>
void horizon_row(const test::QuadrotorBenchmark& b) {
  using Size = mpc::MpcSize<12, 4, 12, P>;
  using TvSize = mpc::MpcSize<12, 4, 12, P, 0, 0, true>;
  auto m = std::make_unique<mpc::LinearMpc<double, Size>>();
  auto tv = std::make_unique<mpc::LinearMpc<double, TvSize>>();
  std::vector<std::vector<double>> t(100);
  std::vector<double> it(100), build, tv_build, tv_step;
  long allocs = 0;
  for (int r = 0; r < g_reps; ++r) {
    test::QuadrotorBenchmark bb = b;
    bb.nh = P + 1;
    test::load_quadrotor_model(bb, *m);
    m->qp().reset();
    const double t0 = now_us();
    m->build();
    build.push_back(now_us() - t0);
    double x[12];
    for (int i = 0; i < 12; ++i) x[i] = b.x0[i];
    for (int s = 0; s < 100; ++s) {
      test::AllocationCounter c;
      const double t1 = now_us();
      m->solve(x);
      const double dt = now_us() - t1;
      allocs += c.allocations();
      t[static_cast<size_t>(s)].push_back(dt);
      it[static_cast<size_t>(s)] = m->iterations();
      double xn[12];
      for (int i = 0; i < 12; ++i) {
        xn[i] = 0;
        for (int j = 0; j < 12; ++j) xn[i] += b.A[i][j] * x[j];
        for (int j = 0; j < 4; ++j) xn[i] += b.B[i][j] * m->u0()[j];
      }
      for (int i = 0; i < 12; ++i) x[i] = xn[i];
    }
    // the same model as an LTV problem (per-stage copies): one rebuild plus its step
    tv->resize(12, 4, 12, P);
    for (int k = 0; k < P; ++k)
      for (int i = 0; i < 12; ++i) {
        for (int j = 0; j < 12; ++j) tv->A(k, i, j) = b.A[i][j];
        for (int j = 0; j < 4; ++j) tv->B(k, i, j) = b.B[i][j];
      }
    for (int i = 0; i < 12; ++i)
      for (int j = 0; j < 12; ++j) {
        tv->Q(i, j) = b.Q[i][j];
        tv->Pf(i, j) = b.Pf[i][j];
      }
    for (int k = 0; k < P; ++k)
      for (int i = 0; i < 4; ++i) {
        tv->u_lo(k, i) = b.umin;
        tv->u_hi(k, i) = b.umax;
      }
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) tv->R(i, j) = b.R[i][j];
    const double t2 = now_us();
    tv->build();
    const double t3 = now_us();
    tv->solve(b.x0);
    tv_build.push_back(t3 - t2);
    tv_step.push_back(now_us() - t3);
  }
  const Stats s = summarize(t, it, allocs, 1);
  std::printf("| %d | %d | %.2f | %.1f | %.1f | %.0f / %.0f | %g | %.0f | %.0f | %.0f |\n", P, 4 * P, s.med,
              s.max_replayed, s.max_raw, s.it_med, s.it_max, s.allocs / (100.0 * g_reps),
              *std::min_element(build.begin(), build.end()), *std::min_element(tv_build.begin(), tv_build.end()),
              *std::min_element(tv_step.begin(), tv_step.end()));
}

template <int N>
void fleet_row(int reps) {
  constexpr int P = 10;
  auto f = std::make_unique<mpc::UnicycleFleet<double, N, P>>();
  f->mpc().solver().options().max_qp_iterations = 5000;
  std::vector<std::vector<double>> t(100);
  std::vector<double> it(100);
  long allocs = 0;
  int failures = 0;
  for (int r = 0; r < reps; ++r) {
    f->reset();
    double q[3 * N];
    for (int i = 0; i < N; ++i) {  // a fixed start: a line of unicycles facing alternately
      q[3 * i] = -1.5 + 3.0 * i / (N > 1 ? N - 1 : 1);
      q[3 * i + 1] = 0.4 * ((i * 7) % 5 - 2);
      q[3 * i + 2] = (i % 2) ? 2.0 : -1.0;
    }
    for (int s = 0; s < 100; ++s) {
      for (int k = 0; k <= P; ++k) {
        f->centroid_ref(k, 0) = 0.05 * (s + k);
        f->centroid_ref(k, 1) = 0.0;
      }
      test::AllocationCounter c;
      const double t0 = now_us();
      const hqp::Status st = f->step(q);
      const double dt = now_us() - t0;
      allocs += c.allocations();
      if (st != hqp::Status::kOptimal && r == 0) ++failures;
      t[static_cast<size_t>(s)].push_back(dt);
      it[static_cast<size_t>(s)] = f->mpc().solver().total_iterations();
      for (int i = 0; i < N; ++i) {
        const double v = f->u0()[2 * i], w = f->u0()[2 * i + 1];
        q[3 * i] += 0.1 * v * std::cos(q[3 * i + 2] + 0.05 * w);  // midpoint rule: a plant close to RK4
        q[3 * i + 1] += 0.1 * v * std::sin(q[3 * i + 2] + 0.05 * w);
        q[3 * i + 2] += 0.1 * w;
      }
    }
  }
  const Stats s = summarize(t, it, allocs, 0);
  std::printf("| %d | %d | %.2f | %.2f | %.2f | %.0f / %.0f | %d | %g |\n", N, P * 5 * N, s.med / 1e3,
              s.max_replayed / 1e3, s.max_raw / 1e3, s.it_med, s.it_max, failures, s.allocs / (100.0 * reps));
}

}  // namespace

int main(int argc, char** argv) {
  std::string only;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--reps") && i + 1 < argc)
      g_reps = std::max(1, std::atoi(argv[++i]));
    else if (!std::strcmp(argv[i], "--only") && i + 1 < argc)
      only = argv[++i];
    else {
      std::fprintf(stderr, "usage: mpc_bench [--reps N] [--only benchmark|horizon|fleet]\n");
      return 2;
    }
  }
  std::vector<double> pair;
  for (int k = 0; k < 1001; ++k) {
    const double a = now_us();
    pair.push_back(now_us() - a);
  }
  std::printf("mpc_bench: thread CPU time, %d repetitions per closed loop; timer pair %.2f us (in every sample)\n\n",
              g_reps, median(pair));
  if (only.empty() || only == "benchmark") {
    std::printf(
        "quadrotor benchmark (tests/data/mpc_quadrotor, 100 measured states, warm, step 0 cold), factored form\n\n");
    std::printf(
        "| NH | variables | warm median us | warm max (replayed) | warm max (raw) | cold step 0 us | QP steps med / "
        "max |"
        " shortcut steps | max abs(u0 - u0_exact) | allocs/step | DAQP / TinyMPC / OSQP median us |\n");
    std::printf("|---|---|---|---|---|---|---|---|---|---|---|\n");
    benchmark_row<10>();
    benchmark_row<20>();
    benchmark_row<30>();
    std::printf(
        "\nthe same by the multiple-shooting QP with linear memory (RiccatiMpc: Riccati interior point, no warm "
        "start)\n\n");
    std::printf(
        "| NH | step median us | max (replayed) | iterations med / max | max abs(u0 - u0_exact) | object bytes | "
        "allocs/step |\n");
    std::printf("|---|---|---|---|---|---|---|\n");
    ipm_row<10>();
    ipm_row<20>();
    ipm_row<30>();
    std::printf("\n");
  }
  if (only.empty() || only == "horizon") {
    const test::QuadrotorBenchmark b = test::load_quadrotor(HQPCTL_MPC_DATA, 10);
    std::printf(
        "quadrotor against the horizon P (closed loop of the linear model from X0, 100 steps); build: LTI\n"
        "condensing once; LTV: the same model stage by stage, rebuilt (what every LTV period pays)\n\n");
    std::printf(
        "| P | variables | step median us | max (replayed) | max (raw) | QP steps med / max | allocs/step |"
        " LTI build us | LTV build us | LTV step after it us |\n");
    std::printf("|---|---|---|---|---|---|---|---|---|---|\n");
    horizon_row<5>(b);
    horizon_row<10>(b);
    horizon_row<20>(b);
    horizon_row<40>(b);
    std::printf("\n");
  }
  if (only.empty() || only == "fleet") {
    const int reps = std::max(1, g_reps / 5);
    std::printf("unicycle fleet (HQP-MPC, horizon 10, 100 steps, %d repetitions)\n\n", reps);
    std::printf(
        "| N | HQP variables | step median ms | max (replayed) | max (raw) | QP steps med / max | not optimal |"
        " allocs/step |\n");
    std::printf("|---|---|---|---|---|---|---|---|\n");
    fleet_row<2>(reps);
    fleet_row<5>(reps);
    fleet_row<10>(reps);
  }
  return 0;
}
