// hal on the emulated Cortex-M (QEMU mps2-an500 = M7 double FPU, mps2-an386 = M4F): the same
// hand-computed byte vectors as the host tests, in the target's float arithmetic, the
// supervisor's documented cycle counts, the MCU ring-buffer bus; then the cost of each frame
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
  if (!odrive::set_input_pos(1, 2.0f, 0.5f, -0.25f, f) || f.data[3] != 0x40 || f.data[4] != 0xF4 ||
      f.data[5] != 0x01 || f.data[6] != 0x06 || f.data[7] != 0xFF) {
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

  const MitLimits lim = mit_limits_for(MitDriveModel::kAk80_6_V2);
  JointCommand c;
  c.kp = 20.0f;
  c.kd = 0.5f;
  CanFrame f;
  out.text("instructions per operation (average of 200):").newline();
  out.text("  MIT command encode: ").unsigned_integer(per_op([&](std::uint32_t i) {
    c.q_des = static_cast<float>(i) * 0.01f;
    encode_mit_command(lim, 1, c, f);
    g_sink = g_sink + f.data[1];
  })).newline();
  MitReply rep;
  rep.motor_id = 1;
  rep.q = 0.3f;
  CanFrame rf;
  encode_mit_reply(lim, 0, rep, true, rf);
  out.text("  MIT reply decode: ").unsigned_integer(per_op([&](std::uint32_t i) {
    rf.data[2] = static_cast<std::uint8_t>(i);
    MitReply r;
    decode_mit_reply(lim, 1, rf, r);
    g_sink = g_sink + static_cast<std::uint32_t>(r.q * 100.0f);
  })).newline();
  out.text("  MIT command decode (drive side): ").unsigned_integer(per_op([&](std::uint32_t i) {
    f.data[1] = static_cast<std::uint8_t>(i);
    JointCommand d;
    decode_mit_command(lim, f, d);
    g_sink = g_sink + static_cast<std::uint32_t>(d.q_des);
  })).newline();
  out.text("  ODrive Set_Input_Torque encode: ").unsigned_integer(per_op([&](std::uint32_t i) {
    odrive::set_input_torque(3, static_cast<float>(i) * 0.01f, f);
    g_sink = g_sink + f.data[2];
  })).newline();
  static LoopbackHub hub;
  static LoopbackBus<16> a(hub), b(hub);
  static MitJointDriver drv(a, MitDriverConfig{});
  out.text("  MitJointDriver command + loopback + on_frame: ").unsigned_integer(per_op([&](std::uint32_t i) {
    c.tau_ff = static_cast<float>(i & 63) * 0.01f;
    drv.command(c);
    CanFrame g;
    b.receive(g, 0);
    drv.on_frame(rf);
    g_sink = g_sink + drv.state().replies;
  })).newline();
  static Supervisor<12> sup(12);
  static JointObservation obs[12];
  static JointAction act[12];
  for (auto& o : obs) o.reply = true;
  sup.request_enable();
  out.text("  Supervisor step, 12 joints: ").unsigned_integer(per_op([&](std::uint32_t) {
    sup.step(obs, act);
    g_sink = g_sink + static_cast<std::uint32_t>(act[0]);
  })).newline();
  out.text(failures == 0 ? "hal target checks: all passed" : "hal target checks: FAILED").newline();
  return failures == 0 ? 0 : 15 + first;
}
