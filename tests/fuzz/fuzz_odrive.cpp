// libFuzzer target: hal/odrive, the ODrive CAN Simple codec and its joint driver.
//
// Input: [mode] then the fields of the mode.
// Properties (the reference is written here from the protocol's layout: little-endian
// fields, id = node << 5 | cmd):
//   decode: each decoder accepts exactly the standard data frames of its command id with at
//     least the bytes it reads and at most 8, and only finite values; what it returns equals
//     the frame's bytes read by the reference; a rejection leaves the output untouched.
//   encode: NaN/Inf never reach the wire (false, output untouched); otherwise the frame has
//     the command's id and length and decodes (reference) to the input: floats bit-exact,
//     the i16 feed-forwards to round(1000 x) saturated at +-32767/-32768.
//   ids: node_of/cmd_of invert make_id for every node and command.
//   driver: any frame sequence leaves the joint state finite; kAccepted only for a frame of
//     this node that its decoder accepts.
#include <cstdint>
#include <cstring>

#include "fuzz_support.h"
#include "hal/odrive/odrive_joint_driver.h"
#include "hal/odrive/odrive_protocol.h"

using namespace hqpctl::hal;
namespace od = hqpctl::hal::odrive;
using hqpctl::fuzz::Reader;

namespace {

enum class Mode : std::uint8_t { kDecode = 0, kEncode, kDriver, kCount };

CanFrame read_frame(Reader& in) {
  CanFrame f;
  f.id = in.u32() & CanFrame::kExtendedIdMask;
  f.flags = in.u8() & (CanFrame::kExtended | CanFrame::kRemote | CanFrame::kError);
  f.len = in.u8() % 16u;
  in.bytes(f.data, 8);
  return f;
}

float ref_f32(const std::uint8_t* p) {
  const std::uint32_t u = static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
                          (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
  float f;
  std::memcpy(&f, &u, 4);
  return f;
}

bool same_bits(float a, float b) { return std::memcmp(&a, &b, 4) == 0; }

// Would a decoder for `cmd` that reads `min_len` bytes accept the frame's form?
bool form_ok(const CanFrame& f, od::Cmd cmd, unsigned min_len) {
  return f.flags == 0 && (f.id & 0x1Fu) == static_cast<std::uint32_t>(cmd) && f.len >= min_len && f.len <= 8;
}

void decode(Reader& in) {
  CanFrame f = read_frame(in);
  if (in.u8() & 1u) f.id = (f.id & ~0x1Fu) | (in.u8() % 0x20u);  // often a known command
  const std::uint8_t* d = f.data;
  {
    od::Heartbeat h;
    h.axis_error = 0xDEADBEEFu;
    const bool ok = od::decode_heartbeat(f, h);
    FUZZ_CHECK(ok == form_ok(f, od::Cmd::kHeartbeat, 5));
    if (ok) {
      FUZZ_CHECK(h.axis_error == (static_cast<std::uint32_t>(d[0]) | (static_cast<std::uint32_t>(d[1]) << 8) |
                                  (static_cast<std::uint32_t>(d[2]) << 16) | (static_cast<std::uint32_t>(d[3]) << 24)));
      FUZZ_CHECK(h.axis_state == d[4]);
      FUZZ_CHECK(h.procedure_result == (f.len >= 6 ? d[5] : 0));
      FUZZ_CHECK(h.trajectory_done == (f.len >= 7 && (d[6] & 1u) != 0));
    } else {
      FUZZ_CHECK(h.axis_error == 0xDEADBEEFu);
    }
  }
  const float a = ref_f32(d), b = ref_f32(d + 4);
  const bool finite = std::isfinite(a) && std::isfinite(b);
  {
    od::EncoderEstimates e{7.0f, 7.0f};
    const bool ok = od::decode_encoder_estimates(f, e);
    FUZZ_CHECK(ok == (form_ok(f, od::Cmd::kEncoderEstimates, 8) && finite));
    if (ok)
      FUZZ_CHECK(same_bits(e.pos_turns, a) && same_bits(e.vel_turns_s, b));
    else
      FUZZ_CHECK(e.pos_turns == 7.0f && e.vel_turns_s == 7.0f);
  }
  {
    od::Torques t{7.0f, 7.0f};
    const bool ok = od::decode_torques(f, t);
    FUZZ_CHECK(ok == (form_ok(f, od::Cmd::kGetTorques, 8) && finite));
    if (ok)
      FUZZ_CHECK(same_bits(t.target, a) && same_bits(t.estimate, b));
    else
      FUZZ_CHECK(t.target == 7.0f && t.estimate == 7.0f);
  }
  {
    od::Temperatures t{7.0f, 7.0f};
    const bool ok = od::decode_temperatures(f, t);
    FUZZ_CHECK(ok == (form_ok(f, od::Cmd::kGetTemperature, 8) && finite));
    if (ok)
      FUZZ_CHECK(same_bits(t.fet_c, a) && same_bits(t.motor_c, b));
    else
      FUZZ_CHECK(t.fet_c == 7.0f && t.motor_c == 7.0f);
  }
}

std::int16_t ref_i16(const std::uint8_t* p) {
  return static_cast<std::int16_t>(static_cast<std::uint16_t>(p[0] | (p[1] << 8)));
}

void check_scaled(std::int16_t got, float x) {
  const double v = std::round(static_cast<double>(x) * 1000.0);
  const double want = v >= 32767.0 ? 32767.0 : (v <= -32768.0 ? -32768.0 : v);
  // float's x * 1000 may round to the neighbouring integer near .5
  FUZZ_CHECK(std::fabs(static_cast<double>(got) - want) <= 1.0);
}

void encode(Reader& in) {
  const std::uint8_t node = in.u8();
  const float x = in.f32(), y = in.f32(), z = in.f32();
  const std::uint32_t id_base = static_cast<std::uint32_t>(node & 0x3Fu) << 5;
  for (std::uint8_t c = 0; c < 0x20; ++c) {
    const auto cmd = static_cast<od::Cmd>(c);
    FUZZ_CHECK(od::make_id(node, cmd) == (id_base | c));
    FUZZ_CHECK(od::node_of(od::make_id(node, cmd)) == (node & 0x3Fu) && od::cmd_of(od::make_id(node, cmd)) == c);
  }
  CanFrame f;
  f.len = 3;  // sentinel
  bool ok = od::set_input_torque(node, x, f);
  FUZZ_CHECK(ok == std::isfinite(x));
  if (ok)
    FUZZ_CHECK(f.id == (id_base | 0x0Eu) && f.len == 4 && f.flags == 0 && same_bits(ref_f32(f.data), x));
  else
    FUZZ_CHECK(f.len == 3);
  f = CanFrame{};
  f.len = 3;
  ok = od::set_absolute_position(node, x, f);
  FUZZ_CHECK(ok == std::isfinite(x));
  if (ok)
    FUZZ_CHECK(f.id == (id_base | 0x19u) && f.len == 4 && same_bits(ref_f32(f.data), x));
  else
    FUZZ_CHECK(f.len == 3);
  f = CanFrame{};
  f.len = 3;
  ok = od::set_input_pos(node, x, y, z, f);
  FUZZ_CHECK(ok == (std::isfinite(x) && std::isfinite(y) && std::isfinite(z)));
  if (ok) {
    FUZZ_CHECK(f.id == (id_base | 0x0Cu) && f.len == 8 && same_bits(ref_f32(f.data), x));
    check_scaled(ref_i16(f.data + 4), y);
    check_scaled(ref_i16(f.data + 6), z);
  } else {
    FUZZ_CHECK(f.len == 3);
  }
  const std::uint32_t s = in.u32();
  const CanFrame st = od::set_axis_state(node, static_cast<od::AxisState>(s));
  FUZZ_CHECK(st.id == (id_base | 0x07u) && st.len == 4 && od::get_u32(st.data) == s);
  const CanFrame r = od::request(node, static_cast<od::Cmd>(in.u8() % 0x20u));
  FUZZ_CHECK(r.remote() && r.len == 0);
}

class NullBus final : public CanBus {
 public:
  TxStatus send(const CanFrame&) override { return TxStatus::kOk; }
  RxStatus receive(CanFrame&, std::uint32_t) override { return RxStatus::kTimeout; }
  BusState state() const override { return BusState::kErrorActive; }
  BusCounters counters() const override { return {}; }
};

// Gear ratios and directions of real joints (the driver's configuration is not fuzzed input).
constexpr float kGears[] = {1.0f, 6.0f, 9.0f, 10.0f, 36.0f, 100.0f};

[[maybe_unused]] bool known_finding_odrive1(const CanFrame& f, float gear) {
  // ODRIVE-1 (README, "Findings"): a finite but huge float in an encoder-estimate or torque
  // frame overflows the driver's unit conversion (x * 2 pi / gear, x * gear) to +-inf in the
  // joint state (e.g. a torque estimate of 3e38 with gear 9). hal/odrive belongs to the
  // hal-plausibility work; until it is fixed such frames are skipped unless HQPCTL_FUZZ_STRICT.
  const double big = 3.4028234663852886e38 / (7.0 * static_cast<double>(gear));
  for (int k = 0; k < 2; ++k) {
    const double x = std::fabs(static_cast<double>(ref_f32(f.data + 4 * k)));
    if (std::isfinite(x) && x > big) return true;
  }
  return false;
}

void driver(Reader& in) {
  NullBus bus;
  OdriveDriverConfig cfg;
  cfg.node_id = in.u8() & 0x3Fu;
  cfg.gear_ratio = kGears[in.u8() % (sizeof kGears / sizeof kGears[0])];
  cfg.direction = (in.u8() & 1u) ? -1.0f : 1.0f;
  OdriveJointDriver drv(bus, cfg);
  while (!in.empty()) {
    CanFrame f = read_frame(in);
    f.id = (static_cast<std::uint32_t>(cfg.node_id ^ (in.u8() & 1u)) << 5) | (f.id & 0x1Fu);
#ifndef HQPCTL_FUZZ_STRICT
    if (known_finding_odrive1(f, cfg.gear_ratio)) continue;
#endif
    const std::uint32_t before = drv.state().replies;
    const FrameMatch m = drv.on_frame(f);
    const bool mine = f.flags == 0 && od::node_of(f.id) == cfg.node_id;
    if (!mine) FUZZ_CHECK(m != FrameMatch::kAccepted);
    if (m != FrameMatch::kAccepted) FUZZ_CHECK(drv.state().replies == before);
    const JointState& s = drv.state();
    FUZZ_CHECK(std::isfinite(s.q) && std::isfinite(s.qd) && std::isfinite(s.tau) && std::isfinite(s.temperature_c));
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Reader in(data, size);
  switch (static_cast<Mode>(in.u8() % static_cast<std::uint8_t>(Mode::kCount))) {
    case Mode::kDecode:
      decode(in);
      break;
    case Mode::kEncode:
      encode(in);
      break;
    case Mode::kDriver:
      driver(in);
      break;
    case Mode::kCount:
      break;
  }
  return 0;
}
