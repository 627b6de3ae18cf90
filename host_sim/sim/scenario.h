#pragma once
// The scenarios of hqp_sim: what happens to the robot, when. Data only; run.cpp plays them.
#include <array>
#include <string>
#include <vector>

namespace hqpctl::sim {

struct Push {
  double start = 0.0;             // s
  double duration = 0.0;          // s
  std::array<double, 3> force{};  // N, world frame, at the base's center of mass
  double impulse() const;         // |force| * duration, N s
};

struct Scenario {
  std::string name;
  std::string description;
  double duration = 3.0;        // s of simulated time
  bool start_crouched = false;  // start from the model's "crouch" keyframe, else "stand"
  double settle_time = 1.5;     // s after which "holding" is judged (tilt, height error)
  std::vector<Push> pushes;
  double three_legs_at = -1.0;    // s: switch to three-legs mode (lift the front-left foot)
  double fault_at = -1.0;         // s: drive `fault_joint` stops answering
  int fault_joint = 5;            // index into the model's joints (5 = FR knee)
  std::vector<double> snapshots;  // s: times of the 6 rendered pictures; empty = evenly spaced
};

// Sum of the pushes active at time t (the robot side applies it during that cycle's step).
std::array<double, 3> push_at(const Scenario& s, double t);

// stand, push, three-legs, drive-fault, hold. False when the name is unknown.
bool find_scenario(const std::string& name, Scenario* out);
std::vector<std::string> scenario_names();

}  // namespace hqpctl::sim
