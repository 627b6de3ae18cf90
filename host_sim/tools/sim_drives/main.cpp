// sim_drives: the simulated robot as its own process on a SocketCAN bus: the MuJoCo plant,
// 12 MIT-mode drives (motor ids 1..12, replies on id 0) and the IMU stand-in (ids 0x090..0x096),
// in lockstep with whatever controller sends SYNC (0x080) after its commands; it answers each
// cycle with STEP_DONE (0x081). Start it first, then `hqp_sim --can IFACE --external-drives`
// with the same --scenario; or put real drives on the bus instead of this program.
#include <cstdio>
#include <cstdlib>
#include <string>

#include "host_sim/plant/mujoco_plant.h"
#include "host_sim/sim/run.h"
#include "host_sim/sim/scenario.h"
#include "host_sim/sim/sim_bus.h"
#include "host_sim/sim/sim_robot.h"

int main(int argc, char** argv) {
  using namespace hqpctl::sim;
  std::string iface, scenario = "stand", model;
  SimRobotOptions ro;
  ro.noise_q = 1e-4;
  ro.noise_qd = 1e-3;
  double duration = -1.0;
  unsigned first_timeout_ms = 10000, timeout_ms = 2000;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool has = i + 1 < argc;
    if (a == "--can" && has)
      iface = argv[++i];
    else if (a == "--scenario" && has)
      scenario = argv[++i];
    else if (a == "--model" && has)
      model = argv[++i];
    else if (a == "--seed" && has)
      ro.seed = std::strtoull(argv[++i], nullptr, 10);
    else if (a == "--noise-q" && has)
      ro.noise_q = std::atof(argv[++i]);
    else if (a == "--noise-qd" && has)
      ro.noise_qd = std::atof(argv[++i]);
    else if (a == "--reply-delay" && has)
      ro.reply_delay_cycles = static_cast<std::uint32_t>(std::atoi(argv[++i]));
    else if (a == "--duration" && has)
      duration = std::atof(argv[++i]);
    else if (a == "--timeout-ms" && has)
      timeout_ms = static_cast<unsigned>(std::atoi(argv[++i]));
    else if (a == "--first-timeout-ms" && has)
      first_timeout_ms = static_cast<unsigned>(std::atoi(argv[++i]));
    else {
      std::fprintf(stderr,
                   "usage: sim_drives --can IFACE [--scenario NAME] [--duration S] [--seed N] [--noise-q RAD]\n"
                   "                  [--noise-qd RAD_S] [--reply-delay N] [--model FILE] [--timeout-ms N]\n"
                   "                  [--first-timeout-ms N]\n");
      return 2;
    }
  }
  Scenario sc;
  if (iface.empty() || !find_scenario(scenario, &sc)) {
    std::fprintf(stderr, "sim_drives: need --can IFACE and a known --scenario\n");
    return 2;
  }
  MujocoPlant plant;
  if (plant.load(model.empty() ? default_model_path() : model) != PlantStatus::ok) {
    std::fprintf(stderr, "sim_drives: %s\n", plant.error().c_str());
    return 2;
  }
  std::vector<double> q;
  if (!plant.keyframe_joints(sc.start_crouched ? "crouch" : "stand", &q)) {
    std::fprintf(stderr, "sim_drives: the model has no stand/crouch keyframe\n");
    return 2;
  }
  plant.reset(q.data());
  SimBuses buses;
  std::string err;
  if (!open_robot_bus(iface, &buses, &err)) {
    std::fprintf(stderr, "sim_drives: %s\n", err.c_str());
    return 1;
  }
  SimRobot robot(plant, ro);
  const double dt = plant.timestep();
  const long long cycles = std::llround((duration > 0 ? duration : sc.duration) / dt);
  const long long fault_cycle = sc.fault_at >= 0.0 ? std::llround(sc.fault_at / dt) : -1;
  std::printf("sim_drives: %s, scenario %s, %lld cycles: waiting for SYNC\n", iface.c_str(), sc.name.c_str(), cycles);
  std::fflush(stdout);
  for (long long k = 0; k < cycles; ++k) {
    robot.set_push(push_at(sc, static_cast<double>(k) * dt));
    if (k == fault_cycle) robot.set_drive_silent(sc.fault_joint, true);
    const LockstepStatus s = robot.serve_cycle(*buses.robot, (k == 0 ? first_timeout_ms : timeout_ms) * 1000u);
    if (s != LockstepStatus::ok) {
      std::fprintf(stderr, "sim_drives: cycle %lld: %s\n", k, to_string(s));
      return 1;
    }
  }
  const BaseState b = plant.base();
  std::printf("sim_drives: served %lld cycles; final base height %.4f m, tilt %.3f deg\n", cycles, b.position[2],
              base_tilt(b) * 180.0 / 3.14159265358979323846);
  return 0;
}
