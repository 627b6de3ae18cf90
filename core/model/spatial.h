#pragma once
// Spatial algebra on Eigen fixed-size types, float or double.
//
// Ordering convention (everywhere in core/model): 6D vectors are [linear; angular], for motion
// (v = [v_O; omega], v_O the velocity of the point at the frame origin) and for force
// (f = [force; moment about the frame origin]). Same order as the rows of every Jacobian.
//
// A Transform aMb = (R, p) is the placement of frame b in frame a: x_a = R x_b + p.
#include <Eigen/Core>
#include <Eigen/Geometry>  // cross()
#include <cmath>

namespace hqpctl::model {

template <class T>
using Vec3 = Eigen::Matrix<T, 3, 1>;
template <class T>
using Mat3 = Eigen::Matrix<T, 3, 3>;
template <class T>
using Vec6 = Eigen::Matrix<T, 6, 1>;
template <class T>
using Mat6 = Eigen::Matrix<T, 6, 6>;

/// Skew-symmetric matrix: skew(a) * b == a.cross(b).
template <class T>
inline Mat3<T> skew(const Vec3<T>& a) {
  Mat3<T> s;
  s << T(0), -a.z(), a.y(), a.z(), T(0), -a.x(), -a.y(), a.x(), T(0);
  return s;
}

/// A 6D motion vector (twist or spatial acceleration), [linear; angular].
template <class T>
struct Motion {
  Vec3<T> lin;
  Vec3<T> ang;
  static Motion Zero() { return {Vec3<T>::Zero(), Vec3<T>::Zero()}; }
  Motion operator+(const Motion& o) const { return {lin + o.lin, ang + o.ang}; }
  Motion operator-(const Motion& o) const { return {lin - o.lin, ang - o.ang}; }
  Motion& operator+=(const Motion& o) {
    lin += o.lin;
    ang += o.ang;
    return *this;
  }
  Vec6<T> vec() const {
    Vec6<T> r;
    r << lin, ang;
    return r;
  }
  static Motion From(const Vec6<T>& x) { return {x.template head<3>(), x.template tail<3>()}; }
  /// Motion cross product (this x m), "crm".
  Motion cross(const Motion& m) const { return {ang.cross(m.lin) + lin.cross(m.ang), ang.cross(m.ang)}; }
};

/// A 6D force vector (wrench), [force; moment about the frame origin].
template <class T>
struct Force {
  Vec3<T> lin;
  Vec3<T> ang;
  static Force Zero() { return {Vec3<T>::Zero(), Vec3<T>::Zero()}; }
  Force operator+(const Force& o) const { return {lin + o.lin, ang + o.ang}; }
  Force& operator+=(const Force& o) {
    lin += o.lin;
    ang += o.ang;
    return *this;
  }
  Force& operator-=(const Force& o) {
    lin -= o.lin;
    ang -= o.ang;
    return *this;
  }
  Vec6<T> vec() const {
    Vec6<T> r;
    r << lin, ang;
    return r;
  }
  static Force From(const Vec6<T>& x) { return {x.template head<3>(), x.template tail<3>()}; }
  /// Power pairing <m, f>.
  T dot(const Motion<T>& m) const { return lin.dot(m.lin) + ang.dot(m.ang); }
};

/// Force cross product (v x* f), "crf".
template <class T>
inline Force<T> cross_force(const Motion<T>& v, const Force<T>& f) {
  return {v.ang.cross(f.lin), v.ang.cross(f.ang) + v.lin.cross(f.lin)};
}

/// Rigid transform aMb (rotation R, translation p).
template <class T>
struct Transform {
  Mat3<T> R;
  Vec3<T> p;
  static Transform Identity() { return {Mat3<T>::Identity(), Vec3<T>::Zero()}; }
  /// aMc = aMb * bMc
  Transform operator*(const Transform& o) const {
    Transform r;
    r.R.noalias() = R.lazyProduct(o.R);
    r.p.noalias() = R.lazyProduct(o.p);
    r.p += p;
    return r;
  }
  Transform inverse() const { return {R.transpose(), -(R.transpose() * p)}; }
  Vec3<T> act_point(const Vec3<T>& x) const { return R * x + p; }
  /// Motion in b coordinates -> a coordinates.
  Motion<T> act(const Motion<T>& m) const {
    Motion<T> r;
    r.ang.noalias() = R * m.ang;
    r.lin.noalias() = R * m.lin;
    r.lin += p.cross(r.ang);
    return r;
  }
  /// Motion in a coordinates -> b coordinates.
  Motion<T> act_inv(const Motion<T>& m) const {
    Motion<T> r;
    r.ang.noalias() = R.transpose() * m.ang;
    r.lin.noalias() = R.transpose() * (m.lin - p.cross(m.ang));
    return r;
  }
  /// Force in b coordinates -> a coordinates.
  Force<T> act(const Force<T>& f) const {
    Force<T> r;
    r.lin.noalias() = R * f.lin;
    r.ang.noalias() = R * f.ang;
    r.ang += p.cross(r.lin);
    return r;
  }
  /// Force in a coordinates -> b coordinates.
  Force<T> act_inv(const Force<T>& f) const {
    Force<T> r;
    r.lin.noalias() = R.transpose() * f.lin;
    r.ang.noalias() = R.transpose() * (f.ang - p.cross(f.lin));
    return r;
  }
  /// 6x6 matrix of act_inv on motions (a -> b): X = [R^T, -R^T skew(p); 0, R^T].
  Mat6<T> motion_matrix_inv() const {
    Mat6<T> X;
    const Mat3<T> Rt = R.transpose();
    X.template topLeftCorner<3, 3>() = Rt;
    X.template topRightCorner<3, 3>().noalias() = -Rt * skew(p);
    X.template bottomLeftCorner<3, 3>().setZero();
    X.template bottomRightCorner<3, 3>() = Rt;
    return X;
  }
};

/// Rigid-body spatial inertia in "com form": mass m, centre of mass c and rotational inertia
/// Ic about the com, both in the body's coordinates. 10 numbers instead of a 6x6 matrix:
/// composing and transforming stay 3x3 work (CRBA and the centroidal terms use this).
template <class T>
struct Inertia {
  T m;
  Vec3<T> c;
  Mat3<T> Ic;
  static Inertia Zero() { return {T(0), Vec3<T>::Zero(), Mat3<T>::Zero()}; }
  /// Momentum of the body moving with twist v: l = m (v_O + w x c), k_O = Ic w + c x l.
  Force<T> operator*(const Motion<T>& v) const {
    Force<T> f;
    f.lin = m * (v.lin + v.ang.cross(c));
    f.ang.noalias() = Ic * v.ang;
    f.ang += c.cross(f.lin);
    return f;
  }
  /// Same inertia expressed in the parent frame a (this is in b; aMb given).
  Inertia transformed(const Transform<T>& aMb) const {
    Inertia r;
    r.m = m;
    r.c.noalias() = aMb.R * c;
    r.c += aMb.p;
    r.Ic.noalias() = aMb.R.lazyProduct(Ic).lazyProduct(aMb.R.transpose());
    return r;
  }
  /// Sum of two inertias expressed in the same frame (parallel-axis theorem).
  Inertia& operator+=(const Inertia& o) {
    const T mt = m + o.m;
    if (!(mt > T(0))) return *this;
    const Vec3<T> cn = (m * c + o.m * o.c) / mt;
    const Vec3<T> d1 = c - cn;
    const Vec3<T> d2 = o.c - cn;
    Ic += o.Ic;
    Ic += m * (Mat3<T>::Identity() * d1.squaredNorm() - d1 * d1.transpose());
    Ic += o.m * (Mat3<T>::Identity() * d2.squaredNorm() - d2 * d2.transpose());
    m = mt;
    c = cn;
    return *this;
  }
  /// The 6x6 matrix acting on [lin; ang] motions (about the frame origin).
  Mat6<T> matrix() const {
    Mat6<T> I;
    const Mat3<T> C = skew(c);
    I.template topLeftCorner<3, 3>() = m * Mat3<T>::Identity();
    I.template topRightCorner<3, 3>() = -m * C;
    I.template bottomLeftCorner<3, 3>() = m * C;
    I.template bottomRightCorner<3, 3>().noalias() = Ic - m * C * C;
    return I;
  }
};

/// Rotation matrix of a unit quaternion (w, x, y, z).
template <class T>
inline Mat3<T> quat_to_matrix(T w, T x, T y, T z) {
  Mat3<T> R;
  const T xx = x * x, yy = y * y, zz = z * z, xy = x * y, xz = x * z, yz = y * z;
  const T wx = w * x, wy = w * y, wz = w * z;
  R << T(1) - T(2) * (yy + zz), T(2) * (xy - wz), T(2) * (xz + wy), T(2) * (xy + wz), T(1) - T(2) * (xx + zz),
      T(2) * (yz - wx), T(2) * (xz - wy), T(2) * (yz + wx), T(1) - T(2) * (xx + yy);
  return R;
}

/// Rotation by angle q about the unit axis a (Rodrigues).
template <class T>
inline Mat3<T> axis_angle(const Vec3<T>& a, T q) {
  using std::cos;
  using std::sin;
  const T s = sin(q), c = cos(q), t = T(1) - c;
  Mat3<T> R;
  R << t * a.x() * a.x() + c, t * a.x() * a.y() - s * a.z(), t * a.x() * a.z() + s * a.y(),
      t * a.x() * a.y() + s * a.z(), t * a.y() * a.y() + c, t * a.y() * a.z() - s * a.x(),
      t * a.x() * a.z() - s * a.y(), t * a.y() * a.z() + s * a.x(), t * a.z() * a.z() + c;
  return R;
}

}  // namespace hqpctl::model
