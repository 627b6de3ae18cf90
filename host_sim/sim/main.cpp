// hqp_sim: the quadruped in MuJoCo, MIT-mode drives on CAN, the controller in lockstep.
//   hqp_sim --scenario stand|push|three-legs|drive-fault [options]   (see --help)
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "firmware/control_loop/robot_state.h"
#include "host_sim/sim/fault_spec.h"
#include "host_sim/sim/fault_table.h"
#include "host_sim/sim/run.h"

namespace {

void usage(std::FILE* f) {
  std::fprintf(f,
               "usage: hqp_sim --scenario NAME [options]\n"
               "  --scenario NAME     stand | push | three-legs | drive-fault | hold\n"
               "  --list              list the scenarios and exit\n"
               "  --fault-table       run every row of the documented fault table, print it as\n"
               "                      measured (markdown); exit 1 if a row differs from the documented one\n"
               "  --controller K      wbc (whole-body controller, default) | pd (joint-PD stand)\n"
               "  --controller-on T   processor in the loop: the controller runs as the fw_control image\n"
               "                      in QEMU, T = qemu-m7 (Cortex-M7, double) | qemu-m4f (Cortex-M4F,\n"
               "                      float); CAN frames in SLCAN over its UART, lockstep\n"
               "  --image FILE        the fw_control.elf for --controller-on (default: the cross build's)\n"
               "  --qemu FILE         qemu-system-arm for --controller-on (default: from PATH)\n"
               "  --qemu-icount OPTS  QEMU's -icount for --controller-on, e.g. shift=1,sleep=off: the\n"
               "                      image's instruction counts mean something (default off: faster)\n"
               "  --image-args ARGS   more fw_control options for --controller-on (\"key=value ...\")\n"
               "  --can IFACE         SocketCAN interface (e.g. vcan0); default: in-process loopback\n"
               "  --external-drives   the drives and physics run in sim_drives (needs --can)\n"
               "  --duration S        simulated seconds (default: the scenario's)\n"
               "  --seed N            sensor-noise seed (default 1): same seed, same log\n"
               "  --noise-q RAD       position noise std of the drives (default 1e-4)\n"
               "  --noise-qd RAD_S    velocity noise std of the drives (default 1e-3)\n"
               "  --reply-delay N     the drives' replies arrive N cycles late (default 0)\n"
               "  --can-bitrate B     bit/s of the modelled CAN bus for the load summary (default 1000000)\n"
               "  --estimate-base     the controller estimates the base from a simulated IMU (gyro, accel)\n"
               "                      and the legs (core/estimation) instead of the simulator's base state\n"
               "  --realtime          pace the lockstep to the wall clock (1 ms per cycle)\n"
               "  --out DIR           log and plot folder (default: <build>/out/<scenario>)\n"
               "  --no-plot           no PNG\n"
               "  --render            6 rendered snapshots in <out>/<scenario>_frames.png (EGL, headless)\n"
               "  --no-timing         solve_us column 0: the CSV is bit-reproducible\n"
               "  --model FILE        MJCF (default: the bundled quadruped)\n"
               "  --timeout-ms N      lockstep wait for the other side (default 2000)\n"
               "  --record FILE       every frame the controller received and sent, per cycle, for\n"
               "                      the fw_control image's replay (firmware/replay/replay_format.h)\n");
  std::fputs(hqpctl::sim::fault_syntax_help(), f);
}

std::string default_out_root() {
  char buf[4096];
  const ssize_t n = readlink("/proc/self/exe", buf, sizeof(buf) - 1);
  if (n <= 0) return "out";
  std::string exe(buf, static_cast<std::size_t>(n));
  const std::size_t slash = exe.rfind('/');
  const std::string bin = slash == std::string::npos ? "." : exe.substr(0, slash);
  return bin + "/../out";
}

// Runs every documented fault case and prints the README table as measured.
int print_fault_table() {
  using namespace hqpctl::sim;
  std::vector<FaultResult> measured;
  int rc = 0;
  for (const FaultCase& c : fault_cases()) {
    const FaultRun run = run_fault_case(c);
    measured.push_back(run.measured);
    const std::string diff = compare_results(c.expected, run.measured);
    const CommandCheckStats& k = run.summary.commands;
    if (run.rc != 0 || !diff.empty() || k.non_finite != 0 || k.over_limit != 0 || run.summary.nonfinite_commands != 0) {
      std::fprintf(stderr, "hqp_sim: %s: %s%s%s\n", c.faults.c_str(), run.summary.error.c_str(), diff.c_str(),
                   k.first_bad.c_str());
      rc = 1;
    }
  }
  std::fputs(fault_table_markdown(fault_cases(), measured).c_str(), stdout);
  return rc;
}

bool parse_double(const char* s, double* v) {
  char* end = nullptr;
  *v = std::strtod(s, &end);
  return end && *end == '\0' && end != s;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace hqpctl::sim;
  RunOptions o;
  std::string scenario = "stand";
  std::string out_dir;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&](const char* what) -> const char* {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "hqp_sim: %s needs a value\n", what);
        std::exit(2);
      }
      return argv[++i];
    };
    double v = 0.0;
    if (a == "--help" || a == "-h") {
      usage(stdout);
      return 0;
    } else if (a == "--list") {
      for (const std::string& n : scenario_names()) {
        Scenario s;
        find_scenario(n, &s);
        std::printf("%-12s %s\n", n.c_str(), s.description.c_str());
      }
      return 0;
    } else if (a == "--fault-table") {
      return print_fault_table();
    } else if (a == "--scenario") {
      scenario = next("--scenario");
    } else if (a == "--controller") {
      const std::string k = next("--controller");
      if (k == "wbc")
        o.controller = ControllerKind::wbc;
      else if (k == "pd")
        o.controller = ControllerKind::joint_pd;
      else {
        std::fprintf(stderr, "hqp_sim: unknown controller '%s'\n", k.c_str());
        return 2;
      }
    } else if (a == "--controller-on") {
      o.controller_on = next("--controller-on");
    } else if (a == "--image") {
      o.pil_image = next("--image");
    } else if (a == "--qemu") {
      o.qemu = next("--qemu");
    } else if (a == "--image-args") {
      o.pil_image_args = next("--image-args");
    } else if (a == "--qemu-icount") {
      o.qemu_icount = next("--qemu-icount");
    } else if (a == "--can") {
      o.can_interface = next("--can");
    } else if (a == "--external-drives") {
      o.external_drives = true;
    } else if (a == "--duration") {
      if (!parse_double(next("--duration"), &o.duration) || o.duration <= 0) {
        std::fprintf(stderr, "hqp_sim: bad --duration\n");
        return 2;
      }
    } else if (a == "--seed") {
      o.seed = std::strtoull(next("--seed"), nullptr, 10);
    } else if (a == "--noise-q") {
      if (!parse_double(next("--noise-q"), &o.noise_q) || o.noise_q < 0) {
        std::fprintf(stderr, "hqp_sim: bad --noise-q\n");
        return 2;
      }
    } else if (a == "--noise-qd") {
      if (!parse_double(next("--noise-qd"), &o.noise_qd) || o.noise_qd < 0) {
        std::fprintf(stderr, "hqp_sim: bad --noise-qd\n");
        return 2;
      }
    } else if (a == "--estimate-base") {
      o.estimate_base = true;
    } else if (a == "--can-bitrate") {
      if (!parse_double(next("--can-bitrate"), &v) || v < 10000 || v > 8e6) {
        std::fprintf(stderr, "hqp_sim: bad --can-bitrate\n");
        return 2;
      }
      o.can_bitrate = static_cast<std::int64_t>(v);
    } else if (a == "--reply-delay") {
      if (!parse_double(next("--reply-delay"), &v) || v < 0 || v > 1000) {
        std::fprintf(stderr, "hqp_sim: bad --reply-delay\n");
        return 2;
      }
      o.reply_delay_cycles = static_cast<unsigned>(v);
    } else if (a == "--realtime") {
      o.realtime = true;
    } else if (a == "--out") {
      out_dir = next("--out");
    } else if (a == "--render") {
      o.render = true;
    } else if (a == "--no-plot") {
      o.plot = false;
    } else if (a == "--no-timing") {
      o.log_timing = false;
    } else if (a == "--fault") {
      FaultSpec spec;
      std::string err;
      if (!parse_fault_spec(next("--fault"), hqpctl::firmware::kNumJoints, &spec, &err)) {
        std::fprintf(stderr, "hqp_sim: --fault: %s\n", err.c_str());
        return 2;
      }
      o.faults.push_back(spec);
    } else if (a == "--record") {
      o.record_path = next("--record");
    } else if (a == "--model") {
      o.model_path = next("--model");
    } else if (a == "--timeout-ms") {
      if (!parse_double(next("--timeout-ms"), &v) || v < 1) {
        std::fprintf(stderr, "hqp_sim: bad --timeout-ms\n");
        return 2;
      }
      o.wall_timeout_ms = static_cast<std::uint32_t>(v);
    } else {
      std::fprintf(stderr, "hqp_sim: unknown option '%s'\n", a.c_str());
      usage(stderr);
      return 2;
    }
  }
  if (!find_scenario(scenario, &o.scenario)) {
    std::fprintf(stderr, "hqp_sim: unknown scenario '%s' (--list shows them)\n", scenario.c_str());
    return 2;
  }
  if (o.external_drives && o.can_interface.empty()) {
    std::fprintf(stderr, "hqp_sim: --external-drives needs --can IFACE\n");
    return 2;
  }
  o.out_dir = out_dir.empty() ? default_out_root() + "/" + scenario : out_dir;
  RunSummary s;
  const int rc = run_scenario(o, &s);
  std::fputs(format_summary(s).c_str(), stdout);
  if (rc != 0 && !s.error.empty()) std::fprintf(stderr, "hqp_sim: %s\n", s.error.c_str());
  return rc;
}
