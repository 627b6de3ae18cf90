#pragma once
// Centre of mass, its Jacobian and the centroidal momentum matrix (Orin & Goswami):
//   [linear momentum; angular momentum about the CoM] (world axes) = Ag(q) v,
//   CoM velocity = Jcom(q) v = Ag.topRows(3) v / mass.
// Prerequisite: forward_kinematics(q).
#include "core/model/data.h"
#include "core/model/status.h"

namespace hqpctl::model {

/// d.com only.
template <class T>
Status center_of_mass(const ModelView<T>& m, const DataView<T>& d);

/// d.com, d.Jcom and d.Ag (also refreshes the composite inertias).
template <class T>
Status centroidal_map(const ModelView<T>& m, const DataView<T>& d);

/// Centroidal bias "Ȧg v": rate of [linear momentum; angular momentum about the CoM] at
/// v̇ = 0, no gravity (world axes). Its linear part / mass is the CoM bias acceleration J̇com v.
/// Needs forward_kinematics(q, v); uses d.nodes[].f as scratch (like nonlinear_effects).
template <class T>
Status centroidal_bias(const ModelView<T>& m, const DataView<T>& d, Vec6<T>* out);

template <class T, class R>
Status center_of_mass(const Model<T, R>& m, Data<T, R>& d) {
  return center_of_mass<T>(m.view(), d.view());
}
template <class T, class R>
Status centroidal_map(const Model<T, R>& m, Data<T, R>& d) {
  return centroidal_map<T>(m.view(), d.view());
}
template <class T, class R>
Status centroidal_bias(const Model<T, R>& m, Data<T, R>& d, Vec6<T>& out) {
  return centroidal_bias<T>(m.view(), d.view(), &out);
}

}  // namespace hqpctl::model
