#include "host_sim/sim/run.h"

#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <sys/stat.h>
#include <thread>
#include <vector>

#include "firmware/control_loop/can_imu.h"
#include "firmware/control_loop/control_loop.h"
#include "firmware/control_loop/joint_feedback_limits.h"
#include "firmware/control_loop/stand_controller.h"
#include "hal/can/loopback_bus.h"
#include "hal/mit/mit_joint_driver.h"
#include "host_sim/plant/mujoco_plant.h"
#include "host_sim/sim/csv_log.h"
#include "host_sim/sim/lockstep.h"
#include "host_sim/sim/sim_bus.h"
#include "host_sim/sim/sim_robot.h"
#include "host_sim/sim/wbc_setup.h"
#if HQPCTL_HAVE_RENDER
#include "host_sim/plant/offscreen_renderer.h"
#endif

namespace hqpctl::sim {
namespace {

double process_cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

std::int64_t thread_cpu_ns() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

constexpr double kPi = 3.14159265358979323846;
constexpr double kGravity = 9.81;

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

bool make_dirs(const std::string& path) {
  std::string cur;
  for (std::size_t i = 0; i <= path.size(); ++i) {
    if (i == path.size() || path[i] == '/') {
      if (!cur.empty()) mkdir(cur.c_str(), 0755);
    }
    if (i < path.size()) cur += path[i];
  }
  struct stat st {};
  return stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

std::vector<std::string> log_columns(int nj, int nl) {
  std::vector<std::string> c = {"t", "phase", "faults", "base_x", "base_y", "base_z", "quat_w", "quat_x",
                                "quat_y", "quat_z", "tilt_deg"};
  for (int j = 0; j < nj; ++j) {
    const std::string s = std::to_string(j);
    for (const char* n : {"q", "qd", "q_des", "qd_des", "kp", "kd", "tau_ff", "tau_meas", "tau"}) c.push_back(n + s);
  }
  for (int l = 0; l < nl; ++l) {
    const std::string s = std::to_string(l);
    for (const char* a : {"_x", "_y", "_z"}) c.push_back("f" + s + a);
  }
  for (int l = 0; l < nl; ++l) c.push_back("fplan" + std::to_string(l) + "_z");
  c.insert(c.end(), {"push_x", "push_y", "push_z", "iterations", "solve_us"});
  return c;
}

}  // namespace

std::string default_model_path() { return HQPCTL_DEFAULT_MODEL; }

int run_scenario(const RunOptions& o, RunSummary* out) {
  RunSummary& s = *out;
  s = RunSummary{};
  const Scenario& sc = o.scenario;
  s.scenario = sc.name;
  const double duration = o.duration > 0.0 ? o.duration : sc.duration;

  // --- the plant (also on the controller side when the drives run elsewhere: it gives the
  // model's keyframes and the stand height for the summary) ---
  MujocoPlant plant;
  const std::string model = o.model_path.empty() ? default_model_path() : o.model_path;
  if (plant.load(model) != PlantStatus::ok) {
    s.error = plant.error();
    return 2;
  }
  if (plant.num_joints() != firmware::kNumJoints || plant.num_legs() != firmware::kNumLegs) {
    s.error = "the model must have 4 legs with 3 joints each";
    return 2;
  }
  std::vector<double> stand_q, crouch_q;
  if (!plant.keyframe_joints("stand", &stand_q) || !plant.keyframe_joints("crouch", &crouch_q)) {
    s.error = "the model needs keyframes named \"stand\" and \"crouch\"";
    return 2;
  }
  plant.reset(stand_q.data());
  s.stand_height_m = plant.base().position[2];
  plant.reset(sc.start_crouched ? crouch_q.data() : stand_q.data());
  const double dt = plant.timestep();
  const long long cycles = static_cast<long long>(std::llround(duration / dt));

  // --- the buses: the controller's and the robot side's ends ---
  SimBuses buses;
  if (!open_sim_buses(o.can_interface, !o.external_drives, &buses, &s.error)) return 1;
  s.bus = buses.description + (o.external_drives ? " (drives in sim_drives)" : "");
  LockstepControllerBus lbus(*buses.controller, o.wall_timeout_ms * 1000u);

  // --- the controller side: MIT drivers, IMU receiver, controller, control loop ---
  std::vector<hal::MitJointDriver> drivers;
  drivers.reserve(firmware::kNumJoints);
  hal::JointDriver* ptrs[firmware::kNumJoints];
  for (int j = 0; j < firmware::kNumJoints; ++j) {
    hal::MitDriverConfig c;
    c.motor_id = static_cast<std::uint8_t>(1 + j);
    c.reply_can_id = 0;
    c.limits = limits_for_joint(j);
    drivers.emplace_back(lbus, c);
  }
  for (int j = 0; j < firmware::kNumJoints; ++j) ptrs[j] = &drivers[static_cast<std::size_t>(j)];
  firmware::CanImuReceiver<double> imu(firmware::kDefaultImuBaseId);

  firmware::StandControllerOptions<double> pd_opt;
  for (int j = 0; j < firmware::kNumJoints; ++j) pd_opt.stand_q[static_cast<std::size_t>(j)] = stand_q[static_cast<std::size_t>(j)];
  firmware::StandController<double> pd(pd_opt);
  std::unique_ptr<WbcSetup> wbc;
  firmware::Controller<double>* controller = &pd;
  if (o.controller == ControllerKind::wbc) {
    wbc = make_wbc_setup(stand_q, s.stand_height_m, &s.error);
    if (!wbc) return 1;
    controller = wbc->controller();
  }
  s.controller = controller->name();
  firmware::ControlLoopOptions<double> lo;
  lo.period = dt;
  lo.supervision.reply_deadline_cycles = 3;  // the documented bound: damping 3 cycles after the last reply
  // Feedback plausibility: the simulated model's joint ranges (the MJCF the robot description
  // is generated from) and each joint's drive ranges.
  for (int j = 0; j < firmware::kNumJoints; ++j) {
    lo.joint_limits[static_cast<std::size_t>(j)] =
        firmware::joint_feedback_limits(plant.joint_lower(j), plant.joint_upper(j), limits_for_joint(j));
  }
  firmware::ControlLoop<double> loop(lbus, ptrs, *controller, imu, lo, &thread_cpu_ns);

  // --- the robot side, in this process unless sim_drives plays it ---
  SimRobotOptions ro;
  ro.seed = o.seed;
  ro.noise_q = o.noise_q;
  ro.noise_qd = o.noise_qd;
  ro.reply_delay_cycles = o.reply_delay_cycles;
  std::unique_ptr<SimRobot> robot;
  if (!o.external_drives) robot = std::make_unique<SimRobot>(plant, ro);

  CsvLog log;
  if (!o.out_dir.empty()) {
    if (!make_dirs(o.out_dir)) {
      s.error = "cannot create " + o.out_dir;
      return 1;
    }
    s.csv_path = o.out_dir + "/" + sc.name + ".csv";
    if (!log.open(s.csv_path, log_columns(firmware::kNumJoints, firmware::kNumLegs))) {
      s.error = "cannot write " + s.csv_path;
      return 1;
    }
  }

  // Rendered snapshots: 6 tiles (3 x 2) at evenly spaced times, in one PNG.
  constexpr int kTiles = 6, kTileW = 400, kTileH = 300;
  std::vector<unsigned char> sheet;
  std::vector<long long> snap_cycles;
#if HQPCTL_HAVE_RENDER
  std::unique_ptr<OffscreenRenderer> renderer;
  if (o.render && robot && !o.out_dir.empty()) {
    renderer = std::make_unique<OffscreenRenderer>();
    std::string rerr;
    if (!renderer->init(plant, kTileW, kTileH, &rerr)) {
      std::fprintf(stderr, "hqp_sim: no rendering: %s\n", rerr.c_str());
      renderer.reset();
    } else {
      sheet.assign(static_cast<std::size_t>(3 * kTileW) * (2 * kTileH) * 3, 255);
      for (int i = 0; i < kTiles; ++i) {
        const bool given = sc.snapshots.size() == static_cast<std::size_t>(kTiles);
        const long long c = given ? std::llround(sc.snapshots[static_cast<std::size_t>(i)] / dt)
                                  : i * (cycles - 1) / (kTiles - 1);
        snap_cycles.push_back(std::min(c, cycles - 1));
      }
    }
  }
#else
  if (o.render) std::fprintf(stderr, "hqp_sim: built without EGL/libOpenGL: no --render\n");
#endif
  std::vector<double> solve_us;
  double fz_ratio_sum = 0.0;
  long long fz_ratio_n = 0;
  const double mg = plant.total_mass() * kGravity;
  const long long fault_cycle = sc.fault_at >= 0.0 ? std::llround(sc.fault_at / dt) : -1;
  const long long settle_cycle = std::llround(sc.settle_time / dt);
  s.fault_cycle = fault_cycle;
  const auto wall0 = std::chrono::steady_clock::now();
  const double cpu0 = process_cpu_s();
  lbus.start();
  std::uint32_t last_faults = 0;
  for (long long k = 0; k < cycles; ++k) {
    const double t = static_cast<double>(k) * dt;
    const std::int64_t now_ns = k * static_cast<std::int64_t>(std::llround(dt * 1e9));
    const std::array<double, 3> push = push_at(sc, t);
    if (robot) {
      robot->set_push(push);
      if (k == fault_cycle) robot->set_drive_silent(sc.fault_joint, true);
    }
    const firmware::Mode mode = sc.three_legs_at >= 0.0 && t >= sc.three_legs_at - 1e-9 ? firmware::Mode::three_legs
                                                                                          : firmware::Mode::stand;
    buses.set_time_ns(now_ns);
    lbus.set_time_ns(now_ns);
    const firmware::CycleReport<double>& rep = loop.step(mode);
    if (lbus.status() != LockstepStatus::ok) {
      s.error = std::string("controller side: ") + to_string(lbus.status());
      break;
    }
    if (lbus.end_cycle() != hal::TxStatus::kOk) {
      s.error = "controller side: cannot send SYNC";
      break;
    }
    if (robot) {
      const LockstepStatus rs = robot->serve_cycle(*buses.robot, o.wall_timeout_ms * 1000u);
      if (rs != LockstepStatus::ok) {
        s.error = std::string("robot side: ") + to_string(rs) + (rs == LockstepStatus::plant_failed ? ": " + plant.error() : "");
        break;
      }
    }
    // --- bookkeeping: the log row and the summary ---
    const firmware::RobotState<double>& st = loop.state();
    BaseState truth;
    if (robot) {
      truth = plant.base();
    } else {
      truth.position = st.base.position;
      truth.quat_wxyz = st.base.quat_wxyz;
    }
    const double tilt = base_tilt(truth);
    if (rep.faults != last_faults) {
      for (std::uint32_t b = rep.faults & ~last_faults; b; b &= b - 1) ++s.faults_seen;
      last_faults = rep.faults;
    }
    if (s.damping_cycle < 0 && rep.phase >= firmware::LoopPhase::damping) s.damping_cycle = k;
    if (rep.phase == firmware::LoopPhase::running && rep.controller_ns > 0) solve_us.push_back(1e-3 * static_cast<double>(rep.controller_ns));
    double fz = 0.0;
    for (int l = 0; l < firmware::kNumLegs; ++l) {
      const auto f = plant.leg_contact_force(l);
      fz += f[2];
      s.max_foot_force_n = std::max(s.max_foot_force_n, std::sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]));
    }
    if (k >= settle_cycle && robot) {
      s.max_tilt_deg = std::max(s.max_tilt_deg, tilt * 180.0 / kPi);
      s.max_height_error_m = std::max(s.max_height_error_m, std::fabs(truth.position[2] - s.stand_height_m));
      fz_ratio_sum += fz / mg;
      ++fz_ratio_n;
    }
    if (robot && (plant.base_ground_contact() || tilt > kPi / 4)) s.fell = true;
    s.final_height_m = truth.position[2];
    if (log.is_open()) {
      log.add(t);
      log.add_int(static_cast<int>(rep.phase));
      log.add_int(rep.faults);
      for (double v : truth.position) log.add(v);
      for (double v : truth.quat_wxyz) log.add(v);
      log.add(tilt * 180.0 / kPi);
      for (int j = 0; j < firmware::kNumJoints; ++j) {
        const auto i = static_cast<std::size_t>(j);
        const firmware::JointSetpoint<double>& sp = loop.sent()[i];
        log.add(st.q[i]);
        log.add(st.qd[i]);
        log.add(sp.q_des);
        log.add(sp.qd_des);
        log.add(sp.kp);
        log.add(sp.kd);
        log.add(sp.tau_ff);
        log.add(st.tau[i]);
        log.add(robot ? robot->applied_torque(j) : st.tau[i]);
      }
      for (int l = 0; l < firmware::kNumLegs; ++l) {
        for (double v : plant.leg_contact_force(l)) log.add(robot ? v : 0.0);
      }
      for (int l = 0; l < firmware::kNumLegs; ++l) log.add(loop.output().contact_force[static_cast<std::size_t>(l)][2]);
      for (double v : push) log.add(v);
      log.add_int(rep.solver_iterations);
      log.add(o.log_timing ? 1e-3 * static_cast<double>(rep.controller_ns) : 0.0);
      log.end_row();
    }
#if HQPCTL_HAVE_RENDER
    for (int i = 0; renderer && i < kTiles; ++i) {
      if (snap_cycles[static_cast<std::size_t>(i)] != k) continue;
      std::vector<unsigned char> img;
      if (!renderer->render(plant, &img)) continue;
      const int w = renderer->width(), h = renderer->height();
      const std::size_t x0 = static_cast<std::size_t>((i % 3) * kTileW), y0 = static_cast<std::size_t>((i / 3) * kTileH);
      for (int y = 0; y < h; ++y) {
        std::memcpy(&sheet[((y0 + static_cast<std::size_t>(y)) * 3 * kTileW + x0) * 3],
                    &img[static_cast<std::size_t>(y) * static_cast<std::size_t>(w) * 3], static_cast<std::size_t>(w) * 3);
      }
    }
#endif
    ++s.cycles;
    if (o.realtime) std::this_thread::sleep_until(wall0 + std::chrono::nanoseconds(now_ns + static_cast<std::int64_t>(dt * 1e9)));
  }
  log.close();
  s.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  s.cpu_seconds = process_cpu_s() - cpu0;
  s.sim_seconds = static_cast<double>(s.cycles) * dt;
  s.solve_us_median = median(solve_us);
  s.solve_us_max = solve_us.empty() ? 0.0 : *std::max_element(solve_us.begin(), solve_us.end());
  s.mean_vertical_force_ratio = fz_ratio_n ? fz_ratio_sum / static_cast<double>(fz_ratio_n) : 0.0;
  s.completed = s.error.empty() && s.cycles == cycles;
#if HQPCTL_HAVE_RENDER
  if (renderer && !sheet.empty()) {
    s.frames_path = o.out_dir + "/" + sc.name + "_frames.png";
    if (!write_png(s.frames_path, 3 * kTileW, 2 * kTileH, sheet)) s.frames_path = "(cannot write frames)";
  }
#endif
  if (s.completed && log.columns() > 0 && o.plot && !s.csv_path.empty()) {
    s.png_path = o.out_dir + "/" + sc.name + ".png";
    const std::string cmd = "gnuplot -e \"csv='" + s.csv_path + "'; png='" + s.png_path + "'; title='hqp_sim " +
                            sc.name + " (" + s.controller + ", " + buses.description + ")'\" " + HQPCTL_PLOT_SCRIPT +
                            " 2> " + o.out_dir + "/gnuplot.log";
    if (std::system(cmd.c_str()) != 0) s.png_path = "(gnuplot failed: see " + o.out_dir + "/gnuplot.log)";
  }
  return s.completed ? 0 : 1;
}

std::string format_summary(const RunSummary& s) {
  char buf[2048];
  std::snprintf(
      buf, sizeof(buf),
      "scenario        %s\n"
      "controller      %s\n"
      "bus             %s\n"
      "simulated       %.3f s in %.3f s wall (%.3gx real time), %lld cycles\n"
      "                %.3f s CPU (%.3gx real time per CPU second)\n"
      "max tilt        %.3f deg (after settling)\n"
      "height error    %.2f mm max (stand height %.4f m, final %.4f m)\n"
      "contact forces  sum f_z / (m g) = %.3f (mean after settling), max single foot %.1f N\n"
      "controller step %.1f us median, %.1f us max (thread CPU time)\n"
      "faults seen     %lld%s\n"
      "fell            %s\n"
      "result          %s%s\n",
      s.scenario.c_str(), s.controller.c_str(), s.bus.c_str(), s.sim_seconds, s.wall_seconds,
      s.wall_seconds > 0 ? s.sim_seconds / s.wall_seconds : 0.0, s.cycles, s.cpu_seconds,
      s.cpu_seconds > 0 ? s.sim_seconds / s.cpu_seconds : 0.0, s.max_tilt_deg, 1e3 * s.max_height_error_m,
      s.stand_height_m, s.final_height_m, s.mean_vertical_force_ratio, s.max_foot_force_n, s.solve_us_median,
      s.solve_us_max, s.faults_seen,
      s.fault_cycle >= 0 ? (std::string(" (drive fault injected at cycle ") + std::to_string(s.fault_cycle) +
                            ", all drives damping from cycle " + std::to_string(s.damping_cycle) + ": " +
                            std::to_string(s.damping_cycle - s.fault_cycle) + " cycles)")
                               .c_str()
                         : "",
      s.fell ? "yes" : "no", s.completed ? "completed" : "FAILED: ", s.error.c_str());
  std::string r = buf;
  if (!s.csv_path.empty()) r += "log             " + s.csv_path + "\n";
  if (!s.png_path.empty()) r += "plot            " + s.png_path + "\n";
  if (!s.frames_path.empty()) r += "frames          " + s.frames_path + " (6 snapshots, left to right, top to bottom)\n";
  return r;
}

}  // namespace hqpctl::sim
