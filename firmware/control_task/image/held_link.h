#pragma once
// Run mode "held": the other end of the bus is a robot held still in the stand keyframe. Every
// frame the controller sends to a drive is answered in the next period with that drive's
// reply at the keyframe angle (encoded by hal/mit as a drive would), and the IMU set says the
// base rests at the stand height, level. Self-contained (no host data): the whole-body
// controller runs on the target from the first periods on. Passes when the loop reaches
// running with the controller, keeps running to the end without a fault or an overrun, and
// (with budget=) no step exceeds the budget.
#include <cstdint>

#include "firmware/control_task/image/image_args.h"
#include "firmware/control_task/image/step_stats.h"
#include "firmware/control_task/image/system.h"

namespace hqpctl::firmware::image {

class HeldRobotLink final : public Link {
 public:
  bool begin(const ImageArgs& args);
  void before_step(std::uint32_t step) override;
  void kick_tx() override;
  void after_step(std::uint32_t step, const StepProfile& profile) override;
  bool service() override;
  int finish() override;

 private:
  ImageArgs args_{};
  StepStats stats_;
  OutcomeRing outcomes_;
  std::uint32_t reply_pending_ = 0;  // bit j: drive j got a frame this period
  std::uint32_t imu_counter_ = 0;
  std::uint32_t checked_ = 0;
  RunVerdict verdict_;
  volatile bool done_ = false;
};

}  // namespace hqpctl::firmware::image
