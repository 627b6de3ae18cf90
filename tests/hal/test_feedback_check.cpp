// hal/supervision: plausibility of joint feedback. Frame/observation sequences go in; the tests
// assert the exact step in which the robot reaches the safe state (damping) from the documented
// policy (implausible from step m on -> damping in step m + N - 1), that fewer than N
// implausible cycles never trip, and that plausible feedback at the limits of what the joint
// can do never trips. End to end: a spoofed second MIT reply per cycle through the driver, and
// an ODrive reporting 3e38 turns, a frozen MIT drive under a moving command.
#include <CppUTest/TestHarness.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>

#include "hal/can/loopback_bus.h"
#include "hal/joint/joint_dispatch.h"
#include "hal/mit/mit_codec.h"
#include "hal/mit/mit_joint_driver.h"
#include "hal/odrive/odrive_joint_driver.h"
#include "hal/odrive/odrive_protocol.h"
#include "hal/sim/sim_mit_drive.h"
#include "hal/supervision/supervised_action.h"
#include "hal/supervision/supervisor.h"

using namespace hqpctl::hal;

namespace {
constexpr float kInf = std::numeric_limits<float>::infinity();
// A knee and a hip of the bundled quadruped (MJCF ranges, AK80-6 drives).
const JointFeedbackLimits kKnee{-2.7f, -0.5f, 76.0f, 18.0f};
const JointFeedbackLimits kHip{-0.8f, 0.8f, 76.0f, 12.0f};
constexpr int kM = 50;  // first implausible step in the fault tests

JointObservation fb(float q, float qd = 0.0f, float tau = 3.0f, std::uint32_t replies = 1, std::uint32_t rejected = 0,
                    float tau_command = 0.0f) {
  JointObservation o;
  o.tau_command = tau_command;
  o.replies = replies;
  o.reply = replies > 0;
  o.rejected_values = rejected;
  o.q = q;
  o.qd = qd;
  o.tau = tau;
  return o;
}
JointObservation silence() { return fb(0.0f, 0.0f, 0.0f, 0, 0); }

// Two joints (knee, hip), enabled and active; step k = 0 is the first step after that.
struct Rig {
  Supervisor<2> sup;
  JointObservation obs[2];
  JointAction act[2] = {};
  explicit Rig(bool configure = true, std::uint32_t n = 3, float q0 = -1.6f) : sup(2, options(n)) {
    const JointFeedbackLimits l[2] = {kKnee, kHip};
    if (configure) CHECK(sup.configure_feedback(l, 2) == SupervisorConfigStatus::kOk);
    CHECK(sup.request_enable() == RequestStatus::kAccepted);
    step(silence());  // enable frames
    step(fb(q0));     // first replies: active; q0 is the jump reference
    CHECK(sup.status().mode == RobotMode::kRunning);
  }
  static SupervisorOptions options(std::uint32_t n) {
    SupervisorOptions o;
    o.reply_deadline_cycles = 10;  // > N: silence in these tests must not be what stops the robot
    o.feedback.implausible_cycles = n;
    return o;
  }
  void step(const JointObservation& joint0) {
    obs[0] = joint0;
    obs[1] = fb(0.1f);
    sup.step(obs, act);
  }
  std::uint32_t count(FeedbackCheck c) const { return sup.joint(0).feedback.counts[static_cast<int>(c)]; }
};

// Runs `cycles` steps with joint 0's observation from f(k); the first step in which joint 0 is
// sent damping because it faulted, or -1.
template <class F>
int first_damping(Rig& r, int cycles, F f) {
  for (int k = 0; k < cycles; ++k) {
    r.step(f(k));
    if (r.act[0] == JointAction::kDamp) return k;
  }
  return -1;
}

struct Case {
  const char* name;
  std::uint16_t bit;
  FeedbackCheck check;
  JointObservation good;  // before kM
  JointObservation bad;   // from kM on
};
const Case kCases[] = {
    {"range", kFaultFeedbackRange, FeedbackCheck::kRange, fb(-0.41f), fb(-0.39f)},  // q_max + 0.1 = -0.4, a 0.02 step
    {"jump", kFaultFeedbackJump, FeedbackCheck::kJump, fb(-1.6f), fb(-1.1f)},       // 0.5 rad in a period
    {"velocity", kFaultFeedbackVelocity, FeedbackCheck::kVelocity, fb(-1.6f, 83.0f),
     fb(-1.6f, 84.6f)},  // 76 * 1.1 = 83.6
    {"torque", kFaultFeedbackTorque, FeedbackCheck::kTorque, fb(-1.6f, 0.0f, -19.6f), fb(-1.6f, 0.0f, -20.0f)},  // 19.8
    {"duplicate", kFaultFeedbackDuplicate, FeedbackCheck::kDuplicate, fb(-1.6f), fb(-1.6f, 0.0f, 3.0f, 2)},
    {"q inf", kFaultFeedbackNonFinite, FeedbackCheck::kNonFinite, fb(-1.6f), fb(kInf)},
    {"qd nan", kFaultFeedbackNonFinite, FeedbackCheck::kNonFinite, fb(-1.6f), fb(-1.6f, std::nanf(""))},
    {"tau -inf", kFaultFeedbackNonFinite, FeedbackCheck::kNonFinite, fb(-1.6f), fb(-1.6f, 0.0f, -kInf)},
    {"refused by the driver", kFaultFeedbackNonFinite, FeedbackCheck::kNonFinite, fb(-1.6f),
     fb(-1.6f, 0.0f, 3.0f, 0, 1)},
};
}  // namespace

TEST_GROUP(FeedbackCheck){};

TEST(FeedbackCheck, EachCheckDampsTheRobotInTheNthImplausibleCycle) {
  for (const Case& c : kCases) {
    Rig r(true, 3, c.good.q);
    const int n = 3;  // the documented default
    LONGS_EQUAL(static_cast<long>(n), static_cast<long>(r.sup.options().feedback.implausible_cycles));
    const int at = first_damping(r, 200, [&](int k) { return k < kM ? c.good : c.bad; });
    LONGS_EQUAL_TEXT(kM + n - 1, at, c.name);
    CHECK_TEXT(r.act[1] == JointAction::kDamp, c.name);      // the whole robot, in the same step
    LONGS_EQUAL_TEXT(c.bit, r.sup.joint(0).faults, c.name);  // exactly this check
    LONGS_EQUAL_TEXT(kFaultRobotStop, r.sup.joint(1).faults, c.name);
    LONGS_EQUAL_TEXT(0, r.sup.status().first_faulted_joint, c.name);
    LONGS_EQUAL_TEXT(c.bit, r.sup.status().first_fault, c.name);
    LONGS_EQUAL_TEXT(n, r.count(c.check), c.name);
    CHECK_TEXT(r.sup.status().mode == RobotMode::kStopping, c.name);
  }
}

TEST(FeedbackCheck, FewerThanNImplausibleCyclesNeverTrip) {
  for (const Case& c : kCases) {
    Rig r(true, 3, c.good.q);
    const int at = first_damping(r, 300, [&](int k) { return (k >= kM && k < kM + 2) ? c.bad : c.good; });
    LONGS_EQUAL_TEXT(-1, at, c.name);
    CHECK_TEXT(r.sup.status().mode == RobotMode::kRunning, c.name);
    LONGS_EQUAL_TEXT(2, r.count(c.check), c.name);
    LONGS_EQUAL_TEXT(kFaultNone, r.sup.status().faults, c.name);
  }
}

TEST(FeedbackCheck, SilenceNeitherExtendsNorBreaksARun) {
  // bad, silent, bad, silent, bad: three implausible cycles with feedback in a row.
  Rig r;
  const int at = first_damping(r, 100, [](int k) {
    if (k < kM) return fb(-1.6f);
    return (k - kM) % 2 == 0 ? fb(-1.6f, 0.0f, 3.0f, 2) : silence();
  });
  LONGS_EQUAL(kM + 4, at);
  LONGS_EQUAL(kFaultFeedbackDuplicate, r.sup.joint(0).faults);
}

TEST(FeedbackCheck, OneOutlierCostsOneCycleBecauseOnlyPlausibleValuesBecomeTheReference) {
  Rig r;
  first_damping(r, 100, [](int k) { return k == kM ? fb(-1.1f) : fb(-1.6f); });
  LONGS_EQUAL(1, r.count(FeedbackCheck::kJump));  // the step back to -1.6 is no jump
  CHECK(r.sup.status().mode == RobotMode::kRunning);
}

TEST(FeedbackCheck, JumpAllowanceFollowsTheDocumentedFormula) {
  // qd_max (1 + 0.1) period (cycles + 1) + 0.02, from the last plausible q.
  const double one = 76.0 * 1.1 * 1e-3 * 2 + 0.02;  // reference one step back
  const double two = 76.0 * 1.1 * 1e-3 * 3 + 0.02;  // one silent step in between
  auto at = [](double q) { return fb(static_cast<float>(q)); };
  Rig r;
  const double q0 = -1.6;
  r.step(at(q0));
  const double q1 = q0 + one - 0.003;
  r.step(at(q1));
  LONGS_EQUAL(0, r.count(FeedbackCheck::kJump));
  r.step(at(q1 + one + 0.003));
  LONGS_EQUAL(1, r.count(FeedbackCheck::kJump));
  r.step(at(q1));  // back at the reference: plausible
  r.step(silence());
  const double q2 = q1 - two + 0.003;
  r.step(at(q2));
  LONGS_EQUAL(1, r.count(FeedbackCheck::kJump));
  r.step(silence());
  r.step(at(q2 - two - 0.003));
  LONGS_EQUAL(2, r.count(FeedbackCheck::kJump));
  CHECK(r.sup.status().mode == RobotMode::kRunning);
}

TEST(FeedbackCheck, PlausibleFeedbackAtTheJointsLimitsNeverTrips) {
  // 20 s of the knee sweeping its whole range plus 0.09 of the 0.1 margin at the drive's full
  // velocity (76 rad/s, reported as such), torque at 19.7 of the allowed 19.8 N*m, position
  // quantised by the MIT codec (16 bit over +-12.5 rad) with +-5 mrad of noise, and every
  // 997 steps a late reply (none in one step, two in the next).
  Rig r;
  const double lo = -2.7 - 0.09, hi = -0.5 + 0.09, v = 76.0, dt = 1e-3;
  double q = -1.6, dir = 1.0;
  std::uint32_t lcg = 12345u;
  int late = 0;
  const int at = first_damping(r, 20000, [&](int k) {
    q += dir * v * dt;
    if (q > hi) {
      q = 2 * hi - q;
      dir = -1.0;
    } else if (q < lo) {
      q = 2 * lo - q;
      dir = 1.0;
    }
    lcg = lcg * 1664525u + 1013904223u;
    const double noise = 0.005 * (static_cast<double>(lcg >> 8) / 8388608.0 - 1.0);
    const double qn = std::fmin(hi, std::fmax(lo, q + noise));
    const float qq = mit_uint_to_float(mit_float_to_uint(static_cast<float>(qn), -12.5f, 12.5f, 16), -12.5f, 12.5f, 16);
    if (k % 997 == 996) return silence();
    std::uint32_t replies = 1;
    if (k % 997 == 0 && k > 0) {
      replies = 2;
      ++late;
    }
    return fb(qq, static_cast<float>(dir * v), static_cast<float>(dir * 19.7), replies);
  });
  LONGS_EQUAL(-1, at);
  CHECK(r.sup.status().mode == RobotMode::kRunning);
  CHECK(late == 20);
  LONGS_EQUAL(static_cast<long>(late), static_cast<long>(r.count(FeedbackCheck::kDuplicate)));
  for (FeedbackCheck c : {FeedbackCheck::kRange, FeedbackCheck::kJump, FeedbackCheck::kVelocity, FeedbackCheck::kTorque,
                          FeedbackCheck::kNonFinite}) {
    LONGS_EQUAL(0, r.count(c));
  }
}

TEST(FeedbackCheck, ImplausibleCyclesOptionSetsTheStep) {
  for (std::uint32_t n : {1u, 2u, 5u, 8u}) {
    Rig r(true, n);
    const int at = first_damping(r, 200, [](int k) { return k < kM ? fb(-1.6f) : fb(-0.3f, 0.0f, 3.0f, 2); });
    LONGS_EQUAL(kM + static_cast<int>(n) - 1, at);
  }
}

TEST(FeedbackCheck, WithoutLimitsOnlyDuplicateAndNonFiniteRun) {
  Rig r(false);
  CHECK_FALSE(r.sup.feedback_configured());
  // Far outside the range, jumping, too fast, too strong: not checked without configuration.
  LONGS_EQUAL(-1, first_damping(r, 100, [](int k) { return fb(k % 2 ? 9.0f : -9.0f, 500.0f, 400.0f); }));
  Rig d(false);
  LONGS_EQUAL(kM + 2, first_damping(d, 100, [](int k) { return k < kM ? fb(1.0f) : fb(1.0f, 0.0f, 0.0f, 2); }));
  Rig nf(false);
  LONGS_EQUAL(kM + 2, first_damping(nf, 100, [](int k) { return k < kM ? fb(1.0f) : fb(std::nanf("")); }));
}

TEST(FeedbackCheck, ConfigurationIsValidated) {
  Supervisor<2> sup(2);
  const JointFeedbackLimits good[2] = {kKnee, kHip};
  CHECK(sup.configure_feedback(good, 1) == SupervisorConfigStatus::kWrongCount);
  CHECK(sup.configure_feedback(nullptr, 2) == SupervisorConfigStatus::kWrongCount);
  const JointFeedbackLimits bad_sets[][2] = {
      {kKnee, {0.0f, std::nanf(""), 1.0f, 1.0f}}, {kKnee, {1.0f, 1.0f, 1.0f, 1.0f}}, {kKnee, {0.0f, 1.0f, 0.0f, 1.0f}},
      {kKnee, {0.0f, 1.0f, 1.0f, -kInf}},         {kKnee, JointFeedbackLimits{}},  // default: not configured
  };
  const FeedbackLimitsStatus why[] = {FeedbackLimitsStatus::kNonFinite, FeedbackLimitsStatus::kEmptyRange,
                                      FeedbackLimitsStatus::kNonPositive, FeedbackLimitsStatus::kNonFinite,
                                      FeedbackLimitsStatus::kEmptyRange};
  for (int i = 0; i < 5; ++i) {
    CHECK(sup.configure_feedback(bad_sets[i], 2) == SupervisorConfigStatus::kBadLimits);
    LONGS_EQUAL(1, sup.config_error_joint());
    CHECK(check_feedback_limits(bad_sets[i][1]) == why[i]);
    CHECK_FALSE(sup.feedback_configured());
  }
  CHECK(sup.configure_feedback(good, 2) == SupervisorConfigStatus::kOk);
  CHECK(sup.feedback_configured());
  LONGS_EQUAL(-1, sup.config_error_joint());
  DOUBLES_EQUAL(-0.5, sup.feedback_limits(0).q_max, 0.0);
  CHECK(sup.request_enable() == RequestStatus::kAccepted);
  CHECK(sup.configure_feedback(good, 2) == SupervisorConfigStatus::kBusy);

  FeedbackCheckOptions o;
  CHECK(check_feedback_options(o) == FeedbackOptionsStatus::kOk);
  o.period_s = 0.0f;
  CHECK(check_feedback_options(o) == FeedbackOptionsStatus::kBadPeriod);
  o = FeedbackCheckOptions{};
  o.jump_margin_rad = -0.1f;
  CHECK(check_feedback_options(o) == FeedbackOptionsStatus::kBadMargin);
  o = FeedbackCheckOptions{};
  o.velocity_margin = std::nanf("");
  CHECK(check_feedback_options(o) == FeedbackOptionsStatus::kBadMargin);
  o = FeedbackCheckOptions{};
  o.implausible_cycles = 0;
  CHECK(check_feedback_options(o) == FeedbackOptionsStatus::kBadCount);
  SupervisorOptions so;
  so.feedback = o;
  Supervisor<2> bad_options(2, so);
  CHECK(bad_options.configure_feedback(good, 2) == SupervisorConfigStatus::kBadOptions);
  CHECK_FALSE(bad_options.feedback_configured());
}

namespace {
// One MIT joint at 1 kHz: driver and simulated drive on a loopback hub; `spoof` sends a second
// reply for the same motor right after the drive's own (last one wins at the driver).
struct MitLoop {
  LoopbackHub hub;
  LoopbackBus<16> host{hub};
  LoopbackBus<16> drive_port{hub};
  MitJointDriver driver{host, [] {
                          MitDriverConfig c;
                          c.motor_id = 3;
                          c.limits = mit_limits_for(MitDriveModel::kAk80_6_V2_Belt1_5);
                          return c;
                        }()};
  SimMitDrive drive{[] {
    SimMitDriveConfig c;
    c.motor_id = 3;
    c.limits = mit_limits_for(MitDriveModel::kAk80_6_V2_Belt1_5);
    return c;
  }()};
  Supervisor<1> sup{1};
  JointDriver* drivers[1] = {&driver};
  DispatchCounters dispatch{};
  ObservationCursor seen{};
  JointAction action = JointAction::kNone;
  bool spoof = false;
  float spoof_q = 0.0f;
  bool freeze = false;  // the drive is stuck: frozen_frame instead of its reply
  CanFrame frozen_frame{};

  MitLoop() {
    const JointFeedbackLimits l[1] = {kKnee};
    CHECK(sup.configure_feedback(l, 1) == SupervisorConfigStatus::kOk);
    drive.set_plant_state(-1.6f, 0.0f);
    CHECK(sup.request_enable() == RequestStatus::kAccepted);
  }
  // Holds the knee at -1.6 rad (its start) with a soft position loop.
  static JointCommand holding_command() {
    JointCommand c;
    c.q_des = -1.6f;
    c.kp = 5.0f;
    c.kd = 0.3f;
    return c;
  }
  void cycle(const JointCommand& cmd) {
    dispatch_frames(host, drivers, 1, 16, dispatch);
    const JointObservation o = observe(driver, seen, host.state(), cmd);
    sup.step(&o, &action);
    apply_action(driver, action, cmd, 2.0f);
    if (freeze) {
      drive_port.send(frozen_frame);
    } else {
      drive.service(drive_port);
    }
    if (spoof) {
      MitReply r;
      r.motor_id = 3;
      r.q = spoof_q;
      CanFrame f;
      encode_mit_reply(mit_limits_for(MitDriveModel::kAk80_6_V2_Belt1_5), 0, r, true, f);
      drive_port.send(f);
    }
    for (int i = 0; i < 10; ++i) drive.step_builtin(1e-4f, 0.01f, 0.05f);
    hub.advance_ns(1000000);
  }
};
}  // namespace

TEST(FeedbackCheck, SpoofedSecondMitReplyIsDetectedAtTheDocumentedCycle) {
  MitLoop l;
  JointCommand cmd = MitLoop::holding_command();
  for (int k = 0; k < 500; ++k) {
    l.cycle(cmd);
    CHECK(l.action != JointAction::kDamp || k < 2);  // damping frames only while enabling
  }
  CHECK(l.sup.status().mode == RobotMode::kRunning);
  // From cycle s on a spoofer answers after the drive, with a plausible position (inside the
  // range, no jump): only the second reply gives it away. The driver reads both in s + 1.
  const int s = 500;
  const std::uint32_t replies_before = l.driver.counters().replies_ok;
  int damping_at = -1;
  for (int k = s; k < s + 20 && damping_at < 0; ++k) {
    l.spoof = true;
    l.spoof_q = l.drive.plant_q() + 0.01f;
    l.cycle(cmd);
    if (l.action == JointAction::kDamp) damping_at = k;
  }
  LONGS_EQUAL(s + 1 + 3 - 1, damping_at);
  LONGS_EQUAL(kFaultFeedbackDuplicate, l.sup.joint(0).faults);
  // The last reply read was the spoofer's: the driver's state shows it (last one wins), which
  // is why the duplicate itself, not the value, must be the evidence.
  DOUBLES_EQUAL(l.spoof_q, l.driver.state().q, 25.0 / 65535.0 + 1e-6);
  // Cycle s read the drive's last lone reply, cycles s+1..s+3 two each.
  LONGS_EQUAL(1 + 2 * 3, l.driver.counters().replies_ok - replies_before);
}

TEST(FeedbackCheck, OdriveReporting3e38TurnsIsStoppedWithoutEverReachingTheState) {
  LoopbackHub hub;
  LoopbackBus<16> host(hub), wire(hub);
  OdriveDriverConfig cfg;
  cfg.node_id = 2;
  cfg.gear_ratio = 9.0f;
  OdriveJointDriver d(host, cfg);
  SupervisorOptions so;
  so.reply_deadline_cycles = 10;  // > N: the refused frames, not the silence, must stop it
  Supervisor<1> sup(1, so);
  const JointFeedbackLimits l[1] = {kHip};
  CHECK(sup.configure_feedback(l, 1) == SupervisorConfigStatus::kOk);
  CHECK(sup.request_enable() == RequestStatus::kAccepted);
  JointDriver* drivers[1] = {&d};
  DispatchCounters dc{};
  ObservationCursor seen{};
  JointAction a = JointAction::kNone;
  int damping_at = -1;
  for (int k = 0; k < 100 && damping_at < 0; ++k) {
    std::uint8_t b[8];
    odrive::put_f32(b, k < kM ? 0.01f : 3e38f);
    odrive::put_f32(b + 4, 0.0f);
    wire.send(make_frame(odrive::make_id(2, odrive::Cmd::kEncoderEstimates), b, 8));
    dispatch_frames(host, drivers, 1, 16, dc);
    JointCommand cmd;
    const JointObservation o = observe(d, seen, host.state(), cmd);
    sup.step(&o, &a);
    apply_action(d, a, cmd, 1.0f);
    CHECK(std::isfinite(d.state().q));
    if (a == JointAction::kDamp && k > 1) damping_at = k;
  }
  LONGS_EQUAL(kM + 2, damping_at);
  LONGS_EQUAL(kFaultFeedbackNonFinite, sup.joint(0).faults);
  LONGS_EQUAL(3, d.counters().rejected_values);
  DOUBLES_EQUAL(0.01 * 6.283185307 / 9.0, d.state().q, 1e-6);
}

TEST(FeedbackCheck, RandomPositionsAreStoppedWithinAFewCycles) {
  // A drive whose positions are uniformly random, (a) inside the knee's range (only the jump
  // check can see it) and (b) over the whole MIT position range (+-12.5 rad). 1000 seeded runs
  // each; the number of implausible-feed cycles until damping: 3 at best (N), its distribution
  // printed. Asserted: every run stops, within the bound below (fixed seeds: no flakes).
  struct Feed {
    const char* name;
    float lo, hi;
    int bound;
  };
  const Feed feeds[] = {{"in range", -2.7f, -0.5f, 40}, {"whole MIT range", -12.5f, 12.5f, 10}};
  for (const Feed& feed : feeds) {
    int hist[64] = {};
    int worst = 0;
    long sum = 0;
    for (std::uint32_t seed = 1; seed <= 1000; ++seed) {
      Rig r;
      std::uint32_t lcg = seed * 2654435761u;
      const int at = first_damping(r, kM + 200, [&](int k) {
        if (k < kM) return fb(-1.6f);
        lcg = lcg * 1664525u + 1013904223u;
        const float u = static_cast<float>(lcg >> 8) / 16777216.0f;
        return fb(feed.lo + (feed.hi - feed.lo) * u);
      });
      CHECK_TEXT(at >= kM + 2, feed.name);
      const int cycles = at - kM + 1;
      CHECK_TEXT(at >= 0 && cycles <= feed.bound, feed.name);
      if (cycles > worst) worst = cycles;
      sum += cycles;
      ++hist[cycles < 63 ? cycles : 63];
    }
    int median = 0;
    for (int c = 0, seen = 0; c < 64; ++c) {
      seen += hist[c];
      if (seen >= 500) {
        median = c;
        break;
      }
    }
    {
      std::printf("\n  random positions %s: cycles to damping median %d, mean %.2f, max %d; first bins:", feed.name,
                  median, static_cast<double>(sum) / 1000.0, worst);
      for (int c = 3; c <= 10; ++c) std::printf(" %d:%d", c, hist[c]);
      std::printf("\n");
    }
  }
}

namespace {
// Stale (feedback_check.h): the reply of step kM - 1 repeated from kM on, while the command's
// torque ramps by `ramp` per step from kM on (0: steady). Before kM a working drive: q wobbles
// by a tenth of a milliradian and its torque reading is the command.
JointObservation frozen_after_km(int k, float ramp, float tau0 = 3.0f) {
  const float command = tau0 + (k < kM ? 0.0f : ramp * static_cast<float>(k - kM + 1));
  if (k >= kM) return fb(-1.6f + 1e-4f * std::sin(static_cast<float>(kM - 1)), 0.0f, tau0, 1, 0, command);
  return fb(-1.6f + 1e-4f * std::sin(static_cast<float>(k)), 0.0f, command, 1, 0, command);
}
}  // namespace

TEST(FeedbackCheck, AFrozenReplyUnderAMovingCommandIsStaleAtTheDocumentedCycle) {
  Rig r;
  const FeedbackCheckOptions& o = r.sup.options().feedback;
  LONGS_EQUAL(20, static_cast<long>(o.stale_cycles));  // the documented defaults
  DOUBLES_EQUAL(0.05, o.stale_command_fraction, 1e-9);
  // 0.1 N*m per step: the span passes 0.05 * 18 = 0.9 N*m after 9 steps, before the run is
  // long enough. The run starts with the reply of kM - 1: its stale_cycles-th cycle is
  // kM + stale_cycles - 2, and the robot is damped N - 1 cycles later.
  const int at = first_damping(r, 300, [](int k) { return frozen_after_km(k, 0.1f); });
  const int first_stale = kM + static_cast<int>(o.stale_cycles) - 2;
  LONGS_EQUAL(first_stale + static_cast<int>(o.implausible_cycles) - 1, at);
  LONGS_EQUAL(kFaultFeedbackStale, r.sup.joint(0).faults);
  LONGS_EQUAL(static_cast<long>(o.implausible_cycles), static_cast<long>(r.count(FeedbackCheck::kStale)));
  CHECK(r.act[1] == JointAction::kDamp);
}

TEST(FeedbackCheck, StaleNeedsTheCommandToSpanMoreThanTheDocumentedFraction) {
  // A frozen reply under a steady command is not detectable (feedback_check.h): never stale.
  // Under a slow ramp a the span after the run's first j + 2 cycles is a (j + 1).
  Rig steady;
  LONGS_EQUAL(-1, first_damping(steady, 500, [](int k) { return frozen_after_km(k, 0.0f); }));
  LONGS_EQUAL(0, static_cast<long>(steady.count(FeedbackCheck::kStale)));
  Rig slow;  // 0.04 N*m per step: span 0.76 at the run's 20th cycle, above 0.9 at its 24th
  const int at = first_damping(slow, 500, [](int k) { return frozen_after_km(k, 0.04f); });
  LONGS_EQUAL(kM + 22 + 2, at);  // first stale cycle: the run's 24th (span 0.04 * 23 = 0.92)
  LONGS_EQUAL(kFaultFeedbackStale, slow.sup.joint(0).faults);
}

TEST(FeedbackCheck, AWorkingDriveUnderTheSameRampIsNeverStale) {
  Rig r;
  const int at = first_damping(r, 400, [](int k) {
    const float command = 3.0f + 0.1f * static_cast<float>(k % 100);  // 0..9.9 N*m saw tooth
    return fb(-1.6f, 0.0f, command, 1, 0, command);                   // q and qd still, the torque reading follows
  });
  LONGS_EQUAL(-1, at);
  LONGS_EQUAL(0, static_cast<long>(r.count(FeedbackCheck::kStale)));
}

TEST(FeedbackCheck, ACommandBeyondTheTorqueLimitDoesNotCountAsMovement) {
  // A saturated drive reports its limit while the command moves above it: clamped to
  // +-tau_max the command does not move, so a still, saturated joint is not called frozen.
  Rig r;
  const int at = first_damping(r, 400, [](int k) {
    const float command = 19.0f + 0.1f * static_cast<float>(k);
    return fb(-1.6f, 0.0f, 18.0f, 1, 0, command);
  });
  LONGS_EQUAL(-1, at);
}

TEST(FeedbackCheck, StaleCyclesZeroTurnsTheCheckOffAndBadFractionsAreRejected) {
  SupervisorOptions so = Rig::options(3);
  so.feedback.stale_cycles = 0;
  CHECK(check_feedback_options(so.feedback) == FeedbackOptionsStatus::kOk);
  Supervisor<2> sup(2, so);
  const JointFeedbackLimits l[2] = {kKnee, kHip};
  CHECK(sup.configure_feedback(l, 2) == SupervisorConfigStatus::kOk);
  CHECK(sup.request_enable() == RequestStatus::kAccepted);
  JointAction act[2] = {};
  for (int k = -2; k < 300; ++k) {
    const JointObservation obs[2] = {k < -1 ? silence() : frozen_after_km(k, 0.1f), fb(0.1f)};
    sup.step(obs, act);
    CHECK(act[0] != JointAction::kDamp || k < 0);
  }
  CHECK(sup.status().mode == RobotMode::kRunning);
  FeedbackCheckOptions o;
  o.stale_command_fraction = -0.01f;
  CHECK(check_feedback_options(o) == FeedbackOptionsStatus::kBadMargin);
  o.stale_command_fraction = std::nanf("");
  CHECK(check_feedback_options(o) == FeedbackOptionsStatus::kBadMargin);
}

TEST(FeedbackCheck, AFrozenMitDriveIsStoppedOnceTheCommandMoves) {
  MitLoop l;
  JointCommand cmd = MitLoop::holding_command();
  // Working drive under a moving torque command (a 1 N*m, 5 Hz wave): never stale.
  for (int k = 0; k < 500; ++k) {
    cmd.tau_ff = std::sin(2.0f * 3.14159265f * 5.0f * 1e-3f * static_cast<float>(k));
    l.cycle(cmd);
    CHECK(l.action != JointAction::kDamp || k < 2);
  }
  CHECK(l.sup.status().mode == RobotMode::kRunning);
  LONGS_EQUAL(0, static_cast<long>(l.sup.joint(0).feedback.counts[static_cast<int>(FeedbackCheck::kStale)]));
  // From cycle s on the drive is stuck: it answers every command with one frame, the encoding
  // of what the driver read before s. The torque command ramps (a push) by 0.1 N*m per cycle.
  const int s = 500;
  const JointState at_s = l.driver.state();
  l.freeze = true;
  MitReply r;
  r.motor_id = 3;
  r.q = at_s.q;
  r.qd = at_s.qd;
  r.tau = at_s.tau;
  encode_mit_reply(mit_limits_for(MitDriveModel::kAk80_6_V2_Belt1_5), 0, r, true, l.frozen_frame);
  // The frozen frame leaves in cycle s and is read from s + 1 on; its run starts there, or in
  // s if it decodes to exactly what cycle s read.
  int damping_at = -1;
  JointState read_in_s{};
  bool run_starts_at_s = false;
  for (int k = s; k < s + 100 && damping_at < 0; ++k) {
    cmd.tau_ff += 0.1f;
    l.cycle(cmd);
    const JointState now = l.driver.state();
    if (k == s) read_in_s = now;
    if (k == s + 1) run_starts_at_s = now.q == read_in_s.q && now.qd == read_in_s.qd && now.tau == read_in_s.tau;
    if (l.action == JointAction::kDamp) damping_at = k;
  }
  const int run_start = run_starts_at_s ? s : s + 1;
  LONGS_EQUAL(run_start + 20 - 1 + 3 - 1, damping_at);  // stale_cycles 20, N 3
  LONGS_EQUAL(kFaultFeedbackStale, l.sup.joint(0).faults);
}
