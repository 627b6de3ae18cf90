#pragma once
// A configuration of the inverse-dynamics HQP for core/model's humanoid (host_sim/models/
// humanoid.xml): the same six contacts as the passivity controller's (passivity/humanoid_setup.h:
// soles kSurface, knee pads and hands kNormal, Table II values), soles engaged; tasks
//   level 1: CoM (3) + pelvis orientation (3, the "imu" frame at the pelvis origin)
//   level 2: posture (25)
//   level 3: regularization (u_dot = 0, forces towards F_def in the Q metric)
// Used by the tests and host_sim/bench/wbc_bench; a starting point for other setups.
#include "core/model/centroidal.h"
#include "core/model/kinematics.h"
#include "core/model/robots/humanoid.h"
#include "core/wbc/id_hqp/id_hqp_controller.h"
#include "core/wbc/passivity/humanoid_setup.h"

namespace hqpctl::wbc::id_hqp {

struct HumanoidSetup {
  using Robot = model::robots::Humanoid;
  static constexpr ContactKind kContacts[] = {ContactKind::kSurface, ContactKind::kSurface, ContactKind::kNormal,
                                              ContactKind::kNormal,  ContactKind::kNormal,  ContactKind::kNormal};
  static constexpr TaskKind kTasks[] = {TaskKind::kCom, TaskKind::kFrameOrientation, TaskKind::kPosture,
                                        TaskKind::kRegularization};
};

template <class T>
using HumanoidIdHqp = IdHqpController<T, HumanoidSetup>;

/// Task indices of configure_humanoid's task list.
enum class HumanoidTask : int { kCom = 0, kPelvis = 1, kPosture = 2, kRegularization = 3 };

/// Contacts (soles engaged, knees and hands released), tasks and gains for standing.
template <class T>
IdHqpStatus configure_humanoid(HumanoidIdHqp<T>& c) {
  using passivity::HumanoidContact;
  Contact<T> contacts[6];
  for (int k = 0; k < 6; ++k) {
    contacts[k].spec = passivity::humanoid_contact_spec<T>(static_cast<HumanoidContact>(k));
    // Soles: site z up into the foot. Knee pads and hands: site z points out of the pad/hand.
    contacts[k].axes = k < 2 ? ContactAxes::kFrame : ContactAxes::kFlipped;
  }
  IdHqpStatus s = c.set_contacts(contacts, 6);
  if (s != IdHqpStatus::kOk) return s;
  c.set_activation(static_cast<int>(HumanoidContact::kLSole), T(1));
  c.set_activation(static_cast<int>(HumanoidContact::kRSole), T(1));
  Task<T> tasks[4];
  tasks[0].kind = TaskKind::kCom;
  tasks[0].level = 1;
  tasks[0].kp_lin.setConstant(T(100));
  tasks[0].kd_lin.setConstant(T(20));
  tasks[1].kind = TaskKind::kFrameOrientation;
  tasks[1].level = 1;
  tasks[1].frame = model::find_frame<model::robots::Humanoid>("imu");
  tasks[1].kp_ang.setConstant(T(100));
  tasks[1].kd_ang.setConstant(T(20));
  tasks[2].kind = TaskKind::kPosture;
  tasks[2].level = 2;
  tasks[2].kp_lin(0) = T(50);
  tasks[2].kd_lin(0) = T(14);
  tasks[3].kind = TaskKind::kRegularization;
  tasks[3].level = 3;
  return c.set_tasks(tasks, 4);
}

/// References = the configuration q at rest: CoM, pelvis orientation, posture.
template <class T>
IdHqpStatus hold_configuration(HumanoidIdHqp<T>& c, const typename HumanoidIdHqp<T>::ConfigVector& q) {
  model::Data<T, model::robots::Humanoid>& d = c.data();
  if (model::forward_kinematics(c.model(), d, q) != model::Status::kOk ||
      model::center_of_mass(c.model(), d) != model::Status::kOk)
    return IdHqpStatus::kInvalidInput;
  TaskReference<T>& com = c.reference(static_cast<int>(HumanoidTask::kCom));
  com = TaskReference<T>{};
  com.position = d.com;
  TaskReference<T>& pelvis = c.reference(static_cast<int>(HumanoidTask::kPelvis));
  pelvis = TaskReference<T>{};
  pelvis.orientation = Eigen::Quaternion<T>(q(3), q(4), q(5), q(6)).normalized();
  for (int j = 0; j < HumanoidIdHqp<T>::kN; ++j) c.posture_reference()(j) = q(model::robots::Humanoid::kJoints[j].iq);
  return IdHqpStatus::kOk;
}

}  // namespace hqpctl::wbc::id_hqp
