// hal on the emulated Cortex-M (QEMU mps2-an500 = M7 double FPU, mps2-an386 = M4F): the same
// hand-computed byte vectors as the host tests, in the target's float arithmetic, the
// supervisor's documented cycle counts (deadline and implausible feedback), the codec's domain
// at extreme limits, ODrive feedback after the gear ratio, the MCU ring-buffer bus; then the cost of each frame
// operation in executed instructions (SysTick with -icount shift=0: exact to 40 instructions
// per measurement, averaged over many repetitions). Heap use traps (exit 3), faults exit 1.
// Exit 0 = all checks pass, 16 + k = check k failed.
#include <cmath>
#include <cstdint>

#include "firmware/target/console.h"
#include "firmware/target/instruction_counter.h"
#include "hal/can/loopback_bus.h"
#include "hal/can/mcu_can_bus.h"
#include "hal/mit/mit_codec.h"
#include "hal/mit/mit_joint_driver.h"
#include "hal/odrive/odrive_joint_driver.h"
#include "hal/odrive/odrive_protocol.h"
#include "hal/supervision/supervisor.h"

using hqpctl::firmware::Console;
using hqpctl::firmware::InstructionCounter;
using namespace hqpctl::hal;

namespace {

volatile std::uint32_t g_sink = 0;

bool bytes_are(const CanFrame& f, const std::uint8_t (&want)[8]) {
  if (f.len != 8) return false;
  for (int i = 0; i < 8; ++i) {
    if (f.data[i] != want[i]) return false;
  }
  return true;
}

bool check_mit_vectors() {
  const MitLimits lim = mit_limits_for(MitDriveModel::kAk80_6_V2);
  JointCommand c;
  c.q_des = 1.0f;
  c.qd_des = 10.0f;
  c.kp = 100.0f;
  c.kd = 1.0f;
  c.tau_ff = -3.0f;
  CanFrame f;
  const std::uint8_t want[8] = {0x8A, 0x3D, 0x90, 0xD3, 0x33, 0x33, 0x36, 0x00};
  if (encode_mit_command(lim, 5, c, f) != MitEncodeStatus::kOk || !bytes_are(f, want)) return false;
  c.q_des = std::nanf("");
  f.id = 0x77;
  if (encode_mit_command(lim, 5, c, f) != MitEncodeStatus::kNonFinite || f.id != 0x77) return false;
  c.q_des = 100.0f;
  if (encode_mit_command(lim, 5, c, f) != MitEncodeStatus::kClamped || f.data[0] != 0xFF || f.data[1] != 0xFF) {
    return false;
  }
  const std::uint8_t reply[8] = {0x01, 0x8A, 0x3D, 0x90, 0xD6, 0x00, 70, 2};
  MitReply r;
  if (decode_mit_reply(lim, 1, make_frame(0, reply, 8), r) != MitDecodeStatus::kOk) return false;
  const float q_want = 35389.0f * 25.0f / 65535.0f - 12.5f;
  return std::fabs(r.q - q_want) < 1e-5f && std::fabs(r.temperature_c - 30.0f) < 1e-6f && r.error_code == 2 &&
         decode_mit_reply(lim, 1, make_frame(0, reply, 5), r) == MitDecodeStatus::kShort &&
         decode_mit_reply(lim, 2, make_frame(0, reply, 8), r) == MitDecodeStatus::kWrongId;
}

bool check_odrive_vectors() {
  CanFrame f;
  if (!odrive::set_input_torque(3, 1.5f, f) || f.id != 0x6E || f.data[2] != 0xC0 || f.data[3] != 0x3F) return false;
  if (!odrive::set_input_pos(1, 2.0f, 0.5f, -0.25f, f) || f.data[3] != 0x40 || f.data[4] != 0xF4 || f.data[5] != 0x01 ||
      f.data[6] != 0x06 || f.data[7] != 0xFF) {
    return false;
  }
  return !odrive::set_input_torque(3, std::nanf(""), f);
}

bool check_supervisor_cycles() {
  SupervisorOptions o;
  o.reply_deadline_cycles = 3;
  o.damping_cycles = 5;
  o.disable_repeats = 2;
  Supervisor<2> sup(2, o);
  JointObservation obs[2];
  JointAction act[2];
  sup.request_enable();
  sup.step(obs, act);
  obs[0].reply = obs[1].reply = true;
  sup.step(obs, act);
  if (act[0] != JointAction::kCommand) return false;
  obs[0].reply = false;
  JointAction seq[12];
  for (auto& s : seq) {
    sup.step(obs, act);
    s = act[1];  // the healthy joint follows the robot stop
  }
  // 2 more command cycles, fault in the 3rd silent one: 5 damp, 2 disable, then nothing.
  const JointAction want[12] = {JointAction::kCommand, JointAction::kCommand, JointAction::kDamp, JointAction::kDamp,
                                JointAction::kDamp,    JointAction::kDamp,    JointAction::kDamp, JointAction::kDisable,
                                JointAction::kDisable, JointAction::kNone,    JointAction::kNone, JointAction::kNone};
  for (int i = 0; i < 12; ++i) {
    if (seq[i] != want[i]) return false;
  }
  return sup.status().mode == RobotMode::kFaulted && sup.request_enable() == RequestStatus::kRejectedFaulted;
}

// Implausible feedback from step m on: damping in step m + N - 1 (N = 3), for a jump and for a
// value out of range, with the target's float arithmetic.
bool check_feedback_plausibility() {
  const JointFeedbackLimits lim[2] = {{-2.7f, -0.5f, 76.0f, 18.0f}, {-0.8f, 0.8f, 76.0f, 12.0f}};
  for (int variant = 0; variant < 2; ++variant) {
    SupervisorOptions o;
    o.reply_deadline_cycles = 10;
    Supervisor<2> sup(2, o);
    if (sup.configure_feedback(lim, 2) != SupervisorConfigStatus::kOk) return false;
    sup.request_enable();
    JointObservation obs[2];
    JointAction act[2];
    sup.step(obs, act);
    int damping_at = -1;
    for (int k = 0; k < 60 && damping_at < 0; ++k) {
      for (auto& ob : obs) {
        ob.reply = true;
        ob.replies = 1;
        ob.q = -1.6f;
      }
      obs[1].q = 0.1f;
      if (k >= 20) obs[0].q = variant == 0 ? -1.1f : 0.0f;  // a 0.5 rad jump / out of range (and a jump)
      sup.step(obs, act);
      if (act[0] == JointAction::kDamp) damping_at = k;
    }
    const std::uint16_t want = variant == 0 ? kFaultFeedbackJump : (kFaultFeedbackRange | kFaultFeedbackJump);
    if (damping_at != 22 || act[1] != JointAction::kDamp || sup.joint(0).faults != want) return false;
  }
  return true;
}

// No undefined behaviour at the ends of the codec's domain; ODrive values checked in joint units.
bool check_codec_domain() {
  // (1.35 + 1.5) / 3 * 65535 = 62258.25: fraction first, no overflow to inf on the way.
  const std::uint32_t wide = mit_float_to_uint(1.35e38f, -1.5e38f, 1.5e38f, 16);
  if (wide < 62257u || wide > 62259u) return false;
  if (mit_float_to_uint(1.0f, -2.0f, 2.0f, 33) != 0 || mit_float_to_uint(std::nanf(""), -2.0f, 2.0f, 12) != 0) {
    return false;
  }
  if (!std::isfinite(mit_uint_to_float(65535, -1.5e38f, 1.5e38f, 16))) return false;
  MitLimits l = mit_limits_for(MitDriveModel::kAk80_6_V2);
  l.p_min = -3.0e38f;
  l.p_max = 3.0e38f;
  if (check_mit_limits(l) != MitLimitsStatus::kRangeOverflow) return false;
  static LoopbackHub hub;
  static LoopbackBus<4> bus(hub);
  OdriveDriverConfig c;
  c.node_id = 1;
  OdriveJointDriver d(bus, c);
  std::uint8_t b[8];
  odrive::put_f32(b, 3e38f);
  odrive::put_f32(b + 4, 0.0f);
  return d.on_frame(make_frame(odrive::make_id(1, odrive::Cmd::kEncoderEstimates), b, 8)) == FrameMatch::kRejected &&
         d.counters().rejected_values == 1 && d.state().q == 0.0f;
}

bool check_mcu_bus() {
  static McuCanBus<8, 4> bus;  // static: 8+4 frames do not belong on the stack of main
  const std::uint8_t b[2] = {1, 2};
  for (int i = 0; i < 4; ++i) {
    if (bus.send(make_frame(0x10, b, 2)) != TxStatus::kOk) return false;
  }
  if (bus.send(make_frame(0x10, b, 2)) != TxStatus::kTxFull) return false;
  CanFrame f;
  int n = 0;
  while (bus.isr_next_tx(f)) ++n;
  if (n != 4 || !bus.isr_on_receive(make_frame(0x20, b, 2))) return false;
  if (bus.receive(f, 0) != RxStatus::kOk || f.id != 0x20) return false;
  bus.isr_set_state(BusState::kBusOff);
  return bus.send(make_frame(0x10, b, 2)) == TxStatus::kBusOff;
}

template <typename F>
std::uint64_t per_op(F&& op) {
  constexpr std::uint32_t kReps = 200;
  const std::uint64_t t0 = InstructionCounter::now();
  for (std::uint32_t i = 0; i < kReps; ++i) op(i);
  const std::uint64_t t1 = InstructionCounter::now();
  return (t1 - t0 - InstructionCounter::overhead()) / kReps;
}

}  // namespace

int main() {
  Console out;
  int failures = 0, first = 0;
  auto record = [&](bool ok, int id, const char* what) {
    out.text(what).text(ok ? ": ok" : ": WRONG").newline();
    if (!ok && failures++ == 0) first = id;
  };
  record(check_mit_vectors(), 1, "MIT command/reply byte vectors, clamp, NaN, short/wrong id");
  record(check_odrive_vectors(), 2, "ODrive little-endian float/int16 vectors, NaN");
  record(check_supervisor_cycles(), 3, "supervisor: deadline D=3 -> 5 damping -> 2 disable -> faulted");
  record(check_mcu_bus(), 4, "MCU ring-buffer bus: TX full, ISR paths, bus-off");
  record(check_feedback_plausibility(), 5,
         "supervisor: implausible feedback (jump, range) -> damping in the 3rd cycle");
  record(check_codec_domain(), 6,
         "codec domain: wide limits, bits, NaN, overflowing range; ODrive 3e38 turns rejected");

  const MitLimits lim = mit_limits_for(MitDriveModel::kAk80_6_V2);
  JointCommand c;
  c.kp = 20.0f;
  c.kd = 0.5f;
  CanFrame f;
  out.text("instructions per operation (average of 200):").newline();
  out.text("  MIT command encode: ")
      .unsigned_integer(per_op([&](std::uint32_t i) {
        c.q_des = static_cast<float>(i) * 0.01f;
        encode_mit_command(lim, 1, c, f);
        g_sink = g_sink + f.data[1];
      }))
      .newline();
  MitReply rep;
  rep.motor_id = 1;
  rep.q = 0.3f;
  CanFrame rf;
  encode_mit_reply(lim, 0, rep, true, rf);
  out.text("  MIT reply decode: ")
      .unsigned_integer(per_op([&](std::uint32_t i) {
        rf.data[2] = static_cast<std::uint8_t>(i);
        MitReply r;
        decode_mit_reply(lim, 1, rf, r);
        g_sink = g_sink + static_cast<std::uint32_t>(r.q * 100.0f);
      }))
      .newline();
  out.text("  MIT command decode (drive side): ")
      .unsigned_integer(per_op([&](std::uint32_t i) {
        f.data[1] = static_cast<std::uint8_t>(i);
        JointCommand d;
        decode_mit_command(lim, f, d);
        g_sink = g_sink + static_cast<std::uint32_t>(d.q_des);
      }))
      .newline();
  out.text("  ODrive Set_Input_Torque encode: ")
      .unsigned_integer(per_op([&](std::uint32_t i) {
        odrive::set_input_torque(3, static_cast<float>(i) * 0.01f, f);
        g_sink = g_sink + f.data[2];
      }))
      .newline();
  static LoopbackHub hub;
  static LoopbackBus<16> a(hub), b(hub);
  static MitJointDriver drv(a, MitDriverConfig{});
  out.text("  MitJointDriver command + loopback + on_frame: ")
      .unsigned_integer(per_op([&](std::uint32_t i) {
        c.tau_ff = static_cast<float>(i & 63) * 0.01f;
        drv.command(c);
        CanFrame g;
        b.receive(g, 0);
        drv.on_frame(rf);
        g_sink = g_sink + drv.state().replies;
      }))
      .newline();
  // With feedback limits configured: every plausibility check runs on every joint.
  static Supervisor<12> sup(12);
  static JointObservation obs[12];
  static JointAction act[12];
  static JointFeedbackLimits limits[12];
  for (int j = 0; j < 12; ++j) {
    limits[j] =
        j % 3 == 2 ? JointFeedbackLimits{-2.7f, -0.5f, 76.0f, 18.0f} : JointFeedbackLimits{-1.6f, 3.0f, 76.0f, 12.0f};
    obs[j].reply = true;
    obs[j].replies = 1;
    obs[j].q = j % 3 == 2 ? -1.6f : 0.5f;
    obs[j].qd = 0.2f;
    obs[j].tau = 3.0f;
  }
  sup.configure_feedback(limits, 12);
  sup.request_enable();
  out.text("  Supervisor step, 12 joints, feedback checked: ")
      .unsigned_integer(per_op([&](std::uint32_t) {
        sup.step(obs, act);
        g_sink = g_sink + static_cast<std::uint32_t>(act[0]);
      }))
      .newline();
  out.text(failures == 0 ? "hal target checks: all passed" : "hal target checks: FAILED").newline();
  return failures == 0 ? 0 : 15 + first;
}
