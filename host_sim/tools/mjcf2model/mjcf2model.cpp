// mjcf2model: reads an MJCF file with MuJoCo and writes the constexpr robot description used by
// core/model (see core/model/description.h).
//
//   mjcf2model <model.xml> <out.h> <StructName> [<display path of the xml>]
//
// Mapping: each MuJoCo body with k joints becomes k tree nodes (the first k-1 massless with
// identity placement, the last carrying the inertia), each body without joint a fixed node.
// Sites become frames (group 3 = contact frame). Hinge/slide joints become JointDesc entries
// with the torque limit taken from the actuator driving them (ctrlrange x gear, or forcerange).
// Rejected (exit code 2): ball joints, joint anchors off the body origin, free joints below
// the top level or with armature (ABA treats the floating base without armature).
#include <mujoco/mujoco.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <string>
#include <vector>

namespace {

[[noreturn]] void fail(const std::string& msg) {
  std::fprintf(stderr, "mjcf2model: %s\n", msg.c_str());
  std::exit(2);
}

void mujoco_error(const char* msg) { fail(std::string("MuJoCo error: ") + msg); }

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

struct Node {
  std::string name;
  int parent;
  std::string joint;
  int iq, iv;
  double axis[3], pos[3], quat[4], mass, com[3], inertia[6];
};

std::string name_of(const mjModel* m, int type, int id, const char* fallback) {
  const char* n = mj_id2name(m, type, id);
  if (n && *n) return n;
  return std::string(fallback) + std::to_string(id);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 4) {
    std::fprintf(stderr, "usage: mjcf2model <model.xml> <out.h> <StructName> [display path]\n");
    return 1;
  }
  mju_user_error = mujoco_error;
  const std::string display = argc > 4 ? argv[4] : argv[1];
  char err[1024] = {0};
  mjModel* m = mj_loadXML(argv[1], nullptr, err, sizeof err);
  if (!m) fail(std::string("cannot load ") + argv[1] + ": " + err);

  std::vector<Node> nodes;
  std::vector<int> body_node(m->nbody, -1);  // last node of each body
  std::vector<int> joint_node(m->njnt, -1);
  for (int b = 1; b < m->nbody; ++b) {
    const int parent = m->body_parentid[b] == 0 ? -1 : body_node[m->body_parentid[b]];
    const std::string bname = name_of(m, mjOBJ_BODY, b, "body");
    const int nj = m->body_jntnum[b];
    const int count = nj == 0 ? 1 : nj;
    for (int k = 0; k < count; ++k) {
      Node n{};
      n.name = (k == count - 1) ? bname : bname + "#" + std::to_string(k);
      n.parent = k == 0 ? parent : static_cast<int>(nodes.size()) - 1;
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
        for (int i = 0; i < 3; ++i)
          if (std::fabs(m->jnt_pos[3 * j + i]) > 1e-12)
            fail("joint " + name_of(m, mjOBJ_JOINT, j, "joint") + ": anchor off the body origin");
        joint_node[j] = static_cast<int>(nodes.size());
        n.iq = m->jnt_qposadr[j];
        n.iv = m->jnt_dofadr[j];
        for (int i = 0; i < 3; ++i) n.axis[i] = m->jnt_axis[3 * j + i];
        switch (m->jnt_type[j]) {
          case mjJNT_FREE:
            if (parent != -1 || k != 0) fail("free joint below the top level");
            for (int i = 0; i < 6; ++i)
              if (m->dof_armature[n.iv + i] != 0.0) fail("free joint with armature");
            n.joint = "kFree";
            for (int i = 0; i < 3; ++i) { n.pos[i] = 0; n.axis[i] = 0; }
            n.quat[0] = 1; n.quat[1] = n.quat[2] = n.quat[3] = 0;
            break;
          case mjJNT_HINGE: n.joint = "kRevolute"; break;
          case mjJNT_SLIDE: n.joint = "kPrismatic"; break;
          default: fail("ball joints are not supported");
        }
      }
      if (k == count - 1) {
        n.mass = m->body_mass[b];
        for (int i = 0; i < 3; ++i) n.com[i] = m->body_ipos[3 * b + i];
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
        n.inertia[0] = I[0]; n.inertia[1] = I[4]; n.inertia[2] = I[8];
        n.inertia[3] = 0.5 * (I[1] + I[3]); n.inertia[4] = 0.5 * (I[2] + I[6]); n.inertia[5] = 0.5 * (I[5] + I[7]);
      }
      nodes.push_back(n);
    }
    body_node[b] = static_cast<int>(nodes.size()) - 1;
  }

  std::string o;
  o += "#pragma once\n";
  o += "// GENERATED by host_sim/tools/mjcf2model from " + display + " -- do not edit by hand.\n";
  o += "// Regenerate: cmake --build <build dir> --target regenerate_robot_headers\n";
  o += "// (tests/model checks that this file is up to date).\n";
  o += "#include <limits>\n\n#include \"core/model/description.h\"\n\n";
  o += "namespace hqpctl::model::robots {\n\n";
  o += "struct " + std::string(argv[3]) + " {\n";
  o += "  static constexpr const char* kName = \"" + std::string(argv[3]) + "\";\n";
  o += "  static constexpr double kInf = std::numeric_limits<double>::infinity();\n";
  int nframes = m->nsite, ncontact = 0;
  for (int s = 0; s < m->nsite; ++s) ncontact += m->site_group[s] == 3;
  int njoints = 0;
  for (int j = 0; j < m->njnt; ++j) njoints += m->jnt_type[j] == mjJNT_HINGE || m->jnt_type[j] == mjJNT_SLIDE;
  double total = 0;
  for (int b = 1; b < m->nbody; ++b) total += m->body_mass[b];
  o += "  static constexpr int kNq = " + std::to_string(m->nq) + ";\n";
  o += "  static constexpr int kNv = " + std::to_string(m->nv) + ";\n";
  o += "  static constexpr int kNumNodes = " + std::to_string(nodes.size()) + ";\n";
  o += "  static constexpr int kNumFrames = " + std::to_string(nframes) + ";\n";
  o += "  static constexpr int kNumJoints = " + std::to_string(njoints) + ";\n";
  o += "  static constexpr int kNumContactFrames = " + std::to_string(ncontact) + ";\n";
  o += "  static constexpr double kMass = " + num(total) + ";\n";
  o += "  static constexpr double kGravity[3] = " + arr(m->opt.gravity, 3) + ";\n";
  o += "  static constexpr double kTimestep = " + num(m->opt.timestep) + ";\n\n";
  o += "  // name, parent, joint, iq, iv, axis, pos, quat (w x y z), mass, com, inertia about com (xx yy zz xy xz yz)\n";
  o += "  static constexpr NodeDesc kNodes[kNumNodes] = {\n";
  for (const Node& n : nodes) {
    o += "      {\"" + n.name + "\", " + std::to_string(n.parent) + ", JointType::" + n.joint + ", " +
         std::to_string(n.iq) + ", " + std::to_string(n.iv) + ",\n       " + arr(n.axis, 3) + ", " +
         arr(n.pos, 3) + ", " + arr(n.quat, 4) + ",\n       " + num(n.mass) + ", " + arr(n.com, 3) +
         ", " + arr(n.inertia, 6) + "},\n";
  }
  o += "  };\n\n  // name, node, pos, quat (w x y z), contact\n";
  o += "  static constexpr FrameDesc kFrames[kNumFrames] = {\n";
  for (int s = 0; s < m->nsite; ++s) {
    o += "      {\"" + name_of(m, mjOBJ_SITE, s, "site") + "\", " + std::to_string(body_node[m->site_bodyid[s]]) +
         ", " + arr(m->site_pos + 3 * s, 3) + ", " + arr(m->site_quat + 4 * s, 4) + ", " +
         (m->site_group[s] == 3 ? "true" : "false") + "},\n";
  }
  o += "  };\n\n  static constexpr int kContactFrames[kNumContactFrames] = {";
  bool first = true;
  for (int s = 0; s < m->nsite; ++s)
    if (m->site_group[s] == 3) { o += (first ? "" : ", ") + std::to_string(s); first = false; }
  o += "};\n\n  // name, node, iq, iv, lower, upper, torque limit\n";
  o += "  static constexpr JointDesc kJoints[kNumJoints] = {\n";
  for (int j = 0; j < m->njnt; ++j) {
    if (m->jnt_type[j] != mjJNT_HINGE && m->jnt_type[j] != mjJNT_SLIDE) continue;
    double lo = -std::numeric_limits<double>::infinity(), hi = -lo;
    if (m->jnt_limited[j]) { lo = m->jnt_range[2 * j]; hi = m->jnt_range[2 * j + 1]; }
    double limit = 0;
    for (int a = 0; a < m->nu; ++a) {
      if (m->actuator_trntype[a] != mjTRN_JOINT || m->actuator_trnid[2 * a] != j) continue;
      const double gear = std::fabs(m->actuator_gear[6 * a]);
      double l = std::numeric_limits<double>::infinity();
      if (m->actuator_ctrllimited[a])
        l = gear * std::fmax(std::fabs(m->actuator_ctrlrange[2 * a]), std::fabs(m->actuator_ctrlrange[2 * a + 1]));
      if (m->actuator_forcelimited[a])
        l = std::fmin(l, std::fmax(std::fabs(m->actuator_forcerange[2 * a]), std::fabs(m->actuator_forcerange[2 * a + 1])));
      limit = std::isinf(l) ? 0.0 : l;
    }
    o += "      {\"" + name_of(m, mjOBJ_JOINT, j, "joint") + "\", " + std::to_string(joint_node[j]) +
         ", " + std::to_string(m->jnt_qposadr[j]) + ", " + std::to_string(m->jnt_dofadr[j]) + ", " + num(lo) + ", " +
         num(hi) + ", " + num(limit) + "},\n";
  }
  o += "  };\n\n";
  o += "  static constexpr double kArmature[kNv] = " + arr(m->dof_armature, m->nv) + ";\n";
  o += "  static constexpr double kDamping[kNv] = " + arr(m->dof_damping, m->nv) + ";\n";
  if (m->nkey > 0) {
    o += "\n  // MJCF keyframes (qpos)\n";
    for (int k = 0; k < m->nkey; ++k) {
      std::string kn = name_of(m, mjOBJ_KEY, k, "key");
      for (char& c : kn) if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9'))) c = '_';
      o += "  static constexpr double kKey_" + kn + "[kNq] = " + arr(m->key_qpos + k * m->nq, m->nq) + ";\n";
    }
  }
  o += "};\n\n}  // namespace hqpctl::model::robots\n";

  std::FILE* f = std::fopen(argv[2], "wb");
  if (!f) fail(std::string("cannot write ") + argv[2]);
  std::fwrite(o.data(), 1, o.size(), f);
  std::fclose(f);
  mj_deleteModel(m);
  return 0;
}
