#include "host_sim/sim/run.h"

#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <sstream>
#include <sys/stat.h>
#include <thread>
#include <vector>

#include <mujoco/mujoco.h>

#include "firmware/control_loop/can_imu.h"
#include "firmware/control_loop/control_loop.h"
#include "firmware/control_loop/joint_feedback_limits.h"
#include "firmware/control_loop/stand_controller.h"
#include "hal/can/loopback_bus.h"
#include "hal/mit/mit_joint_driver.h"
#include "host_sim/plant/mujoco_plant.h"
#include "host_sim/sim/csv_log.h"
#include "host_sim/sim/lockstep.h"
#include "host_sim/sim/pil.h"
#include "host_sim/sim/recorder.h"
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
constexpr int kNj = firmware::kNumJoints;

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
  std::vector<std::string> c = {"t",      "phase",  "faults", "base_x", "base_y",  "base_z",
                                "quat_w", "quat_x", "quat_y", "quat_z", "tilt_deg"};
  for (int j = 0; j < nj; ++j) {
    const std::string s = std::to_string(j);
    for (const char* n : {"q", "qd", "q_des", "qd_des", "kp", "kd", "tau_ff", "tau_meas", "tau"}) c.push_back(n + s);
  }
  for (int l = 0; l < nl; ++l) {
    const std::string s = std::to_string(l);
    for (const char* a : {"_x", "_y", "_z"}) c.push_back("f" + s + a);
  }
  for (int l = 0; l < nl; ++l) c.push_back("fplan" + std::to_string(l) + "_z");
  c.insert(c.end(), {"push_x", "push_y", "push_z", "iterations", "solve_us", "bus_faults", "bus_state"});
  return c;
}

// Rendered snapshots: 6 tiles (3 x 2) in one PNG.
constexpr int kTiles = 6, kTileW = 400, kTileH = 300;

// Everything one run holds; the phases below (setup, cycles, summary) fill and read it.
struct Run {
  Run(const RunOptions& options, RunSummary& summary) : o(options), s(summary) {}
  const RunOptions& o;
  RunSummary& s;
  MujocoPlant plant;
  std::vector<double> stand_q, crouch_q;
  double dt = 1e-3;
  long long cycles = 0;
  SimBuses buses;
  std::unique_ptr<FaultBus> wire;  // only with --fault
  std::unique_ptr<LockstepControllerBus> lbus;
  std::unique_ptr<RecordingBus> rec;  // only with --record: between the loop and lbus
  std::unique_ptr<BusMeter> meter;    // between the loop and rec/lbus: what a real bus would take
  hal::CanBus* robot_bus = nullptr;
  std::vector<hal::MitJointDriver> drivers;
  hal::JointDriver* ptrs[kNj] = {};
  firmware::CanImuReceiver<double> imu{firmware::kDefaultImuBaseId};
  firmware::CanImuSensorReceiver<double> imu_sensor{firmware::kDefaultImuSensorBaseId};
  double est_vel_sq = 0.0;
  std::unique_ptr<firmware::StandController<double>> pd;
  std::unique_ptr<WbcSetup> wbc;
  firmware::Controller<double>* controller = nullptr;
  std::unique_ptr<firmware::ControlLoop<double>> loop;
  std::unique_ptr<SimRobot> robot;
  std::unique_ptr<QemuController> qemu;  // processor in the loop: the controller is there
  CsvLog log;
#if HQPCTL_HAVE_RENDER
  std::unique_ptr<OffscreenRenderer> renderer;
#endif
  std::vector<unsigned char> sheet;
  std::vector<long long> snap_cycles;
  // Summary accumulators.
  std::vector<double> solve_us;
  double fz_ratio_sum = 0.0;
  long long fz_ratio_n = 0;
  long long settle_cycle = 0;
  std::uint32_t last_faults = 0;
};

// ---- setup ----

int setup_plant(Run& r) {
  RunSummary& s = r.s;
  const std::string model = r.o.model_path.empty() ? default_model_path() : r.o.model_path;
  if (r.plant.load(model) != PlantStatus::ok) {
    s.error = r.plant.error();
    return 2;
  }
  if (r.plant.num_joints() != kNj || r.plant.num_legs() != firmware::kNumLegs) {
    s.error = "the model must have 4 legs with 3 joints each";
    return 2;
  }
  if (!r.plant.keyframe_joints("stand", &r.stand_q) || !r.plant.keyframe_joints("crouch", &r.crouch_q)) {
    s.error = "the model needs keyframes named \"stand\" and \"crouch\"";
    return 2;
  }
  if (!r.o.faults.empty() && r.o.external_drives) {
    s.error = "--fault needs the robot side in this process (not --external-drives)";
    return 2;
  }
  r.plant.reset(r.stand_q.data());
  s.stand_height_m = r.plant.base().position[2];
  r.plant.reset(r.o.scenario.start_crouched ? r.crouch_q.data() : r.stand_q.data());
  r.dt = r.plant.timestep();
  const double duration = r.o.duration > 0.0 ? r.o.duration : r.o.scenario.duration;
  r.cycles = static_cast<long long>(std::llround(duration / r.dt));
  return 0;
}

FaultBusOptions fault_bus_options(const Run& r) {
  FaultBusOptions fo;
  fo.dt = r.dt;
  fo.seed = r.o.seed;
  for (int j = 0; j < kNj; ++j) {
    fo.joint_limits.push_back(limits_for_joint(j));
    JointCommandLimits cl;
    cl.drive = limits_for_joint(j);
    cl.q_min = r.plant.joint_lower(j);
    cl.q_max = r.plant.joint_upper(j);
    cl.tau_max = r.plant.joint_torque_limit(j);
    fo.command_limits.push_back(cl);
  }
  return fo;
}

// The two ends of the bus, with the faulty wire between them when faults are asked for.
int setup_buses(Run& r) {
  if (!open_sim_buses(r.o.can_interface, !r.o.external_drives, &r.buses, &r.s.error)) return 1;
  r.s.bus = r.buses.description + (r.o.external_drives ? " (drives in sim_drives)" : "");
  hal::CanBus* controller_bus = r.buses.controller;
  r.robot_bus = r.buses.robot;
  if (!r.o.faults.empty()) {
    r.wire = std::make_unique<FaultBus>(*r.buses.controller, *r.buses.robot, r.o.faults, fault_bus_options(r));
    r.wire->set_trace(r.o.trace_faults);
    controller_bus = &r.wire->controller_end();
    r.robot_bus = &r.wire->robot_end();
    r.s.bus += ", faults:";
    for (const FaultSpec& f : r.o.faults) r.s.bus += " " + f.text;
  }
  r.lbus = std::make_unique<LockstepControllerBus>(*controller_bus, r.o.wall_timeout_ms * 1000u);
  return 0;
}

// The radius of the first foot sphere: where the feet's points (sphere centres) rest above the
// ground, for the base estimator.
double foot_radius(const MujocoPlant& plant) {
  const mjModel* m = plant.mj_model();
  const int g = mj_name2id(m, mjOBJ_GEOM, "FL_foot");
  return g >= 0 ? m->geom_size[3 * g] : 0.0;
}

// The controller side: MIT drivers, the controller, the control loop.
int setup_controller(Run& r) {
  hal::CanBus* bus = r.lbus.get();
  if (!r.o.record_path.empty()) {
    r.rec = std::make_unique<RecordingBus>(*r.lbus);
    firmware::replay::Header h;
    h.period_s = r.dt;
    h.stand_height_m = r.s.stand_height_m;
    h.seed = r.o.seed;
    std::snprintf(h.scenario, sizeof(h.scenario), "%s", r.o.scenario.name.c_str());
    if (!r.rec->open(r.o.record_path, h)) {
      r.s.error = "cannot write " + r.o.record_path;
      return 1;
    }
    bus = r.rec.get();
  }
  if (r.o.can_bitrate <= 0) {
    r.s.error = "the CAN bitrate must be positive";
    return 2;
  }
  r.meter = std::make_unique<BusMeter>(*bus, r.o.can_bitrate, r.dt);
  bus = r.meter.get();
  r.drivers.reserve(kNj);
  for (int j = 0; j < kNj; ++j) {
    hal::MitDriverConfig c;
    c.motor_id = static_cast<std::uint8_t>(1 + j);
    c.reply_can_id = 0;
    c.limits = limits_for_joint(j);
    r.drivers.emplace_back(*bus, c);
  }
  for (int j = 0; j < kNj; ++j) r.ptrs[j] = &r.drivers[static_cast<std::size_t>(j)];
  firmware::StandControllerOptions<double> pd_opt;
  for (std::size_t j = 0; j < kNj; ++j) pd_opt.stand_q[j] = r.stand_q[j];
  r.pd = std::make_unique<firmware::StandController<double>>(pd_opt);
  r.controller = r.pd.get();
  if (r.o.estimate_base && r.o.controller != ControllerKind::wbc) {
    r.s.error = "the base estimate needs the whole-body controller";
    return 2;
  }
  if (r.o.controller == ControllerKind::wbc) {
    r.wbc = make_wbc_setup(r.stand_q, r.s.stand_height_m, &r.s.error, r.o.estimate_base ? foot_radius(r.plant) : -1.0);
    if (!r.wbc) return 1;
    r.controller = r.wbc->controller();
  }
  r.s.controller = r.controller->name();
  firmware::ControlLoopOptions<double> lo;
  lo.period = r.dt;
  lo.supervision.reply_deadline_cycles = 3;  // the documented bound: damping 3 cycles after the last reply
  // Feedback plausibility: the simulated model's joint ranges (the MJCF the robot description
  // is generated from) and each joint's drive ranges.
  for (int j = 0; j < kNj; ++j) {
    lo.joint_limits[static_cast<std::size_t>(j)] =
        firmware::joint_feedback_limits(r.plant.joint_lower(j), r.plant.joint_upper(j), limits_for_joint(j));
  }
  if (r.o.estimate_base) lo.base_source = firmware::BaseSource::kImuSensor;
  r.loop = std::make_unique<firmware::ControlLoop<double>>(*bus, r.ptrs, *r.controller, r.imu, lo, &thread_cpu_ns);
  r.loop->set_imu_sensor(&r.imu_sensor);
  return 0;
}

// The robot side (in this process unless sim_drives plays it), the log and the snapshots.
int setup_robot_and_log(Run& r) {
  SimRobotOptions ro;
  ro.seed = r.o.seed;
  ro.noise_q = r.o.noise_q;
  ro.noise_qd = r.o.noise_qd;
  ro.reply_delay_cycles = r.o.reply_delay_cycles;
  ro.imu_sensor = r.o.estimate_base;
  if (!r.o.external_drives) r.robot = std::make_unique<SimRobot>(r.plant, ro);
  if (r.o.out_dir.empty() || r.qemu) return 0;  // the CSV's controller columns are not on this side with PIL
  if (!make_dirs(r.o.out_dir)) {
    r.s.error = "cannot create " + r.o.out_dir;
    return 1;
  }
  r.s.csv_path = r.o.out_dir + "/" + r.o.scenario.name + ".csv";
  if (!r.log.open(r.s.csv_path, log_columns(kNj, firmware::kNumLegs))) {
    r.s.error = "cannot write " + r.s.csv_path;
    return 1;
  }
#if HQPCTL_HAVE_RENDER
  if (r.o.render && r.robot) {
    r.renderer = std::make_unique<OffscreenRenderer>();
    std::string rerr;
    if (!r.renderer->init(r.plant, kTileW, kTileH, &rerr)) {
      std::fprintf(stderr, "hqp_sim: no rendering: %s\n", rerr.c_str());
      r.renderer.reset();
      return 0;
    }
    r.sheet.assign(static_cast<std::size_t>(3 * kTileW) * (2 * kTileH) * 3, 255);
    const std::vector<double>& given = r.o.scenario.snapshots;
    for (int i = 0; i < kTiles; ++i) {
      const long long c = given.size() == static_cast<std::size_t>(kTiles)
                              ? std::llround(given[static_cast<std::size_t>(i)] / r.dt)
                              : i * (r.cycles - 1) / (kTiles - 1);
      r.snap_cycles.push_back(std::min(c, r.cycles - 1));
    }
  }
#else
  if (r.o.render) std::fprintf(stderr, "hqp_sim: built without EGL/libOpenGL: no --render\n");
#endif
  return 0;
}

// Processor in the loop: QEMU with the fw_control image as the controller, the robot side here
// on the SLCAN link. What needs the controller in this process is refused.
int setup_pil(Run& r) {
  RunSummary& s = r.s;
  PilOptions po;
  if (!find_pil_target(r.o.controller_on, &po.target)) {
    s.error = "unknown --controller-on '" + r.o.controller_on + "' (qemu-m7, qemu-m4f)";
    return 2;
  }
  if (!r.o.faults.empty() || r.o.external_drives || !r.o.record_path.empty() || !r.o.can_interface.empty() ||
      r.o.controller != ControllerKind::wbc || r.o.scenario.three_legs_at >= 0.0) {
    s.error =
        "--controller-on runs the whole-body controller with the robot side in this process: no --fault, "
        "--external-drives, --record, --can, --controller pd, and no scenario that changes the operator mode "
        "(the link carries no mode)";
    return 2;
  }
  po.image = r.o.pil_image;
  po.qemu = r.o.qemu;
  po.icount = r.o.qemu_icount;
  po.extra_image_args = r.o.pil_image_args;
  po.start_timeout_ms = std::max<std::uint32_t>(r.o.wall_timeout_ms, 10000u);
  r.qemu = std::make_unique<QemuController>();
  if (!r.qemu->start(po, &s.error)) return 1;
  r.robot_bus = &r.qemu->bus();
  s.controller = "wbc in " + po.target.description + " (fw_control image, " +
                 (po.image.empty() ? po.target.image : po.image) + ")";
  s.bus = "SLCAN over QEMU's UART 0 (unix socket), lockstep";
  return 0;
}

int setup_run(Run& r) {
  r.s = RunSummary{};
  r.s.scenario = r.o.scenario.name;
  if (const int rc = setup_plant(r)) return rc;
  if (!r.o.controller_on.empty()) {
    if (const int rc = setup_pil(r)) return rc;
    if (const int rc = setup_robot_and_log(r)) return rc;
    const Scenario& sc = r.o.scenario;
    r.s.fault_cycle = sc.fault_at >= 0.0 ? std::llround(sc.fault_at / r.dt) : -1;
    r.settle_cycle = std::llround(sc.settle_time / r.dt);
    return 0;
  }
  if (const int rc = setup_buses(r)) return rc;
  if (const int rc = setup_controller(r)) return rc;
  if (const int rc = setup_robot_and_log(r)) return rc;
  const Scenario& sc = r.o.scenario;
  r.s.fault_cycle = sc.fault_at >= 0.0 ? std::llround(sc.fault_at / r.dt) : -1;
  r.settle_cycle = std::llround(sc.settle_time / r.dt);
  return 0;
}

// ---- one cycle ----

// Controller step, SYNC, robot step. False (and s.error) when the lockstep broke.
bool step_cycle(Run& r, long long k) {
  const Scenario& sc = r.o.scenario;
  const double t = static_cast<double>(k) * r.dt;
  const std::int64_t now_ns = k * static_cast<std::int64_t>(std::llround(r.dt * 1e9));
  if (r.robot) {
    r.robot->set_push(push_at(sc, t));
    if (k == r.s.fault_cycle) r.robot->set_drive_silent(sc.fault_joint, true);
  }
  if (r.qemu) {  // the controller steps in QEMU; this side serves its cycle
    const LockstepStatus rs = r.robot->serve_cycle(*r.robot_bus, r.o.wall_timeout_ms * 1000u);
    if (rs != LockstepStatus::ok) {
      r.s.error = std::string("robot side (controller in QEMU): ") + to_string(rs) +
                  (rs == LockstepStatus::plant_failed ? ": " + r.plant.error() : "");
      return false;
    }
    return true;
  }
  if (r.wire) r.wire->begin_cycle(k);
  const firmware::Mode mode =
      sc.three_legs_at >= 0.0 && t >= sc.three_legs_at - 1e-9 ? firmware::Mode::three_legs : firmware::Mode::stand;
  r.buses.set_time_ns(now_ns);
  r.lbus->set_time_ns(now_ns);
  const firmware::CycleReport<double>& rep = r.loop->step(mode);
  if (r.rec) r.rec->end_cycle(static_cast<std::uint8_t>(mode), static_cast<std::uint8_t>(rep.phase), rep.faults);
  r.meter->end_cycle();
  if (r.lbus->status() != LockstepStatus::ok) {
    r.s.error = std::string("controller side: ") + to_string(r.lbus->status());
    return false;
  }
  if (r.lbus->end_cycle() != hal::TxStatus::kOk) {
    r.s.error = "controller side: cannot send SYNC";
    return false;
  }
  if (r.robot) {
    const LockstepStatus rs = r.robot->serve_cycle(*r.robot_bus, r.o.wall_timeout_ms * 1000u);
    if (rs != LockstepStatus::ok) {
      r.s.error = std::string("robot side: ") + to_string(rs) +
                  (rs == LockstepStatus::plant_failed ? ": " + r.plant.error() : "");
      return false;
    }
  }
  return true;
}

// Drives on the robot side that hold the damping setpoint (kp 0, tau_ff 0 to within one code
// step: 12-bit torque codes have no exact zero) or left motor mode.
int drives_damped(const SimRobot& robot) {
  int n = 0;
  for (int j = 0; j < kNj; ++j) {
    const hal::SimMitDrive& d = robot.drive(j);
    const hal::MitLimits& l = d.config().limits;
    const float step = (l.t_max - l.t_min) / 4095.0f;
    n += !d.motor_mode() || (d.setpoint().kp == 0.0f && std::fabs(d.setpoint().tau_ff) <= step);
  }
  return n;
}

// The estimate the controller ran on against the base-state frames of the same sample (the
// simulator's truth at the instant the IMU sample was taken).
void account_estimate(Run& r) {
  firmware::BaseMeasurement<double> e;
  if (!r.o.estimate_base || !r.loop || !r.wbc || !r.wbc->estimated_base(&e) || r.imu.samples() == 0) return;
  if (r.loop->report().phase != firmware::LoopPhase::running) return;
  const firmware::BaseMeasurement<double>& t = r.imu.last();
  RunSummary& s = r.s;
  const auto up = [](const std::array<double, 4>& q) {  // body z axis in the world
    const double w = q[0], x = q[1], y = q[2], z = q[3];
    return std::array<double, 3>{2 * (x * z + w * y), 2 * (y * z - w * x), 1 - 2 * (x * x + y * y)};
  };
  const std::array<double, 3> a = up(t.quat_wxyz), b = up(e.quat_wxyz);
  const double c = (a[0] * b[0] + a[1] * b[1] + a[2] * b[2]) /
                   std::sqrt((a[0] * a[0] + a[1] * a[1] + a[2] * a[2]) * (b[0] * b[0] + b[1] * b[1] + b[2] * b[2]));
  s.estimate_tilt_max_deg = std::max(s.estimate_tilt_max_deg, std::acos(std::min(1.0, c)) * 180.0 / kPi);
  s.estimate_height_max_m = std::max(s.estimate_height_max_m, std::fabs(e.position[2] - t.position[2]));
  double dv2 = 0.0;
  for (std::size_t k = 0; k < 3; ++k) dv2 += std::pow(e.linear_vel_world[k] - t.linear_vel_world[k], 2);
  s.estimate_vel_max = std::max(s.estimate_vel_max, std::sqrt(dv2));
  r.est_vel_sq += dv2;
  ++s.estimate_samples;
  s.estimate_vel_rms = std::sqrt(r.est_vel_sq / static_cast<double>(s.estimate_samples));
}

// The controller's report (controller in this process): faults, damping, step time.
void account_controller(Run& r, long long k) {
  RunSummary& s = r.s;
  const firmware::CycleReport<double>& rep = r.loop->report();
  if (rep.faults != r.last_faults) {
    for (std::uint32_t b = rep.faults & ~r.last_faults; b; b &= b - 1) ++s.faults_seen;
    r.last_faults = rep.faults;
  }
  if (s.damping_cycle < 0 && rep.phase >= firmware::LoopPhase::damping) s.damping_cycle = k;
  if (rep.phase == firmware::LoopPhase::running && rep.controller_ns > 0) {
    r.solve_us.push_back(1e-3 * static_cast<double>(rep.controller_ns));
  }
}

// The summary's per-cycle part: faults, damping, tilt, height, forces, fall.
void account_cycle(Run& r, long long k, const BaseState& truth, double tilt) {
  RunSummary& s = r.s;
  if (r.loop) account_controller(r, k);
  // With the controller in QEMU its report stays there: damping is seen at the drives.
  if (r.qemu && s.damping_cycle < 0 && drives_damped(*r.robot) == kNj) s.damping_cycle = k;
  if (r.robot && s.damping_cycle >= 0) {
    const int n = drives_damped(*r.robot);
    s.max_drives_damped = std::max(s.max_drives_damped, n);
    if (n == kNj && s.drives_damped_cycle < 0) s.drives_damped_cycle = k;
  }
  double fz = 0.0;
  for (int l = 0; l < firmware::kNumLegs; ++l) {
    const auto f = r.plant.leg_contact_force(l);
    fz += f[2];
    s.max_foot_force_n = std::max(s.max_foot_force_n, std::sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]));
  }
  if (k >= r.settle_cycle && r.robot) {
    s.max_tilt_deg = std::max(s.max_tilt_deg, tilt * 180.0 / kPi);
    s.max_height_error_m = std::max(s.max_height_error_m, std::fabs(truth.position[2] - s.stand_height_m));
    r.fz_ratio_sum += fz / (r.plant.total_mass() * kGravity);
    ++r.fz_ratio_n;
  }
  if (r.robot && (r.plant.base_ground_contact() || tilt > kPi / 4)) s.fell = true;
  account_estimate(r);
  s.final_height_m = truth.position[2];
}

void log_row(Run& r, long long k, const BaseState& truth, double tilt) {
  CsvLog& log = r.log;
  const firmware::CycleReport<double>& rep = r.loop->report();
  const firmware::RobotState<double>& st = r.loop->state();
  log.add(static_cast<double>(k) * r.dt);
  log.add_int(static_cast<int>(rep.phase));
  log.add_int(rep.faults);
  for (double v : truth.position) log.add(v);
  for (double v : truth.quat_wxyz) log.add(v);
  log.add(tilt * 180.0 / kPi);
  for (int j = 0; j < kNj; ++j) {
    const auto i = static_cast<std::size_t>(j);
    const firmware::JointSetpoint<double>& sp = r.loop->sent()[i];
    for (double v : {st.q[i], st.qd[i], sp.q_des, sp.qd_des, sp.kp, sp.kd, sp.tau_ff, st.tau[i]}) log.add(v);
    log.add(r.robot ? r.robot->applied_torque(j) : st.tau[i]);
  }
  for (int l = 0; l < firmware::kNumLegs; ++l) {
    for (double v : r.plant.leg_contact_force(l)) log.add(r.robot ? v : 0.0);
  }
  for (int l = 0; l < firmware::kNumLegs; ++l) log.add(r.loop->output().contact_force[static_cast<std::size_t>(l)][2]);
  for (double v : push_at(r.o.scenario, static_cast<double>(k) * r.dt)) log.add(v);
  log.add_int(rep.solver_iterations);
  log.add(r.o.log_timing ? 1e-3 * static_cast<double>(rep.controller_ns) : 0.0);
  log.add_int(r.wire ? r.wire->acted_in_cycle() : 0);
  log.add_int(static_cast<int>(r.lbus->state()));
  log.end_row();
}

void render_snapshot(Run& r, long long k) {
#if HQPCTL_HAVE_RENDER
  for (int i = 0; r.renderer && i < kTiles; ++i) {
    if (r.snap_cycles[static_cast<std::size_t>(i)] != k) continue;
    std::vector<unsigned char> img;
    if (!r.renderer->render(r.plant, &img)) continue;
    const int w = r.renderer->width(), h = r.renderer->height();
    const std::size_t x0 = static_cast<std::size_t>((i % 3) * kTileW), y0 = static_cast<std::size_t>((i / 3) * kTileH);
    for (int y = 0; y < h; ++y) {
      std::memcpy(&r.sheet[((y0 + static_cast<std::size_t>(y)) * 3 * kTileW + x0) * 3],
                  &img[static_cast<std::size_t>(y) * static_cast<std::size_t>(w) * 3], static_cast<std::size_t>(w) * 3);
    }
  }
#else
  (void)r;
  (void)k;
#endif
}

void run_cycles(Run& r) {
  const auto wall0 = std::chrono::steady_clock::now();
  const double cpu0 = process_cpu_s();
  if (r.lbus) r.lbus->start();
  for (long long k = 0; k < r.cycles; ++k) {
    if (!step_cycle(r, k)) break;
    BaseState truth;
    if (r.robot) {
      truth = r.plant.base();
    } else {
      truth.position = r.loop->state().base.position;
      truth.quat_wxyz = r.loop->state().base.quat_wxyz;
    }
    const double tilt = base_tilt(truth);
    account_cycle(r, k, truth, tilt);
    if (r.log.is_open()) log_row(r, k, truth, tilt);
    render_snapshot(r, k);
    ++r.s.cycles;
    if (r.o.realtime) {
      const auto next = std::chrono::nanoseconds(std::llround(static_cast<double>(k + 1) * r.dt * 1e9));
      std::this_thread::sleep_until(wall0 + next);
    }
  }
  r.s.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  r.s.cpu_seconds = process_cpu_s() - cpu0;
}

// ---- summary ----

// Closes the link; QEMU's exit status is the image's verdict on the link and its loop.
void finish_pil(Run& r) {
  RunSummary& s = r.s;
  std::string err;
  // After a broken lockstep (a silent or dead image) a short grace only, then QEMU is killed.
  const std::uint32_t grace_ms = s.error.empty() ? 10000u : 500u;
  if (!r.qemu->finish(grace_ms, &s.target_exit, &err) && s.error.empty()) s.error = err;
  s.target_output = r.qemu->output();
  if (s.error.empty() && s.target_exit != 0) {
    s.error = "the image's verdict: exit status " + std::to_string(s.target_exit) +
              " (firmware/control_task/image/exit_codes.h)";
  }
}

void finish_run(Run& r) {
  RunSummary& s = r.s;
  const Scenario& sc = r.o.scenario;
  r.log.close();
  if (r.rec && !r.rec->close() && s.error.empty()) s.error = "cannot write " + r.o.record_path;
  s.sim_seconds = static_cast<double>(s.cycles) * r.dt;
  s.solve_us_median = median(r.solve_us);
  s.solve_us_max = r.solve_us.empty() ? 0.0 : *std::max_element(r.solve_us.begin(), r.solve_us.end());
  s.mean_vertical_force_ratio = r.fz_ratio_n ? r.fz_ratio_sum / static_cast<double>(r.fz_ratio_n) : 0.0;
  if (r.qemu) finish_pil(r);
  s.completed = s.error.empty() && s.cycles == r.cycles;
  if (!r.loop) return;
  s.fault_bits = r.loop->report().faults;
  s.unread_frames = static_cast<long long>(r.lbus->unread());
  s.bus_load = r.meter->stats();
  for (const hal::MitJointDriver& d : r.drivers) s.nonfinite_commands += d.counters().rejected_nonfinite;
  if (r.wire) {
    s.bus_fault_cycle = r.wire->first_fault_cycle();
    s.wire = r.wire->stats();
    s.commands = r.wire->commands();
    s.fault_trace = r.wire->trace();
  }
#if HQPCTL_HAVE_RENDER
  if (r.renderer && !r.sheet.empty()) {
    s.frames_path = r.o.out_dir + "/" + sc.name + "_frames.png";
    if (!write_png(s.frames_path, 3 * kTileW, 2 * kTileH, r.sheet)) s.frames_path = "(cannot write frames)";
  }
#endif
  if (s.completed && r.log.columns() > 0 && r.o.plot && !s.csv_path.empty()) {
    s.png_path = r.o.out_dir + "/" + sc.name + ".png";
    const std::string cmd = "gnuplot -e \"csv='" + s.csv_path + "'; png='" + s.png_path + "'; title='hqp_sim " +
                            sc.name + " (" + s.controller + ", " + r.buses.description + ")'\" " + HQPCTL_PLOT_SCRIPT +
                            " 2> " + r.o.out_dir + "/gnuplot.log";
    if (std::system(cmd.c_str()) != 0) s.png_path = "(gnuplot failed: see " + r.o.out_dir + "/gnuplot.log)";
  }
}

}  // namespace

std::string default_model_path() { return HQPCTL_DEFAULT_MODEL; }

int run_scenario(const RunOptions& o, RunSummary* out) {
  Run r(o, *out);
  if (const int rc = setup_run(r)) return rc;
  run_cycles(r);
  finish_run(r);
  return out->completed ? 0 : 1;
}

std::string format_summary(const RunSummary& s) {
  char buf[2048];
  std::snprintf(buf, sizeof(buf), "%.1f us median, %.1f us max (thread CPU time)", s.solve_us_median, s.solve_us_max);
  // With the controller in QEMU its instruction counts are in the target's lines below, and
  // its faults are not seen here (damping is, at the drives).
  const std::string step_text = s.target_exit >= 0 || !s.target_output.empty()
                                    ? std::string("in the target: instructions per step below")
                                    : std::string(buf);
  std::snprintf(buf, sizeof(buf),
                "scenario        %s\n"
                "controller      %s\n"
                "bus             %s\n"
                "simulated       %.3f s in %.3f s wall (%.3gx real time), %lld cycles\n"
                "                %.3f s CPU (%.3gx real time per CPU second)\n"
                "max tilt        %.3f deg (after settling)\n"
                "height error    %.2f mm max (stand height %.4f m, final %.4f m)\n"
                "contact forces  sum f_z / (m g) = %.3f (mean after settling), max single foot %.1f N\n"
                "controller step %s\n"
                "faults seen     %lld%s\n"
                "fell            %s\n",
                s.scenario.c_str(), s.controller.c_str(), s.bus.c_str(), s.sim_seconds, s.wall_seconds,
                s.wall_seconds > 0 ? s.sim_seconds / s.wall_seconds : 0.0, s.cycles, s.cpu_seconds,
                s.cpu_seconds > 0 ? s.sim_seconds / s.cpu_seconds : 0.0, s.max_tilt_deg, 1e3 * s.max_height_error_m,
                s.stand_height_m, s.final_height_m, s.mean_vertical_force_ratio, s.max_foot_force_n, step_text.c_str(),
                s.faults_seen,
                s.fault_cycle >= 0 ? (std::string(" (drive fault injected at cycle ") + std::to_string(s.fault_cycle) +
                                      ", all drives damping from cycle " + std::to_string(s.damping_cycle) + ": " +
                                      std::to_string(s.damping_cycle - s.fault_cycle) + " cycles)")
                                         .c_str()
                                   : "",
                s.fell ? "yes" : "no");
  std::string r = buf;
  if (s.bus_load.cycles > 0) {
    const BusLoadStats& b = s.bus_load;
    std::snprintf(buf, sizeof(buf),
                  "bus load        %.0f%% median, %.0f%% max of the %.3f ms period: one %lld kbit/s classic CAN bus,\n"
                  "                worst-case stuffing, up to %d frames per cycle; %lld of %lld cycles with frames\n"
                  "                completing after the period (%lld frames)\n%s",
                  100.0 * b.load_median, 100.0 * b.load_max, 1e3 * s.sim_seconds / static_cast<double>(s.cycles),
                  static_cast<long long>(b.bitrate / 1000), b.frames_per_cycle_max, b.cycles_with_late, b.cycles,
                  b.late_frames,
                  b.load_max > 1.0 ? "                OVERLOADED: this configuration cannot run on such a bus (the\n"
                                     "                simulation still delivers every frame within its cycle)\n"
                                   : "");
    r += buf;
  }
  if (s.estimate_samples > 0) {
    std::snprintf(buf, sizeof(buf),
                  "base estimate   tilt %.3f deg max, height %.2f mm max, velocity %.4f m/s RMS (%.4f max) against\n"
                  "                the simulator's base state, %lld cycles (core/estimation on the IMU sensor)\n",
                  s.estimate_tilt_max_deg, 1e3 * s.estimate_height_max_m, s.estimate_vel_rms, s.estimate_vel_max,
                  s.estimate_samples);
    r += buf;
  }
  if (s.bus_fault_cycle >= 0 || !s.commands.first_bad.empty() || s.commands.commands > 0) {
    std::snprintf(
        buf, sizeof(buf),
        "bus faults      first acted in cycle %lld; damping from cycle %lld (%s); every drive damped %s\n"
        "                dropped %lld, delayed %lld, duplicated %lld, altered %lld, spoofed %lld, flood %lld,\n"
        "                CRC errors %lld (retransmitted), corrupted frames delivered %lld, lost to bus-off %lld,\n"
        "                bus-off events %lld, controller TEC/REC max %d/%d, frames left unread %lld\n"
        "commands        %lld checked on the robot side: %lld non-finite, %lld over a limit%s%s; %lld saturated;\n"
        "                %lld NaN/Inf commands refused by the drivers\n",
        s.bus_fault_cycle, s.damping_cycle,
        s.damping_cycle >= 0 && s.bus_fault_cycle >= 0
            ? ("+" + std::to_string(s.damping_cycle - s.bus_fault_cycle) + " cycles").c_str()
            : "-",
        s.drives_damped_cycle >= 0 ? ("from cycle " + std::to_string(s.drives_damped_cycle)).c_str()
                                   : ("never (at most " + std::to_string(s.max_drives_damped) + " of 12)").c_str(),
        s.wire.dropped, s.wire.delayed, s.wire.duplicated, s.wire.altered, s.wire.spoofed, s.wire.flood_frames,
        s.wire.crc_errors, s.wire.corrupted_delivered, s.wire.lost_bus_off, s.wire.bus_off_events,
        s.wire.max_controller_tec, s.wire.max_controller_rec, s.unread_frames, s.commands.commands,
        s.commands.non_finite, s.commands.over_limit, s.commands.first_bad.empty() ? "" : ": first ",
        s.commands.first_bad.c_str(), s.commands.saturated, s.nonfinite_commands);
    r += buf;
  }
  if (!s.target_output.empty()) {
    std::istringstream lines(s.target_output);
    std::string line;
    const char* head = "target          ";
    while (std::getline(lines, line)) {
      r += head + line + "\n";
      head = "                ";
    }
    r += s.target_exit >= 0 ? "                exit status " + std::to_string(s.target_exit) + "\n"
                            : std::string("                no exit status (QEMU killed)\n");
  }
  r += std::string("result          ") + (s.completed ? "completed" : "FAILED: ") + s.error + "\n";
  if (!s.csv_path.empty()) r += "log             " + s.csv_path + "\n";
  if (!s.png_path.empty()) r += "plot            " + s.png_path + "\n";
  if (!s.frames_path.empty())
    r += "frames          " + s.frames_path + " (6 snapshots, left to right, top to bottom)\n";
  return r;
}

}  // namespace hqpctl::sim
