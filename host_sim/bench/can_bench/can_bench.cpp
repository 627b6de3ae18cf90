// can_bench: cost of the hal's per-frame work on this host, in ns per operation (median of 15
// runs of 200k operations each, thread CPU time), and heap allocations per operation.
//   build/<dir>/bin/can_bench
// Numbers are host numbers (x86-64, -O3 Release); on a 2-core machine shared with compilers
// they are pessimistic.
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <ctime>
#include <string>
#include <vector>

#include "alloc_counter.h"
#include "hal/can/loopback_bus.h"
#include "hal/mit/mit_codec.h"
#include "hal/mit/mit_joint_driver.h"
#include "hal/odrive/odrive_protocol.h"
#include "hal/supervision/supervisor.h"

using namespace hqpctl::hal;

namespace {
std::int64_t cpu_ns() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}
volatile std::uint32_t g_sink = 0;

template <typename F>
void bench(const char* name, F&& op) {
  constexpr int kOps = 200000, kRuns = 15;
  std::vector<double> per_op;
  per_op.reserve(kRuns);  // before the counter: the bench's own bookkeeping is not the op's
  hqpctl::test::AllocationCounter allocs;
  for (int r = 0; r < kRuns; ++r) {
    const std::int64_t t0 = cpu_ns();
    for (int i = 0; i < kOps; ++i) op(i);
    per_op.push_back(static_cast<double>(cpu_ns() - t0) / kOps);
  }
  const long long a = static_cast<long long>(allocs.allocations());
  std::sort(per_op.begin(), per_op.end());
  std::printf("| %-44s | %8.1f | %8.1f | %8.1f | %6lld |\n", name, per_op.front(), per_op[kRuns / 2], per_op.back(), a);
}
}  // namespace

int main() {
  const MitLimits lim = mit_limits_for(MitDriveModel::kAk80_6_V2);
  std::printf("hal per-frame cost, ns/op (thread CPU time; min / median / max of 15 runs x 200k ops)\n\n");
  std::printf("| %-44s | %8s | %8s | %8s | %6s |\n", "operation", "min", "median", "max",
              "allocs");  // allocations during all 3M ops
  std::printf("|%s|----------|----------|----------|--------|\n", std::string(46, '-').c_str());

  JointCommand c;
  c.kp = 20.0f;
  c.kd = 0.5f;
  bench("MIT command encode (clamp, quantise, pack)", [&](int i) {
    c.q_des = static_cast<float>(i & 1023) * 0.01f - 5.0f;
    CanFrame f;
    encode_mit_command(lim, 1, c, f);
    g_sink = g_sink + f.data[1];
  });
  CanFrame cmd_frame;
  encode_mit_command(lim, 1, c, cmd_frame);
  bench("MIT command decode (drive side)", [&](int i) {
    cmd_frame.data[1] = static_cast<std::uint8_t>(i);
    JointCommand out;
    decode_mit_command(lim, cmd_frame, out);
    g_sink = g_sink + static_cast<std::uint32_t>(out.q_des);
  });
  MitReply rep;
  rep.motor_id = 1;
  rep.q = 0.3f;
  rep.qd = -2.0f;
  rep.tau = 1.0f;
  rep.temperature_c = 40.0f;
  CanFrame rep_frame;
  bench("MIT reply encode (drive side, 8 bytes)", [&](int i) {
    rep.q = static_cast<float>(i & 255) * 0.01f;
    encode_mit_reply(lim, 0, rep, true, rep_frame);
    g_sink = g_sink + rep_frame.data[2];
  });
  bench("MIT reply decode (id/length checks, unpack)", [&](int i) {
    rep_frame.data[2] = static_cast<std::uint8_t>(i);
    MitReply out;
    decode_mit_reply(lim, 1, rep_frame, out);
    g_sink = g_sink + static_cast<std::uint32_t>(out.q * 100.0f);
  });
  bench("ODrive Set_Input_Torque encode", [&](int i) {
    CanFrame f;
    odrive::set_input_torque(3, static_cast<float>(i & 255) * 0.01f, f);
    g_sink = g_sink + f.data[2];
  });
  CanFrame enc;
  enc.id = odrive::make_id(3, odrive::Cmd::kEncoderEstimates);
  enc.len = 8;
  bench("ODrive encoder estimates decode", [&](int i) {
    enc.data[1] = static_cast<std::uint8_t>(i);
    odrive::EncoderEstimates e;
    odrive::decode_encoder_estimates(enc, e);
    g_sink = g_sink + static_cast<std::uint32_t>(e.pos_turns);
  });

  LoopbackHub hub;
  LoopbackBus<64> a(hub), b(hub);
  bench("Loopback send + receive (1 frame)", [&](int i) {
    cmd_frame.data[0] = static_cast<std::uint8_t>(i);
    a.send(cmd_frame);
    CanFrame f;
    b.receive(f, 0);
    g_sink = g_sink + f.data[0];
  });
  MitDriverConfig dc;
  dc.motor_id = 1;
  MitJointDriver drv(a, dc);
  bench("MitJointDriver command + on_frame(reply)", [&](int i) {
    c.tau_ff = static_cast<float>(i & 63) * 0.01f;
    drv.command(c);
    CanFrame f;
    b.receive(f, 0);
    drv.on_frame(rep_frame);
    g_sink = g_sink + drv.state().replies;
  });
  // Feedback limits configured: every plausibility check runs on every joint (as on the robot).
  Supervisor<12> sup(12);
  JointObservation obs[12];
  JointAction act[12];
  JointFeedbackLimits limits[12];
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
  bench("Supervisor step, 12 joints, feedback checked", [&](int) {
    sup.step(obs, act);
    g_sink = g_sink + static_cast<std::uint32_t>(act[0]);
  });
  std::printf("\n(sink %u)\n", static_cast<unsigned>(g_sink));
  return 0;
}
