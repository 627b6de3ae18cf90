// The passivity controller's full step (assembly + distribution QP + torque map) on the humanoid:
//  - static equilibrium, an independent check of (4): at rest with every compliance at its
//    reference, the commanded torques, the commanded contact wrenches and gravity satisfy the
//    full dynamics in core/model's coordinates, g(q) = S^T tau + sum_k J_k^T F_k (core/model's
//    RNEA gravity and local frame Jacobians; nothing of the CoM-base change), to 1e-8 relative;
//    every contact inequality of (6) holds (CoP inside its box, friction pyramid, f_z bounds);
//  - float gives torques close to double on the same state;
//  - zero heap in the step (counted);
//  - a failed step gives the safe damping command.
#include <cmath>
#include <cstdio>
#include <random>

#include "alloc_counter.h"
#include "core/model/dynamics.h"
#include "core/model/robots/quadruped.h"
#include "core/wbc/passivity/humanoid_setup.h"
#include "passivity_test_util.h"

#include <CppUTest/TestHarness.h>

using namespace hqpctl::wbc;
using namespace hqpctl::wbc::passivity;
using namespace hqpctl::wbc::test;
namespace mdl = hqpctl::model;

namespace {

// Unoptimized / sanitizer builds (host-debug): the engagement test runs a 10x faster ramp.
#if defined(__OPTIMIZE__) && !defined(__SANITIZE_ADDRESS__)
constexpr bool kFullLength = true;
#else
constexpr bool kFullLength = false;
#endif

HumanoidPassivity<double>* const g_ctrl = new HumanoidPassivity<double>;
using Quadruped = mdl::robots::Quadruped;
using QuadPassivity = PassivityController<double, Quadruped, 4, 0>;
QuadPassivity* const g_quad = new QuadPassivity;
HumanoidPassivity<float>* const g_ctrl_f = new HumanoidPassivity<float>;

/// A standing configuration with arm/torso offsets (feet flat as in the keyframe).
HConfig standing(std::mt19937& rng, double amp) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  HConfig q = humanoid_stand();
  for (int j = 12; j < kHN; ++j) q(7 + j) += amp * u(rng);  // waist and arms
  return q;
}

/// Contact inequalities (6) of configured contact k, checked from the wrench itself.
void check_contact_model(const HumanoidPassivity<double>& c, int k, double tol) {
  const ContactSpec<double>& s = c.contact(k);
  const double* F = c.contact_wrench(k);
  const double a = c.activation(k);
  const int iz = contact_fz_index(s.kind);
  const double fz = F[iz];
  CHECK(fz >= a * s.fz_min - tol && fz <= a * s.fz_max + tol);
  if (s.kind == ContactKind::kNormal) return;
  CHECK(std::fabs(F[0]) <= s.mu * fz + tol);
  CHECK(std::fabs(F[1]) <= s.mu * fz + tol);
  if (s.kind != ContactKind::kSurface) return;
  const double px = -F[4] / fz, py = F[3] / fz;  // CoP of [f; tau] at the frame origin
  CHECK(px >= s.px_min - tol && px <= s.px_max + tol);
  CHECK(py >= s.py_min - tol && py <= s.py_max + tol);
}

/// |g - S^T tau - sum J_k^T F_k| / |g| in core/model's coordinates.
double equilibrium_residual(HumanoidPassivity<double>& c, const HConfig& q) {
  mdl::Model<double, Humanoid> m;
  mdl::Data<double, Humanoid> d;
  mdl::forward_kinematics(m, d, q);
  mdl::gravity(m, d);
  HTangent f = HTangent::Zero();
  f.tail<kHN>() = c.torques();
  Eigen::Matrix<double, 6, kHNv> J;
  for (int k = 0; k < c.num_contacts(); ++k) {
    if (!(c.activation(k) > 0)) continue;
    mdl::frame_jacobian(m, d, c.contact(k).frame, mdl::Ref::kLocal, J);
    Eigen::Matrix<double, 6, 1> w = Eigen::Matrix<double, 6, 1>::Zero();
    const double* F = c.contact_wrench(k);
    if (c.contact(k).kind == ContactKind::kSurface) w << F[0], F[1], F[2], F[3], F[4], F[5];
    if (c.contact(k).kind == ContactKind::kPoint) w << F[0], F[1], F[2], 0, 0, 0;
    if (c.contact(k).kind == ContactKind::kNormal) w(2) = F[0];
    f += J.transpose() * w;
  }
  return (d.g - f).norm() / d.g.norm();
}

}  // namespace

TEST_GROUP(PassivityController){};

TEST(PassivityController, StaticEquilibriumOnBothSolesSatisfiesTheFullDynamics) {
  HumanoidPassivity<double>& c = *g_ctrl;
  std::mt19937 rng(3);
  double worst = 0;
  for (HierarchyPreset h :
       {HierarchyPreset::kIntOverCom, HierarchyPreset::kComOverInt, HierarchyPreset::kConfinedSpaces}) {
    for (int trial = 0; trial < 5; ++trial) {
      LONGS_EQUAL(static_cast<int>(PassivityStatus::kOk), static_cast<int>(configure_humanoid(c, h)));
      const HConfig q = standing(rng, trial == 0 ? 0.0 : 0.4);
      LONGS_EQUAL(static_cast<int>(PassivityStatus::kOk), static_cast<int>(hold_configuration(c, q)));
      HumanoidPassivity<double>::Commands cmd;
      const PassivityStatus s = c.step(q, HTangent::Zero(), cmd);
      if (s != PassivityStatus::kOk)
        std::printf("step: %s, distribution %s\n", to_string(s), to_string(c.distribution().status()));
      LONGS_EQUAL(static_cast<int>(PassivityStatus::kOk), static_cast<int>(s));
      const double r = equilibrium_residual(c, q);
      worst = std::max(worst, r);
      CHECK(r <= 1e-8);
      for (int k = 0; k < 2; ++k) check_contact_model(c, k, 1e-6);
      // Sanity: the soles carry the weight (not a trivially zero solution).
      DOUBLES_EQUAL(Humanoid::kMass * 9.81, c.contact_wrench(0)[2] + c.contact_wrench(1)[2],
                    1e-6 * Humanoid::kMass * 9.81);
      for (int j = 0; j < kHN; ++j) CHECK(std::fabs(c.torques()(j)) <= Humanoid::kJoints[j].torque_limit * (1 + 1e-9));
    }
  }
  std::printf("\nstatic equilibrium |g - S^T tau - sum J^T F| / |g|: worst %.2e\n", worst);
}

TEST(PassivityController, KneesEngagedStillSatisfyEquilibriumAndContactModel) {
  HumanoidPassivity<double>& c = *g_ctrl;
  LONGS_EQUAL(static_cast<int>(PassivityStatus::kOk), static_cast<int>(configure_humanoid(c)));
  // The algebra does not need a kneeling posture: the knee pads' normal forces (>= 50 N each,
  // along the pads' z axes) act at their frames wherever they are, and the soles' friction
  // (0.4 x ~750 N) can balance them. Equilibrium and (6) must hold for all four contacts.
  c.set_activation(static_cast<int>(HumanoidContact::kLKnee), 1.0);
  c.set_activation(static_cast<int>(HumanoidContact::kRKnee), 1.0);
  const HConfig q = humanoid_stand();
  hold_configuration(c, q);
  HumanoidPassivity<double>::Commands cmd;
  LONGS_EQUAL(static_cast<int>(PassivityStatus::kOk), static_cast<int>(c.step(q, HTangent::Zero(), cmd)));
  LONGS_EQUAL(14, c.assembly().info().m_bal);
  CHECK(equilibrium_residual(c, q) <= 1e-8);
  for (int k = 0; k < 4; ++k) check_contact_model(c, k, 1e-6);
  CHECK(c.contact_wrench(2)[0] >= 50.0 - 1e-6);
}

TEST(PassivityController, FloatTorquesCloseToDouble) {
  HumanoidPassivity<double>& c = *g_ctrl;
  HumanoidPassivity<float>& cf = *g_ctrl_f;
  configure_humanoid(c);
  configure_humanoid(cf);
  std::mt19937 rng(9);
  const HConfig q = standing(rng, 0.3);
  hold_configuration(c, q);
  const HumanoidPassivity<float>::ConfigVector qf = q.cast<float>();
  hold_configuration(cf, qf);
  // A CoM offset so that the compliances are not zero.
  c.com_reference().position.x() += 0.01;
  cf.com_reference().position.x() += 0.01f;
  HumanoidPassivity<double>::Commands cmd;
  HumanoidPassivity<float>::Commands cmdf;
  LONGS_EQUAL(static_cast<int>(PassivityStatus::kOk), static_cast<int>(c.step(q, HTangent::Zero(), cmd)));
  LONGS_EQUAL(static_cast<int>(PassivityStatus::kOk),
              static_cast<int>(cf.step(qf, HumanoidPassivity<float>::TangentVector::Zero(), cmdf)));
  const double scale = c.torques().cwiseAbs().maxCoeff();
  const double err = (cf.torques().cast<double>() - c.torques()).cwiseAbs().maxCoeff();
  std::printf("\nfloat vs double torques: max |diff| %.3e N m (max |tau| %.1f N m)\n", err, scale);
  CHECK(err <= 2e-3 * scale);
}

TEST(PassivityController, StepAllocatesNothing) {
  CHECK(hqpctl::test::heap_counting_active());
  HumanoidPassivity<double>& c = *g_ctrl;
  configure_humanoid(c);
  HConfig q = humanoid_stand();
  hold_configuration(c, q);
  HumanoidPassivity<double>::Commands cmd;
  HTangent v = HTangent::Zero();
  hqpctl::test::AllocationCounter counter;
  int ok = 0;
  for (int i = 0; i < 50; ++i) {
    q(9) = Humanoid::kKey_stand[9] + 0.01 * std::sin(0.1 * i);
    v(8) = 0.1 * std::cos(0.1 * i);
    ok += c.step(q, v, cmd) == PassivityStatus::kOk ? 1 : 0;
  }
  LONGS_EQUAL(0, counter.allocations());
  LONGS_EQUAL(50, ok);
}

TEST(PassivityController, FailureGivesSafeDamping) {
  HumanoidPassivity<double>& c = *g_ctrl;
  configure_humanoid(c);
  HConfig q = humanoid_stand();
  hold_configuration(c, q);
  q(12) = std::nan("");
  HumanoidPassivity<double>::Commands cmd;
  LONGS_EQUAL(static_cast<int>(PassivityStatus::kInvalidInput), static_cast<int>(c.step(q, HTangent::Zero(), cmd)));
  for (int j = 0; j < kHN; ++j) {
    DOUBLES_EQUAL(0.0, cmd.joint[static_cast<size_t>(j)].tau_ff, 0.0);
    DOUBLES_EQUAL(c.options().fallback_kd, cmd.joint[static_cast<size_t>(j)].kd, 0.0);
  }
  // No engaged contact: not configured, also the damping command.
  q = humanoid_stand();
  for (int k = 0; k < 6; ++k) c.set_activation(k, 0.0);
  LONGS_EQUAL(static_cast<int>(PassivityStatus::kNotConfigured), static_cast<int>(c.step(q, HTangent::Zero(), cmd)));
}

TEST(PassivityController, QuadrupedIsAnotherConfigurationOfTheSameCode) {
  // Any robot core/model describes: the quadruped with 4 point feet, no interaction end effector,
  // "CoM over Int." (its empty interaction level contributes nothing). The foot sites' z axes
  // run along the shanks (not vertical), hence the wide pyramid mu = 2 of this algebra check.
  QuadPassivity& c = *g_quad;
  const char* names[4] = {"FL_foot", "FR_foot", "RL_foot", "RR_foot"};
  const int frames[4] = {mdl::find_frame<Quadruped>("FL_foot"), mdl::find_frame<Quadruped>("FR_foot"),
                         mdl::find_frame<Quadruped>("RL_foot"), mdl::find_frame<Quadruped>("RR_foot")};
  ContactSpec<double> feet[4];
  for (int k = 0; k < 4; ++k) {
    CHECK_TEXT(frames[k] >= 0, names[k]);
    feet[k].kind = ContactKind::kPoint;
    feet[k].frame = frames[k];
    feet[k].fz_min = 5;
    feet[k].fz_max = 300;
    feet[k].mu = 2;
  }
  LONGS_EQUAL(static_cast<int>(PassivityStatus::kOk), static_cast<int>(c.set_contacts(feet, 4)));
  for (int k = 0; k < 4; ++k) c.set_activation(k, 1.0);
  c.set_hierarchy(Hierarchy::preset(HierarchyPreset::kComOverInt));
  c.options().com_gains.k_lin.setConstant(500);
  c.options().com_gains.d_lin.setConstant(50);
  c.options().com_gains.k_ang.setConstant(100);
  c.options().com_gains.d_ang.setConstant(10);
  QuadPassivity::ConfigVector q;
  for (int i = 0; i < Quadruped::kNq; ++i) q(i) = Quadruped::kKey_stand[i];
  mdl::Model<double, Quadruped> m;
  mdl::Data<double, Quadruped> d;
  mdl::forward_kinematics(m, d, q);
  mdl::center_of_mass(m, d);
  mdl::gravity(m, d);
  c.com_reference().position = d.com;
  c.posture_reference() = q.tail<Quadruped::kNumJoints>();
  QuadPassivity::Commands cmd;
  LONGS_EQUAL(static_cast<int>(PassivityStatus::kOk),
              static_cast<int>(c.step(q, QuadPassivity::TangentVector::Zero(), cmd)));
  LONGS_EQUAL(12, c.assembly().info().m_bal);
  Eigen::Matrix<double, Quadruped::kNv, 1> f = Eigen::Matrix<double, Quadruped::kNv, 1>::Zero();
  f.tail<Quadruped::kNumJoints>() = c.torques();
  Eigen::Matrix<double, 6, Quadruped::kNv> J;
  for (int k = 0; k < 4; ++k) {
    mdl::frame_jacobian(m, d, frames[k], mdl::Ref::kLocal, J);
    const double* F = c.contact_wrench(k);
    f += J.topRows<3>().transpose() * Eigen::Vector3d(F[0], F[1], F[2]);
    CHECK(F[2] >= 5 - 1e-6);
  }
  const double r = (d.g - f).norm() / d.g.norm();
  std::printf("\nquadruped static equilibrium residual %.2e\n", r);
  CHECK(r <= 1e-8);
}

TEST(PassivityController, KneeEngagementTorqueSteps) {
  // Engaging a contact adds its rows to J_bal: the lower levels' projectors change at once
  // (README "Contacts in the hierarchy"), while the QP's activation ramp keeps F_bal continuous.
  // Measured at rest with a 1 cm CoM offset (non-zero compliance wrenches): the torque change at
  // the engagement step and the largest per-millisecond change during the ramp.
  HumanoidPassivity<double>& c = *g_ctrl;
  configure_humanoid(c);
  const HConfig q = humanoid_stand();
  hold_configuration(c, q);
  c.com_reference().position.x() += 0.01;
  const int knee = static_cast<int>(HumanoidContact::kLKnee);
  const double ramp = kFullLength ? c.contact(knee).transition_time : 0.05;
  const int steps = kFullLength ? 600 : 70;
  ContactActivation<double> act(ramp, false);
  act.activate(0.010);
  HumanoidPassivity<double>::Commands cmd;
  HumanoidPassivity<double>::JointVector prev = HumanoidPassivity<double>::JointVector::Zero();
  double step_at_engage = 0, max_ramp = 0, max_before = 0;
  bool engaged_before = false;
  for (int i = 0; i < steps; ++i) {
    const double t = 1e-3 * i;
    c.set_activation(knee, act.value(t));
    LONGS_EQUAL(static_cast<int>(PassivityStatus::kOk), static_cast<int>(c.step(q, HTangent::Zero(), cmd)));
    const bool engaged = c.activation(knee) > 0;
    if (i > 0) {
      const double d = (c.torques() - prev).cwiseAbs().maxCoeff();
      if (engaged && !engaged_before)
        step_at_engage = d;
      else if (engaged)
        max_ramp = std::max(max_ramp, d);
      else
        max_before = std::max(max_before, d);
    }
    engaged_before = engaged;
    prev = c.torques();
  }
  std::printf(
      "\nknee engagement: max |dtau| per ms before %.2e, at the engagement step %.3f N m, "
      "during the %.2f s ramp %.4f N m\n",
      max_before, step_at_engage, ramp, max_ramp);
  DOUBLES_EQUAL(0.0, max_before, 1e-9);             // a static state gives the same torques every step
  CHECK(c.contact_wrench(knee)[0] >= 50.0 - 1e-6);  // ramp finished: the knee carries fz_min
  if (!kFullLength) return;
  // Regression bounds, ~3x the measured 0.33 / 0.37 N m (the largest joint limit is 200 N m).
  CHECK(step_at_engage <= 1.0);
  CHECK(max_ramp <= 1.0);
}
