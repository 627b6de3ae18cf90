#pragma once
// Model<T, Robot>: the compile-time description (description.h) converted once to scalar T,
// with fixed-size storage. Algorithms never see Robot: they take a ModelView<T> (pointers +
// runtime counts), so each algorithm is compiled once per scalar, not once per robot.
#include "core/common/assert.h"
#include "core/model/description.h"
#include "core/model/spatial.h"

namespace hqpctl::model {

template <class T>
struct NodeParams {
  int parent;
  JointType joint;
  int iq;
  int iv;
  Vec3<T> axis;
  Transform<T> X0;  ///< placement in the parent at q = 0
  Inertia<T> I;     ///< body inertia in the node frame
};

template <class T>
struct FrameParams {
  int node;
  Transform<T> X;  ///< placement in the node frame
};

/// Size-erased read-only view of a model.
template <class T>
struct ModelView {
  const NodeParams<T>* nodes;
  const FrameParams<T>* frames;
  const T* armature;  ///< nv entries, added to M's diagonal (as MuJoCo does)
  int nb;             ///< nodes
  int nq;
  int nv;
  int nf;           ///< frames
  Vec3<T> gravity;  ///< world gravity acceleration, e.g. (0, 0, -9.81)
  T mass;           ///< total mass
};

template <class T, class Robot>
class Model {
 public:
  using Scalar = T;
  using RobotType = Robot;
  static constexpr int kNq = Robot::kNq;
  static constexpr int kNv = Robot::kNv;
  static constexpr int kNumNodes = Robot::kNumNodes;
  static constexpr int kNumFrames = Robot::kNumFrames;
  static_assert(kNumFrames > 0, "a robot needs at least one frame");
  using ConfigVector = Eigen::Matrix<T, kNq, 1>;   ///< q
  using TangentVector = Eigen::Matrix<T, kNv, 1>;  ///< v, qdd, tau
  using FrameJacobian = Eigen::Matrix<T, 6, kNv>;  ///< 6 x nv, column-major

  Model() {
    mass_ = T(0);
    for (int i = 0; i < kNumNodes; ++i) {
      const NodeDesc& d = Robot::kNodes[i];
      NodeParams<T>& n = nodes_[i];
      n.parent = d.parent;
      n.joint = d.joint;
      n.iq = d.iq;
      n.iv = d.iv;
      n.axis = vec3(d.axis);
      n.X0.R = quat_to_matrix<T>(T(d.quat[0]), T(d.quat[1]), T(d.quat[2]), T(d.quat[3]));
      n.X0.p = vec3(d.pos);
      n.I.m = static_cast<T>(d.mass);
      n.I.c = vec3(d.com);
      n.I.Ic << T(d.inertia[0]), T(d.inertia[3]), T(d.inertia[4]), T(d.inertia[3]), T(d.inertia[1]), T(d.inertia[5]),
          T(d.inertia[4]), T(d.inertia[5]), T(d.inertia[2]);
      mass_ += n.I.m;
    }
    for (int i = 0; i < kNumFrames; ++i) {
      const FrameDesc& d = Robot::kFrames[i];
      frames_[i].node = d.node;
      frames_[i].X.R = quat_to_matrix<T>(T(d.quat[0]), T(d.quat[1]), T(d.quat[2]), T(d.quat[3]));
      frames_[i].X.p = vec3(d.pos);
    }
    for (int i = 0; i < kNv; ++i) armature_[i] = static_cast<T>(Robot::kArmature[i]);
    gravity_ = vec3(Robot::kGravity);
  }

  ModelView<T> view() const { return {nodes_, frames_, armature_, kNumNodes, kNq, kNv, kNumFrames, gravity_, mass_}; }
  const NodeParams<T>& node(int i) const {
    HQPCTL_ASSERT(i >= 0 && i < kNumNodes);
    return nodes_[i];
  }
  const FrameParams<T>& frame(int i) const {
    HQPCTL_ASSERT(i >= 0 && i < kNumFrames);
    return frames_[i];
  }
  T mass() const { return mass_; }
  /// Gravity may be changed (e.g. a test with zero gravity).
  void set_gravity(const Vec3<T>& g) { gravity_ = g; }

 private:
  static Vec3<T> vec3(const double (&a)[3]) {
    return Vec3<T>(static_cast<T>(a[0]), static_cast<T>(a[1]), static_cast<T>(a[2]));
  }
  NodeParams<T> nodes_[kNumNodes];
  FrameParams<T> frames_[kNumFrames];
  T armature_[kNv];
  Vec3<T> gravity_;
  T mass_;
};

}  // namespace hqpctl::model
