// The inverse-dynamics HQP (core/wbc/id_hqp) on the humanoid, against references computed here:
//  - static equilibrium: the commanded contact wrenches (mapped to the world with core/model's frame
//    placements) plus gravity balance the centroidal momentum rate Ag u_dot + Ag_dot v about the CoM
//    (Newton-Euler with core/model's centroidal quantities) to 1e-8 relative; every contact
//    inequality evaluated from the wrench (f_z bounds, pyramid, CoP in its box, torsion); torques
//    within their limits;
//  - the dynamics M u_dot + h = S^T tau + sum J_k^T F_k with MuJoCo's M (mj_fullM), bias
//    (qfrc_bias) and site Jacobians (mj_jacSite): a second implementation of every term;
//  - zero heap in a step (counted), bad input -> status and the safe damping command, capacities,
//    the float instantiation.
#include <mujoco/mujoco.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>

#include "alloc_counter.h"
#include "core/model/centroidal.h"
#include "core/model/kinematics.h"
#include "core/wbc/id_hqp/humanoid_setup.h"
#include "humanoid_mujoco.h"
#include "passivity_test_util.h"

#include <CppUTest/TestHarness.h>

using namespace hqpctl::wbc;
using namespace hqpctl::wbc::id_hqp;
using namespace hqpctl::wbc::test;
namespace model = hqpctl::model;

namespace {

// Static: MuJoCo's compiler and the large controllers must not count as test leaks.
mjModel* const g_model = load_humanoid_model();
HumanoidIdHqp<double>* const g_ctrl = new HumanoidIdHqp<double>;
HumanoidIdHqp<float>* const g_ctrl_f = new HumanoidIdHqp<float>;
HumanoidIdHqp<double>* const g_unconfigured = new HumanoidIdHqp<double>;

using Vec3 = Eigen::Vector3d;
using Controller = HumanoidIdHqp<double>;

/// The wrench of contact k (contact axes) as world force and moment about the point c.
struct WorldWrench {
  Vec3 f = Vec3::Zero();
  Vec3 m = Vec3::Zero();
};

Eigen::Matrix3d contact_rotation(const model::Transform<double>& X, ContactAxes axes) {
  if (axes == ContactAxes::kWorld) return Eigen::Matrix3d::Identity();
  if (axes == ContactAxes::kFlipped) return X.R * Eigen::Vector3d(1, -1, -1).asDiagonal();
  return X.R;
}

/// Components (kind's order) to a full local 6-vector [f; tau].
Eigen::Matrix<double, 6, 1> full_wrench(ContactKind kind, const double* w) {
  Eigen::Matrix<double, 6, 1> r = Eigen::Matrix<double, 6, 1>::Zero();
  if (kind == ContactKind::kNormal) r(2) = w[0];
  for (int i = 0; i < contact_dim(kind) && kind != ContactKind::kNormal; ++i) r(i) = w[i];
  return r;
}

WorldWrench world_wrench(const Controller& c, model::Data<double, Humanoid>& d, int k, const Vec3& about) {
  model::Transform<double> X;
  model::frame_placement(c.model(), d, c.contact(k).spec.frame, X);
  const Eigen::Matrix3d R = contact_rotation(X, c.contact(k).axes);
  const Eigen::Matrix<double, 6, 1> w = full_wrench(c.contact(k).spec.kind, c.contact_wrench(k));
  WorldWrench o;
  o.f = R * w.head<3>();
  o.m = (X.p - about).cross(o.f) + R * w.tail<3>();
  return o;
}

/// Worst violation of contact k's inequalities (f_z bounds scaled by a, pyramid, CoP, torsion),
/// evaluated from its wrench; also returns the CoP.
double contact_violation(const Controller& c, int k, double a, double* px, double* py) {
  const ContactSpec<double>& s = c.contact(k).spec;
  const Eigen::Matrix<double, 6, 1> w = full_wrench(s.kind, c.contact_wrench(k));
  const double fz = w(2);
  double v = std::max(a * s.fz_min - fz, fz - a * s.fz_max);
  if (s.kind != ContactKind::kNormal) {
    v = std::max(v, std::fabs(w(0)) - s.mu * fz);
    v = std::max(v, std::fabs(w(1)) - s.mu * fz);
  }
  *px = *py = 0;
  if (s.kind == ContactKind::kSurface) {
    *px = -w(4) / fz;
    *py = w(3) / fz;
    v = std::max(v, std::max(s.px_min - *px, *px - s.px_max) * fz);
    v = std::max(v, std::max(s.py_min - *py, *py - s.py_max) * fz);
    v = std::max(v, std::fabs(w(5)) - torsion_coefficient(s) * fz);
  }
  return v;
}

HConfig stand_q() { return humanoid_stand(); }

/// Newton-Euler about the CoM: sum f + m g = (Ag u_dot + bias)_lin, sum moments = (...)_ang.
/// Returns the largest residual component divided by m g.
double newton_euler_residual(const Controller& c, const HConfig& q, const HTangent& v) {
  model::Data<double, Humanoid> d;
  model::forward_kinematics(c.model(), d, q, v);
  model::centroidal_map(c.model(), d);
  model::Vec6<double> bias;
  model::centroidal_bias(c.model(), d, bias);
  const Eigen::Matrix<double, 6, 1> hdot = d.Ag * c.u_dot() + bias;
  const double m = c.model().mass();
  const Vec3 g(Humanoid::kGravity[0], Humanoid::kGravity[1], Humanoid::kGravity[2]);
  Vec3 f = m * g, mom = Vec3::Zero();
  for (int k = 0; k < c.num_contacts(); ++k) {
    const WorldWrench w = world_wrench(c, d, k, d.com);
    f += w.f;
    mom += w.m;
  }
  const double r = std::max((f - hdot.head<3>()).cwiseAbs().maxCoeff(), (mom - hdot.tail<3>()).cwiseAbs().maxCoeff());
  return r / (m * g.norm());
}

/// |M u_dot + h - S^T tau - sum J^T F|_inf / (m g) with MuJoCo's M, bias and site Jacobians.
double mujoco_dynamics_residual(const Controller& c, const HConfig& q, const HTangent& v) {
  mjData* d = mj_makeData(g_model);
  for (int i = 0; i < kHNq; ++i) d->qpos[i] = q(i);
  for (int i = 0; i < kHNv; ++i) d->qvel[i] = v(i);
  mj_forward(g_model, d);
  std::vector<double> Mfull(kHNv * kHNv);
  mj_fullM(g_model, Mfull.data(), d->qM);
  const Eigen::Map<Eigen::Matrix<double, kHNv, kHNv, Eigen::RowMajor>> M(Mfull.data());
  HTangent lhs = M * c.u_dot();
  for (int i = 0; i < kHNv; ++i) lhs(i) += d->qfrc_bias[i];
  HTangent rhs = HTangent::Zero();
  for (int j = 0; j < kHN; ++j) rhs(Humanoid::kJoints[j].iv) += c.torques()(j);
  for (int k = 0; k < c.num_contacts(); ++k) {
    const int site = mj_name2id(g_model, mjOBJ_SITE, Humanoid::kFrames[c.contact(k).spec.frame].name);
    Eigen::Matrix<double, 3, kHNv, Eigen::RowMajor> jp, jr;
    mj_jacSite(g_model, d, jp.data(), jr.data(), site);
    const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> Rs(d->site_xmat + 9 * site);
    model::Transform<double> X;
    X.R = Rs;
    const Eigen::Matrix3d R = contact_rotation(X, c.contact(k).axes);
    const Eigen::Matrix<double, 6, 1> w = full_wrench(c.contact(k).spec.kind, c.contact_wrench(k));
    rhs += jp.transpose() * (R * w.head<3>()) + jr.transpose() * (R * w.tail<3>());
  }
  mj_deleteData(d);
  return (lhs - rhs).cwiseAbs().maxCoeff() / (c.model().mass() * 9.81);
}

struct StaticResult {
  double ne = 0;
  double dyn = 0;
  double contact_viol = 0;
  double tau_viol = 0;
  double fz_total = 0;
};

StaticResult check_static(Controller& c, const HConfig& q, const HTangent& v, const char* label) {
  Controller::CommandsType cmd;
  const IdHqpStatus s = c.step(q, v, cmd);
  for (int l = 0; l < c.solver().num_levels(); ++l)
    if (c.solver().level(l).status != hqpctl::hqp::Status::kOptimal)
      std::printf("  level %d: %s, path %s, qp %d, iterations %d\n", l,
                  hqpctl::hqp::to_string(c.solver().level(l).status), hqpctl::hqp::to_string(c.solver().level(l).path),
                  static_cast<int>(c.solver().level(l).qp_status), c.solver().level(l).iterations);
  CHECK_EQUAL(static_cast<int>(IdHqpStatus::kOk), static_cast<int>(s));
  StaticResult r;
  r.ne = newton_euler_residual(c, q, v);
  r.dyn = mujoco_dynamics_residual(c, q, v);
  for (int k = 0; k < c.num_contacts(); ++k) {
    double px = 0, py = 0;
    const double a = c.activation(k);
    if (a <= 0) {
      for (int i = 0; i < 6; ++i) DOUBLES_EQUAL(0.0, c.contact_wrench(k)[i], 0.0);
      continue;
    }
    r.contact_viol = std::max(r.contact_viol, contact_violation(c, k, a, &px, &py));
    r.fz_total += full_wrench(c.contact(k).spec.kind, c.contact_wrench(k))(2);
    if (c.contact(k).spec.kind == ContactKind::kSurface)
      std::printf("  %s contact %d: f_z %.2f N, CoP (%.4f, %.4f) m\n", label, k, c.contact_wrench(k)[2], px, py);
  }
  for (int j = 0; j < kHN; ++j) r.tau_viol = std::max(r.tau_viol, std::fabs(c.torques()(j)) - c.torque_limits()(j));
  std::printf(
      "%s: Newton-Euler residual %.2e m g, MuJoCo dynamics residual %.2e m g, worst contact row %.2e N, "
      "worst |tau| - limit %.1f N m, sum f_z %.2f N, HQP iterations %d\n",
      label, r.ne, r.dyn, r.contact_viol, r.tau_viol, r.fz_total, c.solver().total_iterations());
  return r;
}

void setup_standing(Controller& c) {
  CHECK(configure_humanoid(c) == IdHqpStatus::kOk);
  CHECK(hold_configuration(c, stand_q()) == IdHqpStatus::kOk);
}

}  // namespace

TEST_GROUP(IdHqpHumanoid){void setup() override{CHECK(g_model != nullptr);
}
}
;

TEST(IdHqpHumanoid, CapacitiesFollowFromTheSetup) {
  // 2 surface (6 + 6) + 4 normal (1 each) force columns; rows: 6 + 16 contact motion + CoM 3 +
  // orientation 3 + posture 25 + regularization nx; inequalities: 25 torques + 2 * 11 + 4 * 1.
  constexpr Capacity c = Controller::kCap;
  LONGS_EQUAL(16, c.force_cols);
  LONGS_EQUAL(31 + 16, c.nx);
  LONGS_EQUAL(6 + 16 + 3 + 3 + 25 + 47, c.eq_rows);
  LONGS_EQUAL(25 + 22 + 4, c.ineq_rows);
  LONGS_EQUAL(5, c.levels);
  std::printf("\nsizeof(HumanoidIdHqp<double>) = %zu KiB, <float> = %zu KiB\n", sizeof(HumanoidIdHqp<double>) / 1024,
              sizeof(HumanoidIdHqp<float>) / 1024);
}

TEST(IdHqpHumanoid, StaticEquilibriumOnBothSoles) {
  Controller& c = *g_ctrl;
  setup_standing(c);
  const StaticResult r = check_static(c, stand_q(), HTangent::Zero(), "stand, soles");
  CHECK(r.ne <= 1e-8);
  CHECK(r.dyn <= 1e-8);
  CHECK(r.contact_viol <= 1e-8 * c.model().mass() * 9.81);  // the HQP's feasibility tolerance, in units of m g
  CHECK(r.tau_viol <= 1e-7);
  // Held at rest: the soles carry the weight.
  DOUBLES_EQUAL(c.model().mass() * 9.81, r.fz_total, 1e-6 * c.model().mass() * 9.81);
}

TEST(IdHqpHumanoid, AcceleratingCoMWithKneesEngagedHalfway) {
  // Soles plus both knee pads (kNormal, flipped axes) at activation 0.5, a CoM reference 2 cm
  // ahead and 1 cm to the left, a random small velocity: Newton-Euler now includes the
  // momentum rate Ag u_dot + Ag_dot v.
  Controller& c = *g_ctrl;
  setup_standing(c);
  c.set_activation(2, 0.5);
  c.set_activation(3, 0.5);
  c.reference(static_cast<int>(HumanoidTask::kCom)).position += Vec3(0.02, 0.01, 0.0);
  std::mt19937 rng(7);
  const HTangent v = random_velocity(rng, 0.05);
  const StaticResult r = check_static(c, stand_q(), v, "CoM step, soles + knees at 0.5");
  CHECK(r.ne <= 1e-8);
  CHECK(r.dyn <= 1e-8);
  CHECK(r.contact_viol <= 1e-8 * c.model().mass() * 9.81);  // the HQP's feasibility tolerance, in units of m g
  CHECK(r.tau_viol <= 1e-7);
  // The knees carry at least half their f_z minimum (activation 0.5).
  CHECK(c.contact_wrench(2)[0] >= 0.5 * c.contact(2).spec.fz_min - 1e-7);
}

TEST(IdHqpHumanoid, ZeroHeapInEveryStep) {
  Controller& c = *g_ctrl;
  setup_standing(c);
  CHECK(hqpctl::test::heap_counting_active());
  Controller::CommandsType cmd;
  std::mt19937 rng(3);
  const HTangent v = random_velocity(rng, 0.05);
  int ok = 0, lower = 0;
  hqpctl::test::AllocationCounter counter;
  for (int i = 0; i < 100; ++i) {
    c.set_activation(2, (i % 10) * 0.1);
    const IdHqpStatus st = c.step(stand_q(), v * (i % 7) * 0.2, cmd);
    // Valid commands: kOk, or kLowerLevelNotOptimal (level 0 optimal; the knees engaged in the air
    // over-constrain the legs, and a lower level's QP may end inaccurate).
    ok += st == IdHqpStatus::kOk || st == IdHqpStatus::kLowerLevelNotOptimal ? 1 : 0;
    lower += st == IdHqpStatus::kLowerLevelNotOptimal ? 1 : 0;
  }
  LONGS_EQUAL(0, counter.allocations());
  LONGS_EQUAL(100, ok);
  std::printf("\n100 steps, knee activation 0..0.9: 0 allocations, %d lower-level-not-optimal\n", lower);
}

TEST(IdHqpHumanoid, BadInputGivesStatusAndDampingCommand) {
  Controller& c = *g_ctrl;
  setup_standing(c);
  Controller::CommandsType cmd;
  HConfig q = stand_q();
  q(9) = NAN;
  CHECK(c.step(q, HTangent::Zero(), cmd) == IdHqpStatus::kInvalidInput);
  for (int j = 0; j < kHN; ++j) {
    DOUBLES_EQUAL(0.0, cmd.joint[j].tau_ff, 0.0);
    DOUBLES_EQUAL(0.0, cmd.joint[j].kp, 0.0);
    DOUBLES_EQUAL(c.options().fallback_kd, cmd.joint[j].kd, 0.0);
    CHECK(std::isfinite(cmd.joint[j].q_des));
  }
  q = stand_q();
  q.segment<4>(3).setZero();
  CHECK(c.step(q, HTangent::Zero(), cmd) == IdHqpStatus::kInvalidInput);
  HTangent v = HTangent::Zero();
  v(4) = INFINITY;
  CHECK(c.step(stand_q(), v, cmd) == IdHqpStatus::kInvalidInput);
  c.reference(0).position(0) = NAN;
  CHECK(c.step(stand_q(), HTangent::Zero(), cmd) == IdHqpStatus::kInvalidInput);
  setup_standing(c);
  c.task(1).weight = -1.0;  // changed through the mutable accessor, after set_tasks' checks
  CHECK(c.step(stand_q(), HTangent::Zero(), cmd) == IdHqpStatus::kInvalidInput);
  setup_standing(c);
  c.task(1).frame = 99;
  CHECK(c.step(stand_q(), HTangent::Zero(), cmd) == IdHqpStatus::kInvalidInput);
  setup_standing(c);
  c.options().force_unit = NAN;
  CHECK(c.step(stand_q(), HTangent::Zero(), cmd) == IdHqpStatus::kInvalidInput);
  c.options().force_unit = 0.0;
  setup_standing(c);
  CHECK(c.step(stand_q(), HTangent::Zero(), cmd) == IdHqpStatus::kOk);
  // Never configured: kNotConfigured and the damping command.
  CHECK(g_unconfigured->step(stand_q(), HTangent::Zero(), cmd) == IdHqpStatus::kNotConfigured);
  DOUBLES_EQUAL(g_unconfigured->options().fallback_kd, cmd.joint[0].kd, 0.0);
  DOUBLES_EQUAL(0.0, cmd.joint[0].tau_ff, 0.0);
}

TEST(IdHqpHumanoid, ConfigurationBeyondCapacityIsRejected) {
  Controller& c = *g_ctrl;
  Contact<double> many[7];
  for (auto& k : many) k.spec = passivity::humanoid_contact_spec<double>(passivity::HumanoidContact::kLSole);
  CHECK(c.set_contacts(many, 7) == IdHqpStatus::kCapacityExceeded);
  CHECK(c.set_contacts(many, 3) == IdHqpStatus::kCapacityExceeded);  // 18 force columns > 16
  Task<double> tasks[2];
  tasks[0].kind = TaskKind::kPosture;
  tasks[1].kind = TaskKind::kPosture;
  tasks[1].level = 2;
  CHECK(c.set_tasks(tasks, 2) == IdHqpStatus::kOk);  // 50 rows: within the setup's 78 task rows
  Task<double> four[4];
  for (auto& t : four) t.kind = TaskKind::kPosture;
  CHECK(c.set_tasks(four, 4) == IdHqpStatus::kCapacityExceeded);  // 100 rows > 78
  tasks[0].kind = TaskKind::kFramePose;
  tasks[0].frame = 99;
  CHECK(c.set_tasks(tasks, 1) == IdHqpStatus::kInvalidInput);
  tasks[0].frame = 0;
  tasks[0].level = 0;  // level 0 belongs to dynamics, torques and contacts
  CHECK(c.set_tasks(tasks, 1) == IdHqpStatus::kInvalidInput);
  setup_standing(c);  // leaves the shared controller configured
}

TEST(IdHqpHumanoid, FloatControllerBalancesToo) {
  HumanoidIdHqp<float>& c = *g_ctrl_f;
  CHECK(configure_humanoid(c) == IdHqpStatus::kOk);
  const HConfig qd = stand_q();
  HumanoidIdHqp<float>::ConfigVector q = qd.cast<float>();
  CHECK(hold_configuration(c, q) == IdHqpStatus::kOk);
  HumanoidIdHqp<float>::CommandsType cmd;
  CHECK(c.step(q, HumanoidIdHqp<float>::TangentVector::Zero(), cmd) == IdHqpStatus::kOk);
  // The double controller on the same problem; the float forces agree to 1e-3 of m g.
  Controller& cd = *g_ctrl;
  setup_standing(cd);
  Controller::CommandsType cmdd;
  CHECK(cd.step(qd, HTangent::Zero(), cmdd) == IdHqpStatus::kOk);
  double worst = 0;
  for (int k = 0; k < 2; ++k)
    for (int i = 0; i < 6; ++i)
      worst = std::max(worst, std::fabs(static_cast<double>(c.contact_wrench(k)[i]) - cd.contact_wrench(k)[i]));
  std::printf("float vs double sole wrenches: max difference %.3e (N, N m)\n", worst);
  CHECK(worst <= 1e-3 * cd.model().mass() * 9.81);
}

TEST(IdHqpHumanoid, KneeActivationRampHasNoTorqueStep) {
  // Both knee pads engaged with ContactActivation (T_r = 0.5 s; 0.05 s under sanitizers) at 1 kHz on the standing
  // humanoid (static state). The bounds a fz_min <= f_z <= a fz_max and a F_def move by at most 1.5 dt / T_r per step,
  // so with a solution that depends continuously on a, each torque moves per step by about |tau(a = 1) - tau(a =
  // 0)| 1.5 dt / T_r; asserted with a factor 4 for the piecewise-linear dependence (active-set changes). The one-step
  // switch (a: 0 -> 1) is shown to exceed that bound, so the assertion can fail.
  Controller& c = *g_ctrl;
  setup_standing(c);
  Controller::CommandsType cmd;
  const HConfig q = stand_q();
  const HTangent v = HTangent::Zero();
  CHECK(c.step(q, v, cmd) == IdHqpStatus::kOk);
  const Eigen::Matrix<double, kHN, 1> tau0 = c.torques();
  c.set_activation(2, 1.0);
  c.set_activation(3, 1.0);
  const IdHqpStatus s1 = c.step(q, v, cmd);
  CHECK(s1 == IdHqpStatus::kOk || s1 == IdHqpStatus::kLowerLevelNotOptimal);
  const double jump = (c.torques() - tau0).cwiseAbs().maxCoeff();
  // Unoptimized / sanitizer builds (several times slower) ramp over 0.05 s: the bound scales with 1 / T_r.
#if defined(__OPTIMIZE__) && !defined(__SANITIZE_ADDRESS__)
  const double tr = 0.5;
#else
  const double tr = 0.05;
#endif
  const double dt = 1e-3, t_on = 0.01;
  const int steps = static_cast<int>(std::lround((t_on + tr) / dt)) + 20;
  const double bound = 4.0 * jump * 1.5 * dt / tr;
  setup_standing(c);
  ContactActivation<double> ramp(tr);
  ramp.activate(t_on);
  Eigen::Matrix<double, kHN, 1> prev = tau0;
  double worst = 0, worst_knee_fz_step = 0, prev_fz = 0;
  int lower = 0;
  for (int i = 0; i <= steps; ++i) {
    const double a = ramp.value(i * dt);
    c.set_activation(2, a);
    c.set_activation(3, a);
    const IdHqpStatus s = c.step(q, v, cmd);
    CHECK(s == IdHqpStatus::kOk || s == IdHqpStatus::kLowerLevelNotOptimal);
    lower += s == IdHqpStatus::kLowerLevelNotOptimal ? 1 : 0;
    worst = std::max(worst, (c.torques() - prev).cwiseAbs().maxCoeff());
    worst_knee_fz_step = std::max(worst_knee_fz_step, std::fabs(c.contact_wrench(2)[0] - prev_fz));
    prev = c.torques();
    prev_fz = c.contact_wrench(2)[0];
  }
  std::printf(
      "\nknee ramp %.2f s: switch jump %.2f N m, bound per ms %.3f N m, worst per-ms change %.3f N m, "
      "worst knee f_z step %.3f N, lower-level-not-optimal %d\n",
      tr, jump, bound, worst, worst_knee_fz_step, lower);
  CHECK(jump > bound);
  CHECK(worst <= bound);
  CHECK(std::fabs(prev_fz) >= c.contact(2).spec.fz_min - 1e-6);  // fully engaged at the end
}
