// Closed loop in MuJoCo 2.2.2 (host, no CAN): the humanoid (host_sim/models/humanoid.xml) stands
// on both soles under the inverse-dynamics HQP (core/wbc/id_hqp) at 1 kHz. MuJoCo is the plant:
// its own contact model, joint damping and integrator; the controller sees only q, v (core/model
// coordinates = MuJoCo's qpos/qvel) and commands joint torques, clipped to the actuators' ctrlrange.
#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "core/wbc/id_hqp/humanoid_setup.h"
#include "humanoid_mujoco.h"
#include "passivity_test_util.h"

#include <CppUTest/TestHarness.h>

using namespace hqpctl::wbc;
using namespace hqpctl::wbc::id_hqp;
using namespace hqpctl::wbc::test;

namespace {

// Static: MuJoCo's compiler and the large controllers must not count as test leaks.
mjModel* const g_model = load_humanoid_model();
HumanoidIdHqp<double>* const g_ctrl = new HumanoidIdHqp<double>;
HumanoidIdHqp<float>* const g_ctrl_f = new HumanoidIdHqp<float>;

template <class S>
HumanoidIdHqp<S>& controller();
template <>
HumanoidIdHqp<double>& controller<double>() {
  return *g_ctrl;
}
template <>
HumanoidIdHqp<float>& controller<float>() {
  return *g_ctrl_f;
}

struct Result {
  double max_tilt_deg = 0;
  double max_com_err = 0;  // |CoM - reference| [m], MuJoCo's subtree CoM
  double final_com_err = 0;
  double max_tau_ratio = 0;  // |tau| / ctrlrange
  double min_sole_fz = 1e9;  // commanded
  double peak_tilt_deg = 0;  // over the whole run (also before settle_from)
  double peak_com_err = 0;
  int failed = 0;  // steps with the damping command
  int lower = 0;   // kLowerLevelNotOptimal steps (valid commands)
  int steps = 0;
  bool base_touched_floor = false;
};

struct Scenario {
  double seconds = 5.0;
  Eigen::Vector3d com_shift = Eigen::Vector3d::Zero();  ///< CoM reference moves by this [m]
  double shift_t0 = 0, shift_T = 1;                     ///< smoothly (3x^2 - 2x^3) over shift_T
  Eigen::Vector3d push = Eigen::Vector3d::Zero();       ///< world force on the pelvis [N]
  double push_t0 = 0, push_dur = 0;                     ///< during [push_t0, push_t0 + push_dur)
  double settle_from = 0;                               ///< tilt and CoM error judged from here
};

template <class S>
void send(const typename HumanoidIdHqp<S>::CommandsType& cmd, const int* dof, mjData* d, Result& r) {
  for (int j = 0; j < kHN; ++j) {
    const JointCommand<S>& jc = cmd.joint[static_cast<size_t>(j)];
    const double tau = static_cast<double>(jc.tau_ff) +
                       static_cast<double>(jc.kp) * (static_cast<double>(jc.q_des) - d->qpos[7 + j]) +
                       static_cast<double>(jc.kd) * (static_cast<double>(jc.qd_des) - d->qvel[dof[j]]);
    const double lim = g_model->actuator_ctrlrange[2 * j + 1];
    r.max_tau_ratio = std::max(r.max_tau_ratio, std::fabs(tau) / lim);
    d->ctrl[j] = std::max(-lim, std::min(lim, tau));
  }
}

/// Runs the scenario at 1 kHz (one MuJoCo step of 1 ms per control period).
template <class S>
Result simulate(Scenario sc) {
  if (!kFullLength) {
    sc.seconds = std::min(sc.seconds, 0.1);
    sc.settle_from = 0;
  }
  Result r;
  mjData* d = mj_makeData(g_model);
  mj_resetDataKeyframe(g_model, d, mj_name2id(g_model, mjOBJ_KEY, "stand"));
  mj_forward(g_model, d);
  const int pelvis = mj_name2id(g_model, mjOBJ_BODY, "pelvis");
  HumanoidIdHqp<S>& c = controller<S>();
  CHECK(configure_humanoid(c) == IdHqpStatus::kOk);
  typename HumanoidIdHqp<S>::ConfigVector q;
  typename HumanoidIdHqp<S>::TangentVector v;
  for (int i = 0; i < kHNq; ++i) q(i) = static_cast<S>(d->qpos[i]);
  CHECK(hold_configuration(c, q) == IdHqpStatus::kOk);
  TaskReference<S>& com_task = c.reference(static_cast<int>(HumanoidTask::kCom));
  const Eigen::Vector3d com_ref0 = com_task.position.template cast<double>();
  int dof[kHN];  // actuator j drives core/model joint j (same order): check, then use the dof
  for (int j = 0; j < kHN; ++j) {
    dof[j] = g_model->jnt_dofadr[g_model->actuator_trnid[2 * j]];
    LONGS_EQUAL(Humanoid::kJoints[j].iv, dof[j]);
  }
  typename HumanoidIdHqp<S>::CommandsType cmd;
  const int steps = static_cast<int>(std::lround(sc.seconds / g_model->opt.timestep));
  for (int i = 0; i < steps; ++i) {
    const double x = std::min(1.0, std::max(0.0, (d->time - sc.shift_t0) / sc.shift_T));
    const Eigen::Vector3d com_ref = com_ref0 + sc.com_shift * (x * x * (3 - 2 * x));
    const bool moving = d->time > sc.shift_t0 && x < 1.0;
    const double xd = moving ? 6 * x * (1 - x) / sc.shift_T : 0.0;
    const double xdd = moving ? (6 - 12 * x) / (sc.shift_T * sc.shift_T) : 0.0;
    com_task.position = com_ref.cast<S>();
    com_task.velocity = (sc.com_shift * xd).cast<S>();
    com_task.acceleration = (sc.com_shift * xdd).cast<S>();
    for (int k = 0; k < kHNq; ++k) q(k) = static_cast<S>(d->qpos[k]);
    for (int k = 0; k < kHNv; ++k) v(k) = static_cast<S>(d->qvel[k]);
    const IdHqpStatus st = c.step(q, v, cmd);
    r.failed += st != IdHqpStatus::kOk && st != IdHqpStatus::kLowerLevelNotOptimal ? 1 : 0;
    r.lower += st == IdHqpStatus::kLowerLevelNotOptimal ? 1 : 0;
    for (int k = 0; k < 2; ++k) r.min_sole_fz = std::min(r.min_sole_fz, static_cast<double>(c.contact_wrench(k)[2]));
    send<S>(cmd, dof, d, r);
    const bool pushing = d->time >= sc.push_t0 && d->time < sc.push_t0 + sc.push_dur;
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
    r.peak_tilt_deg = std::max(r.peak_tilt_deg, tilt);
    r.peak_com_err = std::max(r.peak_com_err, (com - com_ref).norm());
    if (d->time < sc.settle_from) continue;
    r.max_tilt_deg = std::max(r.max_tilt_deg, tilt);
    r.final_com_err = (com - com_ref).norm();
    r.max_com_err = std::max(r.max_com_err, r.final_com_err);
  }
  r.steps = steps;
  mj_deleteData(d);
  return r;
}

void report(const char* label, const Result& r) {
  std::printf(
      "\nid-hqp %s, %d ms: max tilt %.3f deg, max CoM error %.2f mm, final %.2f mm, max |tau|/limit %.2f, "
      "min sole f_z %.1f N, failed steps %d, lower-level-not-optimal %d\n",
      label, r.steps, r.max_tilt_deg, 1e3 * r.max_com_err, 1e3 * r.final_com_err, r.max_tau_ratio, r.min_sole_fz,
      r.failed, r.lower);
}

}  // namespace

TEST_GROUP(IdHqpClosedLoop){void setup() override{CHECK(g_model != nullptr);
}
}
;

TEST(IdHqpClosedLoop, HumanoidStandsOnBothSolesFiveSeconds) {
  const Result r = simulate<double>(Scenario{});
  report("stand", r);
  LONGS_EQUAL(0, r.failed);
  CHECK(!r.base_touched_floor);
  if (!kFullLength) return;
  CHECK(r.max_tilt_deg <= 1.0);
  CHECK(r.max_com_err <= 0.01);
}

TEST(IdHqpClosedLoop, HumanoidRecoversFromAPushOnThePelvis) {
  // 60 N forward for 0.2 s (12 N s) at t = 1 s; judged from t = 3 s (recovered) to t = 4 s.
  Scenario sc;
  sc.seconds = 4.0;
  sc.push = Eigen::Vector3d(60, 0, 0);
  sc.push_t0 = 1.0;
  sc.push_dur = 0.2;
  sc.settle_from = 3.0;
  const Result r = simulate<double>(sc);
  report("push 60 N x 0.2 s", r);
  std::printf("  peak tilt %.3f deg, peak CoM error %.2f mm (during the push)\n", r.peak_tilt_deg,
              1e3 * r.peak_com_err);
  LONGS_EQUAL(0, r.failed);
  CHECK(!r.base_touched_floor);
  if (!kFullLength) return;
  CHECK(r.peak_com_err > 0.002);  // the push did move the robot
  CHECK(r.max_tilt_deg <= 1.0);
  CHECK(r.max_com_err <= 0.01);
}

TEST(IdHqpClosedLoop, CoMFollowsAShiftedReference) {
  // The CoM reference moves 3 cm towards the left sole and 1 cm forward over 1 s (t = 0.5..1.5 s)
  // and holds; the CoM must stay within 1 cm of the moving reference for 3 s.
  Scenario sc;
  sc.seconds = 3.0;
  sc.com_shift = Eigen::Vector3d(0.01, 0.03, 0);
  sc.shift_t0 = 0.5;
  const Result r = simulate<double>(sc);
  report("CoM shift (1, 3, 0) cm in 1 s", r);
  LONGS_EQUAL(0, r.failed);
  CHECK(!r.base_touched_floor);
  if (!kFullLength) return;
  CHECK(r.max_tilt_deg <= 1.0);
  CHECK(r.max_com_err <= 0.01);
  CHECK(r.final_com_err <= 0.002);
}

TEST(IdHqpClosedLoop, FloatControllerStandsOnBothSoles) {
  Scenario sc;
  sc.seconds = 2.0;
  const Result r = simulate<float>(sc);
  report("stand, float controller", r);
  LONGS_EQUAL(0, r.failed);
  CHECK(!r.base_touched_floor);
  if (!kFullLength) return;
  CHECK(r.max_tilt_deg <= 1.0);
  CHECK(r.max_com_err <= 0.01);
}
