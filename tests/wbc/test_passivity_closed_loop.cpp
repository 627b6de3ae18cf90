// Closed loop in MuJoCo 2.2.2 (host, no CAN): the humanoid (host_sim/models/humanoid.xml) stands
// on both soles under the passivity controller at 1 kHz. MuJoCo is the plant: its own contact
// model, joint damping and integrator; the controller sees only q, v (core/model coordinates =
// MuJoCo's qpos/qvel) and commands joint torques, clipped to the actuators' ctrlrange.
#include <mujoco/mujoco.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "core/wbc/passivity/humanoid_setup.h"
#include "passivity_test_util.h"

#include <CppUTest/TestHarness.h>

using namespace hqpctl::wbc;
using namespace hqpctl::wbc::passivity;
using namespace hqpctl::wbc::test;

namespace {

void mujoco_error(const char* msg) {
  std::fprintf(stderr, "MuJoCo error: %s\n", msg);
  std::abort();
}

mjModel* load_model() {
  mju_user_error = mujoco_error;
  char err[1000] = "";
  mjModel* m = mj_loadXML(HQPCTL_HUMANOID_XML, nullptr, err, sizeof(err));
  if (m == nullptr) std::fprintf(stderr, "mj_loadXML: %s\n", err);
  return m;
}

// Loaded and allocated by static initializers: MuJoCo's compiler keeps some heap, and the
// controllers are large; CppUTest's leak detector must not blame the first test.
mjModel* const g_model = load_model();
HumanoidPassivity<double>* const g_ctrl = new HumanoidPassivity<double>;

struct Result {
  double max_tilt_deg = 0;
  double max_com_err = 0;       // |CoM - reference| [m], MuJoCo's subtree CoM
  double final_com_err = 0;
  double max_tau_ratio = 0;     // |tau| / ctrlrange
  int failed = 0;
  int steps = 0;
  bool base_touched_floor = false;
};

/// Runs `seconds` at 1 kHz; a push (world force on the pelvis) during [t0, t0 + dur).
Result simulate(double seconds, const Eigen::Vector3d& push, double t0, double dur, double settle_from) {
  Result r;
  mjData* d = mj_makeData(g_model);
  const int key = mj_name2id(g_model, mjOBJ_KEY, "stand");
  mj_resetDataKeyframe(g_model, d, key);
  mj_forward(g_model, d);
  const int pelvis = mj_name2id(g_model, mjOBJ_BODY, "pelvis");
  HumanoidPassivity<double>& c = *g_ctrl;
  CHECK(configure_humanoid(c) == PassivityStatus::kOk);
  HConfig q;
  HTangent v;
  for (int i = 0; i < kHNq; ++i) q(i) = d->qpos[i];
  CHECK(hold_configuration(c, q) == PassivityStatus::kOk);
  const Eigen::Vector3d com_ref = c.com_reference().position;
  // Actuator j drives core/model joint j (same names, same order): check, then use the dof.
  int dof[kHN];
  for (int j = 0; j < kHN; ++j) {
    const int jid = g_model->actuator_trnid[2 * j];
    dof[j] = g_model->jnt_dofadr[jid];
    LONGS_EQUAL(Humanoid::kJoints[j].iv, dof[j]);
  }
  HumanoidPassivity<double>::Commands cmd;
  const int steps = static_cast<int>(std::lround(seconds / g_model->opt.timestep));
  for (int i = 0; i < steps; ++i) {
    for (int k = 0; k < kHNq; ++k) q(k) = d->qpos[k];
    for (int k = 0; k < kHNv; ++k) v(k) = d->qvel[k];
    if (c.step(q, v, cmd) != PassivityStatus::kOk) ++r.failed;
    for (int j = 0; j < kHN; ++j) {
      const JointCommand<double>& jc = cmd.joint[static_cast<size_t>(j)];
      double tau = jc.tau_ff + jc.kp * (jc.q_des - q(7 + j)) + jc.kd * (jc.qd_des - v(dof[j]));
      const double lim = g_model->actuator_ctrlrange[2 * j + 1];
      r.max_tau_ratio = std::max(r.max_tau_ratio, std::fabs(tau) / lim);
      d->ctrl[j] = std::max(-lim, std::min(lim, tau));
    }
    const double t = d->time;
    const bool pushing = t >= t0 && t < t0 + dur;
    for (int a = 0; a < 3; ++a) d->xfrc_applied[6 * pelvis + a] = pushing ? push(a) : 0.0;
    mj_step(g_model, d);
    for (int ci = 0; ci < d->ncon; ++ci) {
      const int b1 = g_model->geom_bodyid[d->contact[ci].geom1], b2 = g_model->geom_bodyid[d->contact[ci].geom2];
      if (b1 == pelvis || b2 == pelvis) r.base_touched_floor = true;
    }
    if (d->time < settle_from) continue;
    const double* R = d->xmat + 9 * pelvis;  // row-major: R[8] = body z . world z
    const double tilt = std::acos(std::min(1.0, std::max(-1.0, R[8]))) * 180.0 / M_PI;
    const Eigen::Vector3d com(d->subtree_com[3 * pelvis], d->subtree_com[3 * pelvis + 1], d->subtree_com[3 * pelvis + 2]);
    r.max_tilt_deg = std::max(r.max_tilt_deg, tilt);
    r.final_com_err = (com - com_ref).norm();
    r.max_com_err = std::max(r.max_com_err, r.final_com_err);
  }
  r.steps = steps;
  mj_deleteData(d);
  return r;
}

}  // namespace

TEST_GROUP(PassivityClosedLoop) {
  void setup() override { CHECK(g_model != nullptr); }
};

TEST(PassivityClosedLoop, HumanoidStandsOnBothSolesFiveSeconds) {
  const Result r = simulate(5.0, Eigen::Vector3d::Zero(), 0, 0, 0.0);
  std::printf("\npassivity stand 5 s: max tilt %.3f deg, max CoM error %.2f mm, final %.2f mm, "
              "max |tau|/limit %.2f, failed steps %d of %d\n",
              r.max_tilt_deg, 1e3 * r.max_com_err, 1e3 * r.final_com_err, r.max_tau_ratio, r.failed, r.steps);
  LONGS_EQUAL(0, r.failed);
  CHECK(!r.base_touched_floor);
  CHECK(r.max_tilt_deg <= 1.0);
  CHECK(r.max_com_err <= 0.01);
}

TEST(PassivityClosedLoop, HumanoidRecoversFromAPushOnThePelvis) {
  // 60 N forward for 0.2 s (12 N s) at t = 1 s; judged from t = 3 s (recovered) to t = 5 s.
  const Result r = simulate(5.0, Eigen::Vector3d(60, 0, 0), 1.0, 0.2, 3.0);
  std::printf("\npassivity push 60 N x 0.2 s: after 3 s max tilt %.3f deg, max CoM error %.2f mm, "
              "final %.2f mm, failed steps %d\n",
              r.max_tilt_deg, 1e3 * r.max_com_err, 1e3 * r.final_com_err, r.failed);
  LONGS_EQUAL(0, r.failed);
  CHECK(!r.base_touched_floor);
  CHECK(r.max_tilt_deg <= 1.0);
  CHECK(r.max_com_err <= 0.01);
}
