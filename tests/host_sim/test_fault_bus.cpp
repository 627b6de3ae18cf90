// The faulty bus of the simulation, piece by piece, without the plant: CAN's CRC-15 against
// an independent formulation (polynomial long division, the CRC catalogue's check value) and
// its Hamming distance; the fault specs; every fault kind on a loopback pair, against the
// ISO 11898 fault-confinement numbers where they apply; the robot side's command check.
#include <cmath>
#include <memory>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "hal/can/loopback_bus.h"
#include "hal/mit/mit_codec.h"
#include "host_sim/sim/can_bits.h"
#include "host_sim/sim/command_check.h"
#include "host_sim/sim/fault_bus.h"
#include "host_sim/sim/fault_spec.h"
#include "host_sim/sim/lockstep.h"
#include "host_sim/sim/sim_bus.h"
#include "host_sim/sim/sim_robot.h"

// CppUTest last: its leak detector redefines new for the code that follows (std::set's nodes).
#include <CppUTest/TestHarness.h>

using namespace hqpctl;

namespace {

hal::CanFrame frame(std::uint32_t id, std::initializer_list<std::uint8_t> bytes) {
  const std::vector<std::uint8_t> b(bytes);
  return hal::make_frame(id, b.data(), b.size());
}

std::uint16_t crc_field(const hal::CanFrame& f) {
  std::uint8_t bits[sim::kMaxCanBits];
  const sim::CanBitLayout l = sim::can_frame_bits(f, bits);
  std::uint16_t v = 0;
  for (int i = l.crc_begin; i < l.total; ++i) v = static_cast<std::uint16_t>((v << 1) | bits[i]);
  return v;
}

sim::FaultSpec spec(const std::string& text) {
  sim::FaultSpec f;
  std::string err;
  CHECK_TEXT(sim::parse_fault_spec(text, 12, &f, &err), err.c_str());
  return f;
}

// A FaultBus between the two ends of the simulation's loopback pair (with its acceptance filters).
struct Wire {
  explicit Wire(std::vector<std::string> specs, std::uint64_t seed = 1) {
    std::string err;
    CHECK_TRUE(sim::open_sim_buses("", true, &buses, &err));
    std::vector<sim::FaultSpec> f;
    for (const std::string& s : specs) f.push_back(spec(s));
    sim::FaultBusOptions o;
    o.seed = seed;
    for (int j = 0; j < 12; ++j) {
      o.joint_limits.push_back(sim::limits_for_joint(j));
      sim::JointCommandLimits cl;
      cl.drive = sim::limits_for_joint(j);
      o.command_limits.push_back(cl);
    }
    bus = std::make_unique<sim::FaultBus>(*buses.controller, *buses.robot, f, o);
  }
  hal::CanFrame reply(int joint, float q) {
    hal::MitReply r;
    r.motor_id = static_cast<std::uint8_t>(joint + 1);
    r.q = q;
    r.qd = 0.5f;
    r.tau = -1.0f;
    r.temperature_c = 30.0f;
    hal::CanFrame f;
    hal::encode_mit_reply(sim::limits_for_joint(joint), 0, r, true, f);
    return f;
  }
  hal::CanFrame command(int joint, float q_des) {
    hal::JointCommand c;
    c.q_des = q_des;
    c.kp = 20.0f;
    c.kd = 0.5f;
    hal::CanFrame f;
    hal::encode_mit_command(sim::limits_for_joint(joint), static_cast<std::uint32_t>(joint + 1), c, f);
    return f;
  }
  std::vector<hal::CanFrame> at_controller() { return drain(bus->controller_end()); }
  std::vector<hal::CanFrame> at_robot() { return drain(bus->robot_end()); }
  static std::vector<hal::CanFrame> drain(hal::CanBus& b) {
    std::vector<hal::CanFrame> v;
    hal::CanFrame f;
    while (b.receive(f, 0) == hal::RxStatus::kOk) v.push_back(f);
    return v;
  }
  sim::SimBuses buses;
  std::unique_ptr<sim::FaultBus> bus;
};

}  // namespace

TEST_GROUP(CanCrc){};

// The CRC catalogue's check value of CRC-15/CAN (poly 0x4599, init 0): "123456789" -> 0x059E.
TEST(CanCrc, CheckValueOfTheCatalogue) {
  std::vector<std::uint8_t> bits;
  for (char ch : std::string("123456789")) {
    for (int b = 7; b >= 0; --b) bits.push_back(static_cast<std::uint8_t>((static_cast<unsigned>(ch) >> b) & 1u));
  }
  LONGS_EQUAL(0x059E, sim::can_crc15(bits.data(), static_cast<int>(bits.size())));
}

// CRC fields of whole frames (SOF .. data), computed independently as M(x) x^15 mod G(x) by
// polynomial long division (Python, arbitrary-precision integers).
TEST(CanCrc, FramesAgreeWithPolynomialLongDivision) {
  LONGS_EQUAL(0x4166, crc_field(frame(0x005, {0x7F, 0xFF, 0x80, 0x0A, 0x3C, 0x28, 0xCC, 0x20})));
  LONGS_EQUAL(0x74FD, crc_field(frame(0x000, {0x06, 0x80, 0x00, 0x80, 0x08, 0x00, 0x46, 0x00})));
  LONGS_EQUAL(0x2986, crc_field(frame(0x081, {0x01, 0x00, 0x00, 0x00})));
  LONGS_EQUAL(0x272F, crc_field(frame(0x7FF, {})));
}

// Hamming distance 6: every pattern of 1 and 2 flipped bits (exhaustive) and of 3, 4, 5
// (20,000 random patterns each) is caught; 6 flips sometimes pass, about 2^-15 of the patterns
// that miss the structural bits, and then the frame reaches the application changed.
TEST(CanCrc, UpToFiveFlipsAreAlwaysDetectedSixSometimesPass) {
  const hal::CanFrame cmd = frame(0x005, {0x7F, 0xFF, 0x80, 0x0A, 0x3C, 0x28, 0xCC, 0x20});
  std::uint8_t bits[sim::kMaxCanBits];
  const int n = sim::can_frame_bits(cmd, bits).total;
  LONGS_EQUAL(1 + 11 + 3 + 4 + 64 + 15, n);
  int undetected = 0;
  for (int a = 0; a < n; ++a) {
    for (int b = a; b < n; ++b) {
      hal::CanFrame f = cmd;
      const int pos[2] = {a, b};
      undetected += sim::flip_bits_at(f, pos, a == b ? 1 : 2) == sim::FlipOutcome::undetected;
    }
  }
  LONGS_EQUAL(0, undetected);
  std::mt19937_64 rng(7);
  for (unsigned k = 3; k <= 5; ++k) {
    for (int t = 0; t < 20000; ++t) {
      hal::CanFrame f = cmd;
      undetected += sim::flip_bits(f, k, rng) == sim::FlipOutcome::undetected;
    }
  }
  LONGS_EQUAL(0, undetected);
  const int trials = 1000000;
  for (int t = 0; t < trials; ++t) {
    hal::CanFrame f = cmd;
    if (sim::flip_bits(f, 6, rng) == sim::FlipOutcome::undetected) {
      ++undetected;
      CHECK_FALSE(hal::same_frame(f, cmd));
    }
  }
  // Expected: trials x P(none of the 6 on one of the 8 structural bits) x 2^-15 = ~18.
  double p_clean = 1.0;
  for (int i = 0; i < 6; ++i) p_clean *= (90.0 - i) / (98.0 - i);
  const double expect = trials * p_clean / 32768.0;
  CHECK_TRUE(undetected > expect / 3.0 && undetected < expect * 3.0);
}

TEST_GROUP(FaultSpec){};

TEST(FaultSpec, ParsesEveryKindWithItsParameters) {
  sim::FaultSpec f = spec("drop:rate=0.25,at=0.5,for=0.1,joint=7,dir=cmd,count=3");
  CHECK_TRUE(f.kind == sim::FaultKind::drop);
  DOUBLES_EQUAL(0.25, f.rate, 0.0);
  DOUBLES_EQUAL(0.5, f.at, 0.0);
  DOUBLES_EQUAL(0.1, f.duration, 0.0);
  LONGS_EQUAL(7, f.joint);
  CHECK_TRUE(f.direction == sim::FaultDirection::command);
  LONGS_EQUAL(3, f.count);
  f = spec("delay:cycles=4,joint=imu");
  LONGS_EQUAL(4, f.cycles);
  LONGS_EQUAL(sim::kImuTarget, f.joint);
  f = spec("corrupt:bits=3,recover=0.02");
  CHECK_TRUE(f.direction == sim::FaultDirection::both);  // a bit error hits whatever is on the wire
  LONGS_EQUAL(3, f.bits);
  f = spec("flood:n=60,id=0x097");
  LONGS_EQUAL(60, f.per_cycle);
  LONGS_EQUAL(0x097, f.id);
  f = spec("wrongid:joint=11");
  LONGS_EQUAL(0, f.as_joint);  // the next joint, wrapping
  f = spec("spoof:offset=-0.5");
  LONGS_EQUAL(5, f.joint);  // drive-level kinds default to the FR knee
  DOUBLES_EQUAL(-0.5, f.offset, 0.0);
  f = spec("busoff:node=3");
  LONGS_EQUAL(3, f.node);
  f = spec("busoff");
  LONGS_EQUAL(sim::kControllerNode, f.node);
  for (const char* k : {"duplicate", "frozen:joint=all", "garbage:count=1"}) spec(k);
}

TEST(FaultSpec, RejectsUnknownKindsKeysAndValues) {
  for (const char* bad : {"explode", "drop:rate=0", "drop:rate=1.5", "drop:joint=12", "drop:joint=x", "drop:cycles=2",
                          "delay:cycles=0", "flood:n=201", "flood:id=0x800", "wrongid:joint=all",
                          "wrongid:joint=4,as=4", "frozen:joint=imu", "busoff:node=all", "drop:at=-1", "drop:rate",
                          "drop:=1", "spoof:offset=nan", "garbage:dir=cmd", "corrupt:bits=0"}) {
    sim::FaultSpec f;
    std::string err;
    CHECK_FALSE_TEXT(sim::parse_fault_spec(bad, 12, &f, &err), bad);
    CHECK_FALSE(err.empty());
  }
}

TEST_GROUP(FaultBus){};

TEST(FaultBus, DropWithCountOneLosesExactlyOneReply) {
  Wire w({"drop:at=0.002,joint=5,count=1"});
  int got = 0;
  for (int k = 0; k < 6; ++k) {
    w.bus->begin_cycle(k);
    w.bus->robot_end().send(w.reply(5, 0.1f));
    w.bus->robot_end().send(w.reply(4, 0.1f));
    got += static_cast<int>(w.at_controller().size());
  }
  LONGS_EQUAL(11, got);
  LONGS_EQUAL(1, w.bus->stats().dropped);
  LONGS_EQUAL(2, w.bus->first_fault_cycle());
}

TEST(FaultBus, DelayedFramesArriveThatManyCyclesLater) {
  Wire w({"delay:at=0,cycles=2,dir=both"});
  w.bus->begin_cycle(10);
  w.bus->robot_end().send(w.reply(3, 0.2f));
  w.bus->controller_end().send(w.command(3, 0.2f));
  CHECK_TRUE(w.at_controller().empty());
  CHECK_TRUE(w.at_robot().empty());
  w.bus->begin_cycle(11);
  CHECK_TRUE(w.at_controller().empty());
  w.bus->begin_cycle(12);
  const std::vector<hal::CanFrame> c = w.at_controller(), r = w.at_robot();
  LONGS_EQUAL(1, c.size());
  LONGS_EQUAL(1, r.size());
  CHECK_TRUE(hal::same_frame(c[0], w.reply(3, 0.2f)));
  CHECK_TRUE(hal::same_frame(r[0], w.command(3, 0.2f)));
}

TEST(FaultBus, DuplicateDeliversTwoIdenticalCopies) {
  Wire w({"duplicate:at=0"});
  w.bus->begin_cycle(0);
  w.bus->robot_end().send(w.reply(0, -0.3f));
  const std::vector<hal::CanFrame> c = w.at_controller();
  LONGS_EQUAL(2, c.size());
  CHECK_TRUE(hal::same_frame(c[0], c[1]));
}

// SYNC and STEP_DONE are the simulation's clock: a fault that drops everything leaves them.
TEST(FaultBus, LockstepFramesAreNeverTouched) {
  Wire w({"drop:at=0,dir=both"});
  w.bus->begin_cycle(0);
  w.bus->controller_end().send(w.command(0, 0.0f));
  w.bus->controller_end().send(sim::make_lockstep_frame(sim::kSyncId, 0));
  w.bus->robot_end().send(w.reply(0, 0.0f));
  w.bus->robot_end().send(frame(0x090, {0, 0, 0, 0, 0, 0, 0, 0}));
  w.bus->robot_end().send(sim::make_lockstep_frame(sim::kStepDoneId, 0));
  const std::vector<hal::CanFrame> c = w.at_controller(), r = w.at_robot();
  LONGS_EQUAL(1, c.size());
  LONGS_EQUAL(sim::kStepDoneId, c[0].id);
  LONGS_EQUAL(1, r.size());
  LONGS_EQUAL(sim::kSyncId, r[0].id);
  LONGS_EQUAL(3, w.bus->stats().dropped);
}

// ISO 11898-1 fault confinement: +8 per transmit error, so a sender whose every attempt fails
// goes bus-off on the 32nd error (TEC 256 > 255), and a bus-off controller neither sends nor
// receives.
TEST(FaultBus, ThirtyTwoTransmitErrorsTakeTheSenderBusOff) {
  Wire w({"corrupt:at=0,dir=cmd"});
  w.bus->begin_cycle(0);
  LONGS_EQUAL(static_cast<int>(hal::TxStatus::kBusOff),
              static_cast<int>(w.bus->controller_end().send(w.command(2, 0.1f))));
  LONGS_EQUAL(32, w.bus->stats().crc_errors);
  LONGS_EQUAL(1, w.bus->stats().bus_off_events);
  LONGS_EQUAL(static_cast<int>(hal::BusState::kBusOff), static_cast<int>(w.bus->controller_end().state()));
  CHECK_TRUE(w.at_robot().empty());
  w.bus->robot_end().send(w.reply(2, 0.1f));
  CHECK_TRUE(w.at_controller().empty());
  w.bus->begin_cycle(1000);  // no recovery without recover=
  LONGS_EQUAL(static_cast<int>(hal::BusState::kBusOff), static_cast<int>(w.bus->controller_end().state()));
}

// TEC thresholds: >= 96 warning, >= 128 passive; a success counts -1; recover= rejoins.
TEST(FaultBus, ErrorCountersFollowIso11898) {
  Wire w({"corrupt:at=0,dir=cmd,count=17,recover=0.005"});
  w.bus->begin_cycle(0);
  // 17 errors (TEC 136), then the 18th attempt passes (TEC 135): delivered once, error passive.
  LONGS_EQUAL(static_cast<int>(hal::TxStatus::kOk), static_cast<int>(w.bus->controller_end().send(w.command(1, 0.0f))));
  LONGS_EQUAL(1, w.at_robot().size());
  LONGS_EQUAL(static_cast<int>(hal::BusState::kErrorPassive), static_cast<int>(w.bus->controller_end().state()));
  for (int i = 0; i < 8; ++i) w.bus->controller_end().send(w.command(1, 0.0f));  // TEC 127
  LONGS_EQUAL(static_cast<int>(hal::BusState::kErrorWarning), static_cast<int>(w.bus->controller_end().state()));
  for (int i = 0; i < 32; ++i) w.bus->controller_end().send(w.command(1, 0.0f));  // TEC 95
  LONGS_EQUAL(static_cast<int>(hal::BusState::kErrorActive), static_cast<int>(w.bus->controller_end().state()));
  LONGS_EQUAL(17, w.bus->stats().crc_errors);
  // A sender that went bus-off rejoins `recover` later with fresh counters.
  Wire b({"corrupt:at=0,dir=cmd,recover=0.005,for=0.001"});
  b.bus->begin_cycle(0);
  b.bus->controller_end().send(b.command(1, 0.0f));
  LONGS_EQUAL(static_cast<int>(hal::BusState::kBusOff), static_cast<int>(b.bus->controller_end().state()));
  b.bus->begin_cycle(4);
  LONGS_EQUAL(static_cast<int>(hal::BusState::kBusOff), static_cast<int>(b.bus->controller_end().state()));
  b.bus->begin_cycle(5);
  LONGS_EQUAL(static_cast<int>(hal::BusState::kErrorActive), static_cast<int>(b.bus->controller_end().state()));
  LONGS_EQUAL(static_cast<int>(hal::TxStatus::kOk), static_cast<int>(b.bus->controller_end().send(b.command(1, 0.0f))));
}

TEST(FaultBus, WrongIdFrozenGarbageAndSpoofChangeWhatTheyClaim) {
  {
    Wire w({"wrongid:at=0,joint=5,as=4"});
    w.bus->begin_cycle(0);
    w.bus->robot_end().send(w.reply(5, 0.3f));
    const std::vector<hal::CanFrame> c = w.at_controller();
    LONGS_EQUAL(1, c.size());
    LONGS_EQUAL(5, c[0].data[0]);  // motor id of joint 4
    hal::CanFrame expect = w.reply(5, 0.3f);
    expect.data[0] = 5;
    CHECK_TRUE(hal::same_frame(expect, c[0]));
  }
  {
    Wire w({"frozen:at=0.010,joint=5"});
    for (int k = 0; k < 20; ++k) {
      w.bus->begin_cycle(k);
      w.bus->robot_end().send(w.reply(5, 0.01f * static_cast<float>(k)));
      const std::vector<hal::CanFrame> c = w.at_controller();
      LONGS_EQUAL(1, c.size());
      CHECK_TRUE(hal::same_frame(c[0], w.reply(5, 0.01f * static_cast<float>(k < 10 ? k : 9))));
    }
  }
  {
    Wire w({"garbage:at=0,joint=5"});
    w.bus->begin_cycle(0);
    const hal::CanFrame orig = w.reply(5, 0.3f);
    w.bus->robot_end().send(orig);
    const hal::CanFrame g = w.at_controller().at(0);
    LONGS_EQUAL(orig.data[0], g.data[0]);  // still names the FR knee
    LONGS_EQUAL(orig.data[6], g.data[6]);  // temperature and error byte untouched
    LONGS_EQUAL(orig.data[7], g.data[7]);
    CHECK_FALSE(hal::same_frame(orig, g));
  }
  {
    Wire w({"spoof:at=0,joint=5,offset=0.2"});
    w.bus->begin_cycle(0);
    w.bus->robot_end().send(w.reply(5, 0.3f));
    const std::vector<hal::CanFrame> c = w.at_controller();
    LONGS_EQUAL(2, c.size());
    CHECK_TRUE(hal::same_frame(c[0], w.reply(5, 0.3f)));
    hal::MitReply r;
    CHECK_TRUE(hal::decode_mit_reply(sim::limits_for_joint(5), 6, c[1], r) == hal::MitDecodeStatus::kOk);
    DOUBLES_EQUAL(0.5, r.q, 25.0 / 65535);  // within one position step
    DOUBLES_EQUAL(0.5, r.qd, 152.0 / 4095);
  }
}

// A flood goes in priority order (after frames of lower or equal id, before higher ones) and
// reaches the controller only through its acceptance filter.
TEST(FaultBus, FloodComesInPriorityOrderThroughTheAcceptanceFilter) {
  Wire w({"flood:at=0,id=0x000,n=3", "flood:at=0,id=0x050,n=5"});
  w.bus->begin_cycle(0);
  w.bus->robot_end().send(w.reply(0, 0.0f));
  w.bus->robot_end().send(frame(0x090, {0, 0, 0, 0, 0, 0, 0, 0}));
  w.bus->robot_end().send(sim::make_lockstep_frame(sim::kStepDoneId, 0));
  const std::vector<hal::CanFrame> c = w.at_controller();
  LONGS_EQUAL(6, c.size());  // reply, 3 on 0x000, IMU frame, STEP_DONE; 0x050 filtered
  LONGS_EQUAL(1, c[0].data[0]);
  for (int i = 1; i <= 3; ++i) {
    LONGS_EQUAL(0x000, c[static_cast<std::size_t>(i)].id);
    LONGS_EQUAL(0xEE, c[static_cast<std::size_t>(i)].data[0]);  // names no motor
  }
  LONGS_EQUAL(0x090, c[4].id);
  LONGS_EQUAL(sim::kStepDoneId, c[5].id);
  LONGS_EQUAL(8, w.bus->stats().flood_frames);
}

TEST(FaultBus, ControllerBusOffWindow) {
  Wire w({"busoff:at=0.002,for=0.003"});
  for (int k = 0; k < 7; ++k) {
    w.bus->begin_cycle(k);
    const bool off = k >= 2 && k < 5;
    LONGS_EQUAL(static_cast<int>(off ? hal::BusState::kBusOff : hal::BusState::kErrorActive),
                static_cast<int>(w.bus->controller_end().state()));
    LONGS_EQUAL(static_cast<int>(off ? hal::TxStatus::kBusOff : hal::TxStatus::kOk),
                static_cast<int>(w.bus->controller_end().send(w.command(0, 0.0f))));
    w.bus->robot_end().send(w.reply(0, 0.0f));
    LONGS_EQUAL(off ? 0 : 1, w.at_robot().size());
    LONGS_EQUAL(off ? 0 : 1, w.at_controller().size());
  }
}

// Same seed, same frames; another seed, others. Each fault has its own stream: adding a second
// fault after it does not change which frames the first one drops.
TEST(FaultBus, SameSeedSameFramesAndFaultsDrawIndependently) {
  auto received = [](const std::vector<std::string>& specs, std::uint64_t seed) {
    Wire w(specs, seed);
    std::set<int> got;
    for (int k = 0; k < 1000; ++k) {
      w.bus->begin_cycle(k);
      w.bus->robot_end().send(w.reply(0, 0.001f * static_cast<float>(k)));
      for (const hal::CanFrame& f : w.at_controller()) got.insert((f.data[1] << 8) | f.data[2]);
    }
    return got;
  };
  const std::set<int> a = received({"drop:at=0,rate=0.5"}, 1), b = received({"drop:at=0,rate=0.5"}, 1),
                      c = received({"drop:at=0,rate=0.5"}, 2),
                      d = received({"drop:at=0,rate=0.5", "duplicate:at=0,rate=0.5"}, 1);
  CHECK_TRUE(a == b);
  CHECK_FALSE(a == c);
  CHECK_TRUE(a == d);
  CHECK_TRUE(a.size() > 400 && a.size() < 600);
}

TEST_GROUP(CommandMonitor){};

TEST(CommandMonitor, FlagsWhatExceedsTheDriveOrJointLimits) {
  sim::JointCommandLimits l;
  l.drive = sim::limits_for_joint(0);
  l.q_min = -0.8;
  l.q_max = 0.8;
  l.tau_max = 5.0;
  sim::CommandMonitor m({l}, 1);
  auto send = [&](float q, float kp, float tau, long long cycle) {
    hal::JointCommand c;
    c.q_des = q;
    c.kp = kp;
    c.tau_ff = tau;
    hal::CanFrame f;
    hal::encode_mit_command(l.drive, 1, c, f);
    m.check(f, cycle);
  };
  send(0.5f, 40.0f, 2.0f, 0);  // fine
  send(1.2f, 0.0f, 0.0f, 1);   // beyond the range but kp = 0: no stiffness towards it
  LONGS_EQUAL(0, m.stats().over_limit);
  send(1.2f, 40.0f, 0.0f, 2);  // a stiff setpoint beyond the stop
  send(0.0f, 0.0f, 8.0f, 3);   // more torque than the joint may take
  LONGS_EQUAL(2, m.stats().over_limit);
  LONGS_EQUAL(2, m.stats().first_bad_cycle);
  m.check(hal::make_mit_special(1, hal::MitFrameKind::kEnterMotorMode), 4);
  m.check(frame(0x001, {1, 2, 3}), 5);                 // short: not a command the drive would act on
  m.check(frame(0x02A, {1, 2, 3, 4, 5, 6, 7, 8}), 6);  // no such motor: ignored
  LONGS_EQUAL(4, m.stats().commands);
  LONGS_EQUAL(1, m.stats().specials);
  LONGS_EQUAL(1, m.stats().malformed);
  LONGS_EQUAL(0, m.stats().non_finite);
}
