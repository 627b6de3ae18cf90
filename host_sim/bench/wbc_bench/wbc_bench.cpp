// wbc_bench: median / max time of the WBC control step and HQP iterations, per scenario.
//   build/host/bin/wbc_bench [--steps N] [--double-only] [--passivity-only] [--id-hqp-only]
//   (double, then float: the M4F scalar)
// Times are thread CPU time (immune to other processes holding the core, not to cache effects)
// of: model = ModelAdapter::fill (FK + CRBA + RNEA + 4 foot Jacobians/J̇u), step =
// WbcController::step (task rows + HQP + torque map), full = both. Then the humanoid passivity
// controller (passivity_bench.cpp): full step only.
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
#include "id_hqp_bench.h"
#include "passivity_bench.h"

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
template <typename S>
void integrate(WbcState<S>& s, const Eigen::Matrix<S, kNv, 1>& a, S dt) {
  s.u += a * dt;
  s.q.template head<3>() += s.u.template head<3>() * dt;
  Eigen::Quaternion<S> q(s.q(3), s.q(4), s.q(5), s.q(6));
  const Eigen::Matrix<S, 3, 1> w = s.u.template segment<3>(3) * dt;  // body frame
  const S angle = w.norm();
  if (angle > S(0)) q = q * Eigen::Quaternion<S>(Eigen::AngleAxis<S>(angle, w / angle));
  q.normalize();
  s.q.template segment<4>(3) << q.w(), q.x(), q.y(), q.z();
  s.q.template tail<kNumJoints>() += s.u.template tail<kNumJoints>() * dt;
}

struct Scenario {
  const char* name;
  int kind;  // 0 stand with drifting base, 1 lift/hold/lower a foot, 2 height/orientation moves
};

template <typename S>
void run(const Scenario& sc, int steps, bool header, const char* scalar) {
  static ModelAdapter<S, Robot> adapter;
  WbcOptions<S> opt;
  adapter.apply_limits(opt);
  static WbcController<S> wbc(opt);
  wbc.set_stack(StackConfig::default_stack());
  wbc.options() = opt;
  ReferenceGenerator<S> gen;
  WbcState<S> s;
  for (int i = 0; i < kNq; ++i) s.q(i) = static_cast<S>(Robot::kKey_stand[i]);
  s.u.setZero();
  WbcModelQuantities<S> m;
  WbcReferences<S> refs;
  ContactSchedule<S> contacts;
  JointCommands<S> cmd;
  adapter.fill(s, m);
  gen.reset(S(0), s.q, m.foot_pos);
  const S dt = S(1e-3);
  std::vector<Sample> samples;
  samples.reserve(static_cast<size_t>(steps));
  int failures = 0;
  std::int64_t allocations = 0;
  int warm = 20;
  for (int i = 0; i < steps + warm; ++i) {
    const S t = static_cast<S>(i) * dt;
    if (sc.kind == 1 && i == 100) gen.lift_foot(t, 0);
    if (sc.kind == 1 && gen.phase() == ReferenceGenerator<S>::Phase::kHold) gen.lower_foot(t + S(0.5));
    if (sc.kind == 2 && i % 1500 == 100) {
      const S sign = (i / 1500) % 2 ? S(-1) : S(1);
      gen.move_base(t, S(0.3) - S(0.03) * (sign > S(0) ? S(1) : S(0)),
                    Eigen::Quaternion<S>(Eigen::AngleAxis<S>(S(0.1) * sign, Eigen::Matrix<S, 3, 1>::UnitX())), S(1));
    }
    gen.update(t, refs, contacts);
    if (sc.kind == 0) {
      refs.base.position.z() += S(0.01) * std::sin(S(2) * t);
      refs.base.position.y() += S(0.01) * std::sin(S(1.3) * t);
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
    std::printf(
        "| scenario | scalar | steps | model med/max us | step med/max us | full med / p99 / max us | HQP iters "
        "med/max | failed | heap allocs |\n");
    std::printf("|---|---|---|---|---|---|---|---|---|\n");
  }
  std::printf("| %s | %s | %d | %.1f / %.1f | %.1f / %.1f | %.1f / %.1f / %.1f | %.0f / %.0f | %d | %lld |\n", sc.name,
              scalar, steps, median(mu), maximum(mu), median(su), maximum(su), median(fu), p99(fu), maximum(fu),
              median(it), maximum(it), failures, static_cast<long long>(allocations));
}

}  // namespace

int main(int argc, char** argv) {
  int steps = 5000;
  bool with_float = true;
  bool passivity_only = false;
  bool id_hqp_only = false;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--steps") == 0 && i + 1 < argc) {
      steps = std::atoi(argv[++i]);
    } else if (std::strcmp(argv[i], "--double-only") == 0) {
      with_float = false;
    } else if (std::strcmp(argv[i], "--passivity-only") == 0) {
      passivity_only = true;
    } else if (std::strcmp(argv[i], "--id-hqp-only") == 0) {
      id_hqp_only = true;
    } else {
      std::fprintf(stderr, "usage: wbc_bench [--steps N] [--double-only] [--passivity-only] [--id-hqp-only]\n");
      return 2;
    }
  }
  if (steps < 1) steps = 1;
  if (passivity_only) {
    run_passivity_bench(steps, with_float);
    return 0;
  }
  if (id_hqp_only) {
    run_id_hqp_bench(steps, with_float);
    return 0;
  }
  std::printf("wbc_bench: full WBC step (model + tasks + HQP), warm, 1 kHz ideal plant\n");
  std::printf("target: full median <= 80 us, max <= 200 us (thread CPU time)\n\n");
  const Scenario scenarios[] = {
      {"stand, drifting base", 0},
      {"lift / hold / lower FL", 1},
      {"height + roll moves", 2},
  };
  bool first = true;
  for (const Scenario& sc : scenarios) {
    run<double>(sc, steps, first, "double");
    first = false;
  }
  if (with_float) {
    for (const Scenario& sc : scenarios) run<float>(sc, steps, false, "float");
  }
  run_passivity_bench(steps, with_float);
  run_id_hqp_bench(steps, with_float);
  return 0;
}
