#pragma once
// The fw_control image's objects, all static (no heap): the MCU CAN bus (two SPSC rings), the 12
// MIT-mode drivers, the IMU receiver, the whole-body controller, the control loop and the
// timer-driven control task; plus the link that plays the other end of the bus (a held robot,
// a recording, or the serial link to the host's simulation). Target only.
#include <cstdint>
#include <utility>

#include "firmware/control_loop/can_imu.h"
#include "firmware/control_loop/control_loop.h"
#include "firmware/control_loop/wbc_stand_controller.h"
#include "firmware/control_task/control_task.h"
#include "firmware/control_task/quadruped_config.h"
#include "hal/can/mcu_can_bus.h"
#include "hal/mit/mit_joint_driver.h"

#ifndef HQPCTL_SCALAR
#error "HQPCTL_SCALAR (float or double) must be defined"
#endif

namespace hqpctl::firmware::image {

using Scalar = HQPCTL_SCALAR;
using Bus = hal::McuCanBus<quadruped::kRxRingFrames, quadruped::kTxRingFrames>;

// The other end of the bus, per run mode. Called from the tick (before_step), the step context
// (kick_tx: a frame was queued; after_step) and the idle loop (service). Never deleted.
class Link {
 public:
  virtual void before_step(std::uint32_t step) = 0;
  virtual void kick_tx() = 0;
  virtual void after_step(std::uint32_t step, const StepProfile& profile) = 0;
  // Idle context: everything that is not the control period's own work (reading the recording,
  // checking results). False once the run is over.
  virtual bool service() = 0;
  // Exit code of the run (after service() returned false).
  virtual int finish() = 0;

 protected:
  Link() = default;
  ~Link() = default;
};

// Test knob: extra instructions of busy work in every controller step while `extra` > 0 (a
// slowed build without a second build).
void spin_instructions(std::uint32_t n);

template <typename S>
class KnobController final : public Controller<S> {
 public:
  explicit KnobController(Controller<S>& inner) : inner_(inner) {}
  void set_extra_instructions(std::uint32_t n) { extra_ = n; }
  void start(const RobotState<S>& s) override { inner_.start(s); }
  void step(const RobotState<S>& s, Mode m, ControllerOutput<S>& out) override {
    if (extra_ != 0) spin_instructions(extra_);
    inner_.step(s, m, out);
  }
  const char* name() const override { return inner_.name(); }

 private:
  Controller<S>& inner_;
  volatile std::uint32_t extra_ = 0;
};

// One MIT-mode driver per joint on the bus (motor ids and drive ranges from quadruped_config.h).
struct Drivers {
  explicit Drivers(hal::CanBus& bus) : Drivers(bus, std::make_index_sequence<kNumJoints>()) {}
  hal::MitJointDriver d[kNumJoints];
  hal::JointDriver* ptr[kNumJoints];

 private:
  template <std::size_t... I>
  Drivers(hal::CanBus& bus, std::index_sequence<I...>)
      : d{hal::MitJointDriver(bus, quadruped::driver_config(static_cast<int>(I)))...}, ptr{&d[I]...} {}
};

struct System {
  System();
  Bus bus;
  Drivers drivers{bus};
  CanImuReceiver<Scalar> imu{kDefaultImuBaseId};
  WbcStandController<Scalar> wbc;
  KnobController<Scalar> controller;
  ControlLoop<Scalar> loop;
  ControlTask<Scalar> task;
};

System& system();
Link*& active_link();
// Executed instructions since reset (SysTick under -icount; see calibrate_clock()).
std::uint64_t instructions();
// Measures the emulator's -icount shift with a known loop; false without -icount (then the
// SysTick count follows the host's clock and means nothing).
bool calibrate_clock(unsigned* shift);

}  // namespace hqpctl::firmware::image
