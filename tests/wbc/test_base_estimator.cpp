// core/estimation's base estimator against MuJoCo's truth: the quadruped stands, is pushed and
// lifts a foot under the whole-body controller (which runs on the true state: the estimate is
// compared, not fed back). The IMU is synthesised from the truth — gyroscope = the base's
// angular velocity + bias + white noise, accelerometer = R^T (finite-difference acceleration of
// the base origin + g) + noise — and the joints carry the drives' noise; the feet's relative
// kinematics come from core/model with the base at the origin, never from the true base state.
#include <cmath>
#include <cstdio>
#include <memory>
#include <random>

#include "alloc_counter.h"
#include "core/estimation/base_estimator.h"
#include "core/model/robots/quadruped.h"
#include "core/wbc/model_adapter.h"
#include "core/wbc/reference_generator.h"
#include "core/wbc/wbc_controller.h"
#include "mujoco_quadruped.h"

// CppUTest last: its leak detector redefines new for the code that follows.
#include <CppUTest/TestHarness.h>

using namespace hqpctl;
using namespace hqpctl::wbc;
using hqpctl::wbc::test::MujocoQuadruped;

namespace {

static const bool kPreloaded = MujocoQuadruped::preload(HQPCTL_QUADRUPED_XML);
using Adapter = ModelAdapter<double, model::robots::Quadruped>;
using Estimator = estimation::BaseEstimator<double, kNumFeet>;
using Input = estimation::EstimatorInput<double, kNumFeet>;

struct Errors {
  double max_tilt_deg = 0, max_height = 0, max_vel = 0, vel_sq = 0, height_sq = 0;
  long n = 0;
  double vel_rms() const { return std::sqrt(vel_sq / static_cast<double>(n)); }
  double height_rms() const { return std::sqrt(height_sq / static_cast<double>(n)); }
};

struct Rig {
  MujocoQuadruped sim{HQPCTL_QUADRUPED_XML};
  std::unique_ptr<Adapter> adapter = std::make_unique<Adapter>();
  std::unique_ptr<Adapter> kin = std::make_unique<Adapter>();  // base at the origin: r_i, rdot_i
  WbcOptions<double> options;
  std::unique_ptr<WbcController<double>> wbc;
  ReferenceGenerator<double> gen;
  WbcModelQuantities<double> model, rel;
  WbcReferences<double> refs;
  ContactSchedule<double> contacts;
  JointCommands<double> cmd;
  std::mt19937_64 rng{7};
  std::normal_distribution<double> unit{0.0, 1.0};
  Eigen::Vector3d gyro_bias{0.004, -0.003, 0.002};  // rad/s
  double ground = 0;
  Errors err;

  Rig() {
    CHECK(sim.reset_keyframe("stand"));
    adapter->apply_limits(options);
    wbc = std::make_unique<WbcController<double>>(options);
    const WbcState<double> s = sim.state();
    adapter->fill(s, model);
    gen.reset(0.0, s.q, model.foot_pos);
    ground = model.foot_pos[0].z();  // the foot spheres' centres rest at this height
  }

  Eigen::Vector3d noise(double sigma) { return sigma * Eigen::Vector3d(unit(rng), unit(rng), unit(rng)); }

  // The sample the robot's sensors would give at state s (a_world: the base origin's acceleration).
  Input sample(const WbcState<double>& s, const Eigen::Vector3d& a_world) {
    WbcState<double> b = s;
    b.q.head<3>().setZero();
    b.q.segment<4>(3) << 1, 0, 0, 0;
    b.u.head<6>().setZero();
    for (int j = 0; j < kNumJoints; ++j) {
      b.q(7 + j) += 1e-4 * unit(rng);  // encoder noise, as the simulated drives
      b.u(6 + j) += 1e-3 * unit(rng);
    }
    CHECK(kin->fill(b, rel) == WbcStatus::kOk);
    Input in;
    const Eigen::Quaterniond q(s.q(3), s.q(4), s.q(5), s.q(6));
    in.gyro = s.u.segment<3>(3) + gyro_bias + noise(2e-3);
    in.accel = q.normalized().conjugate() * (a_world + Eigen::Vector3d(0, 0, 9.81)) + noise(0.05);
    for (int k = 0; k < kNumFeet; ++k) {
      in.foot_rel.col(k) = rel.foot_pos[static_cast<std::size_t>(k)];
      in.foot_rel_vel.col(k) = rel.J_foot[static_cast<std::size_t>(k)].rightCols<kNumJoints>() * b.u.tail<kNumJoints>();
      in.stance[k] = contacts.stance[static_cast<std::size_t>(k)];
    }
    in.dt = 1e-3;
    return in;
  }

  void compare(const Estimator& e, const WbcState<double>& s) {
    const Eigen::Quaterniond qt(s.q(3), s.q(4), s.q(5), s.q(6));
    // Tilt error: the angle between the true and the estimated body z axes (yaw is not observable).
    const Eigen::Vector3d zt = qt.normalized() * Eigen::Vector3d::UnitZ();
    const Eigen::Vector3d ze = e.orientation() * Eigen::Vector3d::UnitZ();
    const double tilt = std::acos(std::min(1.0, zt.dot(ze))) * 180.0 / M_PI;
    const double dz = std::abs(e.position().z() - s.q(2));
    const double dv = (e.velocity() - s.u.head<3>()).norm();
    err.max_tilt_deg = std::max(err.max_tilt_deg, tilt);
    err.max_height = std::max(err.max_height, dz);
    err.max_vel = std::max(err.max_vel, dv);
    err.vel_sq += dv * dv;
    err.height_sq += dz * dz;
    ++err.n;
  }

  // n periods; push_n newtons on the trunk (world x) during [push_from, push_to) seconds.
  void run(Estimator& e, int n, double compare_from, double push_n = 0, double push_from = 0, double push_to = 0) {
    const int trunk = mj_name2id(sim.model(), mjOBJ_BODY, "trunk");
    for (int i = 0; i < n; ++i) {
      const WbcState<double> s = sim.state();
      const double t = sim.time();
      CHECK(adapter->fill(s, model) == WbcStatus::kOk);
      gen.update(t, refs, contacts);
      const WbcStatus st = wbc->step(model, s, refs, contacts, cmd);
      CHECK(st == WbcStatus::kOk || st == WbcStatus::kLowerLevelNotOptimal);
      sim.data()->xfrc_applied[6 * trunk] = (t >= push_from && t < push_to) ? push_n : 0.0;
      sim.step(cmd);
      const WbcState<double> after = sim.state();
      const Eigen::Vector3d a = (after.u.head<3>() - s.u.head<3>()) / 1e-3;
      CHECK(e.update(sample(after, a)) == estimation::EstimatorStatus::kOk);
      if (t >= compare_from) compare(e, after);
    }
  }
};

std::unique_ptr<Estimator> make_estimator(const Rig& rig) {
  estimation::EstimatorOptions<double> o;
  o.ground_height = rig.ground;
  return std::make_unique<Estimator>(o);
}

// Prints the errors and asserts issue 17's targets: tilt <= 0.2 deg, velocity RMS <= 0.02 m/s,
// height <= 5 mm.
void check_targets(const char* run, const Errors& e) {
  std::printf(
      "\n  estimate vs MuJoCo, %s (%ld samples): tilt max %.3f deg, height max %.2f mm (RMS %.2f),"
      " velocity max %.4f m/s (RMS %.4f)\n",
      run, e.n, e.max_tilt_deg, 1e3 * e.max_height, 1e3 * e.height_rms(), e.max_vel, e.vel_rms());
  CHECK(e.max_tilt_deg <= 0.2);
  CHECK(e.vel_rms() <= 0.02);
  CHECK(e.max_height <= 0.005);
}

}  // namespace

TEST_GROUP(BaseEstimator){void setup() override{CHECK_TEXT(kPreloaded, "could not load " HQPCTL_QUADRUPED_XML);
}
}
;

TEST(BaseEstimator, StandingAndPushedTheEstimateStaysWithinTheTargets) {
  Rig rig;
  auto e = make_estimator(rig);
  const WbcState<double> s0 = rig.sim.state();
  // Start from a pose 1 cm and 1 degree off: the filter must pull it in.
  const Eigen::Quaterniond q0 = Eigen::Quaterniond(s0.q(3), s0.q(4), s0.q(5), s0.q(6)) *
                                Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 180.0, Eigen::Vector3d::UnitX()));
  CHECK(e->init(s0.q.head<3>() + Eigen::Vector3d(0, 0, 0.01), q0, rig.sample(s0, Eigen::Vector3d::Zero())) ==
        estimation::EstimatorStatus::kOk);
  // The attitude filter's start-up tilt decays with a ~1 s time constant (base_estimator.h):
  // compared from 2 s on, through a 40 N push of 0.2 s at 2.6 s and the recovery.
  rig.run(*e, 2500, 2.0);
  rig.run(*e, 2000, 2.0, 40.0, 2.6, 2.8);
  check_targets("stand + 40 N push", rig.err);
  // The gyroscope's roll/pitch bias is being found: less than half of it is left after 4.5 s.
  CHECK((e->gyro_bias() - rig.gyro_bias).head<2>().norm() < 0.5 * rig.gyro_bias.head<2>().norm());
}

TEST(BaseEstimator, ALiftedFootDoesNotPullTheEstimate) {
  Rig rig;
  auto e = make_estimator(rig);
  const WbcState<double> s0 = rig.sim.state();
  CHECK(e->init(s0.q.head<3>(), Eigen::Quaterniond(s0.q(3), s0.q(4), s0.q(5), s0.q(6)),
                rig.sample(s0, Eigen::Vector3d::Zero())) == estimation::EstimatorStatus::kOk);
  rig.run(*e, 500, 0.2);  // started at the true pose: the bias alone tilts the estimate
  CHECK(rig.gen.lift_foot(rig.sim.time(), 0));
  rig.run(*e, 2500, 0.2);
  check_targets("lift FL and hold", rig.err);
}

TEST(BaseEstimator, BadSamplesAreStatusesAndUpdateAllocatesNothing) {
  estimation::BaseEstimator<float, 4> e;
  estimation::EstimatorInput<float, 4> in;
  in.accel = Eigen::Vector3f(0, 0, 9.81f);
  for (int k = 0; k < 4; ++k) in.stance[k] = true;
  CHECK(e.update(in) == estimation::EstimatorStatus::kNotInitialized);
  CHECK(e.init(Eigen::Vector3f(0, 0, 0.3f), Eigen::Quaternionf::Identity(), in) == estimation::EstimatorStatus::kOk);
  estimation::EstimatorInput<float, 4> bad = in;
  bad.gyro.x() = std::nanf("");
  CHECK(e.update(bad) == estimation::EstimatorStatus::kInvalidInput);
  bad = in;
  bad.dt = 0;
  CHECK(e.update(bad) == estimation::EstimatorStatus::kInvalidInput);
  CHECK(e.init(Eigen::Vector3f::Zero(), Eigen::Quaternionf(0, 0, 0, 0), in) ==
        estimation::EstimatorStatus::kInvalidInput);
  // A robot at rest, feet under the base: the estimate stays put (float).
  for (int k = 0; k < 4; ++k) in.foot_rel.col(k) = Eigen::Vector3f(k < 2 ? 0.2f : -0.2f, (k % 2) ? -0.1f : 0.1f, -0.3f);
  CHECK(e.init(Eigen::Vector3f(0, 0, 0.3f), Eigen::Quaternionf::Identity(), in) == estimation::EstimatorStatus::kOk);
  CHECK_TRUE(hqpctl::test::heap_counting_active());
  hqpctl::test::AllocationCounter counter;
  for (int i = 0; i < 1000; ++i) CHECK(e.update(in) == estimation::EstimatorStatus::kOk);
  LONGS_EQUAL(0, counter.allocations());
  CHECK(std::abs(e.position().z() - 0.3f) < 1e-4f);
  CHECK(e.velocity().norm() < 1e-4f);
}
