#pragma once
// Plausibility of joint feedback: is what a drive reported this cycle something the joint can
// physically do? A drive that reports random positions, a second (spoofed) reply per cycle, or
// a value that is non-finite after unit conversion must not be trusted by the controller.
//
// Checks, each evaluated in every cycle that brought feedback (at least one accepted reply, or
// a reply the driver refused for its values):
//   range      q < q_min - position_margin  or  q > q_max + position_margin
//   jump       |q - q_ref| > qd_max (1 + velocity_margin) period (cycles + 1) + jump_margin
//              q_ref: the last plausible q, `cycles` steps ago (+1: the reply may have been
//              sampled up to one period apart from the cycle it is read in)
//   velocity   |qd| > qd_max (1 + velocity_margin)
//   torque     |tau| > tau_max (1 + torque_margin)
//   duplicate  more than max_replies_per_cycle accepted replies since the last cycle
//   non-finite q, qd or tau NaN/Inf, or the driver refused a reply for its decoded values
//   stale      q, qd and tau bit-identical in stale_cycles consecutive cycles with feedback
//              while the torque the command asks for (clamped to +-tau_max) spanned more than
//              stale_command_fraction tau_max: a frozen encoder or stuck drive firmware that
//              repeats its last reply. A working drive's torque reading follows its command
//              within its current loop's response (about a millisecond), so its reply changes.
//              A frozen drive under a steady command (standing still) is not detectable from
//              the replies: MIT replies carry no counter, and at rest a working drive's replies
//              are byte-identical too (noise below one position code).
// range, jump, velocity, torque and stale need the joint's limits (JointFeedbackLimits, from
// the robot's configuration); without them only duplicate and non-finite run.
//
// Policy: a cycle with feedback that fails any check is implausible; implausible_cycles (N)
// consecutive implausible cycles fault the joint (the supervisor then damps the robot in that
// same cycle). A plausible cycle resets the run; a cycle without feedback leaves it as it is
// (silence is the reply deadline's business). Only a plausible q becomes the jump reference, so
// one outlier costs one implausible cycle, not two.
#include <cstdint>

#include "hal/supervision/fault_bits.h"

namespace hqpctl::hal {

/// What one joint can physically report, in joint units. From configuration: the joint's range
/// from the robot's description, velocity and torque from its drive. Default-constructed it is
/// invalid (not configured).
struct JointFeedbackLimits {
  float q_min = 0.0f;    // rad
  float q_max = 0.0f;    // rad
  float qd_max = 0.0f;   // rad/s, |qd| the drive can reach
  float tau_max = 0.0f;  // N*m, |tau| the drive can produce
};

enum class FeedbackLimitsStatus : std::uint8_t {
  kOk = 0,
  kNonFinite = 1,    // a field is NaN/Inf
  kEmptyRange = 2,   // q_min >= q_max
  kNonPositive = 3,  // qd_max or tau_max <= 0
};
FeedbackLimitsStatus check_feedback_limits(const JointFeedbackLimits& l);

struct FeedbackCheckOptions {
  // Control period [s]: turns qd_max into a position change per cycle. The control loop sets
  // it from its own period.
  float period_s = 1e-3f;
  // 0.1 rad: the range comes from the model (MJCF joint range); real and simulated joints go a
  // little past it at the end stops (MuJoCo's limits are soft, hardware stops are compliant).
  float position_margin_rad = 0.1f;
  // 0.02 rad: quantisation (0.4 mrad for the MIT 16-bit position), encoder noise and the
  // difference between the moments two replies were sampled, beyond the period term.
  float jump_margin_rad = 0.02f;
  // 10 %: a drive's velocity estimate and current measurement overshoot their rated values
  // briefly (filtering, current ripple at saturation).
  float velocity_margin = 0.1f;
  float torque_margin = 0.1f;
  // MIT drives answer each command once; an ODrive's cyclic encoder message must be configured
  // at no more than the control rate for this to hold.
  std::uint32_t max_replies_per_cycle = 1;
  // N = 3: the same as the reply deadline, so a drive whose feedback is garbage is stopped as
  // fast as a silent one (3 ms at 1 kHz); 1 would stop the robot on a single late reply (which
  // arrives together with the next one: a duplicate) or one frame of encoder glitch. 0 is taken
  // as 1.
  std::uint32_t implausible_cycles = 3;
  // Stale: 20 cycles (20 ms at 1 kHz), twenty times a drive's current-loop response, and a
  // command span of 5 % of tau_max (0.9 N*m on an 18 N*m knee, about 100 torque codes of the
  // MIT reply): a working drive's reply cannot stay bit-identical through that. 0 turns the
  // check off. tau_max must be the drive's real torque limit: a drive saturating lower holds
  // its torque reading while the command moves above it.
  std::uint32_t stale_cycles = 20;
  float stale_command_fraction = 0.05f;
};

enum class FeedbackOptionsStatus : std::uint8_t {
  kOk = 0,
  kBadPeriod = 1,  // period_s not finite or <= 0
  kBadMargin = 2,  // a margin not finite or < 0
  kBadCount = 3,   // max_replies_per_cycle or implausible_cycles is 0
};
FeedbackOptionsStatus check_feedback_options(const FeedbackCheckOptions& o);

/// Index of each check (counters) and its fault bit.
enum class FeedbackCheck : std::uint8_t {
  kRange = 0,
  kJump = 1,
  kVelocity = 2,
  kTorque = 3,
  kDuplicate = 4,
  kNonFinite = 5,
  kStale = 6,
};
inline constexpr int kNumFeedbackChecks = 7;
constexpr std::uint16_t feedback_fault_bit(FeedbackCheck c) {
  return static_cast<std::uint16_t>(kFaultFeedbackRange << static_cast<unsigned>(c));
}

/// What one cycle brought from one drive.
struct FeedbackSample {
  std::uint32_t replies = 0;              // replies the driver accepted since the last cycle
  std::uint32_t rejected_values = 0;      // replies it refused for their decoded values
  float q = 0.0f, qd = 0.0f, tau = 0.0f;  // driver state after them (the last reply wins)
  // Torque the command in force asks for at that state, tau_ff + kp (q_des - q) + kd (qd_des - qd)
  // (observe() in supervised_action.h); NaN when unknown (the stale check then restarts).
  float tau_command = 0.0f;
};

/// The stale check's run: how long the reply has been repeating and what the command did.
struct FeedbackStaleState {
  bool has_last = false;
  float q = 0.0f, qd = 0.0f, tau = 0.0f;         // the reply being repeated
  std::uint32_t repeats = 0;                     // cycles with feedback identical to it, after the first
  float command_min = 0.0f, command_max = 0.0f;  // clamped tau_command over the run
};

/// Per-joint state of the checks.
struct FeedbackCheckState {
  bool has_reference = false;
  float q_reference = 0.0f;  // last plausible q
  std::uint32_t cycles_since_reference = 0;
  std::uint32_t run = 0;                          // consecutive implausible cycles with feedback
  std::uint16_t run_bits = kFaultNone;            // every check that failed during that run
  std::uint16_t last_bits = kFaultNone;           // checks failed in the last cycle with feedback
  std::uint32_t counts[kNumFeedbackChecks] = {};  // implausible cycles per check (saturating)
  FeedbackStaleState stale{};
};

/// Starts over (enabling): no reference, no run. Counters are kept.
void reset_feedback_check(FeedbackCheckState& st);

/// One cycle. limits == nullptr: only duplicate and non-finite. Returns true when this cycle
/// completes N consecutive implausible cycles (st.run_bits then says which checks failed).
bool check_feedback(const FeedbackSample& s, const JointFeedbackLimits* limits, const FeedbackCheckOptions& o,
                    FeedbackCheckState& st);

}  // namespace hqpctl::hal
