// model_bench: time of one control-step model evaluation for each robot and scalar:
//   forward_kinematics(q, v) + crba (M) + nonlinear_effects (h)
//   + for every contact frame: world-aligned frame_jacobian + frame_bias_acceleration (J̇v).
// Thread CPU time over N calls on 256 random states: the median per call from batches of 64
// calls (a timer pair costs ~1 µs on these VMs), p99 and max of single calls (those include one
// timer pair: see the 'timer' column), a breakdown per algorithm (batch medians), and the heap
// allocations counted during all timed loops (must be 0).
//
//   model_bench [iterations=20000]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <vector>

#include "alloc_counter.h"
#include "core/model/centroidal.h"
#include "core/model/dynamics.h"
#include "core/model/kinematics.h"
#include "core/model/robots/quadruped.h"
#include "cpu_time.h"
#if __has_include("core/model/robots/humanoid.h")
#include "core/model/robots/humanoid.h"
#define HQPCTL_HAVE_HUMANOID 1
#endif

namespace {

using namespace hqpctl::model;

struct Stats {
  double median, p99, max;
};

Stats stats(std::vector<double>& t) {
  std::sort(t.begin(), t.end());
  return {t[t.size() / 2], t[static_cast<size_t>(0.99 * static_cast<double>(t.size() - 1))], t.back()};
}

template <class T, class Robot>
void bench(const char* robot, const char* scalar, int iters) {
  using M = Model<T, Robot>;
  auto* model = new M();
  auto* data = new Data<T, Robot>();
  typename M::FrameJacobian J;
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  constexpr int kStates = 256;
  std::vector<typename M::ConfigVector> qs(kStates);
  std::vector<typename M::TangentVector> vs(kStates);
  for (int s = 0; s < kStates; ++s) {
    for (int i = 0; i < Robot::kNq; ++i) qs[s][i] = static_cast<T>(0.3 * u(rng));
    for (int i = 0; i < Robot::kNv; ++i) vs[s][i] = static_cast<T>(u(rng));
    // free base quaternion: random unit
    T n = 0;
    for (int i = 3; i < 7; ++i) {
      qs[s][i] = static_cast<T>(u(rng));
      n += qs[s][i] * qs[s][i];
    }
    for (int i = 3; i < 7; ++i) qs[s][i] /= std::sqrt(n);
    for (int j = 0; j < Robot::kNumJoints; ++j) {
      const JointDesc& jd = Robot::kJoints[j];
      qs[s][jd.iq] = static_cast<T>(jd.lower + (jd.upper - jd.lower) * 0.5 * (u(rng) + 1.0));
    }
  }
  std::vector<double> total, batch, fk, crb, nle, jac, timer;
  for (auto* t : {&total, &batch, &fk, &crb, &nle, &jac, &timer}) t->reserve(iters);
  Motion<T> a;
  T sink = 0;
  int bad = 0;
  auto contact_terms = [&]() {
    for (int c = 0; c < Robot::kNumContactFrames; ++c) {
      const int f = Robot::kContactFrames[c];
      bad += frame_jacobian(*model, *data, f, Ref::kWorldAligned, J) != Status::kOk;
      bad += frame_bias_acceleration(*model, *data, f, Ref::kWorldAligned, a) != Status::kOk;
      sink += J(0, 0) + a.lin[0];
    }
  };
  auto step = [&](int it) {
    bad += forward_kinematics(*model, *data, qs[it % kStates], vs[it % kStates]) != Status::kOk;
    bad += crba(*model, *data) != Status::kOk;
    bad += nonlinear_effects(*model, *data) != Status::kOk;
    contact_terms();
    sink += data->M(0, 0) + data->h[0];
  };
  using hqpctl::test::thread_cpu_time_ns;
  auto us = [](std::int64_t t0, std::int64_t t1, int n) { return static_cast<double>(t1 - t0) * 1e-3 / n; };
  // Why batches: on these VMs one clock_gettime(CLOCK_THREAD_CPUTIME_ID) pair costs ~1 µs
  // (a syscall), as much as the work; the median per call comes from batches of kBatch calls,
  // p99/max from single calls (those include one timer pair, reported in the 'timer' column).
  constexpr int kBatch = 64;
  hqpctl::test::AllocationCounter counter;
  for (int it = 0; it < iters; ++it) {
    const auto t0 = thread_cpu_time_ns();
    step(it);
    const auto t1 = thread_cpu_time_ns();
    const auto t2 = thread_cpu_time_ns();
    total.push_back(us(t0, t1, 1));
    timer.push_back(us(t1, t2, 1));
  }
  for (int b = 0; b < iters / kBatch; ++b) {
    auto t0 = thread_cpu_time_ns();
    for (int k = 0; k < kBatch; ++k) step(b * kBatch + k);
    auto t1 = thread_cpu_time_ns();
    batch.push_back(us(t0, t1, kBatch));
    t0 = thread_cpu_time_ns();
    for (int k = 0; k < kBatch; ++k)
      bad += forward_kinematics(*model, *data, qs[(b * kBatch + k) % kStates], vs[(b * kBatch + k) % kStates]) !=
             Status::kOk;
    t1 = thread_cpu_time_ns();
    fk.push_back(us(t0, t1, kBatch));
    t0 = thread_cpu_time_ns();
    for (int k = 0; k < kBatch; ++k) bad += crba(*model, *data) != Status::kOk;
    t1 = thread_cpu_time_ns();
    crb.push_back(us(t0, t1, kBatch));
    t0 = thread_cpu_time_ns();
    for (int k = 0; k < kBatch; ++k) bad += nonlinear_effects(*model, *data) != Status::kOk;
    t1 = thread_cpu_time_ns();
    nle.push_back(us(t0, t1, kBatch));
    t0 = thread_cpu_time_ns();
    for (int k = 0; k < kBatch; ++k) contact_terms();
    t1 = thread_cpu_time_ns();
    jac.push_back(us(t0, t1, kBatch));
  }
  const long long allocs = counter.allocations();
  const Stats s = stats(total);
  std::printf("| %-9s | %-6s | %2d | %2d | %7.2f | %7.2f | %7.2f | %6.2f | %6.2f | %6.2f | %6.2f | %5.2f | %lld | %s\n",
              robot, scalar, Robot::kNv, Robot::kNumContactFrames, stats(batch).median, s.p99, s.max, stats(fk).median,
              stats(crb).median, stats(nle).median, stats(jac).median, stats(timer).median, allocs,
              bad ? "ERRORS" : "ok");
  if (!std::isfinite(static_cast<double>(sink))) std::printf("non-finite result\n");
  delete data;
  delete model;
}

}  // namespace

int main(int argc, char** argv) {
  const int iters = argc > 1 ? std::atoi(argv[1]) : 20000;
  std::printf("model_bench: FK + M + h + all contact-frame Jacobians and J̇v, %d calls, thread CPU time [µs]\n", iters);
  std::printf(
      "| robot     | scalar | nv | nc |  median | p99 (1) | max (1) |     FK |   CRBA |   RNEA |  J+J̇v | timer | heap "
      "allocs | status\n");
  std::printf(
      "|-----------|--------|----|----|---------|---------|---------|--------|--------|--------|--------|-------|---|--"
      "-\n");
  bench<double, robots::Quadruped>("quadruped", "double", iters);
  bench<float, robots::Quadruped>("quadruped", "float", iters);
#ifdef HQPCTL_HAVE_HUMANOID
  bench<double, robots::Humanoid>("humanoid", "double", iters);
  bench<float, robots::Humanoid>("humanoid", "float", iters);
#endif
  return 0;
}
