// wbc_bench, inverse-dynamics HQP part: core/wbc/id_hqp on the humanoid (6 contacts configured:
// soles kSurface, knee pads and hands kNormal; tasks CoM + pelvis orientation > posture >
// regularization). One full step = core/model (FK, CRBA, RNEA, centroidal, Jacobians) + rows +
// HQP (core/hqp) + torque map. The state sways slowly around the stand keyframe, as in
// passivity_bench.cpp (no plant: the HQP's warm start sees a slowly changing problem).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

#include "alloc_counter.h"
#include "core/wbc/id_hqp/humanoid_setup.h"
#include "core/wbc/id_hqp/quadruped_setup.h"
#include "cpu_time.h"
#include "humanoid_sway.h"
#include "id_hqp_bench.h"

namespace {

using namespace hqpctl::wbc;
using namespace hqpctl::wbc::id_hqp;
using HRobot = hqpctl::model::robots::Humanoid;

using hqpctl::bench::humanoid_sway;
using hqpctl::bench::max_of;
using hqpctl::bench::median_of;
using hqpctl::bench::p99_of;

template <class S>
void run_case(int steps, const char* scalar) {
  static std::unique_ptr<HumanoidIdHqp<S>> holder(new HumanoidIdHqp<S>);
  HumanoidIdHqp<S>& c = *holder;
  configure_humanoid(c);
  typename HumanoidIdHqp<S>::ConfigVector q0;
  for (int i = 0; i < HRobot::kNq; ++i) q0(i) = static_cast<S>(HRobot::kKey_stand[i]);
  hold_configuration(c, q0);
  typename HumanoidIdHqp<S>::ConfigVector q = q0;
  typename HumanoidIdHqp<S>::TangentVector v;
  v.setZero();
  typename HumanoidIdHqp<S>::CommandsType cmd;
  std::vector<double> us, it;
  us.reserve(static_cast<size_t>(steps));
  it.reserve(static_cast<size_t>(steps));
  int failed = 0, lower = 0;
  std::int64_t allocs = 0;
  const int warm = 20;
  for (int i = 0; i < steps + warm; ++i) {
    const S t = static_cast<S>(i) * S(1e-3);
    humanoid_sway(q0, t, q, v);
    hqpctl::test::AllocationCounter counter;
    const std::int64_t t0 = hqpctl::test::thread_cpu_time_ns();
    const IdHqpStatus s = c.step(q, v, cmd);
    const std::int64_t t1 = hqpctl::test::thread_cpu_time_ns();
    allocs += counter.allocations();
    if (s != IdHqpStatus::kOk && s != IdHqpStatus::kLowerLevelNotOptimal) ++failed;
    if (s == IdHqpStatus::kLowerLevelNotOptimal) ++lower;
    if (i >= warm) {
      us.push_back(static_cast<double>(t1 - t0) * 1e-3);
      it.push_back(c.solver().total_iterations());
    }
  }
  std::printf("| humanoid ID-HQP, soles active | %s | %d | %d | %.1f / %.1f / %.1f | %.0f / %.0f | %d | %d | %lld |\n",
              scalar, steps, c.stack().nx, median_of(us), p99_of(us), max_of(us), median_of(it), max_of(it), failed,
              lower, static_cast<long long>(allocs));
}

/// The quadruped on the generic controller, standing with a drifting base: the ideal plant
/// integrates the controller's own u_dot from a base offset by 5 mm and 0.02 rad (wbc_bench.cpp's
/// "stand, drifting base" for the quadruped controller).
template <class S>
void run_quadruped(int steps, const char* scalar) {
  using QRobot = hqpctl::model::robots::Quadruped;
  static std::unique_ptr<QuadrupedIdHqp<S>> holder(new QuadrupedIdHqp<S>);
  QuadrupedIdHqp<S>& c = *holder;
  configure_quadruped(c);
  typename QuadrupedIdHqp<S>::ConfigVector q;
  for (int i = 0; i < QRobot::kNq; ++i) q(i) = static_cast<S>(QRobot::kKey_stand[i]);
  TaskReference<S>& base = c.reference(static_cast<int>(QuadrupedTask::kBase));
  base.position = q.template head<3>();
  for (int j = 0; j < QRobot::kNumJoints; ++j) c.posture_reference()(j) = q(QRobot::kJoints[j].iq);
  q(0) += S(0.005);
  q(4) = S(0.01);  // ~0.02 rad roll
  typename QuadrupedIdHqp<S>::TangentVector v = QuadrupedIdHqp<S>::TangentVector::Zero();
  typename QuadrupedIdHqp<S>::CommandsType cmd;
  std::vector<double> us, it;
  us.reserve(static_cast<size_t>(steps));
  it.reserve(static_cast<size_t>(steps));
  int failed = 0, lower = 0;
  std::int64_t allocs = 0;
  const int warm = 20;
  const S dt = S(1e-3);
  for (int i = 0; i < steps + warm; ++i) {
    hqpctl::test::AllocationCounter counter;
    const std::int64_t t0 = hqpctl::test::thread_cpu_time_ns();
    const IdHqpStatus s = c.step(q, v, cmd);
    const std::int64_t t1 = hqpctl::test::thread_cpu_time_ns();
    allocs += counter.allocations();
    if (s != IdHqpStatus::kOk && s != IdHqpStatus::kLowerLevelNotOptimal) ++failed;
    if (s == IdHqpStatus::kLowerLevelNotOptimal) ++lower;
    if (i >= warm) {
      us.push_back(static_cast<double>(t1 - t0) * 1e-3);
      it.push_back(c.solver().total_iterations());
    }
    // Ideal plant: semi-implicit Euler on the commanded u_dot.
    v += c.u_dot() * dt;
    q.template head<3>() += v.template head<3>() * dt;
    Eigen::Quaternion<S> r(q(3), q(4), q(5), q(6));
    const Eigen::Matrix<S, 3, 1> w = v.template segment<3>(3) * dt;
    if (w.norm() > S(0)) r = r * Eigen::Quaternion<S>(Eigen::AngleAxis<S>(w.norm(), w / w.norm()));
    r.normalize();
    q.template segment<4>(3) << r.w(), r.x(), r.y(), r.z();
    q.template tail<QRobot::kNumJoints>() += v.template tail<QRobot::kNumJoints>() * dt;
  }
  std::printf(
      "| quadruped ID-HQP, stand, drifting base | %s | %d | %d | %.1f / %.1f / %.1f | %.0f / %.0f | %d | %d | %lld |\n",
      scalar, steps, c.stack().nx, median_of(us), p99_of(us), max_of(us), median_of(it), max_of(it), failed, lower,
      static_cast<long long>(allocs));
}

}  // namespace

void run_id_hqp_bench(int steps, bool with_float) {
  std::printf("\nwbc_bench: generic inverse-dynamics HQP (core/wbc/id_hqp), full step (model + rows + HQP)\n");
  std::printf("target: humanoid (6 contacts configured) full median <= 250 us (thread CPU time)\n\n");
  std::printf(
      "| scenario | scalar | steps | nx | full med / p99 / max us | HQP iters med/max | failed | lower-level | heap "
      "allocs |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|\n");
  run_case<double>(steps, "double");
  if (with_float) run_case<float>(steps, "float");
  run_quadruped<double>(steps, "double");
  if (with_float) run_quadruped<float>(steps, "float");
}
