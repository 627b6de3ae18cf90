#include "hal/supervision/feedback_check.h"

#include <cmath>

namespace hqpctl::hal {
namespace {

bool margin_ok(float m) { return std::isfinite(m) && m >= 0.0f; }

void count(FeedbackCheckState& st, std::uint16_t bits) {
  for (int i = 0; i < kNumFeedbackChecks; ++i) {
    const bool failed = (bits & feedback_fault_bit(static_cast<FeedbackCheck>(i))) != 0;
    if (failed && st.counts[i] < UINT32_MAX) ++st.counts[i];
  }
}

// The checks that need the joint's limits; q, qd, tau are finite here.
std::uint16_t limit_checks(const FeedbackSample& s, const JointFeedbackLimits& l, const FeedbackCheckOptions& o,
                           const FeedbackCheckState& st) {
  std::uint16_t bits = kFaultNone;
  if (s.q < l.q_min - o.position_margin_rad || s.q > l.q_max + o.position_margin_rad) bits |= kFaultFeedbackRange;
  const float qd_allowed = l.qd_max * (1.0f + o.velocity_margin);
  if (std::fabs(s.qd) > qd_allowed) bits |= kFaultFeedbackVelocity;
  if (std::fabs(s.tau) > l.tau_max * (1.0f + o.torque_margin)) bits |= kFaultFeedbackTorque;
  if (st.has_reference) {
    const float periods = static_cast<float>(st.cycles_since_reference) + 1.0f;
    const float allowed = qd_allowed * o.period_s * periods + o.jump_margin_rad;
    if (std::fabs(s.q - st.q_reference) > allowed) bits |= kFaultFeedbackJump;
  }
  return bits;
}

// Stale (feedback_check.h): updates the run and says whether it is long enough, with a command
// that moved enough, to call the reply frozen. q, qd, tau are finite here.
bool stale_check(const FeedbackSample& s, const JointFeedbackLimits& l, const FeedbackCheckOptions& o,
                 FeedbackStaleState& st) {
  if (o.stale_cycles == 0 || !std::isfinite(s.tau_command)) {
    st.has_last = false;
    return false;
  }
  const float c = std::fmin(std::fmax(s.tau_command, -l.tau_max), l.tau_max);
  if (st.has_last && s.q == st.q && s.qd == st.qd && s.tau == st.tau) {
    if (st.repeats < UINT32_MAX) ++st.repeats;
    st.command_min = std::fmin(st.command_min, c);
    st.command_max = std::fmax(st.command_max, c);
  } else {
    st.has_last = true;
    st.q = s.q;
    st.qd = s.qd;
    st.tau = s.tau;
    st.repeats = 0;
    st.command_min = c;
    st.command_max = c;
  }
  return st.repeats + 1 >= o.stale_cycles && st.command_max - st.command_min > o.stale_command_fraction * l.tau_max;
}

}  // namespace

FeedbackLimitsStatus check_feedback_limits(const JointFeedbackLimits& l) {
  if (!std::isfinite(l.q_min) || !std::isfinite(l.q_max) || !std::isfinite(l.qd_max) || !std::isfinite(l.tau_max)) {
    return FeedbackLimitsStatus::kNonFinite;
  }
  if (!(l.q_min < l.q_max)) return FeedbackLimitsStatus::kEmptyRange;
  if (!(l.qd_max > 0.0f) || !(l.tau_max > 0.0f)) return FeedbackLimitsStatus::kNonPositive;
  return FeedbackLimitsStatus::kOk;
}

FeedbackOptionsStatus check_feedback_options(const FeedbackCheckOptions& o) {
  if (!std::isfinite(o.period_s) || !(o.period_s > 0.0f)) return FeedbackOptionsStatus::kBadPeriod;
  if (!margin_ok(o.position_margin_rad) || !margin_ok(o.jump_margin_rad) || !margin_ok(o.velocity_margin) ||
      !margin_ok(o.torque_margin) || !margin_ok(o.stale_command_fraction)) {
    return FeedbackOptionsStatus::kBadMargin;
  }
  if (o.max_replies_per_cycle == 0 || o.implausible_cycles == 0) return FeedbackOptionsStatus::kBadCount;
  return FeedbackOptionsStatus::kOk;
}

void reset_feedback_check(FeedbackCheckState& st) {
  st.has_reference = false;
  st.q_reference = 0.0f;
  st.cycles_since_reference = 0;
  st.run = 0;
  st.run_bits = kFaultNone;
  st.last_bits = kFaultNone;
  st.stale = FeedbackStaleState{};
}

bool check_feedback(const FeedbackSample& s, const JointFeedbackLimits* limits, const FeedbackCheckOptions& o,
                    FeedbackCheckState& st) {
  if (st.cycles_since_reference < UINT32_MAX) ++st.cycles_since_reference;
  if (s.replies == 0 && s.rejected_values == 0) return false;  // no feedback this cycle

  std::uint16_t bits = kFaultNone;
  if (s.replies > o.max_replies_per_cycle) bits |= kFaultFeedbackDuplicate;
  const bool finite = std::isfinite(s.q) && std::isfinite(s.qd) && std::isfinite(s.tau);
  if (!finite || s.rejected_values > 0) bits |= kFaultFeedbackNonFinite;
  // With only refused replies, q/qd/tau are the previous reply's: nothing new to judge.
  if (finite && s.replies > 0 && limits != nullptr) {
    bits |= limit_checks(s, *limits, o, st);
    if (stale_check(s, *limits, o, st.stale)) bits |= kFaultFeedbackStale;
  }

  st.last_bits = bits;
  if (bits == kFaultNone) {
    st.run = 0;
    st.run_bits = kFaultNone;
    st.q_reference = s.q;
    st.has_reference = true;
    st.cycles_since_reference = 0;
    return false;
  }
  count(st, bits);
  if (st.run < UINT32_MAX) ++st.run;
  st.run_bits = static_cast<std::uint16_t>(st.run_bits | bits);
  const std::uint32_t n = o.implausible_cycles > 0 ? o.implausible_cycles : 1u;
  return st.run >= n;
}

}  // namespace hqpctl::hal
