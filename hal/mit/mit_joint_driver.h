#pragma once
// JointDriver for an MIT-mode drive (Mini Cheetah / CubeMars AK in MIT mode).
//
// Addressing: commands go to CAN id `motor_id`; replies come on `reply_can_id` (the master id,
// 0 by default, shared by all drives on the bus) with the motor id in byte 0. So a reply frame
// on reply_can_id whose byte 0 is another motor is kNotMine (that drive's driver takes it); a
// frame on reply_can_id that is too short to carry a motor id, or whose length is neither 6 nor
// 8, is kRejected by the first driver it is offered to and counted there.
// MIT drives do not report their mode: state().enabled is the mode we last requested, once a
// reply after that request arrived (drives answer every frame, the special ones included).
#include <cstdint>

#include "hal/can/can_bus.h"
#include "hal/joint/joint_driver.h"
#include "hal/mit/mit_codec.h"

namespace hqpctl::hal {

struct MitDriverConfig {
  std::uint8_t motor_id = 1;       // drive's CAN id (commands), also byte 0 of its replies
  std::uint32_t reply_can_id = 0;  // master id the drive replies on
  MitLimits limits{};
};

class MitJointDriver final : public JointDriver {
 public:
  MitJointDriver(CanBus& bus, const MitDriverConfig& config) : bus_(&bus), config_(config) {}

  TxStatus enable() override;
  TxStatus disable() override;
  TxStatus set_zero() override;
  CommandStatus command(const JointCommand& cmd) override;
  FrameMatch on_frame(const CanFrame& frame) override;
  const JointState& state() const override { return state_; }
  const JointDriverCounters& counters() const override { return counters_; }
  TxStatus last_tx_status() const override { return last_tx_; }
  const MitDriverConfig& config() const { return config_; }

 private:
  TxStatus send(const CanFrame& f);

  CanBus* bus_;
  MitDriverConfig config_;
  JointState state_{};
  JointDriverCounters counters_{};
  TxStatus last_tx_ = TxStatus::kOk;
  bool requested_enabled_ = false;
};

}  // namespace hqpctl::hal
