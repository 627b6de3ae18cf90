// Closed loop in MuJoCo 2.2.2 (host, no CAN): the humanoid (host_sim/models/humanoid.xml) stands
// on both soles under the passivity controller at 1 kHz. MuJoCo is the plant: its own contact
// model, joint damping and integrator; the controller sees only q, v (core/model coordinates =
// MuJoCo's qpos/qvel) and commands joint torques, clipped to the actuators' ctrlrange.
#include <mujoco/mujoco.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "core/wbc/passivity/humanoid_setup.h"
#include "humanoid_mujoco.h"
#include "passivity_test_util.h"

#include <CppUTest/TestHarness.h>

using namespace hqpctl::wbc;
using namespace hqpctl::wbc::passivity;
using namespace hqpctl::wbc::test;

namespace {

// Loaded and allocated by static initializers: MuJoCo's compiler keeps some heap, and the
// controllers are large; CppUTest's leak detector must not blame the first test.
mjModel* const g_model = load_humanoid_model();
HumanoidPassivity<double>* const g_ctrl = new HumanoidPassivity<double>;
HumanoidPassivity<float>* const g_ctrl_f = new HumanoidPassivity<float>;

template <class S>
HumanoidPassivity<S>& controller();
template <>
HumanoidPassivity<double>& controller<double>() {
  return *g_ctrl;
}
template <>
HumanoidPassivity<float>& controller<float>() {
  return *g_ctrl_f;
}

struct Result {
  double max_tilt_deg = 0;
  double max_com_err = 0;  // |CoM - reference| [m], MuJoCo's subtree CoM
  double final_com_err = 0;
  double peak_com_err = 0;  // over the whole run (also before settle_from)
  double peak_tilt_deg = 0;
  double max_tau_ratio = 0;  // |tau| / ctrlrange
  int failed = 0;
  int steps = 0;
  bool base_touched_floor = false;
};

struct Scenario {
  double seconds = 5.0;
  Eigen::Vector3d push = Eigen::Vector3d::Zero();       ///< world force on the pelvis [N]
  double push_t0 = 0, push_dur = 0;                     ///< during [push_t0, push_t0 + push_dur)
  double settle_from = 0;                               ///< errors are judged from this time on
  Eigen::Vector3d com_shift = Eigen::Vector3d::Zero();  ///< CoM reference moves by this [m]
  double shift_t0 = 0, shift_T = 1;                     ///< smoothly (3x^2 - 2x^3) over shift_T
};

/// Runs the scenario at 1 kHz (one MuJoCo step of 1 ms per control period).
template <class S>
Result simulate(Scenario sc) {
  if (!kFullLength) {
    sc.seconds = 0.05;
    sc.settle_from = 0.0;
  }
  Result r;
  mjData* d = mj_makeData(g_model);
  const int key = mj_name2id(g_model, mjOBJ_KEY, "stand");
  mj_resetDataKeyframe(g_model, d, key);
  mj_forward(g_model, d);
  const int pelvis = mj_name2id(g_model, mjOBJ_BODY, "pelvis");
  HumanoidPassivity<S>& c = controller<S>();
  CHECK(configure_humanoid(c) == PassivityStatus::kOk);
  typename HumanoidPassivity<S>::ConfigVector q;
  typename HumanoidPassivity<S>::TangentVector v;
  for (int i = 0; i < kHNq; ++i) q(i) = static_cast<S>(d->qpos[i]);
  CHECK(hold_configuration(c, q) == PassivityStatus::kOk);
  const Eigen::Vector3d com_ref0 = c.com_reference().position.template cast<double>();
  // Actuator j drives core/model joint j (same names, same order): check, then use the dof.
  int dof[kHN];
  for (int j = 0; j < kHN; ++j) {
    const int jid = g_model->actuator_trnid[2 * j];
    dof[j] = g_model->jnt_dofadr[jid];
    LONGS_EQUAL(Humanoid::kJoints[j].iv, dof[j]);
  }
  typename HumanoidPassivity<S>::Commands cmd;
  const int steps = static_cast<int>(std::lround(sc.seconds / g_model->opt.timestep));
  for (int i = 0; i < steps; ++i) {
    const double x = std::min(1.0, std::max(0.0, (d->time - sc.shift_t0) / sc.shift_T));
    const Eigen::Vector3d com_ref = com_ref0 + sc.com_shift * (x * x * (3 - 2 * x));
    const bool moving = d->time > sc.shift_t0 && x < 1.0;
    const Eigen::Vector3d com_vel =
        moving ? Eigen::Vector3d(sc.com_shift * (6 * x * (1 - x) / sc.shift_T)) : Eigen::Vector3d::Zero();
    c.com_reference().position = com_ref.cast<S>();
    c.com_reference().velocity = com_vel.cast<S>();
    for (int k = 0; k < kHNq; ++k) q(k) = static_cast<S>(d->qpos[k]);
    for (int k = 0; k < kHNv; ++k) v(k) = static_cast<S>(d->qvel[k]);
    if (c.step(q, v, cmd) != PassivityStatus::kOk) ++r.failed;
    for (int j = 0; j < kHN; ++j) {
      const JointCommand<S>& jc = cmd.joint[static_cast<size_t>(j)];
      const double tau = static_cast<double>(jc.tau_ff) +
                         static_cast<double>(jc.kp) * (static_cast<double>(jc.q_des) - d->qpos[7 + j]) +
                         static_cast<double>(jc.kd) * (static_cast<double>(jc.qd_des) - d->qvel[dof[j]]);
      const double lim = g_model->actuator_ctrlrange[2 * j + 1];
      r.max_tau_ratio = std::max(r.max_tau_ratio, std::fabs(tau) / lim);
      d->ctrl[j] = std::max(-lim, std::min(lim, tau));
    }
    const double t = d->time;
    const bool pushing = t >= sc.push_t0 && t < sc.push_t0 + sc.push_dur;
    for (int a = 0; a < 3; ++a) d->xfrc_applied[6 * pelvis + a] = pushing ? sc.push(a) : 0.0;
    mj_step(g_model, d);
    for (int ci = 0; ci < d->ncon; ++ci) {
      const int b1 = g_model->geom_bodyid[d->contact[ci].geom1], b2 = g_model->geom_bodyid[d->contact[ci].geom2];
      if (b1 == pelvis || b2 == pelvis) r.base_touched_floor = true;
    }
    const double* R = d->xmat + 9 * pelvis;  // row-major: R[8] = body z . world z
    const double tilt = std::acos(std::min(1.0, std::max(-1.0, R[8]))) * 180.0 / M_PI;
    const Eigen::Vector3d com(d->subtree_com[3 * pelvis], d->subtree_com[3 * pelvis + 1],
                              d->subtree_com[3 * pelvis + 2]);
    r.peak_com_err = std::max(r.peak_com_err, (com - com_ref).norm());
    r.peak_tilt_deg = std::max(r.peak_tilt_deg, tilt);
    if (d->time < sc.settle_from) continue;
    r.max_tilt_deg = std::max(r.max_tilt_deg, tilt);
    r.final_com_err = (com - com_ref).norm();
    r.max_com_err = std::max(r.max_com_err, r.final_com_err);
  }
  r.steps = steps;
  mj_deleteData(d);
  return r;
}

}  // namespace

TEST_GROUP(PassivityClosedLoop){void setup() override{CHECK(g_model != nullptr);
}
}
;

TEST(PassivityClosedLoop, HumanoidStandsOnBothSolesFiveSeconds) {
  const Result r = simulate<double>(Scenario{});
  std::printf(
      "\npassivity stand %d ms: max tilt %.3f deg, max CoM error %.2f mm, final %.2f mm, "
      "max |tau|/limit %.2f, failed steps %d of %d\n",
      r.steps, r.max_tilt_deg, 1e3 * r.max_com_err, 1e3 * r.final_com_err, r.max_tau_ratio, r.failed, r.steps);
  LONGS_EQUAL(0, r.failed);
  CHECK(!r.base_touched_floor);
  if (!kFullLength) return;
  CHECK(r.max_tilt_deg <= 1.0);
  CHECK(r.max_com_err <= 0.01);
}

TEST(PassivityClosedLoop, HumanoidRecoversFromAPushOnThePelvis) {
  // 60 N forward for 0.2 s (12 N s) at t = 1 s; judged from t = 3 s (recovered) to t = 5 s.
  Scenario sc;
  sc.push = Eigen::Vector3d(60, 0, 0);
  sc.push_t0 = 1.0;
  sc.push_dur = 0.2;
  sc.settle_from = 3.0;
  const Result r = simulate<double>(sc);
  std::printf(
      "\npassivity push 60 N x 0.2 s: peak tilt %.3f deg, peak CoM error %.2f mm; from t = 3 s max tilt "
      "%.3f deg, max CoM error %.2f mm, final %.2f mm, failed steps %d\n",
      r.peak_tilt_deg, 1e3 * r.peak_com_err, r.max_tilt_deg, 1e3 * r.max_com_err, 1e3 * r.final_com_err, r.failed);
  LONGS_EQUAL(0, r.failed);
  CHECK(!r.base_touched_floor);
  if (!kFullLength) return;
  CHECK(r.max_tilt_deg <= 1.0);
  CHECK(r.max_com_err <= 0.01);
}

TEST(PassivityClosedLoop, CoMFollowsAShiftedReference) {
  // The CoM reference moves 3 cm towards the left sole and 1 cm forward over 1 s (t = 0.5..1.5 s)
  // and holds; the CoM must stay within 1 cm of the moving reference the whole 5 s.
  Scenario sc;
  sc.com_shift = Eigen::Vector3d(0.01, 0.03, 0);
  sc.shift_t0 = 0.5;
  sc.shift_T = 1.0;
  const Result r = simulate<double>(sc);
  std::printf(
      "\npassivity CoM shift (1, 3, 0) cm in 1 s: max tilt %.3f deg, max CoM error %.2f mm, final %.2f mm, "
      "failed steps %d\n",
      r.max_tilt_deg, 1e3 * r.max_com_err, 1e3 * r.final_com_err, r.failed);
  LONGS_EQUAL(0, r.failed);
  CHECK(!r.base_touched_floor);
  if (!kFullLength) return;
  CHECK(r.max_tilt_deg <= 1.0);
  CHECK(r.max_com_err <= 0.01);
  CHECK(r.final_com_err <= 0.002);
}

TEST(PassivityClosedLoop, FloatControllerStandsOnBothSoles) {
  // The Cortex-M4F scalar through the whole loop (rank tolerance 3.5e-3, float QP), 2 s.
  Scenario sc;
  sc.seconds = 2.0;
  const Result r = simulate<float>(sc);
  std::printf(
      "\npassivity stand, float controller, %d ms: max tilt %.3f deg, max CoM error %.2f mm, "
      "failed steps %d\n",
      r.steps, r.max_tilt_deg, 1e3 * r.max_com_err, r.failed);
  LONGS_EQUAL(0, r.failed);
  CHECK(!r.base_touched_floor);
  if (!kFullLength) return;
  CHECK(r.max_tilt_deg <= 1.0);
  CHECK(r.max_com_err <= 0.01);
}
