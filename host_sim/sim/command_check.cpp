#include "host_sim/sim/command_check.h"

#include <cmath>
#include <cstdio>

#include "hal/mit/mit_codec.h"

namespace hqpctl::sim {
namespace {

bool within(float v, float lo, float hi) { return v >= lo && v <= hi; }

}  // namespace

void CommandMonitor::flag(long long cycle, int joint, const char* what, double value) {
  if (stats_.first_bad_cycle >= 0) return;
  stats_.first_bad_cycle = cycle;
  char buf[128];
  std::snprintf(buf, sizeof(buf), "cycle %lld, joint %d: %s = %.6g", cycle, joint, what, value);
  stats_.first_bad = buf;
}

void CommandMonitor::check(const hal::CanFrame& f, long long cycle) {
  if (f.extended() || f.error() || f.id < first_motor_id_ || f.id >= first_motor_id_ + limits_.size()) return;
  const int j = static_cast<int>(f.id - first_motor_id_);
  const JointCommandLimits& lim = limits_[static_cast<std::size_t>(j)];
  hal::JointCommand c;
  switch (hal::decode_mit_command(lim.drive, f, c)) {
    case hal::MitDecodeStatus::kOk:
      break;
    case hal::MitDecodeStatus::kSpecial:
      ++stats_.specials;
      return;
    default:
      ++stats_.malformed;
      return;
  }
  ++stats_.commands;
  const float fields[5] = {c.q_des, c.qd_des, c.kp, c.kd, c.tau_ff};
  const char* names[5] = {"q_des", "qd_des", "kp", "kd", "tau_ff"};
  for (int i = 0; i < 5; ++i) {
    if (!std::isfinite(fields[i])) {
      ++stats_.non_finite;
      flag(cycle, j, names[i], static_cast<double>(fields[i]));
      return;
    }
  }
  const hal::MitLimits& d = lim.drive;
  const char* bad = nullptr;
  double value = 0.0;
  auto require = [&](bool ok, const char* what, float v) {
    if (!ok && !bad) {
      bad = what;
      value = static_cast<double>(v);
    }
  };
  require(within(c.q_des, d.p_min, d.p_max), "q_des (drive range)", c.q_des);
  require(within(c.qd_des, d.v_min, d.v_max), "qd_des (drive range)", c.qd_des);
  require(within(c.kp, d.kp_min, d.kp_max), "kp (drive range)", c.kp);
  require(within(c.kd, d.kd_min, d.kd_max), "kd (drive range)", c.kd);
  require(within(c.tau_ff, d.t_min, d.t_max), "tau_ff (drive range)", c.tau_ff);
  require(std::fabs(static_cast<double>(c.tau_ff)) <= lim.tau_max + 1e-6, "|tau_ff| (joint torque limit)", c.tau_ff);
  const double q = static_cast<double>(c.q_des);
  require(c.kp <= 0.0f || (q >= lim.q_min && q <= lim.q_max), "q_des with kp > 0 (joint range)", c.q_des);
  if (bad) {
    ++stats_.over_limit;
    flag(cycle, j, bad, value);
  }
  const hal::MitCommandCodes k = hal::unpack_mit_command_codes(f);
  const bool at_end = k.p == 0 || k.p == 0xFFFF || k.v == 0 || k.v == 0xFFF || k.kp == 0xFFF || k.kd == 0xFFF ||
                      k.t == 0 || k.t == 0xFFF;
  if (at_end) ++stats_.saturated;
}

}  // namespace hqpctl::sim
