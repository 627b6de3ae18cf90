#include "core/model/centroidal.h"

#include "core/model/dynamics.h"

namespace hqpctl::model {

template <class T>
Status center_of_mass(const ModelView<T>& m, const DataView<T>& d) {
  if (!(*d.stages & kStagePositions)) return Status::kNotComputed;
  Vec3<T> s = Vec3<T>::Zero();
  for (int i = 0; i < m.nb; ++i) s += m.nodes[i].I.m * d.nodes[i].oMi.act_point(m.nodes[i].I.c);
  const Vec3<T> c = m.mass > T(0) ? Vec3<T>(s / m.mass) : Vec3<T>::Zero();
  d.com[0] = c.x();
  d.com[1] = c.y();
  d.com[2] = c.z();
  return Status::kOk;
}

template <class T>
Status centroidal_map(const ModelView<T>& m, const DataView<T>& d) {
  Status st = center_of_mass(m, d);
  if (st != Status::kOk) return st;
  st = composite_inertias(m, d);
  if (st != Status::kOk) return st;
  const Vec3<T> G(d.com[0], d.com[1], d.com[2]);
  MatRef<T> A{d.Ag, 6, m.nv, 6};
  A.set_zero();
  // Column of a unit rotation rate about world axis a through point o, moving a subtree with
  // mass ms, com cs and rotational inertia Iw (about cs, world axes):
  //   l = ms a x (cs - o),  k_G = Iw a + (cs - G) x l.
  auto put = [&](int col, const Vec3<T>& l, const Vec3<T>& k) {
    T* c = A.data + col * A.ld;
    c[0] = l.x();
    c[1] = l.y();
    c[2] = l.z();
    c[3] = k.x();
    c[4] = k.y();
    c[5] = k.z();
  };
  for (int i = 0; i < m.nb; ++i) {
    const NodeParams<T>& n = m.nodes[i];
    if (n.joint == JointType::kFixed) continue;
    const NodeState<T>& s = d.nodes[i];
    const T ms = s.Yc.m;
    const Vec3<T> cs = s.oMi.act_point(s.Yc.c);
    const Vec3<T> o = s.oMi.p;
    const Mat3<T> Iw = s.oMi.R * s.Yc.Ic * s.oMi.R.transpose();
    switch (n.joint) {
      case JointType::kRevolute: {
        const Vec3<T> a = s.oMi.R * n.axis;
        const Vec3<T> l = ms * a.cross(cs - o);
        put(n.iv, l, Iw * a + (cs - G).cross(l));
        break;
      }
      case JointType::kPrismatic: {
        const Vec3<T> l = ms * (s.oMi.R * n.axis);
        put(n.iv, l, (cs - G).cross(l));
        break;
      }
      case JointType::kFree:
        for (int k = 0; k < 3; ++k) {
          const Vec3<T> l = ms * Vec3<T>::Unit(k);
          put(n.iv + k, l, (cs - G).cross(l));
          const Vec3<T> a = s.oMi.R.col(k);
          const Vec3<T> lw = ms * a.cross(cs - o);
          put(n.iv + 3 + k, lw, Iw * a + (cs - G).cross(lw));
        }
        break;
      case JointType::kFixed:
        break;
    }
  }
  const T inv = m.mass > T(0) ? T(1) / m.mass : T(0);
  for (int c = 0; c < m.nv; ++c)
    for (int r = 0; r < 3; ++r) d.Jcom[r + 3 * c] = A(r, c) * inv;
  return Status::kOk;
}

template <class T>
Status centroidal_bias(const ModelView<T>& m, const DataView<T>& d, Vec6<T>* out) {
  if (!(*d.stages & kStageVelocities)) return Status::kNotComputed;
  const Status st = center_of_mass(m, d);
  if (st != Status::kOk) return st;
  // Newton-Euler at v̇ = 0 without gravity: each node's momentum rate I a + v x* I v, summed
  // into the roots = total momentum rate about the world origin; then shift to the CoM
  // (k_G = k_O - c x l, and d/dt(c) x l = 0 since l = m dc/dt).
  for (int i = 0; i < m.nb; ++i) {
    NodeState<T>& s = d.nodes[i];
    const Inertia<T>& I = m.nodes[i].I;
    s.f = I * s.a;
    s.f += cross_force(s.v, I * s.v);
  }
  Force<T> total = Force<T>::Zero();
  for (int i = m.nb - 1; i >= 0; --i) {
    const NodeState<T>& s = d.nodes[i];
    const int p = m.nodes[i].parent;
    if (p >= 0) {
      d.nodes[p].f += s.pMi.act(s.f);
    } else {
      total += s.oMi.act(s.f);
    }
  }
  const Vec3<T> G(d.com[0], d.com[1], d.com[2]);
  out->template head<3>() = total.lin;
  out->template tail<3>() = total.ang - G.cross(total.lin);
  return Status::kOk;
}

template Status center_of_mass<float>(const ModelView<float>&, const DataView<float>&);
template Status center_of_mass<double>(const ModelView<double>&, const DataView<double>&);
template Status centroidal_map<float>(const ModelView<float>&, const DataView<float>&);
template Status centroidal_map<double>(const ModelView<double>&, const DataView<double>&);

}  // namespace hqpctl::model

namespace hqpctl::model {
template Status centroidal_bias<float>(const ModelView<float>&, const DataView<float>&, Vec6<float>*);
template Status centroidal_bias<double>(const ModelView<double>&, const DataView<double>&, Vec6<double>*);
}  // namespace hqpctl::model
