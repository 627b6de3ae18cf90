#pragma once
// Joint-space dynamics in MuJoCo's coordinates (see kinematics.h):
//   M(q) qdd + h(q, v) = tau (+ J^T f_contact - damping v, which are the caller's business).
// M includes armature; h = Coriolis + centrifugal + gravity (MuJoCo qfrc_bias).
// For a free joint, tau[0:3] is a force in world axes, tau[3:6] a torque in base axes
// (the power-conjugate of v), exactly like MuJoCo's qfrc_*.
//
// Prerequisites: forward_kinematics(q) for crba/gravity; forward_kinematics(q, v) for
// nonlinear_effects and aba. All are O(n) or O(n d) (d = tree depth), no iterations.
#include "core/model/data.h"
#include "core/model/status.h"

namespace hqpctl::model {

/// Composite (subtree) inertias Yc in node coordinates (used by crba and centroidal_map).
template <class T>
Status composite_inertias(const ModelView<T>& m, const DataView<T>& d);

/// Composite-rigid-body algorithm: d.M (full symmetric matrix).
template <class T>
Status crba(const ModelView<T>& m, const DataView<T>& d);

/// Recursive Newton-Euler with qdd = 0: d.h = C(q, v) v + g(q).
template <class T>
Status nonlinear_effects(const ModelView<T>& m, const DataView<T>& d);

/// Gravity torques only: d.g = g(q).
template <class T>
Status gravity(const ModelView<T>& m, const DataView<T>& d);

/// Articulated-body algorithm: d.qdd = M^-1 (tau - h). No damping, no contacts.
/// kSingular if an articulated inertia is not positive definite (e.g. zero-mass subtree).
template <class T>
Status aba(const ModelView<T>& m, const DataView<T>& d, const T* tau);

template <class T, class R>
Status crba(const Model<T, R>& m, Data<T, R>& d) {
  return crba<T>(m.view(), d.view());
}
template <class T, class R>
Status nonlinear_effects(const Model<T, R>& m, Data<T, R>& d) {
  return nonlinear_effects<T>(m.view(), d.view());
}
template <class T, class R>
Status gravity(const Model<T, R>& m, Data<T, R>& d) {
  return gravity<T>(m.view(), d.view());
}
template <class T, class R>
Status aba(const Model<T, R>& m, Data<T, R>& d, const typename Model<T, R>::TangentVector& tau) {
  return aba<T>(m.view(), d.view(), tau.data());
}

}  // namespace hqpctl::model
