// hal/mit and hal/odrive: every input and every valid limit set gives a defined, in-range
// result; invalid limit sets are rejected with their reason; ODrive feedback is checked after
// the conversion to joint units. References are computed in double from the documented
// formulas, not with the codec. (The host-debug preset adds UBSan's float-cast-overflow check
// to hal: a float -> integer conversion out of range aborts there.)
#include <CppUTest/TestHarness.h>

#include <cfloat>
#include <cmath>
#include <limits>
#include <vector>

#include "hal/can/loopback_bus.h"
#include "hal/mit/mit_codec.h"
#include "hal/mit/mit_joint_driver.h"
#include "hal/odrive/odrive_joint_driver.h"
#include "hal/odrive/odrive_protocol.h"

using namespace hqpctl::hal;
namespace od = hqpctl::hal::odrive;

namespace {
constexpr float kInf = std::numeric_limits<float>::infinity();
const float kNan = std::numeric_limits<float>::quiet_NaN();

struct Range {
  float min, max;
};
// Valid ranges from ordinary to extreme: the widest with a finite width, one float step, a
// subnormal width, a huge offset.
const Range kRanges[] = {
    {-12.5f, 12.5f},     {0.0f, 500.0f}, {-1.5e38f, 1.5e38f},   {-FLT_MAX / 2.0f, FLT_MAX / 2.0f},
    {1.0f, 1.00000012f}, {0.0f, 1e-40f}, {1e30f, 1.000001e30f}, {-FLT_MAX, -FLT_MAX / 2.0f},
};
const unsigned kBits[] = {1u, 12u, 16u};

double d(float x) { return static_cast<double>(x); }
// The i-th of 1000 steps from r.min to r.max (computed in double, rounded once).
float sweep(const Range& r, int i) { return static_cast<float>(d(r.min) + i / 1000.0 * (d(r.max) - d(r.min))); }

// Documented formula in double: round((clamp(x) - min) / (max - min) * top).
double reference_code(double x, double min, double max, unsigned bits) {
  const double top = static_cast<double>((1u << bits) - 1u);
  if (!(x > min)) return 0.0;
  if (x >= max) return top;
  return std::floor((x - min) / (max - min) * top + 0.5);
}

std::vector<float> probe_inputs(const Range& r) {
  std::vector<float> v = {kNan,
                          -kInf,
                          kInf,
                          -FLT_MAX,
                          FLT_MAX,
                          -1e38f,
                          1e38f,
                          0.0f,
                          -0.0f,
                          std::numeric_limits<float>::denorm_min(),
                          r.min,
                          r.max,
                          std::nextafter(r.min, kInf),
                          std::nextafter(r.max, -kInf),
                          std::nextafter(r.min, -kInf),
                          std::nextafter(r.max, kInf)};
  for (int i = 0; i <= 1000; ++i) v.push_back(sweep(r, i));
  return v;
}
}  // namespace

TEST_GROUP(CodecDomain){};

TEST(CodecDomain, FloatToCodeIsDefinedAndCorrectForEveryInputAndValidRange) {
  for (const Range& r : kRanges) {
    for (unsigned bits : kBits) {
      const std::uint32_t top = (1u << bits) - 1u;
      for (float x : probe_inputs(r)) {
        const std::uint32_t u = mit_float_to_uint(x, r.min, r.max, bits);
        CHECK(u <= top);
        if (std::isnan(x)) {
          LONGS_EQUAL(0, u);
          continue;
        }
        // Float rounding may move a value sitting on a half step by one code, never more.
        const double ref = reference_code(d(x), d(r.min), d(r.max), bits);
        CHECK_TEXT(std::fabs(static_cast<double>(u) - ref) <= 1.0, "code differs from the formula by more than one");
        if (x <= r.min) LONGS_EQUAL(0, u);
        if (x >= r.max) LONGS_EQUAL(top, u);
      }
      // Monotone over the sweep.
      std::uint32_t prev = 0;
      for (int i = 0; i <= 1000; ++i) {
        const float x = sweep(r, i);
        const std::uint32_t u = mit_float_to_uint(x, r.min, r.max, bits);
        CHECK(u >= prev);
        prev = u;
      }
    }
  }
}

TEST(CodecDomain, CodeToFloatIsFiniteInRangeAndMonotoneForEveryValidRange) {
  for (const Range& r : kRanges) {
    for (unsigned bits : {12u, 16u}) {
      const std::uint32_t top = (1u << bits) - 1u;
      const double lo = static_cast<double>(r.min), hi = static_cast<double>(r.max);
      const double scale = std::fmax(std::fabs(lo), std::fabs(hi));
      float prev = -kInf;
      for (std::uint32_t u = 0; u <= top; u += (bits == 16u ? 7u : 1u)) {
        const float x = mit_uint_to_float(u, r.min, r.max, bits);
        CHECK(std::isfinite(x));
        CHECK(x >= r.min && x <= r.max);
        CHECK(x >= prev);
        prev = x;
        const double ref = lo + static_cast<double>(u) / top * (hi - lo);
        // A few float roundings of the largest magnitude involved (subnormal ranges: their spacing).
        const double tol = 4.0 * static_cast<double>(FLT_EPSILON) * scale +
                           static_cast<double>(std::numeric_limits<float>::denorm_min());
        CHECK(std::fabs(static_cast<double>(x) - ref) <= tol);
      }
      DOUBLES_EQUAL(r.min, mit_uint_to_float(0, r.min, r.max, bits), 0.0);
      DOUBLES_EQUAL(r.max, mit_uint_to_float(top, r.min, r.max, bits), 0.0);
      DOUBLES_EQUAL(r.max, mit_uint_to_float(0xFFFFFFFFu, r.min, r.max, bits), 0.0);  // masked
    }
  }
}

TEST(CodecDomain, ScalingHelpersOutsideTheirDomainReturnZero) {
  for (unsigned bits : {0u, 17u, 31u, 32u, 33u, 64u, 1000u}) {
    LONGS_EQUAL(0, mit_float_to_uint(1.0f, -2.0f, 2.0f, bits));
    LONGS_EQUAL(0, mit_float_to_uint(kInf, -2.0f, 2.0f, bits));
    DOUBLES_EQUAL(0.0, mit_uint_to_float(5, -2.0f, 2.0f, bits), 0.0);
  }
  const Range bad[] = {{kNan, 1.0f}, {0.0f, kNan}, {-kInf, 1.0f},       {0.0f, kInf},
                       {1.0f, 1.0f}, {2.0f, 1.0f}, {-FLT_MAX, FLT_MAX}, {-3e38f, 3e38f}};
  for (const Range& r : bad) {
    for (float x : {kNan, -kInf, kInf, 0.0f, 0.5f, 1e38f, -1e38f})
      LONGS_EQUAL(0, mit_float_to_uint(x, r.min, r.max, 12));
    for (std::uint32_t u : {0u, 1u, 2048u, 4095u}) DOUBLES_EQUAL(0.0, mit_uint_to_float(u, r.min, r.max, 12), 0.0);
  }
}

TEST(CodecDomain, InvalidLimitSetsAreRejectedWithTheirReason) {
  const MitLimits ok = mit_limits_for(MitDriveModel::kAk80_6_V2);
  CHECK(check_mit_limits(ok) == MitLimitsStatus::kOk);
  struct Case {
    float MitLimits::*field;
    float value;
    MitLimitsStatus expected;
  };
  const Case cases[] = {
      {&MitLimits::p_min, kNan, MitLimitsStatus::kNonFinite},
      {&MitLimits::v_max, kInf, MitLimitsStatus::kNonFinite},
      {&MitLimits::t_min, -kInf, MitLimitsStatus::kNonFinite},
      {&MitLimits::temperature_offset_c, kNan, MitLimitsStatus::kNonFinite},
      {&MitLimits::kd_max, 0.0f, MitLimitsStatus::kEmptyRange},        // == kd_min: degenerate
      {&MitLimits::p_max, -12.5f, MitLimitsStatus::kEmptyRange},       // == p_min
      {&MitLimits::t_max, -13.0f, MitLimitsStatus::kEmptyRange},       // reversed
      {&MitLimits::p_min, -FLT_MAX, MitLimitsStatus::kRangeOverflow},  // with p_max = FLT_MAX below
      {&MitLimits::kp_min, -1.0f, MitLimitsStatus::kNegativeGain},
      {&MitLimits::kd_min, -0.5f, MitLimitsStatus::kNegativeGain},
  };
  for (const Case& c : cases) {
    MitLimits l = ok;
    l.*c.field = c.value;
    if (c.expected == MitLimitsStatus::kRangeOverflow) l.p_max = FLT_MAX;  // width -FLT_MAX..FLT_MAX overflows
    LONGS_EQUAL(static_cast<int>(c.expected), static_cast<int>(check_mit_limits(l)));
    CHECK_FALSE(mit_limits_valid(l));
    // Every codec entry point refuses the set and leaves its output alone.
    CanFrame f;
    f.id = 0x7AB;
    f.len = 3;
    JointCommand cmd;
    cmd.q_des = 0.1f;
    CHECK(encode_mit_command(l, 1, cmd, f) == MitEncodeStatus::kBadLimits);
    MitReply r;
    r.q = 42.0f;
    CHECK(encode_mit_reply(l, 0, r, true, f) == MitEncodeStatus::kBadLimits);
    LONGS_EQUAL(0x7AB, f.id);
    LONGS_EQUAL(3, f.len);
    const std::uint8_t bytes[8] = {1, 0x80, 0, 0x80, 0x08, 0, 70, 0};
    CHECK(decode_mit_reply(l, 1, make_frame(0, bytes, 8), r) == MitDecodeStatus::kBadLimits);
    DOUBLES_EQUAL(42.0, r.q, 0.0);
    JointCommand back;
    back.kp = 7.0f;
    CHECK(decode_mit_command(l, make_frame(1, bytes, 8), back) == MitDecodeStatus::kBadLimits);
    DOUBLES_EQUAL(7.0, back.kp, 0.0);
    // The driver says why it sent nothing.
    LoopbackHub hub;
    LoopbackBus<4> bus(hub), wire(hub);
    MitDriverConfig dc;
    dc.limits = l;
    MitJointDriver d(bus, dc);
    CHECK(d.command(cmd) == CommandStatus::kBadConfig);
    LONGS_EQUAL(1, d.counters().rejected_config);
    LONGS_EQUAL(0, d.counters().rejected_nonfinite);
    CanFrame g;
    CHECK(wire.receive(g, 0) == RxStatus::kTimeout);
  }
}

TEST(CodecDomain, WidestValidLimitsRoundTripThroughTheFrames) {
  // Every range as wide as a finite width allows: before the fraction-first scaling, codes for
  // large values overflowed to +inf inside the scaling and were converted to integers.
  MitLimits l;
  l.p_min = l.v_min = l.t_min = -1.5e38f;
  l.p_max = l.v_max = l.t_max = 1.5e38f;
  l.kp_min = l.kd_min = 0.0f;
  l.kp_max = l.kd_max = 3e38f;
  CHECK(mit_limits_valid(l));
  for (float x : {-1.4e38f, -1e30f, 0.0f, 1e37f, 1.2e38f, 1.49e38f}) {
    JointCommand c;
    c.q_des = c.qd_des = c.tau_ff = x;
    c.kp = c.kd = std::fabs(x);
    CanFrame f;
    CHECK(encode_mit_command(l, 1, c, f) == MitEncodeStatus::kOk);
    JointCommand b;
    CHECK(decode_mit_command(l, f, b) == MitDecodeStatus::kOk);
    // Half a code step plus float rounding at these magnitudes (x sits on a half step here;
    // the grid and the float roundings move it by ~1e31, 0.3 % of a step).
    const double step16 = 3e38 / 65535.0 * 1.01, step12 = 3e38 / 4095.0 * 1.01;
    DOUBLES_EQUAL(x, b.q_des, 0.5 * step16);
    DOUBLES_EQUAL(x, b.qd_des, 0.5 * step12);
    DOUBLES_EQUAL(x, b.tau_ff, 0.5 * step12);
    DOUBLES_EQUAL(std::fabs(x), b.kp, 0.5 * step12);
    MitReply r;
    r.motor_id = 1;
    r.q = r.qd = r.tau = x;
    CHECK(encode_mit_reply(l, 0, r, false, f) == MitEncodeStatus::kOk);
    MitReply back;
    CHECK(decode_mit_reply(l, 1, f, back) == MitDecodeStatus::kOk);
    CHECK(std::isfinite(back.q) && std::isfinite(back.qd) && std::isfinite(back.tau));
    DOUBLES_EQUAL(x, back.q, 0.5 * step16);
    DOUBLES_EQUAL(x, back.tau, 0.5 * step12);
  }
}

namespace {
CanFrame encoder_frame(std::uint8_t node, float pos_turns, float vel_turns_s) {
  std::uint8_t b[8];
  od::put_f32(b, pos_turns);
  od::put_f32(b + 4, vel_turns_s);
  return make_frame(od::make_id(node, od::Cmd::kEncoderEstimates), b, 8);
}
CanFrame torque_frame(std::uint8_t node, float estimate) {
  std::uint8_t b[8];
  od::put_f32(b, 0.0f);
  od::put_f32(b + 4, estimate);
  return make_frame(od::make_id(node, od::Cmd::kGetTorques), b, 8);
}
}  // namespace

TEST(CodecDomain, OdriveFeedbackIsCheckedAfterTheGearRatio) {
  LoopbackHub hub;
  LoopbackBus<8> bus(hub);
  OdriveDriverConfig cfg;
  cfg.node_id = 4;
  cfg.gear_ratio = 9.0f;
  OdriveJointDriver d(bus, cfg);
  const double two_pi = 6.283185307179586;
  CHECK(d.on_frame(encoder_frame(4, 9.0f, 0.9f)) == FrameMatch::kAccepted);  // one joint turn
  DOUBLES_EQUAL(two_pi, d.state().q, 1e-5);
  CHECK(d.on_frame(torque_frame(4, 0.5f)) == FrameMatch::kAccepted);
  DOUBLES_EQUAL(4.5, d.state().tau, 1e-6);
  // 3e38 turns is a finite float: the decoder's finiteness check passes it. After the
  // conversion it is 3e38 * 2 pi / 9 = 2.1e38 rad (finite, absurd); with gear ratio 1 it is +inf.
  CHECK(d.on_frame(encoder_frame(4, 3e38f, 0.0f)) == FrameMatch::kRejected);
  CHECK(d.on_frame(encoder_frame(4, 0.0f, -3e38f)) == FrameMatch::kRejected);
  CHECK(d.on_frame(torque_frame(4, 3e38f)) == FrameMatch::kRejected);  // * 9 = +inf
  // Sanity bound 100 rad at the joint: 143 motor turns (99.8 rad) pass, 144 (100.5 rad) do not.
  CHECK(d.on_frame(encoder_frame(4, 143.0f, 0.0f)) == FrameMatch::kAccepted);
  DOUBLES_EQUAL(143.0 * two_pi / 9.0, d.state().q, 1e-3);
  CHECK(d.on_frame(encoder_frame(4, 144.0f, 0.0f)) == FrameMatch::kRejected);
  LONGS_EQUAL(4, d.counters().rejected_values);
  LONGS_EQUAL(2, d.state().replies);                       // rejected frames are no replies
  DOUBLES_EQUAL(143.0 * two_pi / 9.0, d.state().q, 1e-3);  // state keeps the last good value
  DOUBLES_EQUAL(4.5, d.state().tau, 1e-6);
  CHECK(std::isfinite(d.state().qd));

  OdriveDriverConfig unit = cfg;
  unit.gear_ratio = 1.0f;
  OdriveJointDriver u(bus, unit);
  CHECK(u.on_frame(encoder_frame(4, 3e38f, 0.0f)) == FrameMatch::kRejected);  // q = +inf
  LONGS_EQUAL(1, u.counters().rejected_values);
  DOUBLES_EQUAL(0.0, u.state().q, 0.0);
  // A tiny (valid) gear ratio overflows one motor turn: rejected, not +inf.
  OdriveDriverConfig tiny = cfg;
  tiny.gear_ratio = 1e-38f;
  OdriveJointDriver t(bus, tiny);
  CHECK(t.on_frame(encoder_frame(4, 1.0f, 0.0f)) == FrameMatch::kRejected);
  DOUBLES_EQUAL(0.0, t.state().q, 0.0);
}

TEST(CodecDomain, InvalidOdriveConfigRefusesCommandsAndFeedback) {
  LoopbackHub hub;
  LoopbackBus<8> bus(hub), wire(hub);
  OdriveDriverConfig good;
  CHECK(odrive_config_valid(good));
  float OdriveDriverConfig::*fields[] = {&OdriveDriverConfig::gear_ratio,
                                         &OdriveDriverConfig::direction,
                                         &OdriveDriverConfig::torque_limit,
                                         &OdriveDriverConfig::max_abs_position_rad,
                                         &OdriveDriverConfig::max_abs_velocity_rad_s,
                                         &OdriveDriverConfig::max_abs_torque_nm};
  for (auto field : fields) {
    for (float bad : {kNan, kInf, -1.5f}) {
      OdriveDriverConfig c = good;
      c.*field = bad;
      if (field == &OdriveDriverConfig::direction && bad == -1.5f) c.direction = 0.5f;
      CHECK_FALSE(odrive_config_valid(c));
      OdriveJointDriver d(bus, c);
      JointCommand cmd;
      CHECK(d.command(cmd) == CommandStatus::kBadConfig);
      CHECK(d.on_frame(encoder_frame(0, 0.1f, 0.0f)) == FrameMatch::kRejected);
      LONGS_EQUAL(1, d.counters().rejected_config);
      LONGS_EQUAL(1, d.counters().rejected_values);
      LONGS_EQUAL(0, d.state().replies);
    }
  }
  CanFrame f;
  CHECK(wire.receive(f, 0) == RxStatus::kTimeout);  // nothing was sent
}
