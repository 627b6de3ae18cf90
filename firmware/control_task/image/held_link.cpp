#include "firmware/control_task/image/held_link.h"

#include "firmware/control_task/image/exit_codes.h"
#include "firmware/control_task/mps2.h"
#include "firmware/target/console.h"
#include "hal/mit/mit_codec.h"

namespace hqpctl::firmware::image {

bool HeldRobotLink::begin(const ImageArgs& args) {
  args_ = args;
  if (args_.steps == 0) args_.steps = 300;
  return stats_.open(args.profile);
}

void HeldRobotLink::before_step(std::uint32_t) {
  Bus& bus = system().bus;
  for (int j = 0; j < kNumJoints; ++j) {
    if ((reply_pending_ & (1u << j)) == 0u) continue;
    hal::MitReply r;
    r.motor_id = quadruped::motor_id(j);
    r.q = static_cast<float>(quadruped::Robot::kKey_stand[7 + j]);
    hal::CanFrame f;
    if (hal::encode_mit_reply(quadruped::driver_config(j).limits, quadruped::kReplyCanId, r, false, f) ==
        hal::MitEncodeStatus::kOk) {
      bus.isr_on_receive(f);
    }
  }
  reply_pending_ = 0;
  BaseMeasurement<Scalar> b;
  b.position = {Scalar(0), Scalar(0), static_cast<Scalar>(quadruped::kStandHeight)};
  hal::CanFrame imu[kImuFrames];
  encode_imu(b, imu_counter_++, kDefaultImuBaseId, imu);
  for (const hal::CanFrame& f : imu) bus.isr_on_receive(f);
}

void HeldRobotLink::kick_tx() {
  hal::CanFrame f;
  while (system().bus.isr_next_tx(f)) {
    if (!f.extended() && f.id >= 1 && f.id <= static_cast<std::uint32_t>(kNumJoints)) reply_pending_ |= 1u << (f.id - 1);
  }
}

void HeldRobotLink::after_step(std::uint32_t step, const StepProfile&) {
  outcomes_.put(step, system().loop.report());
  if (step + 1 >= args_.steps) {
    mps2::Timer::stop();
    done_ = true;
  }
}

bool HeldRobotLink::service() {
  const std::uint32_t done = system().task.steps();
  while (checked_ < done) {
    const std::uint32_t k = checked_++;
    stats_.add(k);
    const StepOutcome o = outcomes_.get(k);
    const bool running = o.phase == LoopPhase::running && o.controller_status == ControllerStatus::ok;
    if (first_running_ < 0 && running) first_running_ = k;
    if (first_running_ >= 0 && first_bad_ < 0 && (!running || o.faults != 0)) {
      first_bad_ = k;
      bad_faults_ = o.faults;
    }
  }
  return !(done_ && checked_ >= args_.steps);
}

int HeldRobotLink::finish() {
  stats_.close();
  stats_.print();
  Console out;
  out.text("held robot: running from step ").integer(first_running_).text(", first step not running cleanly ")
      .integer(first_bad_);
  if (first_bad_ >= 0) out.text(" (faults ").hex(bad_faults_).text(")");
  out.newline();
  const ControlTask<Scalar>& t = system().task;
  if (first_running_ < 0 || first_bad_ >= 0) return static_cast<int>(ImageExit::kNotRunning);
  if (t.missed_ticks() != 0) return static_cast<int>(ImageExit::kOverrun);
  if (stats_.lost() != 0) return static_cast<int>(ImageExit::kFellBehind);
  if (args_.budget != 0 && stats_.max_total() > args_.budget) return static_cast<int>(ImageExit::kOverBudget);
  out.text("held robot: pass").newline();
  return 0;
}

}  // namespace hqpctl::firmware::image
