// Short scenario runs of the whole simulation (plant, drives, CAN, control loop, controller)
// with stated tolerances, and the reproducibility promise: same seed, same bytes.
#include <CppUTest/TestHarness.h>
// after TestHarness.h (it needs SimpleString)
#include <CppUTest/MemoryLeakWarningPlugin.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "host_sim/sim/run.h"

using namespace hqpctl::sim;

namespace {

RunOptions options(const char* scenario, ControllerKind c, const std::string& out) {
  RunOptions o;
  CHECK_TRUE(find_scenario(scenario, &o.scenario));
  o.controller = c;
  o.out_dir = std::string(HQPCTL_TEST_TMP) + "/" + out;
  o.plot = false;
  o.log_timing = false;
  return o;  // default noise (1e-4 rad, 1e-3 rad/s) and seed 1
}

std::string slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// Column `name` of a CSV log.
std::vector<double> column(const std::string& csv, const std::string& name) {
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);
  int idx = -1, i = 0;
  std::istringstream h(line);
  for (std::string c; std::getline(h, c, ','); ++i) {
    if (c == name) idx = i;
  }
  CHECK_TRUE(idx >= 0);
  std::vector<double> v;
  while (std::getline(in, line)) {
    std::istringstream r(line);
    std::string c;
    for (int k = 0; k <= idx; ++k) std::getline(r, c, ',');
    v.push_back(std::stod(c));
  }
  return v;
}

}  // namespace

// libmujoco's C++ parser allocates through the global operator new that CppUTest's leak
// detector replaces, and frees some of it in ways the detector does not see, so it reports
// "leaks" valgrind does not find (README: valgrind shows all heap blocks freed). The
// detector is off around these tests; zero-allocation claims use the malloc counter instead.
TEST_GROUP(Scenarios){void setup() override{MemoryLeakWarningPlugin::saveAndDisableNewDeleteOverloads();
}
void teardown() override { MemoryLeakWarningPlugin::restoreNewDeleteOverloads(); }
}
;

// The bus a real robot would need: in every running cycle the controller sends 12 MIT commands
// and reads 12 replies and the 7 IMU frames, all 8 bytes (these drives send the long reply):
// 31 x 135 bit times (worst-case stuffing) = 4.185 ms on one 1 Mbit/s bus, 4.185 periods. A
// 1 ms cycle fits floor(1000 / 135) = 7 of them, so 24 complete late; at 500 kbit/s, 3 and 28.
TEST(Scenarios, OneBusForTheWholeQuadrupedIsReportedOverloaded) {
  for (const auto& [bitrate, late] : {std::pair<long long, int>{1000000, 24}, {500000, 28}}) {
    RunOptions o = options("stand", ControllerKind::joint_pd, "bus_load");
    o.duration = 0.2;
    o.can_bitrate = bitrate;
    RunSummary s;
    LONGS_EQUAL(0, run_scenario(o, &s));
    DOUBLES_EQUAL(31 * 135e-6 * 1e6 / static_cast<double>(bitrate) / 1e-3, s.bus_load.load_median, 1e-12);
    LONGS_EQUAL(31, s.bus_load.frames_per_cycle_max);
    // Every cycle but the first two (enable frames, then the first replies) is a full one.
    CHECK_TRUE(s.bus_load.cycles_with_late >= s.bus_load.cycles - 2);
    CHECK_TRUE(s.bus_load.late_frames >= static_cast<long long>(late) * (s.bus_load.cycles - 2));
    CHECK_TRUE(s.bus_load.late_frames <= static_cast<long long>(late) * s.bus_load.cycles);
    CHECK_TRUE(format_summary(s).find("OVERLOADED") != std::string::npos);
  }
}

// Joint-PD stand (the fallback controller): it holds within 1.5 cm and 1 deg; the legs sag by
// the weight over the joint stiffness (~1 cm), which the WBC's feed-forward removes.
TEST(Scenarios, JointPdStandRisesFromTheCrouchAndHolds) {
  RunOptions o = options("stand", ControllerKind::joint_pd, "pd_stand");
  RunSummary s;
  LONGS_EQUAL(0, run_scenario(o, &s));
  CHECK_TRUE(s.completed);
  CHECK_FALSE(s.fell);
  CHECK_TRUE(s.max_tilt_deg < 1.0);
  CHECK_TRUE(s.max_height_error_m < 0.015);
  // Newton, from the simulator's contact forces: the feet carry m g on average (2%).
  DOUBLES_EQUAL(1.0, s.mean_vertical_force_ratio, 0.02);
  LONGS_EQUAL(0, s.faults_seen);
  // The log starts in the crouch (0.20 m) and ends standing.
  const std::string csv = slurp(s.csv_path);
  const std::vector<double> z = column(csv, "base_z");
  LONGS_EQUAL(3000, z.size());
  DOUBLES_EQUAL(0.20, z.front(), 0.005);
  DOUBLES_EQUAL(s.stand_height_m, z.back(), 0.015);
}

TEST(Scenarios, JointPdStandSurvivesTheStatedPush) {
  RunOptions o = options("push", ControllerKind::joint_pd, "pd_push");
  RunSummary s;
  LONGS_EQUAL(0, run_scenario(o, &s));
  DOUBLES_EQUAL(8.0, o.scenario.pushes[0].impulse(), 1e-12);  // the stated impulse: 8 N s
  CHECK_TRUE(s.completed);
  CHECK_FALSE(s.fell);
  CHECK_TRUE(s.max_tilt_deg < 10.0);
  // The push really moved the robot sideways.
  const std::vector<double> y = column(slurp(s.csv_path), "base_y");
  double ymax = 0;
  for (double v : y) ymax = std::fmax(ymax, std::fabs(v));
  CHECK_TRUE(ymax > 0.002);
}

// The whole-body controller: dynamics-consistent torques remove the sag, the base is held to
// millimetres, and the simulator's contact forces agree with m g.
TEST(Scenarios, WbcStandRisesFromTheCrouchAndHoldsWithinMillimetres) {
  RunOptions o = options("stand", ControllerKind::wbc, "wbc_stand");
  RunSummary s;
  LONGS_EQUAL(0, run_scenario(o, &s));
  STRCMP_EQUAL("wbc", s.controller.c_str());
  CHECK_TRUE(s.completed);
  CHECK_FALSE(s.fell);
  CHECK_TRUE(s.max_tilt_deg < 0.5);
  CHECK_TRUE(s.max_height_error_m < 0.003);
  DOUBLES_EQUAL(1.0, s.mean_vertical_force_ratio, 0.01);
  LONGS_EQUAL(0, s.faults_seen);
  const std::vector<double> z = column(slurp(s.csv_path), "base_z");
  DOUBLES_EQUAL(0.20, z.front(), 0.005);  // it did start in the crouch
}

TEST(Scenarios, WbcSurvivesTheStatedPush) {
  RunOptions o = options("push", ControllerKind::wbc, "wbc_push");
  RunSummary s;
  LONGS_EQUAL(0, run_scenario(o, &s));
  // 8 N s each way (80 N for 0.1 s: 0.58 m/s on 13.68 kg). Measured margin: 12 N s still
  // stands, 16 N s falls (README).
  DOUBLES_EQUAL(8.0, o.scenario.pushes[0].impulse(), 1e-12);
  CHECK_TRUE(s.completed);
  CHECK_FALSE(s.fell);
  CHECK_TRUE(s.max_tilt_deg < 2.0);
  CHECK_TRUE(s.max_height_error_m < 0.01);
  const std::vector<double> y = column(slurp(s.csv_path), "base_y");
  double ymax = 0;
  for (double v : y) ymax = std::fmax(ymax, std::fabs(v));
  CHECK_TRUE(ymax > 0.002);            // it was pushed
  DOUBLES_EQUAL(0.0, y.back(), 0.01);  // and came back
}

TEST(Scenarios, WbcLiftsOneFootAndHoldsOnThreeLegs) {
  RunOptions o = options("three-legs", ControllerKind::wbc, "wbc_three");
  RunSummary s;
  LONGS_EQUAL(0, run_scenario(o, &s));
  CHECK_TRUE(s.completed);
  CHECK_FALSE(s.fell);
  CHECK_TRUE(s.max_tilt_deg < 1.0);
  const std::string csv = slurp(s.csv_path);
  const std::vector<double> f0 = column(csv, "f0_z"), f1 = column(csv, "f1_z"), f2 = column(csv, "f2_z"),
                            f3 = column(csv, "f3_z");
  // The last second: the front-left foot carries nothing in the simulator (it is in the air),
  // the other three carry m g.
  const double mg = 13.68 * 9.81;
  for (std::size_t k = f0.size() - 1000; k < f0.size(); ++k) {
    DOUBLES_EQUAL(0.0, f0[k], 0.0);
    DOUBLES_EQUAL(mg, f1[k] + f2[k] + f3[k], 0.03 * mg);
  }
}

// The whole-body controller on its own base estimate (core/estimation: a simulated IMU with
// gyroscope bias (4, -3, 2) mrad/s and noise, and the legs), not on the simulator's base state:
// each scenario passes its own bounds above, and the estimate stays near the truth. Issue 17's
// targets (tilt <= 0.2 deg, velocity RMS <= 0.02 m/s, height <= 5 mm) hold standing; during the
// push and on three legs the tilt reaches ~0.26-0.28 deg (README: the attitude filter's bias
// learning), so the tilt bound here is 0.35 deg.
TEST(Scenarios, WbcOnTheEstimatedBaseStandsIsPushedAndLiftsAFoot) {
  struct Case {
    const char* scenario;
    double tilt_deg, height_m;
  };
  for (const Case& c : {Case{"stand", 0.5, 0.003}, Case{"push", 2.0, 0.01}, Case{"three-legs", 1.0, 0.01}}) {
    RunOptions o = options(c.scenario, ControllerKind::wbc, std::string("est_") + c.scenario);
    o.estimate_base = true;
    RunSummary s;
    LONGS_EQUAL(0, run_scenario(o, &s));
    CHECK_TRUE(s.completed);
    CHECK_FALSE(s.fell);
    CHECK_TRUE(s.max_tilt_deg < c.tilt_deg);
    CHECK_TRUE(s.max_height_error_m < c.height_m);
    LONGS_EQUAL(0, s.faults_seen);
    CHECK_TRUE(s.estimate_samples > s.cycles - 10);  // the controller ran on the estimate throughout
    std::printf(
        "\n  %s on the estimate: robot tilt %.3f deg, height %.2f mm; estimate tilt %.3f deg, height %.2f mm,"
        " velocity RMS %.4f (max %.4f) m/s",
        c.scenario, s.max_tilt_deg, 1e3 * s.max_height_error_m, s.estimate_tilt_max_deg, 1e3 * s.estimate_height_max_m,
        s.estimate_vel_rms, s.estimate_vel_max);
    CHECK_TRUE(s.estimate_tilt_max_deg < 0.35);
    CHECK_TRUE(s.estimate_height_max_m < 0.005);
    CHECK_TRUE(s.estimate_vel_rms < 0.03);
    if (std::string(c.scenario) == "stand") {
      CHECK_TRUE(s.estimate_tilt_max_deg <= 0.2);
      CHECK_TRUE(s.estimate_vel_rms <= 0.02);
    }
  }
}

TEST(Scenarios, WbcThreeLegsRequestedDuringTheRiseFromTheCrouchEndsAtTheStandHeight) {
  // The stand scenario's crouched start, with three legs requested half-way through the 1 s rise.
  RunOptions o = options("three-legs", ControllerKind::wbc, "wbc_three_from_crouch");
  o.scenario.start_crouched = true;
  o.scenario.three_legs_at = 0.5;
  o.scenario.settle_time = 2.5;
  RunSummary s;
  LONGS_EQUAL(0, run_scenario(o, &s));
  CHECK_TRUE(s.completed);
  CHECK_FALSE(s.fell);
  const std::string csv = slurp(s.csv_path);
  const std::vector<double> z = column(csv, "base_z"), f0 = column(csv, "f0_z"), f1 = column(csv, "f1_z"),
                            f2 = column(csv, "f2_z"), f3 = column(csv, "f3_z");
  // The last second: on three legs at the stand height (the rise did not stop at the request).
  const double mg = 13.68 * 9.81;
  for (std::size_t k = z.size() - 1000; k < z.size(); ++k) {
    DOUBLES_EQUAL(s.stand_height_m, z[k], 0.01);
    DOUBLES_EQUAL(0.0, f0[k], 0.0);
    DOUBLES_EQUAL(mg, f1[k] + f2[k] + f3[k], 0.03 * mg);
  }
  LONGS_EQUAL(0, s.faults_seen);
}

TEST(Scenarios, WbcDriveFaultReachesDampingWithinTheDeadline) {
  RunOptions o = options("drive-fault", ControllerKind::wbc, "wbc_fault");
  RunSummary s;
  LONGS_EQUAL(0, run_scenario(o, &s));
  CHECK_TRUE(s.completed);
  CHECK_TRUE(s.damping_cycle - s.fault_cycle <= 3);
  CHECK_TRUE(s.damping_cycle >= s.fault_cycle);
}

// Latency: one extra cycle between a drive's reply and the controller (2 ms from sensing to
// command in all) still stands; replies later than the supervision deadline (3 cycles) stop the
// robot during enabling, before the controller ever runs.
TEST(Scenarios, WbcStandsWithOneCycleOfExtraReplyLatency) {
  RunOptions o = options("stand", ControllerKind::wbc, "wbc_delay1");
  o.reply_delay_cycles = 1;
  RunSummary s;
  LONGS_EQUAL(0, run_scenario(o, &s));
  CHECK_FALSE(s.fell);
  LONGS_EQUAL(0, s.faults_seen);
  CHECK_TRUE(s.max_tilt_deg < 1.0);
  CHECK_TRUE(s.max_height_error_m < 0.005);
}

TEST(Scenarios, RepliesLaterThanTheDeadlineStopTheRobot) {
  RunOptions o = options("stand", ControllerKind::wbc, "wbc_delay4");
  o.reply_delay_cycles = 4;
  o.duration = 0.3;
  RunSummary s;
  LONGS_EQUAL(0, run_scenario(o, &s));
  CHECK_TRUE(s.faults_seen >= 1);
  CHECK_TRUE(s.damping_cycle >= 0 && s.damping_cycle <= 4);
  DOUBLES_EQUAL(0.0, s.solve_us_median, 0.0);  // the controller never ran
}

TEST(Scenarios, DriveFaultReachesDampingWithinTheDeadline) {
  RunOptions o = options("drive-fault", ControllerKind::joint_pd, "pd_fault");
  RunSummary s;
  LONGS_EQUAL(0, run_scenario(o, &s));
  CHECK_TRUE(s.completed);
  // Documented bound: damping at most reply_deadline_cycles (3) after the drive's last answer.
  CHECK_TRUE(s.damping_cycle >= s.fault_cycle);
  CHECK_TRUE(s.damping_cycle - s.fault_cycle <= 3);
  CHECK_TRUE(s.faults_seen >= 1);
  // In the log: from damping on, every drive is sent kp = 0, tau_ff = 0, kd = 1 for 200
  // cycles, then disable frames; and the torque the plant's drives apply is the damping law
  // -kd qd (the silent drive keeps its last setpoint: it never heard the stop).
  const std::string csv = slurp(s.csv_path);
  const std::vector<double> phase = column(csv, "phase");
  const long long d = s.damping_cycle;
  for (int j = 0; j < 12; ++j) {
    const std::string n = std::to_string(j);
    const std::vector<double> kp = column(csv, "kp" + n), kd = column(csv, "kd" + n), tff = column(csv, "tau_ff" + n);
    for (long long k = d; k < d + 200; ++k) {
      DOUBLES_EQUAL(0.0, kp[static_cast<size_t>(k)], 0.0);
      DOUBLES_EQUAL(0.0, tff[static_cast<size_t>(k)], 0.0);
      DOUBLES_EQUAL(1.0, kd[static_cast<size_t>(k)], 0.0);
    }
    DOUBLES_EQUAL(0.0, kd[static_cast<size_t>(d + 210)], 0.0);  // disable frames: nothing but zeros
    if (j == o.scenario.fault_joint) continue;
    const std::vector<double> tau = column(csv, "tau" + n), qd = column(csv, "qd" + n);
    // tau at cycle k+1 is applied with the setpoint sent at k; qd logged at k+1 is from k.
    for (long long k = d + 5; k < d + 150; ++k) {
      DOUBLES_EQUAL(-qd[static_cast<size_t>(k + 1)], tau[static_cast<size_t>(k)],
                    0.05 + 0.05 * std::fabs(qd[static_cast<size_t>(k + 1)]));
    }
  }
  CHECK_TRUE(phase.back() == 3.0);  // disabled at the end
}

TEST(Scenarios, SameSeedGivesTheSameBytesAndAnotherSeedDoesNot) {
  RunOptions a = options("push", ControllerKind::wbc, "seed_a");
  a.duration = 1.2;
  RunOptions b = a;
  b.out_dir = std::string(HQPCTL_TEST_TMP) + "/seed_b";
  RunOptions c = a;
  c.out_dir = std::string(HQPCTL_TEST_TMP) + "/seed_c";
  c.seed = 2;
  RunSummary sa, sb, sc;
  LONGS_EQUAL(0, run_scenario(a, &sa));
  LONGS_EQUAL(0, run_scenario(b, &sb));
  LONGS_EQUAL(0, run_scenario(c, &sc));
  const std::string la = slurp(sa.csv_path), lb = slurp(sb.csv_path), lc = slurp(sc.csv_path);
  CHECK_TRUE(la.size() > 100000);
  CHECK_TRUE(la == lb);
  CHECK_FALSE(la == lc);  // the seed drives the sensor noise
}

TEST(Scenarios, UnknownModelOrMissingInterfaceIsAnErrorNotACrash) {
  RunOptions o = options("stand", ControllerKind::joint_pd, "bad");
  o.model_path = "/nonexistent.xml";
  RunSummary s;
  LONGS_EQUAL(2, run_scenario(o, &s));
  CHECK_FALSE(s.error.empty());
  RunOptions v = options("stand", ControllerKind::joint_pd, "bad2");
  v.can_interface = "nosuchcan7";
  LONGS_EQUAL(1, run_scenario(v, &s));
  CHECK_FALSE(s.error.empty());
}
