// wbc_bench: median / max time of the WBC control step and HQP iterations, per scenario.
//   build/host/bin/wbc_bench [--steps N]
// Times are thread CPU time (immune to other processes holding the core, not to cache effects)
// of: model = ModelAdapter::fill (FK + CRBA + RNEA + 4 foot Jacobians/J̇u), step =
// WbcController::step (task rows + HQP + torque map), full = both.
#include <time.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <vector>

#include "alloc_counter.h"
#include "core/model/robots/quadruped.h"
#include "core/wbc/model_adapter.h"
#include "core/wbc/reference_generator.h"
#include "core/wbc/wbc_controller.h"
#include "cpu_time.h"

namespace {

using namespace hqpctl::wbc;
using Robot = hqpctl::model::robots::Quadruped;

struct Sample {
  double model_us;
  double step_us;
  double full_us;
  int iterations;
};

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}
double maximum(const std::vector<double>& v) { return v.empty() ? 0.0 : *std::max_element(v.begin(), v.end()); }
double p99(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[(v.size() * 99) / 100];
}

/// Integrates the controller's accelerations (semi-implicit Euler), MuJoCo's coordinates.
void integrate(WbcState<double>& s, const Eigen::Matrix<double, kNv, 1>& a, double dt) {
  s.u += a * dt;
  s.q.head<3>() += s.u.head<3>() * dt;
  Eigen::Quaterniond q(s.q(3), s.q(4), s.q(5), s.q(6));
  const Eigen::Vector3d w = s.u.segment<3>(3) * dt;  // body frame
  const double angle = w.norm();
  if (angle > 0) q = q * Eigen::Quaterniond(Eigen::AngleAxisd(angle, w / angle));
  q.normalize();
  s.q.segment<4>(3) << q.w(), q.x(), q.y(), q.z();
  s.q.tail<kNumJoints>() += s.u.tail<kNumJoints>() * dt;
}

struct Scenario {
  const char* name;
  int kind;  // 0 stand with drifting base, 1 lift/hold/lower a foot, 2 height/orientation moves
};

void run(const Scenario& sc, int steps, bool header) {
  static ModelAdapter<double, Robot> adapter;
  WbcOptions<double> opt;
  adapter.apply_limits(opt);
  static WbcController<double> wbc(opt);
  wbc.set_stack(StackConfig::default_stack());
  wbc.options() = opt;
  ReferenceGenerator<double> gen;
  WbcState<double> s;
  for (int i = 0; i < kNq; ++i) s.q(i) = Robot::kKey_stand[i];
  s.u.setZero();
  WbcModelQuantities<double> m;
  WbcReferences<double> refs;
  ContactSchedule<double> contacts;
  JointCommands<double> cmd;
  adapter.fill(s, m);
  gen.reset(0.0, s.q, m.foot_pos);
  const double dt = 1e-3;
  std::vector<Sample> samples;
  samples.reserve(static_cast<size_t>(steps));
  int failures = 0;
  std::int64_t allocations = 0;
  int warm = 20;
  for (int i = 0; i < steps + warm; ++i) {
    const double t = i * dt;
    if (sc.kind == 1 && i == 100) gen.lift_foot(t, 0);
    if (sc.kind == 1 && gen.phase() == ReferenceGenerator<double>::Phase::kHold) gen.lower_foot(t + 0.5);
    if (sc.kind == 2 && i % 1500 == 100) {
      const double sign = (i / 1500) % 2 ? -1.0 : 1.0;
      gen.move_base(t, 0.3 - 0.03 * (sign > 0), Eigen::Quaterniond(Eigen::AngleAxisd(0.1 * sign, Eigen::Vector3d::UnitX())), 1.0);
    }
    gen.update(t, refs, contacts);
    if (sc.kind == 0) {
      refs.base.position.z() += 0.01 * std::sin(2.0 * t);
      refs.base.position.y() += 0.01 * std::sin(1.3 * t);
    }
    hqpctl::test::AllocationCounter counter;
    const std::int64_t t0 = hqpctl::test::thread_cpu_time_ns();
    const WbcStatus ms = adapter.fill(s, m);
    const std::int64_t t1 = hqpctl::test::thread_cpu_time_ns();
    const WbcStatus st = wbc.step(m, s, refs, contacts, cmd);
    const std::int64_t t2 = hqpctl::test::thread_cpu_time_ns();
    allocations += counter.allocations();
    if (ms != WbcStatus::kOk || (st != WbcStatus::kOk && st != WbcStatus::kLowerLevelNotOptimal)) ++failures;
    if (i >= warm) {
      samples.push_back({(t1 - t0) * 1e-3, (t2 - t1) * 1e-3, (t2 - t0) * 1e-3, wbc.solution().hqp_iterations});
    }
    if (st == WbcStatus::kOk || st == WbcStatus::kLowerLevelNotOptimal) integrate(s, wbc.solution().u_dot, dt);
  }
  std::vector<double> mu, su, fu, it;
  for (const Sample& x : samples) {
    mu.push_back(x.model_us);
    su.push_back(x.step_us);
    fu.push_back(x.full_us);
    it.push_back(x.iterations);
  }
  if (header) {
    std::printf("| scenario | steps | model med/max us | step med/max us | full med / p99 / max us | HQP iters med/max | failed | heap allocs |\n");
    std::printf("|---|---|---|---|---|---|---|---|\n");
  }
  std::printf("| %s | %d | %.1f / %.1f | %.1f / %.1f | %.1f / %.1f / %.1f | %.0f / %.0f | %d | %lld |\n", sc.name, steps,
              median(mu), maximum(mu), median(su), maximum(su), median(fu), p99(fu), maximum(fu), median(it), maximum(it),
              failures, static_cast<long long>(allocations));
}

}  // namespace

int main(int argc, char** argv) {
  int steps = 5000;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--steps") == 0 && i + 1 < argc) steps = std::atoi(argv[++i]);
  }
  std::printf("wbc_bench: full WBC step (model + tasks + HQP), warm, 1 kHz ideal plant, double\n");
  std::printf("target: full median <= 80 us, max <= 200 us (thread CPU time)\n\n");
  const Scenario scenarios[] = {
      {"stand, drifting base", 0},
      {"lift / hold / lower FL", 1},
      {"height + roll moves", 2},
  };
  bool first = true;
  for (const Scenario& sc : scenarios) {
    run(sc, steps, first);
    first = false;
  }
  return 0;
}
