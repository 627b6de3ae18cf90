// hal/dbc: the DBC file must decode our frames as our codec means them, for every motor type
// it declares. The decoder (tests/support/dbc_reader.h) is a generic DBC signal extractor
// (Motorola/Intel bit numbering, factor and offset, multiplexing, from the DBC format), not the
// codec's layout, so a wrong start bit or scale in the file fails. Each message's ranges come
// from its MitDriveModel attribute through hal's table (mit_limits_for): a knee message scaled
// for +-12 N*m while its type says +-18 fails here; that the robot's joints have those types is
// checked where the robot's drive configuration lives (tests/host_sim, RobotDbc).
// Standard headers first: CppUTest's leak detector redefines `new` for what follows it.
#include <cstdint>
#include <set>
#include <string>

#include "dbc_reader.h"
#include "hal/mit/mit_codec.h"

#include <CppUTest/TestHarness.h>

using namespace hqpctl::hal;
using hqpctl::test::dbc_decode;
using hqpctl::test::dbc_present_signals;
using hqpctl::test::DbcMessage;
using hqpctl::test::DbcSignal;

namespace {
MitLimits limits_of(const DbcMessage& m) {
  const auto it = m.attributes.find("MitDriveModel");
  const long model = it == m.attributes.end() ? 0 : it->second;  // BA_DEF_DEF_: AK80-6 V2
  return mit_limits_for(static_cast<MitDriveModel>(model));
}
float lerp(float lo, float hi, float s) { return lo + (hi - lo) * s; }
// The one signal present in this frame named `field`, or `field`_mN (a multiplexed field).
DbcSignal present(const DbcMessage& m, const CanFrame& f, const std::string& field) {
  DbcSignal found;
  int n = 0;
  const std::string mux = field + "_m";
  for (const auto& kv : dbc_present_signals(m, f)) {
    if (kv.first == field || kv.first.compare(0, mux.size(), mux) == 0) {
      found = kv.second;
      ++n;
    }
  }
  LONGS_EQUAL(1, n);
  return found;
}
}  // namespace

TEST_GROUP(MitDbc){};

TEST(MitDbc, EveryMotorTypesCommandAndReplySignalsMatchTheCodec) {
  const auto db = hqpctl::test::load_dbc(HQPCTL_MIT_DBC);
  LONGS_EQUAL(13, db.size());  // 12 command messages + the reply
  std::set<long> types;
  const DbcMessage& reply = db.at(0);
  for (std::uint32_t motor = 1; motor <= 12; ++motor) {
    const auto it = db.find(motor);
    CHECK(it != db.end());
    const DbcMessage& m = it->second;
    CHECK(m.attributes.count("MitDriveModel") == 1);
    types.insert(m.attributes.at("MitDriveModel"));
    const MitLimits lim = limits_of(m);
    CHECK(mit_limits_valid(lim));
    for (int k = 0; k < 50; ++k) {
      // Spread over each field's whole range (2 % inside the ends: the special frames live at
      // the maximum codes).
      const float s = 0.02f + 0.96f * static_cast<float>((k * 37 + static_cast<int>(motor) * 11) % 101) / 100.0f;
      JointCommand c;
      c.q_des = lerp(lim.p_min, lim.p_max, s);
      c.qd_des = lerp(lim.v_max, lim.v_min, s);
      c.kp = lerp(lim.kp_min, lim.kp_max, 1.0f - s);
      c.kd = lerp(lim.kd_min, lim.kd_max, s);
      c.tau_ff = lerp(lim.t_min, lim.t_max, 1.0f - s);
      CanFrame f;
      CHECK(encode_mit_command(lim, motor, c, f) == MitEncodeStatus::kOk);
      JointCommand q;
      CHECK(decode_mit_command(lim, f, q) == MitDecodeStatus::kOk);  // the quantised values both must agree on
      DOUBLES_EQUAL(q.q_des, dbc_decode(m.signals.at("q_des"), f), 1e-4);
      DOUBLES_EQUAL(q.qd_des, dbc_decode(m.signals.at("qd_des"), f), 1e-4);
      DOUBLES_EQUAL(q.kp, dbc_decode(m.signals.at("kp"), f), 1e-3);
      DOUBLES_EQUAL(q.kd, dbc_decode(m.signals.at("kd"), f), 1e-5);
      DOUBLES_EQUAL(q.tau_ff, dbc_decode(m.signals.at("tau_ff"), f), 1e-4);
    }
    // This motor's replies (on id 0, multiplexed by motor id), with this motor's ranges.
    for (int k = 0; k < 50; ++k) {
      const float s = static_cast<float>(k) / 49.0f;
      MitReply rep;
      rep.motor_id = static_cast<std::uint8_t>(motor);
      rep.q = lerp(lim.p_max, lim.p_min, s);
      rep.qd = lerp(lim.v_min, lim.v_max, s);
      rep.tau = lerp(lim.t_min, lim.t_max, s);
      rep.temperature_c = 20.0f + static_cast<float>(k);
      rep.error_code = static_cast<std::uint8_t>(k % 7);
      CanFrame f;
      CHECK(encode_mit_reply(lim, 0, rep, true, f) == MitEncodeStatus::kOk);
      MitReply back;
      CHECK(decode_mit_reply(lim, rep.motor_id, f, back) == MitDecodeStatus::kOk);
      DOUBLES_EQUAL(rep.motor_id, dbc_decode(reply.signals.at("motor_id"), f), 0.0);
      DOUBLES_EQUAL(back.q, dbc_decode(present(reply, f, "q"), f), 1e-4);
      DOUBLES_EQUAL(back.qd, dbc_decode(present(reply, f, "qd"), f), 1e-4);
      DOUBLES_EQUAL(back.tau, dbc_decode(present(reply, f, "tau"), f), 1e-4);
      DOUBLES_EQUAL(back.temperature_c, dbc_decode(present(reply, f, "temperature"), f), 1e-9);
      DOUBLES_EQUAL(rep.error_code, dbc_decode(present(reply, f, "error"), f), 0.0);
    }
  }
  // The file describes more than one motor type (hips and knees): each was exercised above.
  CHECK(types.size() >= 2);
}
