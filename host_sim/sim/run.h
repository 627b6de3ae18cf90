#pragma once
// Plays one scenario: the simulated robot (MuJoCo plant, 12 simulated MIT-mode drives, the IMU
// stand-in) and the controller (firmware/control_loop, the same code the target runs) in
// lockstep on simulated time, over the loopback bus or SocketCAN. Host only.
#include <cstdint>
#include <string>
#include <vector>

#include "host_sim/sim/bus_meter.h"
#include "host_sim/sim/command_check.h"
#include "host_sim/sim/fault_bus.h"
#include "host_sim/sim/fault_spec.h"
#include "host_sim/sim/scenario.h"

namespace hqpctl::sim {

enum class ControllerKind : int { wbc = 0, joint_pd = 1 };

struct RunOptions {
  std::string model_path;  // MJCF; default: the bundled quadruped
  Scenario scenario;
  double duration = -1.0;           // s; < 0: the scenario's own
  std::uint64_t seed = 1;           // sensor noise
  double noise_q = 1e-4;            // rad, std of the drives' position noise (encoder-like)
  double noise_qd = 1e-3;           // rad/s, std of the drives' velocity noise
  unsigned reply_delay_cycles = 0;  // extra latency of the drives' replies (cycles)
  std::int64_t can_bitrate = 1000000;
  // The controller estimates the base (core/estimation) from a simulated IMU sensor (gyroscope
  // bias and noise, accelerometer noise: SimRobotOptions) and the legs, instead of reading the
  // simulator's base state; needs the whole-body controller.
  bool estimate_base = false;    // bit/s of the modelled bus (bus_meter.h: load, late frames)
  std::string can_interface;     // empty: in-process loopback bus; e.g. "vcan0": SocketCAN
  bool external_drives = false;  // the robot side runs in another process (sim_drives)
  bool realtime = false;         // pace cycles to the wall clock (1 cycle per ms)
  bool log_timing = true;        // false: solve_us column is 0, the log is bit-reproducible
  ControllerKind controller = ControllerKind::wbc;
  std::string out_dir;  // CSV and PNG land here; empty: no files
  bool plot = true;     // run gnuplot on the CSV
  bool render = false;  // 6 rendered snapshots in one PNG (EGL, headless)
  bool quiet = false;
  std::uint32_t wall_timeout_ms = 2000;  // a silent peer ends the run (lockstep waits)
  std::vector<FaultSpec> faults;         // bus faults between the two sides (fault_bus.h); needs the
                                         // robot side in this process (not with external_drives)
  bool trace_faults = false;             // keep every frame-level fault action in the summary
  std::string record_path;               // every frame the controller received and sent, per cycle
                                         // (firmware/replay/replay_format.h); empty: none
  // Processor in the loop (pil.h): "qemu-m7" | "qemu-m4f" runs the controller as the fw_control
  // image in QEMU, the robot side here; empty: the controller in this process.
  std::string controller_on;
  std::string pil_image;  // empty: the target's compiled-in fw_control.elf
  std::string qemu = "qemu-system-arm";
  std::string qemu_icount = "off";  // QEMU's -icount for --controller-on (pil.h)
  std::string pil_image_args;       // more fw_control options ("key=value ...")
};

struct RunSummary {
  std::string scenario;
  std::string controller;
  std::string bus;
  double sim_seconds = 0.0;
  double wall_seconds = 0.0;
  double cpu_seconds = 0.0;  // process CPU time of the loop (both sides, all threads)
  long long cycles = 0;
  double max_tilt_deg = 0.0;        // after settle_time
  double max_height_error_m = 0.0;  // |z - z_stand| after settle_time
  double final_height_m = 0.0;
  double stand_height_m = 0.0;             // base height of the stand keyframe resting on the floor
  double mean_vertical_force_ratio = 0.0;  // sum of foot f_z / (m g), mean after settle_time
  double max_foot_force_n = 0.0;           // largest single-foot |f| (simulator)
  double solve_us_median = 0.0;            // controller step, thread CPU time
  double solve_us_max = 0.0;
  long long faults_seen = 0;     // supervision events
  long long fault_cycle = -1;    // cycle the scenario's drive fault was injected
  long long damping_cycle = -1;  // first cycle the loop is stopping (supervision's damping)
  std::uint32_t fault_bits = 0;  // latched at the end: hal::FaultBit | firmware::LoopFaultBits
  // Bus faults (--fault): the first cycle one acted, what the wire did, what the drives got.
  long long bus_fault_cycle = -1;
  long long drives_damped_cycle = -1;  // first cycle from which every simulated drive holds the
                                       // damping setpoint (kp 0, tau_ff 0) or is out of motor mode
  int max_drives_damped = 0;           // most drives in that state at once (after damping began)
  BusFaultStats wire;
  CommandCheckStats commands;        // every command frame the drives received, checked
  long long nonfinite_commands = 0;  // NaN/Inf commands the drivers refused to encode
  long long unread_frames = 0;       // frames the bounded read loop left (discarded at cycle end)
  BusLoadStats bus_load;
  // With estimate_base: the estimate against the simulator's base state of the same instant.
  long long estimate_samples = 0;
  double estimate_tilt_max_deg = 0.0;
  double estimate_height_max_m = 0.0;
  double estimate_vel_rms = 0.0;
  double estimate_vel_max = 0.0;        // the controller's frames on one classic CAN bus (bus_meter.h)
  std::vector<FaultEvent> fault_trace;  // with trace_faults
  bool fell = false;                    // the trunk touched the floor or tilt > 45 deg
  bool completed = false;               // ran the whole duration without an error
  std::string error;
  std::string csv_path;
  std::string png_path;
  std::string frames_path;    // rendered snapshots (with render)
  int target_exit = -1;       // processor in the loop: QEMU's exit status (the image's verdict)
  std::string target_output;  // ... and what the image printed
};

// Runs the scenario; returns 0 on completion, 2 on bad options, 1 on a runtime error.
int run_scenario(const RunOptions& options, RunSummary* summary);
std::string format_summary(const RunSummary& s);
// Path of the bundled quadruped model (compiled in).
std::string default_model_path();

}  // namespace hqpctl::sim
