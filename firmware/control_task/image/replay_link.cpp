#include "firmware/control_task/image/replay_link.h"

#include <cmath>

#include "firmware/control_task/image/exit_codes.h"
#include "firmware/control_task/mps2.h"
#include "firmware/target/console.h"
#include "firmware/target/semihosting.h"
#include "hal/mit/mit_codec.h"

namespace hqpctl::firmware::image {
namespace {

std::uint8_t g_bytes[(quadruped::kRxRingFrames + quadruped::kTxRingFrames) * replay::kFrameBytes];

bool read_exact(int file, void* buf, unsigned long n) {
  return n == 0 || semihost_read(file, buf, n) == static_cast<long>(n);
}

// Joint of a command frame's id (quadruped_config.h: motor id = joint + 1), or -1.
int joint_of(std::uint32_t id) {
  return id >= 1 && id <= static_cast<std::uint32_t>(kNumJoints) ? static_cast<int>(id) - 1 : -1;
}

// The codes of the damping command of joint j (what hal::apply_action sends on kDamp).
hal::MitCommandCodes damping_codes(int j, float damping_kd) {
  const hal::MitLimits l = quadruped::driver_config(j).limits;
  hal::MitCommandCodes c;
  c.kp = static_cast<std::uint16_t>(hal::mit_float_to_uint(0.0f, l.kp_min, l.kp_max, 12));
  c.kd = static_cast<std::uint16_t>(hal::mit_float_to_uint(damping_kd, l.kd_min, l.kd_max, 12));
  c.t = static_cast<std::uint16_t>(hal::mit_float_to_uint(0.0f, l.t_min, l.t_max, 12));
  return c;
}

}  // namespace

int ReplayLink::begin(const ImageArgs& args) {
  args_ = args;
  file_ = semihost_open(args.file);
  Console out;
  std::uint8_t h[replay::kHeaderBytes];
  if (file_ < 0 || !read_exact(file_, h, sizeof(h)) || replay::decode_header(h, header_) != replay::HeaderStatus::kOk) {
    out.text("replay: cannot read a recording from ").text(args.file).newline();
    return static_cast<int>(ImageExit::kBadRecording);
  }
  out.text("replay: ")
      .text(header_.scenario)
      .text(", ")
      .unsigned_integer(header_.cycles)
      .text(" cycles, recorded with a ")
      .unsigned_integer(header_.scalar_bits)
      .text("-bit controller, seed ")
      .unsigned_integer(header_.seed)
      .newline();
  // The same configuration, or the comparison would test nothing but the difference.
  if (header_.stand_height_m != quadruped::kStandHeight || header_.period_s != quadruped::Robot::kTimestep) {
    out.text("replay: recorded with stand height ")
        .scalar(header_.stand_height_m, 17)
        .text(", period ")
        .scalar(header_.period_s, 17)
        .text(": the image is configured with ")
        .scalar(quadruped::kStandHeight, 17)
        .text(", ")
        .scalar(quadruped::Robot::kTimestep, 17)
        .newline();
    return static_cast<int>(ImageExit::kBadRecording);
  }
  cycles_ = header_.cycles;
  if (args.steps != 0 && args.steps < cycles_) cycles_ = args.steps;
  if (cycles_ == 0 || !stats_.open(args.profile)) return static_cast<int>(ImageExit::kBadRecording);
  if (!stage(0) || (cycles_ > 1 && !stage(1))) return static_cast<int>(ImageExit::kBadRecording);
  return 0;
}

bool ReplayLink::stage(std::uint32_t cycle) {
  Slot& s = slots_[cycle % 2];
  s.cycle = -1;
  std::uint8_t h[replay::kCycleHeaderBytes];
  if (!read_exact(file_, h, sizeof(h))) return false;
  s.head = replay::decode_cycle_header(h);
  if (s.head.received > kMaxReceived || s.head.sent > kMaxSent) {
    Console()
        .text("replay: cycle ")
        .unsigned_integer(cycle)
        .text(" has ")
        .unsigned_integer(s.head.received)
        .text(" received / ")
        .unsigned_integer(s.head.sent)
        .text(" sent frames: more than the rings hold")
        .newline();
    return false;
  }
  const unsigned long n = static_cast<unsigned long>(s.head.received + s.head.sent) * replay::kFrameBytes;
  if (!read_exact(file_, g_bytes, n)) return false;
  for (std::uint32_t i = 0; i < s.head.received; ++i)
    s.received[i] = replay::decode_frame(g_bytes + i * replay::kFrameBytes);
  for (std::uint32_t i = 0; i < s.head.sent; ++i) {
    s.expected[i] = replay::decode_frame(g_bytes + (s.head.received + i) * replay::kFrameBytes);
  }
  s.n_sent = 0;
  s.sent_overflow = false;
  s.cycle = static_cast<std::int32_t>(cycle);
  return true;
}

void ReplayLink::before_step(std::uint32_t step) {
  Slot& s = slots_[step % 2];
  current_ = &s;
  if (s.cycle != static_cast<std::int32_t>(step)) {  // the idle context did not stage it in time
    ++late_feeds_;
    return;
  }
  for (std::uint32_t i = 0; i < s.head.received; ++i) system().bus.isr_on_receive(s.received[i]);
  system().task.set_mode(static_cast<Mode>(s.head.mode));
  if (args_.slow != 0 && step >= args_.slow_from) system().controller.set_extra_instructions(args_.slow);
}

void ReplayLink::kick_tx() {
  hal::CanFrame f;
  while (system().bus.isr_next_tx(f)) {
    if (current_ == nullptr) continue;
    if (current_->n_sent < kMaxSent) {
      current_->sent[current_->n_sent++] = f;
    } else {
      current_->sent_overflow = true;
    }
  }
}

void ReplayLink::after_step(std::uint32_t step, const StepProfile&) {
  outcomes_.put(step, system().loop.report());
  if (step + 1 >= cycles_) {
    mps2::Timer::stop();
    done_ = true;
  }
}

bool ReplayLink::service() {
  while (checked_ < system().task.steps()) {
    const std::uint32_t k = checked_++;
    check(k);
    if (k + 2 < cycles_ && !read_error_ && !stage(k + 2)) read_error_ = true;
  }
  return !(done_ && checked_ >= cycles_);
}

void ReplayLink::check(std::uint32_t step) {
  StepProfile p;
  stats_.add(step, &p);
  const Slot& s = slots_[step % 2];
  if (s.cycle != static_cast<std::int32_t>(step)) return;  // counted as a late feed
  const StepOutcome o = outcomes_.get(step);
  if (p.late && first_late_ < 0) first_late_ = step;
  const bool knob_active = args_.slow != 0 && step >= args_.slow_from;
  if (!knob_active) {
    check_comparison(step, s);
    if (first_phase_diff_ < 0 && (static_cast<std::uint8_t>(o.phase) != s.head.phase || o.faults != s.head.faults)) {
      first_phase_diff_ = step;
      phase_got_ = o;
      phase_want_ = s.head;
    }
  }
  if (args_.expect_overrun_stop) check_overrun_path(step, s, o);
}

void ReplayLink::check_comparison(std::uint32_t step, const Slot& s) {
  ++compared_;
  replay::CycleDiff d = replay::compare_sent_frames(s.sent, s.n_sent, s.expected, s.head.sent, args_.tolerance);
  if (s.sent_overflow && d.status < replay::CompareStatus::kCountDiffers)
    d.status = replay::CompareStatus::kCountDiffers;
  if (d.max_abs.p > max_abs_.p) max_abs_.p = d.max_abs.p;
  if (d.max_abs.v > max_abs_.v) max_abs_.v = d.max_abs.v;
  if (d.max_abs.kp > max_abs_.kp) max_abs_.kp = d.max_abs.kp;
  if (d.max_abs.kd > max_abs_.kd) max_abs_.kd = d.max_abs.kd;
  if (d.max_abs.t > max_abs_.t) max_abs_.t = d.max_abs.t;
  if (d.status == replay::CompareStatus::kEqual) {
    ++equal_;
  } else if (d.status == replay::CompareStatus::kWithinTolerance) {
    ++within_;
  } else {
    ++beyond_;
    if (first_beyond_ < 0) {
      first_beyond_ = step;
      first_diff_ = d;
    }
  }
}

void ReplayLink::check_overrun_path(std::uint32_t step, const Slot& s, const StepOutcome& o) {
  const std::int64_t stop = system().task.overrun_stop_step();
  if (stop >= 0 && static_cast<std::int64_t>(step) == stop + 1) {
    // The step after the stop: damping to every drive, the overrun bit latched.
    const float kd = static_cast<float>(quadruped::loop_options<Scalar>().damping_kd);
    bool ok = o.phase == LoopPhase::damping && (o.faults & kLoopFaultOverrun) != 0u &&
              s.n_sent == static_cast<std::uint32_t>(kNumJoints);
    for (std::uint32_t i = 0; ok && i < s.n_sent; ++i) {
      const int j = joint_of(s.sent[i].id);
      if (j < 0 || hal::classify_mit_frame(s.sent[i]) != hal::MitFrameKind::kCommand) {
        ok = false;
        break;
      }
      const hal::MitCommandCodes got = hal::unpack_mit_command_codes(s.sent[i]);
      const hal::MitCommandCodes want = damping_codes(j, kd);
      ok = got.kp == want.kp && got.kd == want.kd && got.t == want.t;
    }
    stop_checked_ = step;
    stop_step_ok_ = ok;
  }
  if (first_disabled_ < 0 && stop >= 0 && o.phase == LoopPhase::disabled) first_disabled_ = step;
}

int ReplayLink::overrun_verdict() const {
  const ControlTask<Scalar>& t = system().task;
  const std::int64_t stop = t.overrun_stop_step();
  const hal::SupervisorOptions sup = quadruped::loop_options<Scalar>().supervision;
  const std::int64_t limit = static_cast<std::int64_t>(t.options().overrun_limit);
  const std::int64_t disabled_at = stop + 1 + static_cast<std::int64_t>(sup.damping_cycles + sup.disable_repeats);
  Console out;
  out.text("overrun path: first late step ")
      .integer(first_late_)
      .text(", stop at step ")
      .integer(stop)
      .text(" (expected ")
      .integer(first_late_ + limit - 1)
      .text("), damping to every drive at step ")
      .integer(stop_checked_)
      .text(stop_step_ok_ ? ": yes" : ": NO")
      .text(", disabled from step ")
      .integer(first_disabled_)
      .text(" (expected ")
      .integer(disabled_at)
      .text(")")
      .newline();
  const bool ok = first_late_ >= static_cast<std::int64_t>(args_.slow_from) && stop == first_late_ + limit - 1 &&
                  stop_checked_ == stop + 1 && stop_step_ok_ && first_disabled_ == disabled_at;
  return ok ? 0 : static_cast<int>(ImageExit::kOverrunPath);
}

int ReplayLink::finish() {
  stats_.close();
  if (file_ >= 0) semihost_close(file_);
  stats_.print();
  print_summary();
  const ControlTask<Scalar>& t = system().task;
  if (read_error_) return static_cast<int>(ImageExit::kBadRecording);
  if (late_feeds_ != 0 || stats_.lost() != 0) return static_cast<int>(ImageExit::kFellBehind);
  if (beyond_ > args_.allow_beyond || first_phase_diff_ >= 0) return static_cast<int>(ImageExit::kMismatch);
  if (args_.expect_overrun_stop) return overrun_verdict();
  if (t.missed_ticks() != 0) return static_cast<int>(ImageExit::kOverrun);
  if (args_.budget != 0 && stats_.max_total() > args_.budget) {
    Console()
        .text("replay: max step ")
        .unsigned_integer(stats_.max_total())
        .text(" instructions > budget ")
        .unsigned_integer(args_.budget)
        .newline();
    return static_cast<int>(ImageExit::kOverBudget);
  }
  Console().text("replay: pass").newline();
  return 0;
}

void ReplayLink::print_summary() const {
  Console out;
  out.text("replay: ")
      .unsigned_integer(compared_)
      .text(" cycles compared: ")
      .unsigned_integer(equal_)
      .text(" bit-equal, ")
      .unsigned_integer(within_)
      .text(" within tolerance, ")
      .unsigned_integer(beyond_)
      .text(" beyond (allowed ")
      .unsigned_integer(args_.allow_beyond)
      .text("); late feeds ")
      .unsigned_integer(late_feeds_)
      .newline();
  out.text("largest |difference| in codes: q_des ")
      .unsigned_integer(max_abs_.p)
      .text(", qd_des ")
      .unsigned_integer(max_abs_.v)
      .text(", kp ")
      .unsigned_integer(max_abs_.kp)
      .text(", kd ")
      .unsigned_integer(max_abs_.kd)
      .text(", tau_ff ")
      .unsigned_integer(max_abs_.t)
      .text(" (tolerance ")
      .unsigned_integer(args_.tolerance.p)
      .text("/")
      .unsigned_integer(args_.tolerance.v)
      .text("/")
      .unsigned_integer(args_.tolerance.kp)
      .text("/")
      .unsigned_integer(args_.tolerance.kd)
      .text("/")
      .unsigned_integer(args_.tolerance.t)
      .text(")")
      .newline();
  if (first_beyond_ >= 0) {
    out.text("first difference beyond tolerance: cycle ")
        .integer(first_beyond_)
        .text(", frame ")
        .integer(first_diff_.frame)
        .text(" (id ")
        .hex(first_diff_.id)
        .text(", joint ")
        .integer(joint_of(first_diff_.id))
        .text("): ")
        .text(replay::to_string(first_diff_.status))
        .text(", field ")
        .text(replay::to_string(first_diff_.field))
        .text(", ")
        .integer(first_diff_.code_diff)
        .text(" codes")
        .newline();
  }
  if (first_phase_diff_ >= 0) {
    out.text("first phase/fault difference: cycle ")
        .integer(first_phase_diff_)
        .text(": phase ")
        .unsigned_integer(static_cast<unsigned>(phase_got_.phase))
        .text(" faults ")
        .hex(phase_got_.faults)
        .text(", host phase ")
        .unsigned_integer(phase_want_.phase)
        .text(" faults ")
        .hex(phase_want_.faults)
        .newline();
  }
}

}  // namespace hqpctl::firmware::image
