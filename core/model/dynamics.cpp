#include "core/model/dynamics.h"

#include <Eigen/Cholesky>
#include <cmath>

namespace hqpctl::model {

namespace {

/// Motion subspace of a 1-dof joint in node coordinates.
template <class T>
Motion<T> subspace(const NodeParams<T>& n) {
  if (n.joint == JointType::kPrismatic) return {n.axis, Vec3<T>::Zero()};
  return {Vec3<T>::Zero(), n.axis};
}

}  // namespace

template <class T>
Status composite_inertias(const ModelView<T>& m, const DataView<T>& d) {
  if (!(*d.stages & kStagePositions)) return Status::kNotComputed;
  for (int i = 0; i < m.nb; ++i) d.nodes[i].Yc = m.nodes[i].I;
  for (int i = m.nb - 1; i >= 0; --i) {
    const int p = m.nodes[i].parent;
    if (p >= 0) d.nodes[p].Yc += d.nodes[i].Yc.transformed(d.nodes[i].pMi);
  }
  *d.stages = static_cast<std::uint8_t>(*d.stages | kStageComposites);
  return Status::kOk;
}

template <class T>
Status crba(const ModelView<T>& m, const DataView<T>& d) {
  const Status st = composite_inertias(m, d);
  if (st != Status::kOk) return st;
  const int nv = m.nv;
  MatRef<T> M{d.M, nv, nv, nv};
  M.set_zero();
  for (int i = m.nb - 1; i >= 0; --i) {
    const NodeParams<T>& n = m.nodes[i];
    const NodeState<T>& s = d.nodes[i];
    if (n.joint == JointType::kFree) {
      // Root block in local coordinates (S = identity): the composite inertia itself.
      const Mat6<T> I = s.Yc.matrix();
      for (int c = 0; c < 6; ++c)
        for (int r = 0; r < 6; ++r) M(n.iv + r, n.iv + c) = I(r, c);
      continue;
    }
    if (n.joint == JointType::kFixed) continue;
    const Motion<T> S = subspace(n);
    Force<T> F = s.Yc * S;
    M(n.iv, n.iv) = F.dot(S);
    for (int j = i; m.nodes[j].parent >= 0;) {
      F = d.nodes[j].pMi.act(F);
      j = m.nodes[j].parent;
      const NodeParams<T>& nj = m.nodes[j];
      if (nj.joint == JointType::kFree) {
        const Vec6<T> Fv = F.vec();
        for (int k = 0; k < 6; ++k) {
          M(nj.iv + k, n.iv) = Fv[k];
          M(n.iv, nj.iv + k) = Fv[k];
        }
      } else if (nj.joint != JointType::kFixed) {
        const T x = F.dot(subspace(nj));
        M(nj.iv, n.iv) = x;
        M(n.iv, nj.iv) = x;
      }
    }
  }
  // Free joints: local coordinates [R^T v_world; omega] -> MuJoCo's [v_world; omega]:
  // M_mj = P^T M P with P = blockdiag(R^T, I): rows (iv..iv+2) <- R * rows, cols <- cols * R^T.
  for (int i = 0; i < m.nb; ++i) {
    const NodeParams<T>& n = m.nodes[i];
    if (n.joint != JointType::kFree) continue;
    const Mat3<T>& R = d.nodes[i].oMi.R;
    for (int c = 0; c < nv; ++c) {
      const Vec3<T> x(M(n.iv, c), M(n.iv + 1, c), M(n.iv + 2, c));
      const Vec3<T> y = R * x;
      M(n.iv, c) = y.x();
      M(n.iv + 1, c) = y.y();
      M(n.iv + 2, c) = y.z();
    }
    for (int r = 0; r < nv; ++r) {
      const Vec3<T> x(M(r, n.iv), M(r, n.iv + 1), M(r, n.iv + 2));
      const Vec3<T> y = R * x;
      M(r, n.iv) = y.x();
      M(r, n.iv + 1) = y.y();
      M(r, n.iv + 2) = y.z();
    }
  }
  for (int k = 0; k < nv; ++k) M(k, k) += m.armature[k];
  return Status::kOk;
}

namespace {

/// Backward pass of RNEA: joint forces from the node forces in d.nodes[].f.
template <class T>
void rnea_backward(const ModelView<T>& m, const DataView<T>& d, T* out) {
  for (int i = m.nb - 1; i >= 0; --i) {
    const NodeParams<T>& n = m.nodes[i];
    NodeState<T>& s = d.nodes[i];
    switch (n.joint) {
      case JointType::kFree: {
        const Vec3<T> fw = s.oMi.R * s.f.lin;  // world-axes force: conjugate of v_world
        out[n.iv] = fw.x();
        out[n.iv + 1] = fw.y();
        out[n.iv + 2] = fw.z();
        out[n.iv + 3] = s.f.ang.x();
        out[n.iv + 4] = s.f.ang.y();
        out[n.iv + 5] = s.f.ang.z();
        break;
      }
      case JointType::kRevolute:
        out[n.iv] = n.axis.dot(s.f.ang);
        break;
      case JointType::kPrismatic:
        out[n.iv] = n.axis.dot(s.f.lin);
        break;
      case JointType::kFixed:
        break;
    }
    if (n.parent >= 0) d.nodes[n.parent].f += s.pMi.act(s.f);
  }
}

}  // namespace

template <class T>
Status nonlinear_effects(const ModelView<T>& m, const DataView<T>& d) {
  if (!(*d.stages & kStageVelocities)) return Status::kNotComputed;
  for (int i = 0; i < m.nb; ++i) {
    NodeState<T>& s = d.nodes[i];
    const Inertia<T>& I = m.nodes[i].I;
    // Gravity as a fictitious upward acceleration of the world, seen in node axes.
    Motion<T> a = s.a;
    a.lin.noalias() -= s.oMi.R.transpose() * m.gravity;
    s.f = I * a;
    s.f += cross_force(s.v, I * s.v);
  }
  rnea_backward(m, d, d.h);
  return Status::kOk;
}

template <class T>
Status gravity(const ModelView<T>& m, const DataView<T>& d) {
  if (!(*d.stages & kStagePositions)) return Status::kNotComputed;
  for (int i = 0; i < m.nb; ++i) {
    NodeState<T>& s = d.nodes[i];
    const Inertia<T>& I = m.nodes[i].I;
    s.f.lin.noalias() = -I.m * (s.oMi.R.transpose() * m.gravity);
    s.f.ang = I.c.cross(s.f.lin);
  }
  rnea_backward(m, d, d.g);
  return Status::kOk;
}

template <class T>
Status aba(const ModelView<T>& m, const DataView<T>& d, const T* tau) {
  if (!(*d.stages & kStageVelocities)) return Status::kNotComputed;
  for (int k = 0; k < m.nv; ++k)
    if (!std::isfinite(tau[k])) return Status::kNonFinite;
  for (int i = 0; i < m.nb; ++i) {
    NodeState<T>& s = d.nodes[i];
    const Inertia<T>& I = m.nodes[i].I;
    s.IA = I.matrix();
    s.pA = cross_force(s.v, I * s.v);
  }
  // Velocity-product acceleration c_i = a_i - X a_parent (zero for a free root in local coords).
  auto joint_bias = [&](int i) -> Motion<T> {
    const NodeParams<T>& n = m.nodes[i];
    if (n.parent < 0) return Motion<T>::Zero();
    return d.nodes[i].a - d.nodes[i].pMi.act_inv(d.nodes[n.parent].a);
  };
  for (int i = m.nb - 1; i >= 0; --i) {
    const NodeParams<T>& n = m.nodes[i];
    NodeState<T>& s = d.nodes[i];
    if (n.joint == JointType::kFree) continue;  // top-level: solved in the forward pass
    const Motion<T> c = joint_bias(i);
    Mat6<T> Ia = s.IA;
    Vec6<T> pa = s.pA.vec();
    if (n.joint != JointType::kFixed) {
      const Vec6<T> S = subspace(n).vec();
      s.U.noalias() = s.IA * S;
      const T D = S.dot(s.U) + m.armature[n.iv];
      if (!(D > T(0)) || !std::isfinite(D)) return Status::kSingular;
      s.Dinv = T(1) / D;
      s.u = tau[n.iv] - S.dot(pa);
      Ia.noalias() -= (s.Dinv * s.U) * s.U.transpose();
      pa += s.U * (s.Dinv * s.u);
    }
    if (n.parent < 0) continue;
    pa.noalias() += Ia * c.vec();
    const Mat6<T> X = s.pMi.motion_matrix_inv();
    NodeState<T>& p = d.nodes[n.parent];
    p.IA.noalias() += X.transpose().lazyProduct(Ia.lazyProduct(X));
    p.pA += s.pMi.act(Force<T>::From(pa));
  }
  const Motion<T> a_world{-m.gravity, Vec3<T>::Zero()};
  for (int i = 0; i < m.nb; ++i) {
    const NodeParams<T>& n = m.nodes[i];
    NodeState<T>& s = d.nodes[i];
    const Motion<T> ap = s.pMi.act_inv(n.parent < 0 ? a_world : d.nodes[n.parent].acc) + joint_bias(i);
    switch (n.joint) {
      case JointType::kFree: {
        const Mat3<T>& R = s.oMi.R;
        Vec6<T> rhs;
        rhs.template head<3>().noalias() = R.transpose() * Vec3<T>(tau[n.iv], tau[n.iv + 1], tau[n.iv + 2]);
        rhs.template tail<3>() = Vec3<T>(tau[n.iv + 3], tau[n.iv + 4], tau[n.iv + 5]);
        rhs -= s.pA.vec();
        const Eigen::LLT<Mat6<T>> llt(s.IA);
        if (llt.info() != Eigen::Success) return Status::kSingular;
        s.acc = Motion<T>::From(llt.solve(rhs));
        // Local qdd = acc - ap; MuJoCo's linear part: d/dt v_world = R (d/dt v_local + omega x v_local).
        const Motion<T> ql = s.acc - ap;
        const Vec3<T> lin = R * (ql.lin + s.v.ang.cross(s.v.lin));
        d.qdd[n.iv] = lin.x();
        d.qdd[n.iv + 1] = lin.y();
        d.qdd[n.iv + 2] = lin.z();
        d.qdd[n.iv + 3] = ql.ang.x();
        d.qdd[n.iv + 4] = ql.ang.y();
        d.qdd[n.iv + 5] = ql.ang.z();
        break;
      }
      case JointType::kRevolute:
      case JointType::kPrismatic: {
        const Vec6<T> S = subspace(n).vec();
        const T qdd = s.Dinv * (s.u - s.U.dot(ap.vec()));
        d.qdd[n.iv] = qdd;
        s.acc = ap + Motion<T>::From(S * qdd);
        break;
      }
      case JointType::kFixed:
        s.acc = ap;
        break;
    }
  }
  return Status::kOk;
}

#define HQPCTL_MODEL_INSTANTIATE(T)                                               \
  template Status composite_inertias<T>(const ModelView<T>&, const DataView<T>&); \
  template Status crba<T>(const ModelView<T>&, const DataView<T>&);               \
  template Status nonlinear_effects<T>(const ModelView<T>&, const DataView<T>&);  \
  template Status gravity<T>(const ModelView<T>&, const DataView<T>&);            \
  template Status aba<T>(const ModelView<T>&, const DataView<T>&, const T*);
HQPCTL_MODEL_INSTANTIATE(float)
HQPCTL_MODEL_INSTANTIATE(double)
#undef HQPCTL_MODEL_INSTANTIATE

}  // namespace hqpctl::model
