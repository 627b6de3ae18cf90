// The bundled quadruped's drive configuration against its other descriptions: the DBC declares
// for every motor id the motor type the simulation (and so the controller's drivers) use, and
// each drive's torque range is the joint torque limit of the robot description (core/model) and
// of the MJCF (MuJoCo). A knee configured, described or documented as +-12 N*m fails here.
#include <cmath>
#include <vector>

#include "core/model/robots/quadruped.h"
#include "dbc_reader.h"
#include "host_sim/plant/mujoco_plant.h"
#include "host_sim/sim/sim_robot.h"

// CppUTest last: its leak detector redefines new for the code that follows.
#include <CppUTest/TestHarness.h>
#include <CppUTest/MemoryLeakWarningPlugin.h>

using namespace hqpctl;
using Robot = model::robots::Quadruped;

TEST_GROUP(RobotDrives){
    // libmujoco's parser allocates in ways CppUTest's leak detector misreads (see test_control_loop).
    void setup() override{MemoryLeakWarningPlugin::saveAndDisableNewDeleteOverloads();
}
void teardown() override { MemoryLeakWarningPlugin::restoreNewDeleteOverloads(); }
}
;

TEST(RobotDrives, DbcDeclaresEachMotorsTypeAsConfigured) {
  const test::Dbc db = test::load_dbc(HQPCTL_MIT_DBC);
  for (int j = 0; j < Robot::kNumJoints; ++j) {
    const auto motor = static_cast<std::uint32_t>(j + 1);
    CHECK(db.count(motor) == 1);
    const auto& attrs = db.at(motor).attributes;
    CHECK(attrs.count("MitDriveModel") == 1);
    LONGS_EQUAL(static_cast<long>(sim::drive_model_for_joint(j)), attrs.at("MitDriveModel"));
    // And the configured ranges are that type's, field by field.
    const hal::MitLimits a = sim::limits_for_joint(j);
    const hal::MitLimits b = hal::mit_limits_for(static_cast<hal::MitDriveModel>(attrs.at("MitDriveModel")));
    const float fa[] = {a.p_min, a.p_max, a.v_min, a.v_max, a.kp_min, a.kp_max, a.kd_min, a.kd_max, a.t_min, a.t_max};
    const float fb[] = {b.p_min, b.p_max, b.v_min, b.v_max, b.kp_min, b.kp_max, b.kd_min, b.kd_max, b.t_min, b.t_max};
    for (int i = 0; i < 10; ++i) DOUBLES_EQUAL(fb[i], fa[i], 0.0);
  }
}

TEST(RobotDrives, DriveTorqueRangeIsTheJointTorqueLimitEverywhere) {
  sim::MujocoPlant plant;
  CHECK(plant.load(HQPCTL_QUADRUPED_MJCF) == sim::PlantStatus::ok);
  LONGS_EQUAL(Robot::kNumJoints, plant.num_joints());
  for (int j = 0; j < Robot::kNumJoints; ++j) {
    const hal::MitLimits l = sim::limits_for_joint(j);
    DOUBLES_EQUAL(Robot::kJoints[j].torque_limit, static_cast<double>(l.t_max), 0.0);
    DOUBLES_EQUAL(-Robot::kJoints[j].torque_limit, static_cast<double>(l.t_min), 0.0);
    DOUBLES_EQUAL(plant.joint_torque_limit(j), static_cast<double>(l.t_max), 1e-9);
    // The joint's range fits in what the drive can report.
    CHECK(Robot::kJoints[j].lower >= static_cast<double>(l.p_min));
    CHECK(Robot::kJoints[j].upper <= static_cast<double>(l.p_max));
  }
}
