#pragma once
// A configuration of the inverse-dynamics HQP for core/model's quadruped (host_sim/models/
// quadruped.xml), the same problem as core/wbc's quadruped controller (WbcController) with its
// default stack and WbcOptions defaults:
//   level 0: dynamics, torque limits, 4 point feet (kPoint, world axes at the foot centre,
//            mu 0.6, f_z in [3, 300] N scaled by the activation = the schedule's load_scale)
//   level 1: swing feet (frame position, active only while the foot swings)
//   level 2: base pose (the "imu" frame at the trunk origin)
//   level 3: posture;  level 4: regularization
#include "core/model/description.h"
#include "core/model/robots/quadruped.h"
#include "core/wbc/id_hqp/id_hqp_controller.h"

namespace hqpctl::wbc::id_hqp {

struct QuadrupedSetup {
  using Robot = model::robots::Quadruped;
  static constexpr ContactKind kContacts[] = {ContactKind::kPoint, ContactKind::kPoint, ContactKind::kPoint,
                                              ContactKind::kPoint};
  static constexpr TaskKind kTasks[] = {TaskKind::kFramePosition, TaskKind::kFramePosition, TaskKind::kFramePosition,
                                        TaskKind::kFramePosition, TaskKind::kFramePose,     TaskKind::kPosture,
                                        TaskKind::kRegularization};
};

template <class T>
using QuadrupedIdHqp = IdHqpController<T, QuadrupedSetup>;

/// Task indices: swing foot k is task k (FL, FR, RL, RR), then these.
enum class QuadrupedTask : int { kBase = 4, kPosture = 5, kRegularization = 6 };

template <class T>
IdHqpStatus configure_quadruped(QuadrupedIdHqp<T>& c) {
  using R = model::robots::Quadruped;
  const char* feet[4] = {"FL_foot", "FR_foot", "RL_foot", "RR_foot"};
  Contact<T> contacts[4];
  Task<T> tasks[7];
  for (int k = 0; k < 4; ++k) {
    ContactSpec<T>& s = contacts[k].spec;
    s.kind = ContactKind::kPoint;
    s.frame = model::find_frame<R>(feet[k]);
    s.fz_min = T(3);
    s.fz_max = T(300);
    s.mu = T(0.6);
    contacts[k].axes = ContactAxes::kWorld;  // the foot site turns with the shank; the floor does not
    tasks[k].kind = TaskKind::kFramePosition;
    tasks[k].level = 1;
    tasks[k].frame = s.frame;
    tasks[k].active = false;
    tasks[k].kp_lin.setConstant(T(900));
    tasks[k].kd_lin.setConstant(T(60));
  }
  IdHqpStatus st = c.set_contacts(contacts, 4);
  if (st != IdHqpStatus::kOk) return st;
  for (int k = 0; k < 4; ++k) c.set_activation(k, T(1));
  Task<T>& base = tasks[static_cast<int>(QuadrupedTask::kBase)];
  base.kind = TaskKind::kFramePose;
  base.level = 2;
  base.frame = model::find_frame<R>("imu");
  base.kp_lin.setConstant(T(400));
  base.kd_lin.setConstant(T(40));
  base.kp_ang.setConstant(T(400));
  base.kd_ang.setConstant(T(40));
  Task<T>& posture = tasks[static_cast<int>(QuadrupedTask::kPosture)];
  posture.kind = TaskKind::kPosture;
  posture.level = 3;
  posture.kp_lin(0) = T(100);
  posture.kd_lin(0) = T(20);
  Task<T>& reg = tasks[static_cast<int>(QuadrupedTask::kRegularization)];
  reg.kind = TaskKind::kRegularization;
  reg.level = 4;
  return c.set_tasks(tasks, 7);
}

}  // namespace hqpctl::wbc::id_hqp
