// wbc_bench, passivity part: the paper's passivity-based balancing controller on the humanoid
// (core/wbc/passivity, 6 contacts configured: soles kSurface, knee pads and hands kNormal; the
// hands also interaction end effectors; "Int. over CoM"). One full step = core/model (FK, CRBA,
// CoM, Jacobians) + CoM-base change + task rows + null-space bases + distribution QP (5)-(7) +
// torque map. The state sways slowly around the stand keyframe (no plant: the QP's warm start
// sees a slowly changing problem as in closed loop).
#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

#include "alloc_counter.h"
#include "core/wbc/passivity/humanoid_setup.h"
#include "cpu_time.h"
#include "humanoid_sway.h"
#include "passivity_bench.h"

namespace {

using namespace hqpctl::wbc;
using namespace hqpctl::wbc::passivity;
using HRobot = hqpctl::model::robots::Humanoid;

using hqpctl::bench::humanoid_sway;
using hqpctl::bench::max_of;
using hqpctl::bench::median_of;
using hqpctl::bench::p99_of;

template <class S>
void run_case(bool knees, int steps, const char* scalar) {
  static std::unique_ptr<HumanoidPassivity<S>> holder(new HumanoidPassivity<S>);
  HumanoidPassivity<S>& c = *holder;
  configure_humanoid(c);
  if (knees) {
    c.set_activation(static_cast<int>(HumanoidContact::kLKnee), S(1));
    c.set_activation(static_cast<int>(HumanoidContact::kRKnee), S(1));
  }
  typename HumanoidPassivity<S>::ConfigVector q0;
  for (int i = 0; i < HRobot::kNq; ++i) q0(i) = static_cast<S>(HRobot::kKey_stand[i]);
  hold_configuration(c, q0);
  typename HumanoidPassivity<S>::ConfigVector q = q0;
  typename HumanoidPassivity<S>::TangentVector v;
  v.setZero();
  typename HumanoidPassivity<S>::Commands cmd;
  std::vector<double> us, it;
  us.reserve(static_cast<size_t>(steps));
  it.reserve(static_cast<size_t>(steps));
  int failed = 0;
  std::int64_t allocs = 0;
  const int warm = 20;
  for (int i = 0; i < steps + warm; ++i) {
    const S t = static_cast<S>(i) * S(1e-3);
    humanoid_sway(q0, t, q, v);
    hqpctl::test::AllocationCounter counter;
    const std::int64_t t0 = hqpctl::test::thread_cpu_time_ns();
    const PassivityStatus s = c.step(q, v, cmd);
    const std::int64_t t1 = hqpctl::test::thread_cpu_time_ns();
    allocs += counter.allocations();
    if (s != PassivityStatus::kOk) ++failed;
    if (i >= warm) {
      us.push_back(static_cast<double>(t1 - t0) * 1e-3);
      it.push_back(c.distribution().iterations());
    }
  }
  std::printf("| humanoid passivity, %s | %s | %d | %d | %.1f / %.1f / %.1f | %.0f / %.0f | %d | %lld |\n",
              knees ? "soles + knees active" : "soles active", scalar, steps, c.assembly().info().m_bal, median_of(us),
              p99_of(us), max_of(us), median_of(it), max_of(it), failed, static_cast<long long>(allocs));
}

}  // namespace

void run_passivity_bench(int steps, bool with_float) {
  std::printf("\nwbc_bench: humanoid passivity controller (6 contacts configured), full step\n");
  std::printf("target: full median <= 100 us (thread CPU time)\n\n");
  std::printf(
      "| scenario | scalar | steps | m_bal | full med / p99 / max us | QP iters med/max | failed | heap allocs |\n");
  std::printf("|---|---|---|---|---|---|---|---|\n");
  run_case<double>(false, steps, "double");
  run_case<double>(true, steps, "double");
  if (with_float) {
    run_case<float>(false, steps, "float");
    run_case<float>(true, steps, "float");
  }
}
