// The MuJoCo plant against physics: at rest the ground carries exactly the robot's weight;
// bad models and bad inputs are statuses, never exit() or NaN.
#include <CppUTest/TestHarness.h>
// after TestHarness.h (it needs SimpleString)
#include <CppUTest/MemoryLeakWarningPlugin.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "host_sim/plant/mujoco_plant.h"

using hqpctl::sim::MujocoPlant;
using hqpctl::sim::PlantStatus;

// libmujoco's C++ parser allocates through the global operator new that CppUTest's leak
// detector replaces, and frees some of it in ways the detector does not see, so it reports
// "leaks" valgrind does not find (README: valgrind shows all heap blocks freed). The
// detector is off around these tests; zero-allocation claims use the malloc counter instead.
TEST_GROUP(Plant){void setup() override{MemoryLeakWarningPlugin::saveAndDisableNewDeleteOverloads();
}
void teardown() override { MemoryLeakWarningPlugin::restoreNewDeleteOverloads(); }
}
;

TEST(Plant, LoadsTheBundledQuadruped) {
  MujocoPlant p;
  LONGS_EQUAL(static_cast<int>(PlantStatus::ok), static_cast<int>(p.load(HQPCTL_QUADRUPED_MJCF)));
  LONGS_EQUAL(12, p.num_joints());
  LONGS_EQUAL(4, p.num_legs());
  DOUBLES_EQUAL(13.68, p.total_mass(), 1e-9);  // the model's documented mass
  std::vector<double> stand, crouch;
  CHECK_TRUE(p.keyframe_joints("stand", &stand));
  CHECK_TRUE(p.keyframe_joints("crouch", &crouch));
  DOUBLES_EQUAL(0.7953988, stand[1], 1e-7);
  DOUBLES_EQUAL(12.0, p.joint_torque_limit(0), 1e-12);  // hip: AK80-6 class
  DOUBLES_EQUAL(18.0, p.joint_torque_limit(2), 1e-12);  // knee: 1.5:1 belt
  CHECK_FALSE(p.keyframe_joints("no-such-key", &stand));
}

TEST(Plant, RestingOnTheFloorTheFeetCarryTheWeight) {
  MujocoPlant p;
  p.load(HQPCTL_QUADRUPED_MJCF);
  std::vector<double> q;
  p.keyframe_joints("stand", &q);
  LONGS_EQUAL(static_cast<int>(PlantStatus::ok), static_cast<int>(p.reset(q.data())));
  // reset() puts the lowest foot on the floor: the stand keyframe's documented base height.
  DOUBLES_EQUAL(0.30, p.base().position[2], 1e-6);
  // Hold the posture with a stiff joint PD computed here (independent of the drive models).
  for (int k = 0; k < 1500; ++k) {
    for (int j = 0; j < 12; ++j) {
      p.set_joint_torque(j, 150.0 * (q[static_cast<size_t>(j)] - p.joint_q(j)) - 3.0 * p.joint_qd(j));
    }
    LONGS_EQUAL(static_cast<int>(PlantStatus::ok), static_cast<int>(p.step()));
  }
  double fx = 0, fy = 0, fz = 0;
  for (int l = 0; l < 4; ++l) {
    const auto f = p.leg_contact_force(l);
    CHECK_TRUE(f[2] > 20.0);  // every foot carries a share (13.68 kg / 4 ~ 33.5 N)
    fx += f[0];
    fy += f[1];
    fz += f[2];
  }
  const double mg = 13.68 * 9.81;
  DOUBLES_EQUAL(mg, fz, 0.005 * mg);  // Newton: at rest the ground carries m g (0.5%)
  DOUBLES_EQUAL(0.0, fx, 0.01 * mg);
  DOUBLES_EQUAL(0.0, fy, 0.01 * mg);
  CHECK_FALSE(p.base_ground_contact());
  CHECK_TRUE(hqpctl::sim::base_tilt(p.base()) < 0.01);  // the trunk CoM is 1 cm ahead: a slight pitch
}

TEST(Plant, WithoutTorqueTheRobotCollapsesOntoItsTrunk) {
  MujocoPlant p;
  p.load(HQPCTL_QUADRUPED_MJCF);
  std::vector<double> q;
  p.keyframe_joints("stand", &q);
  p.reset(q.data());
  for (int k = 0; k < 2000; ++k) p.step();
  CHECK_TRUE(p.base().position[2] < 0.12);  // trunk half-height 0.06 m: it lies on the floor
}

TEST(Plant, MissingFileIsAStatus) {
  MujocoPlant p;
  LONGS_EQUAL(static_cast<int>(PlantStatus::load_failed), static_cast<int>(p.load("/nonexistent/robot.xml")));
  CHECK_FALSE(p.error().empty());
}

TEST(Plant, ModelWithoutFreeBaseIsRejected) {
  const std::string path = std::string(HQPCTL_TEST_TMP) + "/fixed_base.xml";
  std::FILE* f = std::fopen(path.c_str(), "w");
  CHECK_TRUE(f != nullptr);
  std::fputs("<mujoco><worldbody><body><joint type='hinge'/><geom size='0.1'/></body></worldbody></mujoco>", f);
  std::fclose(f);
  MujocoPlant p;
  LONGS_EQUAL(static_cast<int>(PlantStatus::bad_model), static_cast<int>(p.load(path)));
}

TEST(Plant, NonFiniteTorqueIsRejected) {
  MujocoPlant p;
  p.load(HQPCTL_QUADRUPED_MJCF);
  std::vector<double> q;
  p.keyframe_joints("stand", &q);
  p.reset(q.data());
  LONGS_EQUAL(static_cast<int>(PlantStatus::invalid_input), static_cast<int>(p.set_joint_torque(0, std::nan(""))));
  LONGS_EQUAL(static_cast<int>(PlantStatus::invalid_input), static_cast<int>(p.set_joint_torque(12, 1.0)));
  q[3] = std::nan("");
  LONGS_EQUAL(static_cast<int>(PlantStatus::invalid_input), static_cast<int>(p.reset(q.data())));
}
