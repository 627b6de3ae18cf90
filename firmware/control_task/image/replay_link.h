#pragma once
// Run mode "replay": the other end of the bus is a recording of a host run of hqp_sim
// (firmware/replay/replay_format.h). In the tick of step k the recorded frames the host's
// controller received in cycle k go into the CAN receive ring (as the peripheral's receive
// interrupt would put them), and the operator mode of cycle k is set; whatever the step queues
// for transmission is taken as sent. The idle context compares it with what the host sent in
// cycle k (frame_compare.h: bit-equal, or each setpoint field within tolerance=codes), and the
// loop's phase and fault bits with the host's; it reads the recording two cycles ahead
// (two slots), so reading it never costs the control period anything but idle time.
//
// Verdict: every compared cycle within tolerance (or all but at most allow_beyond= cycles), the
// same phases and faults, no tick missed (the deadline: zero overruns), no step over budget=.
// With slow=N slow_from=S (the test knob) and expect_overrun_stop=1 it checks the overrun path
// instead (control_task.h): the first late step is >= S, the stop comes at the
// overrun_limit-th consecutive late step, the next step sends damping (kp 0, tau 0,
// kd = damping_kd) to every drive with kLoopFaultOverrun latched, and the loop is disabled
// exactly K + R steps later (supervision's bounds).
#include <cstdint>

#include "firmware/control_task/image/image_args.h"
#include "firmware/control_task/image/step_stats.h"
#include "firmware/control_task/image/system.h"
#include "firmware/replay/frame_compare.h"
#include "firmware/replay/replay_format.h"

namespace hqpctl::firmware::image {

class ReplayLink final : public Link {
 public:
  // 0, or the ImageExit why the recording cannot be replayed.
  int begin(const ImageArgs& args);
  void before_step(std::uint32_t step) override;
  void kick_tx() override;
  void after_step(std::uint32_t step, const StepProfile& profile) override;
  bool service() override;
  int finish() override;

 private:
  static constexpr std::uint32_t kMaxReceived = quadruped::kRxRingFrames;
  static constexpr std::uint32_t kMaxSent = quadruped::kTxRingFrames;
  struct Slot {
    volatile std::int32_t cycle = -1;  // the recording cycle staged here
    replay::CycleHeader head{};
    hal::CanFrame received[kMaxReceived];
    hal::CanFrame expected[kMaxSent];
    hal::CanFrame sent[kMaxSent];
    std::uint32_t n_sent = 0;
    bool sent_overflow = false;
  };

  bool stage(std::uint32_t cycle);
  void check(std::uint32_t step);
  void check_comparison(std::uint32_t step, const Slot& s);
  void check_overrun_path(std::uint32_t step, const Slot& s, const StepOutcome& o);
  int overrun_verdict() const;
  void print_summary() const;

  ImageArgs args_{};
  replay::Header header_{};
  int file_ = -1;
  std::uint32_t cycles_ = 0;  // cycles replayed (the recording's, or steps=)
  Slot slots_[2];
  Slot* current_ = nullptr;
  StepStats stats_;
  OutcomeRing outcomes_;
  std::uint32_t checked_ = 0;
  std::uint32_t late_feeds_ = 0;
  bool read_error_ = false;
  volatile bool done_ = false;
  // comparison
  std::uint32_t compared_ = 0, equal_ = 0, within_ = 0, beyond_ = 0;
  std::int64_t first_beyond_ = -1;
  replay::CycleDiff first_diff_{};
  hal::MitCommandCodes max_abs_{};
  std::int64_t first_phase_diff_ = -1;
  StepOutcome phase_got_{};
  replay::CycleHeader phase_want_{};
  // overrun path (expect_overrun_stop)
  std::int64_t first_late_ = -1;
  std::int64_t stop_checked_ = -1;  // the step after the stop, checked
  bool stop_step_ok_ = false;
  std::int64_t first_disabled_ = -1;
};

}  // namespace hqpctl::firmware::image
