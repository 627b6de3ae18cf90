// hal/dbc: the DBC file must decode our frames as our codec means them. The decoder here is a
// generic DBC signal extractor (Motorola/Intel bit numbering from the DBC format, factor and
// offset from the file), not the codec's layout, so a wrong start bit or scale in the file fails.
// Standard headers first: CppUTest's leak detector redefines `new` for what follows it.
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include <CppUTest/TestHarness.h>

#include "hal/mit/mit_codec.h"

using namespace hqpctl::hal;

namespace {
struct Signal {
  int start = 0, length = 0;
  bool motorola = true, is_signed = false;
  double factor = 1, offset = 0;
};
using Message = std::map<std::string, Signal>;

std::map<std::uint32_t, Message> load_dbc(const char* path) {
  std::map<std::uint32_t, Message> db;
  std::ifstream in(path);
  std::string line;
  std::uint32_t current = 0xFFFFFFFFu;
  while (std::getline(in, line)) {
    std::istringstream s(line);
    std::string tag;
    s >> tag;
    if (tag == "BO_") {
      s >> current;
    } else if (tag == "SG_" && current != 0xFFFFFFFFu) {
      // SG_ name : start|len@order sign (factor,offset) [min|max] "unit" receivers
      std::string name, colon, layout, scale;
      s >> name >> colon >> layout >> scale;
      Signal g;
      char bar, at;
      std::istringstream l(layout);
      l >> g.start >> bar >> g.length >> at;
      const char order = static_cast<char>(l.get());
      const char sign = static_cast<char>(l.get());
      g.motorola = order == '0';
      g.is_signed = sign == '-';
      std::sscanf(scale.c_str(), "(%lf,%lf)", &g.factor, &g.offset);
      db[current][name] = g;
    }
  }
  return db;
}

double decode(const Signal& g, const CanFrame& f) {
  std::uint64_t raw = 0;
  if (g.motorola) {
    int pos = g.start;  // MSB first; DBC "sawtooth" numbering
    for (int i = 0; i < g.length; ++i) {
      raw = (raw << 1) | ((f.data[pos / 8] >> (pos % 8)) & 1u);
      pos = (pos % 8 == 0) ? pos + 15 : pos - 1;
    }
  } else {
    for (int i = 0; i < g.length; ++i) {
      const int pos = g.start + i;
      raw |= static_cast<std::uint64_t>((f.data[pos / 8] >> (pos % 8)) & 1u) << i;
    }
  }
  double v = static_cast<double>(raw);
  if (g.is_signed && (raw >> (g.length - 1)) != 0) v -= static_cast<double>(1ull << g.length);
  return v * g.factor + g.offset;
}
}  // namespace

TEST_GROUP(MitDbc){};

TEST(MitDbc, CommandAndReplySignalsMatchTheCodec) {
  const auto db = load_dbc(HQPCTL_MIT_DBC);
  LONGS_EQUAL(13, db.size());  // 12 command messages + the reply
  const MitLimits lim = mit_limits_for(MitDriveModel::kAk80_6_V2);
  for (std::uint32_t motor = 1; motor <= 12; ++motor) {
    const auto it = db.find(motor);
    CHECK(it != db.end());
    const Message& m = it->second;
    for (int k = 0; k < 50; ++k) {
      const float s = static_cast<float>((k * 37 + static_cast<int>(motor) * 11) % 101) / 100.0f;
      JointCommand c;
      c.q_des = -12.0f + 24.0f * s;
      c.qd_des = 70.0f - 140.0f * s;
      c.kp = 500.0f * (1.0f - s);
      c.kd = 5.0f * s;
      c.tau_ff = -11.0f + 22.0f * (1.0f - s);
      CanFrame f;
      encode_mit_command(lim, motor, c, f);
      JointCommand q;
      decode_mit_command(lim, f, q);  // the quantised values both decoders must agree on
      DOUBLES_EQUAL(q.q_des, decode(m.at("q_des"), f), 1e-4);
      DOUBLES_EQUAL(q.qd_des, decode(m.at("qd_des"), f), 1e-4);
      DOUBLES_EQUAL(q.kp, decode(m.at("kp"), f), 1e-3);
      DOUBLES_EQUAL(q.kd, decode(m.at("kd"), f), 1e-5);
      DOUBLES_EQUAL(q.tau_ff, decode(m.at("tau_ff"), f), 1e-4);
    }
  }
  const Message& r = db.at(0);
  for (int k = 0; k < 50; ++k) {
    const float s = static_cast<float>(k) / 49.0f;
    MitReply rep;
    rep.motor_id = static_cast<std::uint8_t>(1 + k % 12);
    rep.q = 12.5f - 25.0f * s;
    rep.qd = -76.0f + 152.0f * s;
    rep.tau = 12.0f * (2.0f * s - 1.0f);
    rep.temperature_c = 20.0f + static_cast<float>(k);
    rep.error_code = static_cast<std::uint8_t>(k % 7);
    CanFrame f;
    encode_mit_reply(lim, 0, rep, true, f);
    MitReply back;
    CHECK(decode_mit_reply(lim, rep.motor_id, f, back) == MitDecodeStatus::kOk);
    DOUBLES_EQUAL(rep.motor_id, decode(r.at("motor_id"), f), 0.0);
    DOUBLES_EQUAL(back.q, decode(r.at("q"), f), 1e-4);
    DOUBLES_EQUAL(back.qd, decode(r.at("qd"), f), 1e-4);
    DOUBLES_EQUAL(back.tau, decode(r.at("tau"), f), 1e-4);
    DOUBLES_EQUAL(back.temperature_c, decode(r.at("temperature"), f), 1e-9);
    DOUBLES_EQUAL(rep.error_code, decode(r.at("error"), f), 0.0);
  }
}
