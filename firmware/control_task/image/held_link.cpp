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
    if (!f.extended() && f.id >= 1 && f.id <= static_cast<std::uint32_t>(kNumJoints))
      reply_pending_ |= 1u << (f.id - 1);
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
    verdict_.observe(k, outcomes_.get(k));
  }
  return !(done_ && checked_ >= args_.steps);
}

int HeldRobotLink::finish() {
  stats_.close();
  stats_.print();
  Console out;
  out.text("held robot: running from step ")
      .integer(verdict_.first_running)
      .text(", first step not running cleanly ")
      .integer(verdict_.first_bad);
  if (verdict_.first_bad >= 0) out.text(" (faults ").hex(verdict_.bad_faults).text(")");
  out.newline();
  const ControlTask<Scalar>& t = system().task;
  if (verdict_.first_running < 0 || verdict_.first_bad >= 0) return static_cast<int>(ImageExit::kNotRunning);
  if (t.missed_ticks() != 0) return static_cast<int>(ImageExit::kOverrun);
  if (stats_.lost() != 0) return static_cast<int>(ImageExit::kFellBehind);
  if (args_.budget != 0 && stats_.max_total() > args_.budget) return static_cast<int>(ImageExit::kOverBudget);
  out.text("held robot: pass").newline();
  return 0;
}

}  // namespace hqpctl::firmware::image
