// libFuzzer target: mjcf2model's own part (host_sim/tools/mjcf2model/mjcf_convert.h): the
// conversion of MuJoCo's compiled model into core/model's description and its header text.
//
// Input: MJCF text. MuJoCo (a trusted dependency, not instrumented) parses and compiles it
// from a virtual file; inputs that name files or set sizes/allocations (file=, <include>,
// <size>, <composite>, <hfield>, <texture>, <skin>) are skipped: they test MuJoCo's resource
// handling, not our conversion. A model MuJoCo rejects is skipped too (mjcf2model: exit 2).
// Properties of a model that describe_mjcf accepts (else it threw MjcfError: exit 2):
//   - counts: nq, nv as MuJoCo's; one node per body without joint, one per joint otherwise;
//   - tree: parent in [-1, own index); node kinds with their q/v index ranges inside nq/nv
//     (free: 7/6, hinge/slide: 1/1, fixed: -1); frames on a node (>= 0: core/model indexes
//     nodes by it); joints on the node of their kind with the same indices; contact frames
//     exactly the contact-flagged frames;
//   - values: everything finite except unlimited joint ranges (+-inf), unit joint axes and
//     quaternions, mass and inertia diagonal >= 0, lower <= upper, torque limits >= 0;
//   - header text: its string literals, decoded, are exactly the include, the struct name and
//     the node, frame and joint names in order; keyframe identifiers are distinct; outside
//     literals and comments no "nan"/"inf" token but kInf.
#include <mujoco/mujoco.h>

#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <set>
#include <string>
#include <vector>

#include "fuzz_support.h"
#include "mjcf_convert.h"

using namespace hqpctl;

namespace {

mjVFS g_vfs;  // large (2000 file slots): static storage

void quiet(const char*) {}
[[noreturn]] void fatal(const char* msg) {
  // mju_error: MuJoCo itself gave up (mjcf2model prints it and exits with code 2). Not a
  // finding of the conversion, but it cannot return: report and stop.
  std::fprintf(stderr, "MuJoCo fatal error: %s\n", msg);
  std::abort();
}

bool skipped(const std::string& xml) {
  for (const char* s : {"file=", "<include", "<size", "<composite", "<hfield", "<texture", "<skin"})
    if (xml.find(s) != std::string::npos) return true;
  return false;
}

bool finite3(const double* x, int n) {
  for (int i = 0; i < n; ++i)
    if (!std::isfinite(x[i])) return false;
  return true;
}

double norm(const double* x, int n) {
  double s = 0;
  for (int i = 0; i < n; ++i) s += x[i] * x[i];
  return std::sqrt(s);
}

void check_tree(const mjModel* m, const tools::MjcfDescription& d) {
  FUZZ_CHECK(d.nq == m->nq && d.nv == m->nv);
  int want_nodes = 0;
  for (int b = 1; b < m->nbody; ++b) want_nodes += m->body_jntnum[b] == 0 ? 1 : m->body_jntnum[b];
  FUZZ_CHECK(static_cast<int>(d.nodes.size()) == want_nodes);
  for (size_t i = 0; i < d.nodes.size(); ++i) {
    const tools::MjcfNode& n = d.nodes[i];
    FUZZ_CHECK(n.parent >= -1 && n.parent < static_cast<int>(i));
    int nq = 0, nv = 0;
    if (n.joint == "kFree") {
      nq = 7;
      nv = 6;
      FUZZ_CHECK(n.parent == -1);
    } else if (n.joint == "kRevolute" || n.joint == "kPrismatic") {
      nq = 1;
      nv = 1;
      FUZZ_CHECK(std::fabs(norm(n.axis, 3) - 1.0) < 1e-9);
    } else
      FUZZ_CHECK(n.joint == "kFixed");
    if (nq == 0)
      FUZZ_CHECK(n.iq == -1 && n.iv == -1);
    else
      FUZZ_CHECK(n.iq >= 0 && n.iq + nq <= d.nq && n.iv >= 0 && n.iv + nv <= d.nv);
    FUZZ_CHECK(finite3(n.axis, 3) && finite3(n.pos, 3) && finite3(n.quat, 4) && finite3(n.com, 3) &&
               finite3(n.inertia, 6) && std::isfinite(n.mass));
    FUZZ_CHECK(std::fabs(norm(n.quat, 4) - 1.0) < 1e-9);
    FUZZ_CHECK(n.mass >= 0 && n.inertia[0] >= 0 && n.inertia[1] >= 0 && n.inertia[2] >= 0);
  }
}

void check_frames_joints(const mjModel* m, const tools::MjcfDescription& d) {
  FUZZ_CHECK(static_cast<int>(d.frames.size()) == m->nsite);
  size_t c = 0;
  for (size_t i = 0; i < d.frames.size(); ++i) {
    const tools::MjcfFrame& f = d.frames[i];
    FUZZ_CHECK(f.node >= 0 && f.node < static_cast<int>(d.nodes.size()));
    FUZZ_CHECK(finite3(f.pos, 3) && finite3(f.quat, 4) && std::fabs(norm(f.quat, 4) - 1.0) < 1e-9);
    if (f.contact) {
      FUZZ_CHECK(c < d.contact_frames.size() && d.contact_frames[c] == static_cast<int>(i));
      ++c;
    }
  }
  FUZZ_CHECK(c == d.contact_frames.size());
  for (const tools::MjcfJoint& j : d.joints) {
    FUZZ_CHECK(j.node >= 0 && j.node < static_cast<int>(d.nodes.size()));
    const tools::MjcfNode& n = d.nodes[static_cast<size_t>(j.node)];
    FUZZ_CHECK((n.joint == "kRevolute" || n.joint == "kPrismatic") && n.iq == j.iq && n.iv == j.iv);
    FUZZ_CHECK(!std::isnan(j.lower) && !std::isnan(j.upper) && j.lower <= j.upper);
    FUZZ_CHECK(std::isfinite(j.torque_limit) && j.torque_limit >= 0);
  }
  FUZZ_CHECK(static_cast<int>(d.armature.size()) == d.nv && static_cast<int>(d.damping.size()) == d.nv);
  FUZZ_CHECK(finite3(d.armature.data(), d.nv) && finite3(d.damping.data(), d.nv));
  FUZZ_CHECK(finite3(d.gravity, 3) && std::isfinite(d.timestep) && std::isfinite(d.mass));
  std::set<std::string> keys;
  for (const tools::MjcfKey& k : d.keys) {
    FUZZ_CHECK(static_cast<int>(k.qpos.size()) == d.nq && finite3(k.qpos.data(), d.nq));
    FUZZ_CHECK(keys.insert(k.name).second);  // distinct C++ identifiers kKey_<name>
  }
}

// The string literals of a C++ text, decoded (simple escapes and octal), and the text with
// literals and comments removed.
void literals(const std::string& t, std::vector<std::string>& out, std::string& code) {
  for (size_t i = 0; i < t.size(); ++i) {
    if (t.compare(i, 2, "//") == 0) {
      while (i < t.size() && t[i] != '\n') ++i;
      code += '\n';
      continue;
    }
    if (t[i] != '"') {
      code += t[i];
      continue;
    }
    std::string s;
    for (++i;; ++i) {
      FUZZ_CHECK(i < t.size());
      const char ch = t[i];
      FUZZ_CHECK(ch != '\n' && static_cast<unsigned char>(ch) >= 0x20 && ch != 0x7F);  // raw control chars
      if (ch == '"') break;
      if (ch != '\\') {
        s += ch;
        continue;
      }
      ++i;
      FUZZ_CHECK(i < t.size());
      if (t[i] >= '0' && t[i] <= '7') {
        int v = 0, k = 0;
        for (; k < 3 && i < t.size() && t[i] >= '0' && t[i] <= '7'; ++k, ++i) v = 8 * v + (t[i] - '0');
        --i;
        s += static_cast<char>(v);
      } else {
        FUZZ_CHECK(t[i] == '"' || t[i] == '\\');
        s += t[i];
      }
    }
    out.push_back(s);
    code += "\"\"";
  }
}

void check_header(const tools::MjcfDescription& d) {
  const std::string h = tools::description_header(d, "Fuzzed", "fuzz.xml");
  std::vector<std::string> lit;
  std::string code;
  literals(h, lit, code);
  std::vector<std::string> want = {"core/model/description.h", "Fuzzed"};
  for (const auto& n : d.nodes) want.push_back(n.name);
  for (const auto& f : d.frames) want.push_back(f.name);
  for (const auto& j : d.joints) want.push_back(j.name);
  FUZZ_CHECK(lit == want);
  // printf's spellings of non-finite values, as whole tokens (identifiers may contain them)
  auto ident = [](char ch) { return std::isalnum(static_cast<unsigned char>(ch)) || ch == '_'; };
  for (size_t p = 0; p < code.size();) {
    if (!ident(code[p])) {
      ++p;
      continue;
    }
    size_t e = p;
    while (e < code.size() && ident(code[e])) ++e;
    const std::string tok = code.substr(p, e - p);
    FUZZ_CHECK(tok != "nan" && tok != "inf" && tok != "NaN" && tok != "INF");
    p = e;
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static bool once = [] {
    mju_user_warning = quiet;
    mju_user_error = fatal;
    return true;
  }();
  (void)once;
  const std::string xml(reinterpret_cast<const char*>(data), size);
  if (size == 0 || skipped(xml)) return 0;
  mj_defaultVFS(&g_vfs);
  if (mj_makeEmptyFileVFS(&g_vfs, "fuzz.xml", static_cast<int>(size)) != 0) return 0;
  const int i = mj_findFileVFS(&g_vfs, "fuzz.xml");
  FUZZ_CHECK(i >= 0);
  std::memcpy(g_vfs.filedata[i], data, size);
  char err[1000] = {0};
  mjModel* m = mj_loadXML("fuzz.xml", &g_vfs, err, sizeof err);
  mj_deleteVFS(&g_vfs);
  if (m == nullptr) return 0;  // MuJoCo rejected it: mjcf2model exits with code 2
  try {
    const tools::MjcfDescription d = tools::describe_mjcf(m);
    check_tree(m, d);
    check_frames_joints(m, d);
    check_header(d);
  } catch (const tools::MjcfError&) {
    // the documented refusals: mjcf2model exits with code 2
  }
  mj_deleteModel(m);
  return 0;
}
