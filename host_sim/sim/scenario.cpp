#include "host_sim/sim/scenario.h"

#include <cmath>

namespace hqpctl::sim {

double Push::impulse() const {
  return std::sqrt(force[0] * force[0] + force[1] * force[1] + force[2] * force[2]) * duration;
}

namespace {

std::vector<Scenario> all_scenarios() {
  std::vector<Scenario> v;
  {
    Scenario s;
    s.name = "stand";
    s.description = "from the crouch keyframe up to the stand posture in 1 s, then hold";
    s.duration = 3.0;
    s.start_crouched = true;
    s.settle_time = 1.5;
    v.push_back(s);
  }
  {
    Scenario s;
    s.name = "push";
    s.description =
        "standing; lateral pushes of 80 N for 0.1 s (8 N s, 0.58 m/s on 13.7 kg) at 1.0 s (+y) and 2.0 s (-y)";
    s.duration = 3.0;
    s.settle_time = 0.5;
    s.pushes.push_back({1.0, 0.1, {0.0, 80.0, 0.0}});
    s.pushes.push_back({2.0, 0.1, {0.0, -80.0, 0.0}});
    s.snapshots = {0.5, 1.1, 1.3, 2.1, 2.3, 2.999};
    v.push_back(s);
  }
  {
    Scenario s;
    s.name = "three-legs";
    s.description = "standing; at 0.5 s shift the weight and lift the front-left foot, hold";
    s.duration = 4.0;
    s.settle_time = 0.5;
    s.three_legs_at = 0.5;
    s.snapshots = {0.4, 1.0, 1.6, 2.0, 2.5, 3.999};
    v.push_back(s);
  }
  {
    Scenario s;
    s.name = "drive-fault";
    s.description =
        "standing; at 1.0 s the FR knee drive stops answering: all drives damp for 0.2 s, then disable (the robot sits "
        "down)";
    s.duration = 2.0;
    s.settle_time = 0.5;
    s.fault_at = 1.0;
    s.fault_joint = 5;
    s.snapshots = {0.9, 1.05, 1.1, 1.2, 1.3, 1.999};
    v.push_back(s);
  }
  {
    Scenario s;
    s.name = "hold";
    s.description = "standing, nothing happens: the base scenario of the --fault runs (faults from 0.5 s)";
    s.duration = 1.5;
    s.settle_time = 0.3;
    s.snapshots = {0.4, 0.55, 0.7, 0.9, 1.1, 1.499};
    v.push_back(s);
  }
  return v;
}

}  // namespace

std::array<double, 3> push_at(const Scenario& s, double t) {
  std::array<double, 3> f{0.0, 0.0, 0.0};
  for (const Push& p : s.pushes) {
    if (t >= p.start - 1e-9 && t < p.start + p.duration - 1e-9) {
      for (std::size_t a = 0; a < 3; ++a) f[a] += p.force[a];
    }
  }
  return f;
}

bool find_scenario(const std::string& name, Scenario* out) {
  for (const Scenario& s : all_scenarios()) {
    if (s.name == name) {
      *out = s;
      return true;
    }
  }
  return false;
}

std::vector<std::string> scenario_names() {
  std::vector<std::string> n;
  for (const Scenario& s : all_scenarios()) n.push_back(s.name);
  return n;
}

}  // namespace hqpctl::sim
