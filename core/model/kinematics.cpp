#include "core/model/kinematics.h"

#include <cmath>

namespace hqpctl::model {

namespace {

template <class T>
bool finite(const T* x, int n) {
  for (int i = 0; i < n; ++i)
    if (!std::isfinite(x[i])) return false;
  return true;
}

}  // namespace

template <class T>
Status forward_kinematics(const ModelView<T>& m, const DataView<T>& d, const T* q, const T* v) {
  *d.stages = 0;
  if (!finite(q, m.nq) || (v != nullptr && !finite(v, m.nv))) return Status::kNonFinite;
  for (int i = 0; i < m.nb; ++i) {
    const NodeParams<T>& n = m.nodes[i];
    NodeState<T>& s = d.nodes[i];
    switch (n.joint) {
      case JointType::kFree: {
        const T* qq = q + n.iq;
        const T nrm = std::sqrt(qq[3] * qq[3] + qq[4] * qq[4] + qq[5] * qq[5] + qq[6] * qq[6]);
        // Why 1e-6 and not 0: a quaternion that small carries no orientation worth trusting.
        if (!(nrm > T(1e-6))) return Status::kBadQuaternion;
        const T inv = T(1) / nrm;
        s.pMi.R = quat_to_matrix<T>(qq[3] * inv, qq[4] * inv, qq[5] * inv, qq[6] * inv);
        // MuJoCo: a free joint sets the world placement directly (body pos/quat only seed qpos0).
        s.pMi.p = Vec3<T>(qq[0], qq[1], qq[2]);
        break;
      }
      case JointType::kRevolute:
        s.pMi.R.noalias() = n.X0.R.lazyProduct(axis_angle<T>(n.axis, q[n.iq]));
        s.pMi.p = n.X0.p;
        break;
      case JointType::kPrismatic:
        s.pMi.R = n.X0.R;
        s.pMi.p.noalias() = n.X0.R * n.axis;
        s.pMi.p = n.X0.p + s.pMi.p * q[n.iq];
        break;
      case JointType::kFixed:
        s.pMi = n.X0;
        break;
    }
    if (n.parent < 0) {
      s.oMi = s.pMi;
    } else {
      s.oMi = d.nodes[n.parent].oMi * s.pMi;
    }
    if (v == nullptr) continue;
    // Twist and bias acceleration (qdd = 0), node coordinates.
    Motion<T> vp = Motion<T>::Zero();
    Motion<T> ap = Motion<T>::Zero();
    if (n.parent >= 0) {
      vp = s.pMi.act_inv(d.nodes[n.parent].v);
      ap = s.pMi.act_inv(d.nodes[n.parent].a);
    }
    switch (n.joint) {
      case JointType::kFree: {
        // v_local = [R^T v_world; omega_body]; d/dt v_local at qdd = 0 is [-omega x v_lin; 0].
        // (The parent of a free joint is the world: MuJoCo requires top-level free joints.)
        const T* vv = v + n.iv;
        const Vec3<T> vw(vv[0], vv[1], vv[2]);
        s.v.lin.noalias() = s.oMi.R.transpose() * vw;
        s.v.ang = Vec3<T>(vv[3], vv[4], vv[5]);
        s.a.lin = -s.v.ang.cross(s.v.lin);
        s.a.ang.setZero();
        break;
      }
      case JointType::kRevolute: {
        const Vec3<T> w = n.axis * v[n.iv];
        s.v = vp;
        s.v.ang += w;
        s.a = ap;
        s.a.lin += s.v.lin.cross(w);
        s.a.ang += s.v.ang.cross(w);
        break;
      }
      case JointType::kPrismatic: {
        const Vec3<T> u = n.axis * v[n.iv];
        s.v = vp;
        s.v.lin += u;
        s.a = ap;
        s.a.lin += s.v.ang.cross(u);
        break;
      }
      case JointType::kFixed:
        s.v = vp;
        s.a = ap;
        break;
    }
  }
  *d.stages = static_cast<std::uint8_t>(v == nullptr ? kStagePositions : (kStagePositions | kStageVelocities));
  return Status::kOk;
}

template <class T>
Status frame_placement(const ModelView<T>& m, const DataView<T>& d, int frame, Transform<T>* out) {
  if (frame < 0 || frame >= m.nf) return Status::kBadIndex;
  if (!(*d.stages & kStagePositions)) return Status::kNotComputed;
  const FrameParams<T>& f = m.frames[frame];
  *out = d.nodes[f.node].oMi * f.X;
  return Status::kOk;
}

template <class T>
Status frame_velocity(const ModelView<T>& m, const DataView<T>& d, int frame, Ref ref, Motion<T>* out) {
  if (frame < 0 || frame >= m.nf) return Status::kBadIndex;
  if (!(*d.stages & kStageVelocities)) return Status::kNotComputed;
  const FrameParams<T>& f = m.frames[frame];
  const Motion<T> vf = f.X.act_inv(d.nodes[f.node].v);
  if (ref == Ref::kLocal) {
    *out = vf;
  } else {
    const Mat3<T> R = d.nodes[f.node].oMi.R * f.X.R;
    out->lin.noalias() = R * vf.lin;
    out->ang.noalias() = R * vf.ang;
  }
  return Status::kOk;
}

template <class T>
Status frame_jacobian(const ModelView<T>& m, const DataView<T>& d, int frame, Ref ref, const MatRef<T>& J) {
  if (frame < 0 || frame >= m.nf) return Status::kBadIndex;
  if (!(*d.stages & kStagePositions)) return Status::kNotComputed;
  const FrameParams<T>& f = m.frames[frame];
  const Transform<T> oMf = d.nodes[f.node].oMi * f.X;
  J.set_zero();
  // World-aligned columns first: each ancestor joint moves the frame origin.
  for (int j = f.node; j >= 0; j = m.nodes[j].parent) {
    const NodeParams<T>& n = m.nodes[j];
    const NodeState<T>& s = d.nodes[j];
    switch (n.joint) {
      case JointType::kRevolute: {
        const Vec3<T> a = s.oMi.R * n.axis;
        const Vec3<T> l = a.cross(oMf.p - s.oMi.p);
        T* c = J.data + n.iv * J.ld;
        c[0] = l.x();
        c[1] = l.y();
        c[2] = l.z();
        c[3] = a.x();
        c[4] = a.y();
        c[5] = a.z();
        break;
      }
      case JointType::kPrismatic: {
        const Vec3<T> a = s.oMi.R * n.axis;
        T* c = J.data + n.iv * J.ld;
        c[0] = a.x();
        c[1] = a.y();
        c[2] = a.z();
        break;
      }
      case JointType::kFree: {
        const Vec3<T> r = oMf.p - s.oMi.p;
        for (int k = 0; k < 3; ++k) {
          T* c = J.data + (n.iv + k) * J.ld;
          c[k] = T(1);
          T* cw = J.data + (n.iv + 3 + k) * J.ld;
          const Vec3<T> a = s.oMi.R.col(k);
          const Vec3<T> l = a.cross(r);
          cw[0] = l.x();
          cw[1] = l.y();
          cw[2] = l.z();
          cw[3] = a.x();
          cw[4] = a.y();
          cw[5] = a.z();
        }
        break;
      }
      case JointType::kFixed:
        break;
    }
  }
  if (ref == Ref::kLocal) {
    const Mat3<T> Rt = oMf.R.transpose();
    for (int j = f.node; j >= 0; j = m.nodes[j].parent) {
      const NodeParams<T>& n = m.nodes[j];
      const int nd = n.joint == JointType::kFree ? 6 : (n.joint == JointType::kFixed ? 0 : 1);
      for (int k = 0; k < nd; ++k) {
        T* c = J.data + (n.iv + k) * J.ld;
        const Vec3<T> l = Rt * Vec3<T>(c[0], c[1], c[2]);
        const Vec3<T> a = Rt * Vec3<T>(c[3], c[4], c[5]);
        c[0] = l.x();
        c[1] = l.y();
        c[2] = l.z();
        c[3] = a.x();
        c[4] = a.y();
        c[5] = a.z();
      }
    }
  }
  return Status::kOk;
}

template <class T>
Status frame_bias_acceleration(const ModelView<T>& m, const DataView<T>& d, int frame, Ref ref, Motion<T>* out) {
  if (frame < 0 || frame >= m.nf) return Status::kBadIndex;
  if (!(*d.stages & kStageVelocities)) return Status::kNotComputed;
  const FrameParams<T>& f = m.frames[frame];
  const NodeState<T>& s = d.nodes[f.node];
  const Motion<T> af = f.X.act_inv(s.a);
  if (ref == Ref::kLocal) {
    *out = af;
    return Status::kOk;
  }
  const Motion<T> vf = f.X.act_inv(s.v);
  const Mat3<T> R = s.oMi.R * f.X.R;
  // Classical acceleration of the origin = spatial linear part + omega x v.
  out->lin.noalias() = R * (af.lin + vf.ang.cross(vf.lin));
  out->ang.noalias() = R * af.ang;
  return Status::kOk;
}

#define HQPCTL_MODEL_INSTANTIATE(T)                                                                       \
  template Status forward_kinematics<T>(const ModelView<T>&, const DataView<T>&, const T*, const T*);     \
  template Status frame_placement<T>(const ModelView<T>&, const DataView<T>&, int, Transform<T>*);        \
  template Status frame_velocity<T>(const ModelView<T>&, const DataView<T>&, int, Ref, Motion<T>*);       \
  template Status frame_jacobian<T>(const ModelView<T>&, const DataView<T>&, int, Ref, const MatRef<T>&); \
  template Status frame_bias_acceleration<T>(const ModelView<T>&, const DataView<T>&, int, Ref, Motion<T>*);
HQPCTL_MODEL_INSTANTIATE(float)
HQPCTL_MODEL_INSTANTIATE(double)
#undef HQPCTL_MODEL_INSTANTIATE

}  // namespace hqpctl::model
