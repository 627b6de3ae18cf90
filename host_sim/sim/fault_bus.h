#pragma once
// A faulty CAN bus between the two sides of the simulation: it wraps the controller's and the
// robot side's ends of a SimBuses pair and applies the --fault specs (fault_spec.h) to every
// frame that crosses, in both directions. Host only (heap: vectors, reused per frame).
//
//   FaultBus wire(*buses.controller, *buses.robot, faults, options);
//   LockstepControllerBus lbus(wire.controller_end(), ...);   // the controller's bus
//   robot.serve_cycle(wire.robot_end(), ...);                // the robot side's bus
//   per cycle k, before the control step: wire.begin_cycle(k)
//
// What is modelled (README "Fault injection" has the table and the reasons):
// - Every node (controller, each drive, the IMU stand-in) has ISO 11898 fault-confinement
//   counters: a transmission the receiver's CRC rejects costs the sender +8 TEC and is
//   retransmitted at once, a successful one -1; the receiver's REC +1 / -1. TEC or REC >= 96:
//   error warning, >= 128: error passive, TEC > 255: bus-off (the node neither sends nor
//   receives). The controller's state() reports its node's state: supervision sees bus-off.
// - Faults act in the order given, each with its own random stream (seed, index): adding a
//   fault does not change the draws of another, and the same seed gives the same frames.
// - The lockstep frames (SYNC, STEP_DONE) are the simulation's clock, not bus traffic: no fault
//   touches them (on a robot the 1 kHz timer is the clock).
// - No bus timing: a retransmission arrives within the same cycle, and a flood costs the
//   controller read budget (at most max_frames_per_cycle per cycle), not arbitration time.
// - A drive that is bus-off neither answers nor hears its commands (it keeps its last setpoint).
#include <cstdint>
#include <deque>
#include <random>
#include <vector>

#include "hal/can/can_bus.h"
#include "hal/mit/mit_limits.h"
#include "host_sim/sim/command_check.h"
#include "host_sim/sim/fault_spec.h"

namespace hqpctl::sim {

struct FaultBusOptions {
  double dt = 1e-3;  // s per cycle (fault times -> cycles)
  std::uint64_t seed = 1;
  std::uint32_t first_motor_id = 1;
  std::uint32_t reply_can_id = 0;  // MIT master id
  std::uint32_t imu_base_id = 0x090;
  int imu_frames = 7;
  std::vector<hal::MitLimits> joint_limits;        // per joint (spoof re-encodes with them)
  std::vector<JointCommandLimits> command_limits;  // per joint, for the command check
};

struct FaultActivity {
  long long acted = 0;         // frames acted on (flood: frames sent; busoff: cycles)
  long long first_cycle = -1;  // first cycle the fault acted
};

struct BusFaultStats {
  long long dropped = 0;              // drop
  long long delayed = 0;              // delay (held, released later)
  long long duplicated = 0;           // duplicate (extra copies)
  long long altered = 0;              // wrongid, frozen, garbage
  long long spoofed = 0;              // spoof (extra replies)
  long long flood_frames = 0;         // flood
  long long crc_errors = 0;           // corrupt attempts the CRC caught (each one retransmitted)
  long long corrupted_delivered = 0;  // corrupt attempts the CRC let through
  long long lost_bus_off = 0;         // frames not sent or not received because a node was bus-off
  long long bus_off_events = 0;       // nodes that went bus-off through their TEC
  int max_controller_tec = 0;
  int max_controller_rec = 0;
};

// One frame a frame-level fault acted on (kept only with set_trace(true)).
struct FaultEvent {
  long long cycle = 0;
  int fault = 0;   // index into faults()
  int joint = -1;  // -1: not a drive's frame
  bool imu = false;
  FaultDirection dir = FaultDirection::reply;
  std::uint32_t id = 0;  // the frame's identifier
};

class FaultBus {
 public:
  FaultBus(hal::CanBus& controller_inner, hal::CanBus& robot_inner, std::vector<FaultSpec> faults,
           FaultBusOptions options);
  FaultBus(const FaultBus&) = delete;
  FaultBus& operator=(const FaultBus&) = delete;

  hal::CanBus& controller_end() { return controller_end_; }
  hal::CanBus& robot_end() { return robot_end_; }

  // Start of control cycle k (before the control step): releases delayed frames due now,
  // bus-off windows and recoveries, arms this cycle's flood.
  void begin_cycle(long long k);

  const std::vector<FaultSpec>& faults() const { return faults_; }
  const FaultActivity& activity(std::size_t i) const { return active_[i].activity; }
  long long first_fault_cycle() const;                          // -1: no fault acted yet
  long long acted_in_cycle() const { return acted_in_cycle_; }  // frames altered, lost or added this cycle
  const BusFaultStats& stats() const { return stats_; }
  const CommandCheckStats& commands() const { return monitor_.stats(); }
  // Records every frame-level action (drop, delay, duplicate, wrongid, frozen, garbage, spoof).
  void set_trace(bool on) { trace_on_ = on; }
  const std::vector<FaultEvent>& trace() const { return trace_; }
  hal::BusState controller_state() const;

 private:
  enum : int { kController = 0 };  // node index; drives 1..n, IMU n+1

  struct FrameInfo {
    FaultDirection dir = FaultDirection::reply;
    int joint = -1;  // drive the frame is from / to, -1 none
    bool imu = false;
    int sender = -1;    // node
    int receiver = -1;  // node that samples it for us (the controller, or the addressed drive)
  };
  struct Node {
    int tec = 0, rec = 0;
    bool off = false;           // bus-off through its TEC
    long long recover_at = -1;  // cycle it rejoins; -1 never
  };
  struct ActiveFault {
    FaultSpec spec;
    std::mt19937_64 rng;
    long long start = 0, end = -1;  // cycles [start, end); end -1: open
    FaultActivity activity;
    std::vector<hal::CanFrame> last;  // frozen: per joint, the reply repeated
    std::vector<bool> have_last;
    bool flood_due = false;
  };
  struct Held {
    long long release = 0;
    hal::CanFrame frame;
    FrameInfo info;
  };

  class End final : public hal::CanBus {
   public:
    End(FaultBus& wire, hal::CanBus& inner, bool controller) : wire_(wire), inner_(inner), controller_(controller) {}
    hal::TxStatus send(const hal::CanFrame& f) override;
    hal::RxStatus receive(hal::CanFrame& out, std::uint32_t timeout_us) override;
    hal::BusState state() const override;
    hal::BusCounters counters() const override { return inner_.counters(); }
    hal::CanBus& inner() { return inner_; }

   private:
    FaultBus& wire_;
    hal::CanBus& inner_;
    bool controller_;
  };

  hal::TxStatus from_controller(const hal::CanFrame& f);
  hal::TxStatus from_robot(const hal::CanFrame& f);
  FrameInfo classify(const hal::CanFrame& f, FaultDirection dir) const;
  bool matches(const ActiveFault& a, const FrameInfo& c) const;
  bool live(const ActiveFault& a) const;
  bool draw(ActiveFault& a);
  void note(ActiveFault& a);
  void apply_frame_faults(const FrameInfo& c);
  bool apply_one(ActiveFault& a, const FrameInfo& c, const hal::CanFrame& f, std::vector<hal::CanFrame>* out);
  enum class Transmission : int { delivered = 0, sender_off = 1, receiver_off = 2 };
  Transmission transmit(hal::CanFrame& f, const FrameInfo& c);
  hal::TxStatus deliver(const hal::CanFrame& f, const FrameInfo& c);
  void send_floods(std::uint32_t before_id);
  bool node_off(int node) const;
  int joint_node(int joint) const { return joint < 0 ? -1 : 1 + joint; }

  End controller_end_;
  End robot_end_;
  std::vector<ActiveFault> active_;
  std::vector<FaultSpec> faults_;
  FaultBusOptions opt_;
  std::vector<Node> nodes_;
  std::deque<Held> held_;
  std::vector<hal::CanFrame> work_, next_;
  CommandMonitor monitor_;
  BusFaultStats stats_;
  long long cycle_ = 0;
  long long acted_in_cycle_ = 0;
  std::uint32_t flood_counter_ = 0;
  bool trace_on_ = false;
  std::vector<FaultEvent> trace_;
};

}  // namespace hqpctl::sim
