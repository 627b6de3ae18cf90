#pragma once
// Run mode "pil" (processor in the loop): the other end of the bus is the host's simulation
// (hqp_sim --controller-on qemu-m7|qemu-m4f) behind UART 0, CAN frames in SLCAN framing
// (hal/can/slcan.h), one line per frame. The closed loop runs in lockstep on simulated time
// with the lockstep frames (firmware/control_task/lockstep_frames.h; protocol: host_sim/sim/lockstep.h), the image in
// the controller's role (as the host's LockstepControllerBus plays it):
//
//   image step k: drain the receive ring (the robot side's replies and IMU set of cycle k-1),
//                 control step, commands into the transmit ring
//   idle context: the commands, then SYNC(k), SLCAN-encoded to the UART
//   host:         reads until SYNC(k), replies, IMU set, one physics period, STEP_DONE(k)
//   UART RX ISR:  SLCAN decode; replies and IMU frames into the receive ring (as a CAN
//                 peripheral's receive interrupt); STEP_DONE(k) arms step k+1
//   idle context: step k+1 starts (the timer interrupt, pended by software) once STEP_DONE(k)
//                 has come and step k has left the step context
//
// So the image steps once per STEP_DONE, whatever QEMU's or the host's speed: the run is
// deterministic. The CMSDK timer is not started (its interrupt is the step's trigger, pended by
// the link). Step 0 needs no STEP_DONE. The host ends the run with the SLCAN close command
// "C" (answered CR). Transmission happens in the idle context (the UART's TX interrupt), not
// inside the step, so the instructions per step are the control step's, as in the replay.
//
// Verdict (finish): 0 when the host closed the link, the loop reached running, no SLCAN
// error, no out-of-step STEP_DONE, no receive-ring overflow, no byte dropped for a full
// transmit ring, no lost profile; else kLink (or kNotRunning, kOverBudget with budget=).
#include <cstdint>

#include "firmware/control_task/image/image_args.h"
#include "firmware/control_task/image/step_stats.h"
#include "firmware/control_task/image/system.h"
#include "hal/can/slcan.h"
#include "hal/can/spsc_ring.h"

namespace hqpctl::firmware::image {

class SerialLink final : public Link {
 public:
  // 0, or the ImageExit why the run cannot start.
  int begin(const ImageArgs& args);
  void before_step(std::uint32_t step) override;
  void kick_tx() override;
  void after_step(std::uint32_t step, const StepProfile& profile) override;
  // Blocks (sleeping in WFI) until the host closes the link or the link breaks; false then.
  bool service() override;
  int finish() override;

  // UART 0 interrupts.
  void on_rx();
  void on_tx();

 private:
  // One cycle: the commands (12 x 22 characters) and SYNC (14), with room for a second cycle.
  static constexpr std::uint32_t kTxBytes = 1024;

  void send_cycle(std::uint32_t step);
  bool queue_frame(const hal::CanFrame& f);
  void start_tx();
  void account(std::uint32_t step);

  ImageArgs args_{};
  StepStats stats_;
  OutcomeRing outcomes_;
  hal::SlcanDecoder decoder_;
  hal::SpscRing<std::uint8_t, kTxBytes> tx_;
  volatile bool tx_busy_ = false;
  volatile bool step_armed_ = false;      // STEP_DONE of the last step came (or: step 0)
  volatile std::int64_t step_done_ = -1;  // last step that left after_step
  std::int64_t step_sent_ = -1;           // last step whose frames and SYNC are queued
  std::uint32_t next_step_ = 0;           // the step the next STEP_DONE arms
  volatile bool closed_ = false;          // the host's "C"
  volatile bool broken_ = false;          // out of step: the run ends
  volatile std::uint32_t out_of_step_ = 0;
  volatile std::uint32_t other_commands_ = 0;
  volatile std::uint32_t rx_dropped_ = 0;  // frames the receive ring refused
  std::uint32_t tx_dropped_ = 0;           // frames that did not fit the transmit bytes
  std::uint32_t checked_ = 0;
  RunVerdict verdict_;
};

}  // namespace hqpctl::firmware::image
