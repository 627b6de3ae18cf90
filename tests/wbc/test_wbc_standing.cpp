// The controller's HQP solution in the model's own dynamics, checked against physics that does
// not go through M or h: Newton-Euler of the whole robot (mass, CoM and centroidal momentum
// matrix built body by body from MuJoCo), the friction pyramid, normal-force and torque bounds.
#include <cmath>
#include <memory>

#include "alloc_counter.h"
#include "core/model/robots/quadruped.h"
#include "core/wbc/model_adapter.h"
#include "core/wbc/wbc_controller.h"
#include "cpu_time.h"
#include "mujoco_quadruped.h"
#include "wbc_test_util.h"

// CppUTest last: its leak detector redefines new for the code that follows.
#include <CppUTest/TestHarness.h>

using namespace hqpctl::wbc;
using hqpctl::wbc::test::MujocoQuadruped;

namespace {

constexpr double kG = 9.81;

using Adapter = ModelAdapter<double, hqpctl::model::robots::Quadruped>;

// The controller runs on core/model's quantities (the model's own dynamics); MuJoCo supplies the
// independent facts the checks use (mass, CoM, centroidal momentum matrix).
struct Standing {
  MujocoQuadruped sim{HQPCTL_QUADRUPED_XML};
  std::unique_ptr<Adapter> adapter = std::make_unique<Adapter>();
  WbcOptions<double> options = test::quadruped_options();
  std::unique_ptr<WbcController<double>> wbc;
  WbcModelQuantities<double> model;
  WbcState<double> state;
  WbcReferences<double> refs;
  ContactSchedule<double> contacts;
  JointCommands<double> cmd;

  explicit Standing(const StackConfig& stack = StackConfig::default_stack()) {
    CHECK_TEXT(sim.ok(), sim.error().c_str());
    CHECK(sim.reset_keyframe("stand"));
    wbc = std::make_unique<WbcController<double>>(options, stack);
    state = sim.state();
    LONGS_EQUAL(static_cast<int>(WbcStatus::kOk), static_cast<int>(adapter->fill(state, model)));
    refs = test::hold_pose(state, model);
  }
  WbcStatus step() { return wbc->step(model, state, refs, contacts, cmd); }

  /// Newton-Euler residual of the solution at v = 0 (so d/dt(A_G) v = 0):
  ///   sum f + m g = m c'' = (A_G u_dot)_lin,   sum (p_k - c) x f_k = (A_G u_dot)_ang.
  Eigen::Matrix<double, 6, 1> newton_euler_residual() const {
    const auto& sol = wbc->solution();
    const Eigen::Vector3d c = const_cast<MujocoQuadruped&>(sim).com();
    Eigen::Vector3d F = Eigen::Vector3d(0, 0, -kG) * sim.total_mass();
    Eigen::Vector3d N = Eigen::Vector3d::Zero();
    for (int k = 0; k < kNumFeet; ++k) {
      F += sol.force[k];
      N += (model.foot_pos[k] - c).cross(sol.force[k]);
    }
    const Eigen::Matrix<double, 6, 1> rate = const_cast<MujocoQuadruped&>(sim).centroidal_matrix() * sol.u_dot;
    Eigen::Matrix<double, 6, 1> r;
    r << F - rate.head<3>(), N - rate.tail<3>();
    return r;
  }
};

}  // namespace

// Load the MJCF before the tests run (see MujocoQuadruped::preload).
static const bool kPreloaded = MujocoQuadruped::preload(HQPCTL_QUADRUPED_XML);

TEST_GROUP(Standing){void setup() override{CHECK_TEXT(kPreloaded, "could not load " HQPCTL_QUADRUPED_XML);
}
}
;

TEST(Standing, ModelAdapterAgreesWithMujoco) {
  // core/model (through the adapter) and MuJoCo describe the same robot: a random moving state.
  Standing s;
  WbcState<double> st = s.state;
  for (int i = 0; i < kNv; ++i) st.u(i) = 0.5 * std::sin(1.7 * i + 0.3);
  st.q.tail<kNumJoints>() += Eigen::Matrix<double, kNumJoints, 1>::LinSpaced(-0.2, 0.25);
  st.q.segment<4>(3) = Eigen::Vector4d(0.98, 0.05, -0.1, 0.08).normalized();
  s.sim.set_state(st);
  WbcModelQuantities<double> a;
  WbcModelQuantities<double> b;
  LONGS_EQUAL(static_cast<int>(WbcStatus::kOk), static_cast<int>(s.adapter->fill(st, a)));
  s.sim.fill_quantities(b);
  CHECK((a.M - b.M).norm() < 1e-9 * b.M.norm());
  CHECK((a.h - b.h).norm() < 1e-9 * b.h.norm());
  DOUBLES_EQUAL(b.total_mass, a.total_mass, 1e-12);
  for (int k = 0; k < kNumFeet; ++k) {
    CHECK((a.J_foot[k] - b.J_foot[k]).norm() < 1e-9);
    CHECK((a.foot_pos[k] - b.foot_pos[k]).norm() < 1e-9);
    CHECK((a.Jdot_u_foot[k] - b.Jdot_u_foot[k]).norm() <
          1e-6 * (1 + b.Jdot_u_foot[k].norm()));  // b: central difference
  }
}

TEST(Standing, HoldingPoseSatisfiesNewtonEulerAndEveryInequality) {
  Standing s;
  LONGS_EQUAL(static_cast<int>(WbcStatus::kOk), static_cast<int>(s.step()));
  const auto& sol = s.wbc->solution();
  // At rest with the reference at the current pose, nothing should accelerate.
  CHECK_TEXT(sol.u_dot.norm() < 1e-8, "u_dot should vanish when holding the pose at rest");
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const auto& f : sol.force) sum += f;
  const double mg = s.sim.total_mass() * kG;
  DOUBLES_EQUAL(mg, sum.z(), 1e-8 * mg);
  CHECK(std::abs(sum.x()) < 1e-8 * mg && std::abs(sum.y()) < 1e-8 * mg);
  CHECK(s.newton_euler_residual().norm() < 1e-8 * mg);
  CHECK(test::max_inequality_violation(sol, s.contacts, s.options) <= 1e-9);
  // Every foot carries load; symmetric-ish stance: each between 20 % and 30 % of the weight.
  for (const auto& f : sol.force) CHECK(f.z() > 0.2 * mg && f.z() < 0.3 * mg);
  // Levels: nothing gives way.
  for (int p = 0; p < sol.num_levels - 1; ++p) CHECK(sol.levels[p].eq_residual_sq < 1e-16);
}

TEST(Standing, AcceleratingBaseStillSatisfiesNewtonEuler) {
  Standing s;
  // Small enough for the friction cone and torque limits (checked: level 2 is met exactly).
  const Eigen::Vector3d dp(0.004, -0.002, -0.003);
  s.refs.base.position += dp;
  s.refs.base.orientation =
      Eigen::Quaterniond(Eigen::AngleAxisd(0.01, Eigen::Vector3d(1, 2, 3).normalized())) * s.refs.base.orientation;
  LONGS_EQUAL(static_cast<int>(WbcStatus::kOk), static_cast<int>(s.step()));
  const auto& sol = s.wbc->solution();
  CHECK(sol.u_dot.head<6>().norm() > 1.0);  // really accelerating
  const double mg = s.sim.total_mass() * kG;
  CHECK(s.newton_euler_residual().norm() < 1e-8 * mg);
  CHECK(test::max_inequality_violation(sol, s.contacts, s.options) <= 1e-9);
  // The base task is met exactly (feasible): p'' = kp e.
  CHECK(sol.levels[2].eq_residual_sq < 1e-16);
  CHECK((sol.u_dot.head<3>() - s.options.base_position_kp.cwiseProduct(dp)).norm() < 1e-8);
}

TEST(Standing, ThreeLegsSwingFootHasNoForceAndFollowsItsReference) {
  Standing s;
  s.contacts.stance[0] = false;  // FL in the air (here: its force variable is dropped)
  s.refs.feet[0].position.z() += 0.01;
  // The base is not over the support triangle, so the base level cannot be met (it gives way);
  // the HQP's level-2 QP may stop at its iteration cap there (kLowerLevelNotOptimal): the
  // levels above it, which this test checks, are optimal either way.
  const WbcStatus st = s.step();
  CHECK(st == WbcStatus::kOk || st == WbcStatus::kLowerLevelNotOptimal);
  const auto& sol = s.wbc->solution();
  LONGS_EQUAL(kNv + 9, sol.num_vars);
  CHECK(sol.force[0].norm() == 0.0);
  const double mg = s.sim.total_mass() * kG;
  CHECK(s.newton_euler_residual().norm() < 1e-8 * mg);
  CHECK(test::max_inequality_violation(sol, s.contacts, s.options) <= 1e-9);
  // Swing foot acceleration J u_dot + Jdot u equals the PD command (level 1 feasible).
  const Eigen::Vector3d acc = s.model.J_foot[0] * sol.u_dot + s.model.Jdot_u_foot[0];
  CHECK((acc - Eigen::Vector3d(0, 0, s.options.swing_kp * 0.01)).norm() < 1e-6);
}

TEST(Standing, UnreachableBaseHeightNeverViolatesTorqueOrFrictionAndResidualsSaySo) {
  Standing s;
  s.refs.base.position.z() += 0.3;  // 0.6 m: above what the legs reach; kp * 0.3 = 120 m/s^2
  LONGS_EQUAL(static_cast<int>(WbcStatus::kOk), static_cast<int>(s.step()));
  const auto& sol = s.wbc->solution();
  const double mg = s.sim.total_mass() * kG;
  CHECK(test::max_inequality_violation(sol, s.contacts, s.options) <= 1e-9);
  CHECK(s.newton_euler_residual().norm() < 1e-8 * mg);
  CHECK(sol.levels[0].ineq_violation_sq < 1e-16);  // hard level intact
  CHECK(sol.levels[1].eq_residual_sq < 1e-16);     // feet still do not accelerate
  CHECK(sol.levels[2].eq_residual_sq > 1.0);       // the base level gives way, and says so
  // It still pushes up as hard as the limits allow: some joint torque sits at its limit.
  double worst = 0;
  for (int i = 0; i < kNumJoints; ++i) worst = std::max(worst, std::abs(sol.tau(i)) / s.options.tau_max(i));
  DOUBLES_EQUAL(1.0, worst, 1e-6);
  CHECK(sol.u_dot(2) > 1.0);
}

TEST(Standing, ReorderedStackRunsAndKeepsPhysics) {
  // Base pose above the feet ("CoM over interaction"), posture and regularization regrouped.
  StackConfig st;
  st.add(0, TaskKind::kDynamics);
  st.add(0, TaskKind::kTorqueLimits);
  st.add(0, TaskKind::kFriction);
  st.add(1, TaskKind::kBasePosition);
  st.add(1, TaskKind::kBaseOrientation);
  st.add(2, TaskKind::kStanceFeet);
  st.add(2, TaskKind::kSwingFeet);
  st.add(3, TaskKind::kPosture);
  st.add(4, TaskKind::kRegularization);
  Standing s(st);
  s.refs.base.position.z() += 0.3;
  LONGS_EQUAL(static_cast<int>(WbcStatus::kOk), static_cast<int>(s.step()));
  const auto& sol = s.wbc->solution();
  LONGS_EQUAL(5, sol.num_levels);
  const double mg = s.sim.total_mass() * kG;
  CHECK(s.newton_euler_residual().norm() < 1e-8 * mg);
  CHECK(test::max_inequality_violation(sol, s.contacts, s.options) <= 1e-9);
  // Now the feet give way to the (unreachable) base: their level reports a residual.
  CHECK(sol.levels[2].eq_residual_sq > 1e-6);
}

TEST(Standing, BadInputGivesStatusAndSafeFiniteCommands) {
  Standing s;
  s.state.u(8) = NAN;
  LONGS_EQUAL(static_cast<int>(WbcStatus::kInvalidInput), static_cast<int>(s.step()));
  for (const auto& j : s.cmd.joint) {
    CHECK(std::isfinite(j.tau_ff) && std::isfinite(j.q_des) && j.tau_ff == 0.0);
    DOUBLES_EQUAL(s.options.fallback_kd, j.kd, 0);
  }
  s.state = s.sim.state();
  s.state.q.segment<4>(3).setZero();  // no orientation
  LONGS_EQUAL(static_cast<int>(WbcStatus::kInvalidInput), static_cast<int>(s.step()));
  s.state = s.sim.state();
  s.model.M(3, 3) = INFINITY;
  LONGS_EQUAL(static_cast<int>(WbcStatus::kInvalidInput), static_cast<int>(s.step()));
  StackConfig bad;
  LONGS_EQUAL(static_cast<int>(WbcStatus::kInvalidStack), static_cast<int>(s.wbc->set_stack(bad)));
}

TEST(Standing, StepAllocatesNothingAndFitsTheControlPeriod) {
  CHECK(hqpctl::test::heap_counting_active());
  Standing s;
  // A slowly varying problem, as in a control loop: the base reference drifts.
  const int kSteps = 300;
  std::int64_t worst_ns = 0;
  std::int64_t allocations = 0;
  for (int i = 0; i < kSteps; ++i) {
    s.refs.base.position.z() = 0.3 + 0.01 * std::sin(0.02 * i);
    s.refs.base.position.x() = 0.01 * std::sin(0.03 * i);
    hqpctl::test::AllocationCounter counter;
    const std::int64_t t0 = hqpctl::test::thread_cpu_time_ns();
    const WbcStatus st = s.step();
    const std::int64_t dt = hqpctl::test::thread_cpu_time_ns() - t0;
    allocations += counter.allocations();
    LONGS_EQUAL(static_cast<int>(WbcStatus::kOk), static_cast<int>(st));
    if (i >= 5) worst_ns = std::max(worst_ns, dt);  // warm steps
  }
  LONGS_EQUAL(0, allocations);
  // Budget: 700 us of the 1 ms period for task assembly + HQP, leaving 300 us for the model
  // (~5 us), drive I/O and logging. Measured worst case of the full step in wbc_bench: ~250 us
  // on a quiet machine, up to ~450 us with other builds running on both cores (thread CPU time
  // excludes preemption but not the cache and SMT interference), so the margin is >= 1.5x under
  // load and ~3x quiet. The median (~40-70 us) is a benchmark number, not asserted here.
  const std::int64_t kBudgetNs = 700000;
#if defined(NDEBUG) && !defined(__SANITIZE_ADDRESS__)
  CHECK_TEXT(worst_ns < kBudgetNs, "worst-case WBC step over 700 us of thread CPU time");
#else
  // Debug / sanitizer builds (host-debug preset) are 10-50x slower: time is not asserted there.
  (void)kBudgetNs;
  (void)worst_ns;
#endif
}

namespace {
template <typename To, typename From>
WbcModelQuantities<To> cast_quantities(const WbcModelQuantities<From>& a) {
  WbcModelQuantities<To> b;
  b.M = a.M.template cast<To>();
  b.h = a.h.template cast<To>();
  b.total_mass = static_cast<To>(a.total_mass);
  for (int k = 0; k < kNumFeet; ++k) {
    b.J_foot[k] = a.J_foot[k].template cast<To>();
    b.Jdot_u_foot[k] = a.Jdot_u_foot[k].template cast<To>();
    b.foot_pos[k] = a.foot_pos[k].template cast<To>();
  }
  return b;
}
}  // namespace

TEST(Standing, FloatControllerAgreesWithDouble) {
  // The Cortex-M4F build runs WbcController<float>: same problem, float all the way.
  Standing s;
  s.refs.base.position += Eigen::Vector3d(0.004, -0.002, -0.003);
  LONGS_EQUAL(static_cast<int>(WbcStatus::kOk), static_cast<int>(s.step()));
  const auto& d = s.wbc->solution();
  static WbcController<float> wf{[] {
    WbcOptions<float> o;
    for (int i = 0; i < kNumJoints; ++i) o.tau_max(i) = static_cast<float>(test::quadruped_options().tau_max(i));
    return o;
  }()};
  const WbcModelQuantities<float> mf = cast_quantities<float>(s.model);
  WbcState<float> sf;
  sf.q = s.state.q.cast<float>();
  sf.u = s.state.u.cast<float>();
  WbcReferences<float> rf;
  rf.base.position = s.refs.base.position.cast<float>();
  rf.base.orientation = s.refs.base.orientation.cast<float>();
  rf.joint_position = s.refs.joint_position.cast<float>();
  for (int k = 0; k < kNumFeet; ++k) rf.feet[k].position = s.refs.feet[k].position.cast<float>();
  ContactSchedule<float> cf;
  JointCommands<float> cmdf;
  LONGS_EQUAL(static_cast<int>(WbcStatus::kOk), static_cast<int>(wf.step(mf, sf, rf, cf, cmdf)));
  const auto& f = wf.solution();
  const double mg = s.sim.total_mass() * kG;
  for (int k = 0; k < kNumFeet; ++k) CHECK((f.force[k].cast<double>() - d.force[k]).norm() < 1e-3 * mg);
  CHECK((f.tau.cast<double>() - d.tau).norm() < 5e-2);  // force tolerance x ~0.4 m of leg lever
  CHECK((f.u_dot.cast<double>() - d.u_dot).norm() < 1e-2 * (1 + d.u_dot.norm()));
}
