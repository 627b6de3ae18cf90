#pragma once
// mjcf2model's own part: MuJoCo's compiled model (mjModel) -> the robot description of
// core/model/description.h, first as data (MjcfDescription), then as the text of the generated
// header. MuJoCo parses and compiles the XML; everything after mj_loadXML is here, so tests
// and the fuzz target (tests/fuzz) run the same code as the tool. Host only.
//
// Mapping: each MuJoCo body with k joints becomes k tree nodes (the first k-1 massless with
// identity placement, the last carrying the inertia), each body without joint a fixed node.
// Sites become frames (group 3 = contact frame). Hinge/slide joints become JointDesc entries
// with the torque limit taken from the actuator driving them (ctrlrange x gear, or forcerange).
// Rejected (MjcfError): ball joints, joint anchors off the body origin, free joints below the
// top level or with armature (ABA treats the floating base without armature), sites on the
// world body (a frame hangs on a node), keyframes whose names give the same identifier
// (kKey_<name> with every character outside [A-Za-z0-9] as '_'), non-finite values (MuJoCo
// gives a geom of size "inf" an infinite mass; only joint ranges may be infinite). Names may hold any
// character: the header escapes them in its string literals.
#include <mujoco/mujoco.h>

#include <stdexcept>
#include <string>
#include <vector>

namespace hqpctl::tools {

/// An MJCF model the description cannot represent (the message names the reason).
struct MjcfError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct MjcfNode {
  std::string name;
  int parent;
  std::string joint;  // "kFixed", "kFree", "kRevolute", "kPrismatic" (JointType enumerators)
  int iq, iv;
  double axis[3], pos[3], quat[4], mass, com[3], inertia[6];
};

struct MjcfFrame {
  std::string name;
  int node;
  double pos[3], quat[4];
  bool contact;
};

struct MjcfJoint {
  std::string name;
  int node, iq, iv;
  double lower, upper, torque_limit;
};

struct MjcfKey {
  std::string name;  // sanitized: [A-Za-z0-9_] only
  std::vector<double> qpos;
};

struct MjcfDescription {
  int nq = 0, nv = 0;
  double mass = 0.0;
  double gravity[3] = {0.0, 0.0, 0.0};
  double timestep = 0.0;
  std::vector<MjcfNode> nodes;
  std::vector<MjcfFrame> frames;
  std::vector<int> contact_frames;  // indices into frames
  std::vector<MjcfJoint> joints;
  std::vector<double> armature, damping;  // nv each
  std::vector<MjcfKey> keys;
};

/// The description of `m`. Throws MjcfError for what core/model cannot represent.
MjcfDescription describe_mjcf(const mjModel* m);

/// The generated header for `d` (struct `struct_name`, comment naming `display` as source).
std::string description_header(const MjcfDescription& d, const std::string& struct_name, const std::string& display);

}  // namespace hqpctl::tools
