#pragma once
// A joint drive on a CAN bus, independent of its protocol (MIT mode, ODrive CAN Simple, ...).
//
// One control cycle with several drives on one bus reads top to bottom:
//   while (bus.receive(f, 0) == RxStatus::kOk) for (d : drives) if (d->on_frame(f) != kNotMine) break;
//   ... controller uses d->state() ...
//   d->command(cmd);   // or enable()/disable()/set_zero()
// The driver never reads the bus itself, so any number of drives share one bus and one read
// loop, and a simulated drive can sit on the other end of the same bus.
#include <cstdint>

#include "hal/can/can_frame.h"
#include "hal/can/can_status.h"
#include "hal/joint/joint_types.h"

namespace hqpctl::hal {

enum class FrameMatch : std::uint8_t {
  kNotMine = 0,   // not addressed to this driver: offer it to the next one
  kAccepted = 1,  // a valid reply: state() updated
  kRejected = 2,  // addressed to us but malformed: counted, state() unchanged
};

/// Outcome of JointDriver::command.
enum class CommandStatus : std::uint8_t {
  kSent = 0,       // frame queued as given
  kClamped = 1,    // frame queued with at least one field clamped to the drive's range
  kNonFinite = 2,  // a NaN/Inf field: nothing sent (the supervisor turns this into damping)
  kBusError = 3,   // the bus refused the frame (see last_tx_status())
  kBadConfig = 4,  // the driver's configuration is invalid (e.g. MIT limits): nothing sent
};

class JointDriver {
 public:
  virtual TxStatus enable() = 0;    // enter closed-loop / motor mode
  virtual TxStatus disable() = 0;   // leave it (drive goes limp)
  virtual TxStatus set_zero() = 0;  // current position becomes q = 0
  virtual CommandStatus command(const JointCommand& cmd) = 0;
  /// Offer a received frame; see FrameMatch.
  virtual FrameMatch on_frame(const CanFrame& frame) = 0;
  virtual const JointState& state() const = 0;
  virtual const JointDriverCounters& counters() const = 0;
  virtual TxStatus last_tx_status() const = 0;

 protected:
  JointDriver() = default;
  JointDriver(const JointDriver&) = default;
  JointDriver& operator=(const JointDriver&) = default;
  ~JointDriver() = default;
};

}  // namespace hqpctl::hal
