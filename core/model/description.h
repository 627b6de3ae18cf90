#pragma once
// Compile-time robot description: plain constexpr tables, in double, generated from an MJCF
// file by host_sim/tools/mjcf2model (see core/model/robots/*.h). No Eigen here so that the
// tables are literal types and cost nothing until a Model<T, Robot> converts them to T.
//
// A Robot type provides:
//   static constexpr int kNq, kNv, kNumNodes, kNumFrames, kNumJoints, kNumContactFrames;
//   static constexpr NodeDesc kNodes[kNumNodes];       // tree, parents before children
//   static constexpr FrameDesc kFrames[kNumFrames];    // named frames (MJCF sites)
//   static constexpr JointDesc kJoints[kNumJoints];    // actuated 1-dof joints (limits, drives)
//   static constexpr int kContactFrames[...];          // indices into kFrames
//   static constexpr double kArmature[kNv];            // reflected rotor inertia per dof
//   static constexpr double kDamping[kNv];             // viscous joint damping per dof (not in h)
//   static constexpr double kGravity[3];
//   static constexpr const char* kName;
#include <cstdint>

namespace hqpctl::model {

enum class JointType : std::uint8_t {
  kFixed = 0,      ///< no dof: welded to the parent (MJCF body without joint)
  kFree = 1,       ///< 7 q (position, quaternion w x y z), 6 v ([v world; omega body])
  kRevolute = 2,   ///< MJCF hinge, 1 q, 1 v
  kPrismatic = 3,  ///< MJCF slide, 1 q, 1 v
};

/// One node of the kinematic tree. An MJCF body with k joints becomes k nodes (the first k-1
/// massless, identity placement), so every node has at most one joint.
struct NodeDesc {
  const char* name;  ///< MJCF body name (intermediate nodes of multi-joint bodies: "body#i")
  int parent;        ///< parent node, -1 = world; always < own index
  JointType joint;
  int iq;          ///< first q index (-1 for fixed)
  int iv;          ///< first v index (-1 for fixed)
  double axis[3];  ///< joint axis in the node frame (unit)
  double pos[3];   ///< node frame origin in the parent frame (at q = 0)
  double quat[4];  ///< node frame orientation in the parent frame, w x y z
  double mass;
  double com[3];      ///< centre of mass in the node frame
  double inertia[6];  ///< rotational inertia about the com, node axes: xx yy zz xy xz yz
};

/// A named frame rigidly attached to a node (MJCF site).
struct FrameDesc {
  const char* name;
  int node;
  double pos[3];
  double quat[4];  ///< w x y z
  bool contact;    ///< MJCF site group 3: a contact frame (foot, knee pad, hand)
};

/// An actuated one-dof joint with its limits (MJCF joint range + actuator ctrlrange * gear).
struct JointDesc {
  const char* name;
  int node;
  int iq;
  int iv;
  double lower;  ///< position limits [rad or m]; -inf/+inf style huge if unlimited
  double upper;
  double torque_limit;  ///< symmetric |tau| limit at the joint [N m or N]; 0 = no actuator
};

/// Index of a frame by name at compile time (-1 if absent).
template <class Robot>
constexpr int find_frame(const char* name) {
  for (int i = 0; i < Robot::kNumFrames; ++i) {
    const char* a = Robot::kFrames[i].name;
    const char* b = name;
    while (*a != '\0' && *a == *b) {
      ++a;
      ++b;
    }
    if (*a == *b) return i;
  }
  return -1;
}

/// Index of an actuated joint by name at compile time (-1 if absent).
template <class Robot>
constexpr int find_joint(const char* name) {
  for (int i = 0; i < Robot::kNumJoints; ++i) {
    const char* a = Robot::kJoints[i].name;
    const char* b = name;
    while (*a != '\0' && *a == *b) {
      ++a;
      ++b;
    }
    if (*a == *b) return i;
  }
  return -1;
}

}  // namespace hqpctl::model
