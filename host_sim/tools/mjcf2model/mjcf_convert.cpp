// mjcf2model's conversion (see mjcf_convert.h).
#include "mjcf_convert.h"

#include <cmath>
#include <cstdio>
#include <limits>

namespace hqpctl::tools {
namespace {

std::string num(double x) {
  if (std::isinf(x)) return x > 0 ? "kInf" : "-kInf";
  if (x == 0.0) return "0.0";  // also folds -0.0 so the output is stable
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  std::string s(buf);
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

std::string arr(const double* x, int n) {
  std::string s = "{";
  for (int i = 0; i < n; ++i) s += (i ? ", " : "") + num(x[i]);
  return s + "}";
}

std::string arr(const std::vector<double>& x) { return arr(x.data(), static_cast<int>(x.size())); }

// A C++ string literal of `s`: MJCF names may hold any character (&quot; &#10; ...); quotes,
// backslashes and control characters are escaped (octal: always 3 digits, so a following
// digit is not read as part of the escape).
std::string lit(const std::string& s) {
  std::string o = "\"";
  for (const char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    if (ch == '"' || ch == '\\') {
      o += '\\';
      o += ch;
    } else if (c < 0x20 || c == 0x7F) {
      const char oct[5] = {'\\', static_cast<char>('0' + (c >> 6)), static_cast<char>('0' + ((c >> 3) & 7)),
                           static_cast<char>('0' + (c & 7)), '\0'};
      o += oct;
    } else {
      o += ch;
    }
  }
  return o + "\"";
}

std::string name_of(const mjModel* m, int type, int id, const char* fallback) {
  const char* n = mj_id2name(m, type, id);
  if (n && *n) return n;
  return std::string(fallback) + std::to_string(id);
}

// Inertia about the com in body axes from MuJoCo's principal inertia and its frame.
void body_inertia(const mjModel* m, int b, double out[6]) {
  double R[9];
  mju_quat2Mat(R, m->body_iquat + 4 * b);
  const double* d = m->body_inertia + 3 * b;
  double I[9];
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) {
      double s = 0;
      for (int k2 = 0; k2 < 3; ++k2) s += R[3 * r + k2] * d[k2] * R[3 * c + k2];
      I[3 * r + c] = s;
    }
  out[0] = I[0];
  out[1] = I[4];
  out[2] = I[8];
  out[3] = 0.5 * (I[1] + I[3]);
  out[4] = 0.5 * (I[2] + I[6]);
  out[5] = 0.5 * (I[5] + I[7]);
}

// Sets the joint fields of node n from MuJoCo joint j (the body's k-th joint).
void joint_node(const mjModel* m, int j, int parent, int k, MjcfNode& n) {
  for (int i = 0; i < 3; ++i)
    if (std::fabs(m->jnt_pos[3 * j + i]) > 1e-12)
      throw MjcfError("joint " + name_of(m, mjOBJ_JOINT, j, "joint") + ": anchor off the body origin");
  n.iq = m->jnt_qposadr[j];
  n.iv = m->jnt_dofadr[j];
  for (int i = 0; i < 3; ++i) n.axis[i] = m->jnt_axis[3 * j + i];
  switch (m->jnt_type[j]) {
    case mjJNT_FREE:
      if (parent != -1 || k != 0) throw MjcfError("free joint below the top level");
      for (int i = 0; i < 6; ++i)
        if (m->dof_armature[n.iv + i] != 0.0) throw MjcfError("free joint with armature");
      n.joint = "kFree";
      for (int i = 0; i < 3; ++i) {
        n.pos[i] = 0;
        n.axis[i] = 0;
      }
      n.quat[0] = 1;
      n.quat[1] = n.quat[2] = n.quat[3] = 0;
      break;
    case mjJNT_HINGE:
      n.joint = "kRevolute";
      break;
    case mjJNT_SLIDE:
      n.joint = "kPrismatic";
      break;
    default:
      throw MjcfError("ball joints are not supported");
  }
}

void describe_nodes(const mjModel* m, MjcfDescription& d, std::vector<int>& body_node, std::vector<int>& joint_nodes) {
  for (int b = 1; b < m->nbody; ++b) {
    const int parent = m->body_parentid[b] == 0 ? -1 : body_node[static_cast<size_t>(m->body_parentid[b])];
    const std::string bname = name_of(m, mjOBJ_BODY, b, "body");
    const int nj = m->body_jntnum[b];
    const int count = nj == 0 ? 1 : nj;
    for (int k = 0; k < count; ++k) {
      MjcfNode n{};
      n.name = (k == count - 1) ? bname : bname + "#" + std::to_string(k);
      n.parent = k == 0 ? parent : static_cast<int>(d.nodes.size()) - 1;
      n.iq = n.iv = -1;
      n.quat[0] = 1.0;
      if (k == 0) {
        for (int i = 0; i < 3; ++i) n.pos[i] = m->body_pos[3 * b + i];
        for (int i = 0; i < 4; ++i) n.quat[i] = m->body_quat[4 * b + i];
      }
      if (nj == 0) {
        n.joint = "kFixed";
      } else {
        const int j = m->body_jntadr[b] + k;
        joint_nodes[static_cast<size_t>(j)] = static_cast<int>(d.nodes.size());
        joint_node(m, j, parent, k, n);
      }
      if (k == count - 1) {
        n.mass = m->body_mass[b];
        for (int i = 0; i < 3; ++i) n.com[i] = m->body_ipos[3 * b + i];
        body_inertia(m, b, n.inertia);
      }
      d.nodes.push_back(n);
    }
    body_node[static_cast<size_t>(b)] = static_cast<int>(d.nodes.size()) - 1;
  }
}

// Torque limit of joint j: the last actuator driving it (ctrlrange x gear, or forcerange).
double torque_limit(const mjModel* m, int j) {
  double limit = 0;
  for (int a = 0; a < m->nu; ++a) {
    if (m->actuator_trntype[a] != mjTRN_JOINT || m->actuator_trnid[2 * a] != j) continue;
    const double gear = std::fabs(m->actuator_gear[6 * a]);
    double l = std::numeric_limits<double>::infinity();
    if (m->actuator_ctrllimited[a])
      l = gear * std::fmax(std::fabs(m->actuator_ctrlrange[2 * a]), std::fabs(m->actuator_ctrlrange[2 * a + 1]));
    if (m->actuator_forcelimited[a])
      l = std::fmin(l,
                    std::fmax(std::fabs(m->actuator_forcerange[2 * a]), std::fabs(m->actuator_forcerange[2 * a + 1])));
    limit = std::isinf(l) ? 0.0 : l;
  }
  return limit;
}

bool finite(const double* x, size_t n) {
  for (size_t i = 0; i < n; ++i)
    if (!std::isfinite(x[i])) return false;
  return true;
}

// MuJoCo compiles some degenerate inputs (e.g. a geom of size "inf") into infinite masses and
// NaN inertias; the header would then hold kInf and "-nan" (not C++). Only joint ranges may be
// infinite (unlimited).
void require_finite(const MjcfDescription& d) {
  for (const MjcfNode& n : d.nodes)
    if (!finite(n.axis, 3) || !finite(n.pos, 3) || !finite(n.quat, 4) || !std::isfinite(n.mass) || !finite(n.com, 3) ||
        !finite(n.inertia, 6))
      throw MjcfError("body " + n.name + ": non-finite placement, mass or inertia");
  for (const MjcfFrame& f : d.frames)
    if (!finite(f.pos, 3) || !finite(f.quat, 4)) throw MjcfError("site " + f.name + ": non-finite placement");
  for (const MjcfKey& k : d.keys)
    if (!finite(k.qpos.data(), k.qpos.size())) throw MjcfError("keyframe " + k.name + ": non-finite qpos");
  if (!finite(d.armature.data(), d.armature.size()) || !finite(d.damping.data(), d.damping.size()) ||
      !finite(d.gravity, 3) || !std::isfinite(d.timestep) || !std::isfinite(d.mass))
    throw MjcfError("non-finite armature, damping, gravity, timestep or total mass");
}

}  // namespace

MjcfDescription describe_mjcf(const mjModel* m) {
  MjcfDescription d;
  d.nq = m->nq;
  d.nv = m->nv;
  std::vector<int> body_node(static_cast<size_t>(m->nbody), -1);  // last node of each body
  std::vector<int> joint_nodes(static_cast<size_t>(m->njnt), -1);
  describe_nodes(m, d, body_node, joint_nodes);
  for (int s = 0; s < m->nsite; ++s) {
    MjcfFrame f{};
    f.name = name_of(m, mjOBJ_SITE, s, "site");
    f.node = body_node[static_cast<size_t>(m->site_bodyid[s])];
    // core/model places a frame on a node (it indexes the nodes with it): none for the world.
    if (f.node < 0) throw MjcfError("site " + f.name + ": on the world body (a frame needs a body)");
    for (int i = 0; i < 3; ++i) f.pos[i] = m->site_pos[3 * s + i];
    for (int i = 0; i < 4; ++i) f.quat[i] = m->site_quat[4 * s + i];
    f.contact = m->site_group[s] == 3;
    if (f.contact) d.contact_frames.push_back(s);
    d.frames.push_back(f);
  }
  for (int j = 0; j < m->njnt; ++j) {
    if (m->jnt_type[j] != mjJNT_HINGE && m->jnt_type[j] != mjJNT_SLIDE) continue;
    MjcfJoint J{};
    J.name = name_of(m, mjOBJ_JOINT, j, "joint");
    J.node = joint_nodes[static_cast<size_t>(j)];
    J.iq = m->jnt_qposadr[j];
    J.iv = m->jnt_dofadr[j];
    J.lower = -std::numeric_limits<double>::infinity();
    J.upper = std::numeric_limits<double>::infinity();
    if (m->jnt_limited[j]) {
      J.lower = m->jnt_range[2 * j];
      J.upper = m->jnt_range[2 * j + 1];
    }
    J.torque_limit = torque_limit(m, j);
    d.joints.push_back(J);
  }
  for (int b = 1; b < m->nbody; ++b) d.mass += m->body_mass[b];
  for (int i = 0; i < 3; ++i) d.gravity[i] = m->opt.gravity[i];
  d.timestep = m->opt.timestep;
  d.armature.assign(m->dof_armature, m->dof_armature + m->nv);
  d.damping.assign(m->dof_damping, m->dof_damping + m->nv);
  for (int k = 0; k < m->nkey; ++k) {
    MjcfKey key;
    key.name = name_of(m, mjOBJ_KEY, k, "key");
    for (char& c : key.name)
      if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9'))) c = '_';
    key.qpos.assign(m->key_qpos + k * m->nq, m->key_qpos + (k + 1) * m->nq);
    for (size_t o = 0; o < d.keys.size(); ++o)  // each becomes the member kKey_<name>
      if (d.keys[o].name == key.name)
        throw MjcfError("keyframes " + std::to_string(o) + " and " + std::to_string(k) + ": both named kKey_" +
                        key.name);
    d.keys.push_back(key);
  }
  require_finite(d);
  return d;
}

std::string description_header(const MjcfDescription& d, const std::string& struct_name, const std::string& display) {
  std::string o;
  o += "#pragma once\n";
  o += "// GENERATED by host_sim/tools/mjcf2model from " + display + " -- do not edit by hand.\n";
  o += "// Regenerate: cmake --build <build dir> --target regenerate_robot_headers\n";
  o += "// (tests/model checks that this file is up to date).\n";
  o += "#include <limits>\n\n#include \"core/model/description.h\"\n\n";
  o += "namespace hqpctl::model::robots {\n\n";
  o += "struct " + struct_name + " {\n";
  o += "  static constexpr const char* kName = \"" + struct_name + "\";\n";
  o += "  static constexpr double kInf = std::numeric_limits<double>::infinity();\n";
  o += "  static constexpr int kNq = " + std::to_string(d.nq) + ";\n";
  o += "  static constexpr int kNv = " + std::to_string(d.nv) + ";\n";
  o += "  static constexpr int kNumNodes = " + std::to_string(d.nodes.size()) + ";\n";
  o += "  static constexpr int kNumFrames = " + std::to_string(d.frames.size()) + ";\n";
  o += "  static constexpr int kNumJoints = " + std::to_string(d.joints.size()) + ";\n";
  o += "  static constexpr int kNumContactFrames = " + std::to_string(d.contact_frames.size()) + ";\n";
  o += "  static constexpr double kMass = " + num(d.mass) + ";\n";
  o += "  static constexpr double kGravity[3] = " + arr(d.gravity, 3) + ";\n";
  o += "  static constexpr double kTimestep = " + num(d.timestep) + ";\n\n";
  o +=
      "  // name, parent, joint, iq, iv, axis, pos, quat (w x y z), mass, com, inertia about com (xx yy zz xy xz yz)\n";
  o += "  static constexpr NodeDesc kNodes[kNumNodes] = {\n";
  for (const MjcfNode& n : d.nodes) {
    o += "      {" + lit(n.name) + ", " + std::to_string(n.parent) + ", JointType::" + n.joint + ", " +
         std::to_string(n.iq) + ", " + std::to_string(n.iv) + ",\n       " + arr(n.axis, 3) + ", " + arr(n.pos, 3) +
         ", " + arr(n.quat, 4) + ",\n       " + num(n.mass) + ", " + arr(n.com, 3) + ", " + arr(n.inertia, 6) + "},\n";
  }
  o += "  };\n\n  // name, node, pos, quat (w x y z), contact\n";
  o += "  static constexpr FrameDesc kFrames[kNumFrames] = {\n";
  for (const MjcfFrame& f : d.frames) {
    o += "      {" + lit(f.name) + ", " + std::to_string(f.node) + ", " + arr(f.pos, 3) + ", " + arr(f.quat, 4) + ", " +
         (f.contact ? "true" : "false") + "},\n";
  }
  o += "  };\n\n  static constexpr int kContactFrames[kNumContactFrames] = {";
  for (size_t i = 0; i < d.contact_frames.size(); ++i) o += (i ? ", " : "") + std::to_string(d.contact_frames[i]);
  o += "};\n\n  // name, node, iq, iv, lower, upper, torque limit\n";
  o += "  static constexpr JointDesc kJoints[kNumJoints] = {\n";
  for (const MjcfJoint& j : d.joints) {
    o += "      {" + lit(j.name) + ", " + std::to_string(j.node) + ", " + std::to_string(j.iq) + ", " +
         std::to_string(j.iv) + ", " + num(j.lower) + ", " + num(j.upper) + ", " + num(j.torque_limit) + "},\n";
  }
  o += "  };\n\n";
  o += "  static constexpr double kArmature[kNv] = " + arr(d.armature) + ";\n";
  o += "  static constexpr double kDamping[kNv] = " + arr(d.damping) + ";\n";
  if (!d.keys.empty()) {
    o += "\n  // MJCF keyframes (qpos)\n";
    for (const MjcfKey& k : d.keys) o += "  static constexpr double kKey_" + k.name + "[kNq] = " + arr(k.qpos) + ";\n";
  }
  o += "};\n\n}  // namespace hqpctl::model::robots\n";
  return o;
}

}  // namespace hqpctl::tools
