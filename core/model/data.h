#pragma once
// Data<T, Robot>: fixed-size workspace and results of the algorithms for one robot. Algorithms
// take a DataView<T> (pointers + counts) so they are compiled once per scalar.
//
// Results are public fixed-size Eigen members (read them directly):
//   M   (nv x nv)  joint-space inertia incl. armature       crba()
//   h   (nv)       bias forces C(q,v) v + g(q) (MuJoCo qfrc_bias; damping NOT included)
//   g   (nv)       gravity torques                          gravity()
//   qdd (nv)       forward dynamics                         aba()
//   com (3), Jcom (3 x nv), Ag (6 x nv, centroidal momentum matrix)   centroidal()
#include <cstdint>

#include "core/model/model.h"

namespace hqpctl::model {

/// Column-major matrix view (rows x cols, leading dimension ld) for size-erased outputs.
template <class T>
struct MatRef {
  T* data;
  int rows;
  int cols;
  int ld;
  T& operator()(int r, int c) const { return data[r + c * ld]; }
  void set_zero() const {
    for (int c = 0; c < cols; ++c)
      for (int r = 0; r < rows; ++r) data[r + c * ld] = T(0);
  }
};

/// Per-node state (node coordinates unless noted).
template <class T>
struct NodeState {
  Transform<T> oMi;  ///< world placement
  Transform<T> pMi;  ///< placement in the parent (including the joint)
  Motion<T> v;       ///< twist
  Motion<T> a;       ///< bias acceleration: acceleration at qdd = 0, without gravity
  Force<T> f;        ///< RNEA force
  Inertia<T> Yc;     ///< composite (subtree) inertia
  // ABA workspace
  Motion<T> acc;  ///< ABA acceleration (with gravity as a fictitious base acceleration)
  Mat6<T> IA;
  Force<T> pA;
  Vec6<T> U;
  T Dinv;
  T u;
};

/// Stage flags: what the last successful calls established.
enum Stage : std::uint8_t {
  kStagePositions = 1,   ///< forward_kinematics(q) succeeded: placements valid
  kStageVelocities = 2,  ///< forward_kinematics(q, v) succeeded: twists and bias accelerations valid
  kStageComposites = 4,  ///< composite inertias valid (crba or centroidal)
};

template <class T>
struct DataView {
  NodeState<T>* nodes;
  T* M;  ///< nv x nv, column-major, ld = nv
  T* h;
  T* g;
  T* qdd;
  T* Jcom;  ///< 3 x nv column-major
  T* Ag;    ///< 6 x nv column-major
  T* com;   ///< 3
  std::uint8_t* stages;
};

template <class T, class Robot>
class Data {
 public:
  static constexpr int kNv = Robot::kNv;
  static constexpr int kNq = Robot::kNq;

  Data() { reset(); }
  void reset() {
    stages = 0;
    M.setZero();
    h.setZero();
    g.setZero();
    qdd.setZero();
    Jcom.setZero();
    Ag.setZero();
    com.setZero();
  }
  DataView<T> view() {
    return {nodes, M.data(), h.data(), g.data(), qdd.data(), Jcom.data(), Ag.data(), com.data(), &stages};
  }

  Eigen::Matrix<T, kNv, kNv> M;
  Eigen::Matrix<T, kNv, 1> h;
  Eigen::Matrix<T, kNv, 1> g;
  Eigen::Matrix<T, kNv, 1> qdd;
  Eigen::Matrix<T, 3, kNv> Jcom;
  Eigen::Matrix<T, 6, kNv> Ag;
  Vec3<T> com;
  NodeState<T> nodes[Robot::kNumNodes];
  std::uint8_t stages;
};

}  // namespace hqpctl::model
