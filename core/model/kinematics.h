#pragma once
// Forward kinematics and frame quantities (placement, velocity, Jacobian, J̇v).
//
// Coordinates (same as MuJoCo, so MuJoCo is an oracle without conversions):
//   q = [p_IB (3), quaternion w x y z (4), joints],
//   v = [linear velocity of the base origin in WORLD axes (3), angular velocity in BASE axes (3),
//        joint velocities].
// Frame Jacobian rows are [linear; angular]:
//   Ref::kWorldAligned  J v = [velocity of the frame origin; angular velocity], world axes
//                        (MuJoCo mj_jacSite: [jacp; jacr]).
//   Ref::kLocal         the same twist in the frame's own axes.
// Bias acceleration is J̇ v, the time derivative of (J v) at constant v, for the same J:
//   kWorldAligned: [classical acceleration of the frame origin; angular acceleration], world axes
//   kLocal:        the spatial acceleration in frame axes (d/dt of the local twist).
#include "core/model/data.h"
#include "core/model/status.h"

namespace hqpctl::model {

enum class Ref : std::uint8_t { kLocal = 0, kWorldAligned = 1 };

// ---- size-erased algorithms (compiled once per scalar in kinematics.cpp) ----

/// Placements of every node; with v != nullptr also twists and bias accelerations.
/// Quaternions are normalised (MuJoCo does the same); ~0 norm gives kBadQuaternion.
template <class T>
Status forward_kinematics(const ModelView<T>& m, const DataView<T>& d, const T* q, const T* v);

/// World placement of a frame (needs positions).
template <class T>
Status frame_placement(const ModelView<T>& m, const DataView<T>& d, int frame, Transform<T>* out);

/// Frame twist (needs velocities).
template <class T>
Status frame_velocity(const ModelView<T>& m, const DataView<T>& d, int frame, Ref ref, Motion<T>* out);

/// 6 x nv frame Jacobian into J (needs positions). Columns outside the frame's support are zeroed.
template <class T>
Status frame_jacobian(const ModelView<T>& m, const DataView<T>& d, int frame, Ref ref, const MatRef<T>& J);

/// J̇ v of the frame (needs velocities).
template <class T>
Status frame_bias_acceleration(const ModelView<T>& m, const DataView<T>& d, int frame, Ref ref, Motion<T>* out);

// ---- typed convenience wrappers ----

template <class T, class R>
Status forward_kinematics(const Model<T, R>& m, Data<T, R>& d, const typename Model<T, R>::ConfigVector& q) {
  return forward_kinematics<T>(m.view(), d.view(), q.data(), nullptr);
}
template <class T, class R>
Status forward_kinematics(const Model<T, R>& m, Data<T, R>& d, const typename Model<T, R>::ConfigVector& q,
                          const typename Model<T, R>::TangentVector& v) {
  return forward_kinematics<T>(m.view(), d.view(), q.data(), v.data());
}
template <class T, class R>
Status frame_placement(const Model<T, R>& m, Data<T, R>& d, int frame, Transform<T>& out) {
  return frame_placement<T>(m.view(), d.view(), frame, &out);
}
template <class T, class R>
Status frame_velocity(const Model<T, R>& m, Data<T, R>& d, int frame, Ref ref, Motion<T>& out) {
  return frame_velocity<T>(m.view(), d.view(), frame, ref, &out);
}
template <class T, class R, int Rows, int Opt, int MaxR, int MaxC>
Status frame_jacobian(const Model<T, R>& m, Data<T, R>& d, int frame, Ref ref,
                      Eigen::Matrix<T, Rows, R::kNv, Opt, MaxR, MaxC>& J) {
  static_assert(Rows == 6, "frame Jacobian is 6 x nv");
  static_assert(!(Opt & Eigen::RowMajor) || R::kNv == 1, "column-major storage expected");
  return frame_jacobian<T>(m.view(), d.view(), frame, ref, MatRef<T>{J.data(), 6, R::kNv, 6});
}
template <class T, class R>
Status frame_bias_acceleration(const Model<T, R>& m, Data<T, R>& d, int frame, Ref ref, Motion<T>& out) {
  return frame_bias_acceleration<T>(m.view(), d.view(), frame, ref, &out);
}

}  // namespace hqpctl::model
