#include "host_sim/sim/fault_spec.h"

#include <cmath>
#include <cstdlib>
#include <sstream>

namespace hqpctl::sim {
namespace {

struct KindInfo {
  FaultKind kind;
  const char* name;
  const char* keys;  // accepted keys besides at and for, space separated
};

constexpr KindInfo kKinds[] = {
    {FaultKind::drop, "drop", " rate count joint dir "},
    {FaultKind::delay, "delay", " rate count joint dir cycles "},
    {FaultKind::duplicate, "duplicate", " rate count joint dir "},
    {FaultKind::corrupt, "corrupt", " rate count joint dir bits recover "},
    {FaultKind::wrong_id, "wrongid", " rate count joint as "},
    {FaultKind::flood, "flood", " n id "},
    {FaultKind::frozen, "frozen", " rate count joint "},
    {FaultKind::garbage, "garbage", " rate count joint "},
    {FaultKind::spoof, "spoof", " rate count joint offset "},
    {FaultKind::bus_off, "busoff", " node "},
};

bool to_double(const std::string& s, double* v) {
  char* end = nullptr;
  *v = std::strtod(s.c_str(), &end);
  return !s.empty() && end && *end == '\0' && std::isfinite(*v);
}

bool to_uint(const std::string& s, unsigned long max, unsigned long* v) {
  char* end = nullptr;
  *v = std::strtoul(s.c_str(), &end, 0);  // 0x... accepted
  return !s.empty() && s[0] != '-' && end && *end == '\0' && *v <= max;
}

// A joint index 0..n-1, or one of the names the kind allows.
bool to_joint(const std::string& s, int n, bool allow_all, bool allow_imu, int* j) {
  if (allow_all && s == "all") {
    *j = kAllJoints;
    return true;
  }
  if (allow_imu && s == "imu") {
    *j = kImuTarget;
    return true;
  }
  unsigned long v = 0;
  if (!to_uint(s, static_cast<unsigned long>(n - 1), &v)) return false;
  *j = static_cast<int>(v);
  return true;
}

bool kind_has_direction(FaultKind k) {
  return k == FaultKind::drop || k == FaultKind::delay || k == FaultKind::duplicate || k == FaultKind::corrupt;
}

void set_kind_defaults(FaultSpec* f) {
  switch (f->kind) {
    case FaultKind::corrupt:
      f->direction = FaultDirection::both;
      break;
    case FaultKind::wrong_id:
    case FaultKind::frozen:
    case FaultKind::garbage:
    case FaultKind::spoof:
      f->joint = 5;
      break;  // the FR knee, as in the drive-fault scenario
    default:
      break;
  }
}

bool apply_key(const std::string& key, const std::string& val, int nj, FaultSpec* f, std::string* error) {
  double d = 0.0;
  unsigned long u = 0;
  const bool imu_ok = kind_has_direction(f->kind);
  const bool all_ok = f->kind != FaultKind::wrong_id;
  bool ok = true;
  if (key == "rate") {
    ok = to_double(val, &d) && d > 0.0 && d <= 1.0;
    f->rate = d;
  } else if (key == "at") {
    ok = to_double(val, &d) && d >= 0.0;
    f->at = d;
  } else if (key == "for") {
    ok = to_double(val, &d) && d > 0.0;
    f->duration = d;
  } else if (key == "recover") {
    ok = to_double(val, &d) && d >= 0.0;
    f->recover = d;
  } else if (key == "offset") {
    ok = to_double(val, &d) && std::fabs(d) <= 25.0;
    f->offset = d;
  } else if (key == "count") {
    ok = to_uint(val, 1000000000ul, &u) && u > 0;
    f->count = static_cast<long long>(u);
  } else if (key == "cycles") {
    ok = to_uint(val, 1000, &u) && u > 0;
    f->cycles = static_cast<unsigned>(u);
  } else if (key == "bits") {
    ok = to_uint(val, 64, &u) && u > 0;
    f->bits = static_cast<unsigned>(u);
  } else if (key == "n") {
    ok = to_uint(val, kMaxFloodPerCycle, &u) && u > 0;
    f->per_cycle = static_cast<unsigned>(u);
  } else if (key == "id") {
    ok = to_uint(val, 0x7FF, &u);
    f->id = static_cast<std::uint32_t>(u);
  } else if (key == "joint") {
    ok = to_joint(val, nj, all_ok, imu_ok, &f->joint);
  } else if (key == "as") {
    ok = to_joint(val, nj, false, false, &f->as_joint);
  } else if (key == "node") {
    f->node = kControllerNode;
    ok = val == "controller" || to_joint(val, nj, false, false, &f->node);
  } else if (key == "dir") {
    ok = val == "reply" || val == "cmd" || val == "both";
    f->direction = val == "cmd"    ? FaultDirection::command
                   : val == "both" ? FaultDirection::both
                                   : FaultDirection::reply;
  }
  if (!ok) *error = "bad value '" + val + "' for " + key;
  return ok;
}

}  // namespace

const char* to_string(FaultKind k) {
  for (const KindInfo& i : kKinds) {
    if (i.kind == k) return i.name;
  }
  return "?";
}

bool parse_fault_spec(const std::string& text, int num_joints, FaultSpec* out, std::string* error) {
  FaultSpec f;
  f.text = text;
  const std::size_t colon = text.find(':');
  const std::string name = text.substr(0, colon);
  const KindInfo* info = nullptr;
  for (const KindInfo& i : kKinds) {
    if (name == i.name) info = &i;
  }
  if (!info) {
    *error = "unknown fault kind '" + name + "'";
    return false;
  }
  f.kind = info->kind;
  set_kind_defaults(&f);
  std::string rest = colon == std::string::npos ? std::string() : text.substr(colon + 1);
  while (!rest.empty()) {
    const std::size_t comma = rest.find(',');
    const std::string item = rest.substr(0, comma);
    rest = comma == std::string::npos ? std::string() : rest.substr(comma + 1);
    const std::size_t eq = item.find('=');
    if (eq == std::string::npos || eq == 0) {
      *error = "expected key=value, got '" + item + "'";
      return false;
    }
    const std::string key = item.substr(0, eq), val = item.substr(eq + 1);
    const bool common = key == "at" || key == "for";
    if (!common && std::string(info->keys).find(" " + key + " ") == std::string::npos) {
      std::string keys = "at, for";
      std::istringstream in(info->keys);
      for (std::string k; in >> k;) keys += ", " + k;
      *error = std::string("'") + key + "' is not a parameter of " + info->name + " (it takes " + keys + ")";
      return false;
    }
    if (!apply_key(key, val, num_joints, &f, error)) return false;
  }
  if (f.kind == FaultKind::wrong_id && f.as_joint < 0) f.as_joint = (f.joint + 1) % num_joints;
  if (f.kind == FaultKind::wrong_id && f.as_joint == f.joint) {
    *error = "wrongid: 'as' must name another joint";
    return false;
  }
  *out = f;
  return true;
}

const char* fault_syntax_help() {
  return "  --fault KIND[:key=value,...]   inject a bus fault (repeatable; seeded by --seed)\n"
         "      every kind: at=S (start, default 1.0 s)  for=S (duration, default: to the end)\n"
         "      frame kinds: rate=P (per matching frame, default 1)  count=N (at most N frames)\n"
         "                   joint=0..11|all (whose frames; imu for drop/delay/duplicate/corrupt)\n"
         "      drop, delay, duplicate, corrupt: dir=reply|cmd|both (default reply; corrupt both)\n"
         "      delay:cycles=N (default 1)      corrupt:bits=N (flips, default 1),recover=S\n"
         "      wrongid:joint=J,as=M            frozen:joint=J   garbage:joint=J  (default J = 5)\n"
         "      spoof:joint=J,offset=RAD (0.2)  flood:n=N (per cycle, 50),id=0xHHH (0x000)\n"
         "      busoff:node=controller|J        e.g. --fault drop:joint=5,count=2 --fault corrupt:rate=0.01\n";
}

}  // namespace hqpctl::sim
