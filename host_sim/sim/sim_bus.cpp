#include "host_sim/sim/sim_bus.h"

#include "hal/can/loopback_bus.h"
#include "hal/linux/socketcan_bus.h"
#include "host_sim/sim/lockstep.h"

namespace hqpctl::sim {
namespace {

// Room for one cycle's traffic with a flood (fault_spec.h caps a flood at 200 frames per cycle)
// on top of the 20 frames of a cycle (12 replies + 7 IMU + STEP_DONE).
constexpr std::size_t kQueue = 256;

// Acceptance filters, so each end sees only its own traffic: kernel-side on SocketCAN, and the
// same table on the loopback ports (as an MCU's CAN peripheral filters in hardware), so a
// foreign frame is dropped or delivered alike on every bus.
// Controller: MIT replies (master id 0), the IMU stand-in's window 0x090-0x097, the IMU
// sensor's 0x0A0-0x0A3, STEP_DONE.
const hal::CanFilter kControllerFilters[] = {
    {0x000, 0x7FF, false}, {0x090, 0x7F8, false}, {0x0A0, 0x7FC, false}, {kStepDoneId, 0x7FF, false}};
// Robot side: commands to motor ids 1..15 and SYNC.
const hal::CanFilter kRobotFilters[] = {{0x000, 0x7F0, false}, {kSyncId, 0x7FF, false}};

struct LoopbackPair {
  LoopbackPair() {
    controller.set_filters(hal::CanFilterList{kControllerFilters, 4});
    robot.set_filters(hal::CanFilterList{kRobotFilters, 2});
  }
  hal::LoopbackHub hub;
  hal::LoopbackBus<kQueue> controller{hub};
  hal::LoopbackBus<kQueue> robot{hub};
};

struct SocketPair {
  hal::SocketCanBus controller;
  hal::SocketCanBus robot;
};

const char* open_error(hal::SocketCanOpenStatus s) {
  switch (s) {
    case hal::SocketCanOpenStatus::kOk:
      return "ok";
    case hal::SocketCanOpenStatus::kNoCanSupport:
      return "this kernel has no CAN (see README: the UML route)";
    case hal::SocketCanOpenStatus::kNoSuchInterface:
      return "no such interface";
    case hal::SocketCanOpenStatus::kBadArgument:
      return "bad interface name";
    case hal::SocketCanOpenStatus::kSocketError:
      return "socket error";
  }
  return "unknown";
}

bool open_socket(hal::SocketCanBus& bus, const std::string& interface, const hal::CanFilter* f, std::size_t n,
                 std::string* error) {
  hal::SocketCanOptions opt;
  opt.filters = hal::CanFilterList{f, n};
  // vcan0's default txqueuelen is small; a lockstep cycle sends ~20 frames in a burst.
  opt.tx_retries = 100;
  opt.tx_retry_wait_us = 100;
  const hal::SocketCanOpenStatus st = bus.open(interface.c_str(), opt);
  if (st != hal::SocketCanOpenStatus::kOk) {
    *error = "cannot open " + interface + ": " + open_error(st);
    return false;
  }
  return true;
}

}  // namespace

bool open_sim_buses(const std::string& interface, bool with_robot, SimBuses* out, std::string* error) {
  if (interface.empty()) {
    if (!with_robot) {
      *error = "the loopback bus lives in one process: sim_drives needs --can IFACE";
      return false;
    }
    auto p = std::make_shared<LoopbackPair>();
    out->controller = &p->controller;
    out->robot = &p->robot;
    out->description = "loopback (in-process)";
    out->set_time = [](void* st, std::int64_t ns) { static_cast<LoopbackPair*>(st)->hub.set_time_ns(ns); };
    out->storage = p;
    return true;
  }
  auto p = std::make_shared<SocketPair>();
  if (!open_socket(p->controller, interface, kControllerFilters,
                   sizeof(kControllerFilters) / sizeof(kControllerFilters[0]), error))
    return false;
  if (with_robot && !open_socket(p->robot, interface, kRobotFilters, 2, error)) return false;
  out->controller = &p->controller;
  out->robot = with_robot ? &p->robot : nullptr;
  out->description = "SocketCAN " + interface;
  out->storage = p;
  return true;
}

bool open_robot_bus(const std::string& interface, SimBuses* out, std::string* error) {
  auto p = std::make_shared<SocketPair>();
  if (!open_socket(p->robot, interface, kRobotFilters, 2, error)) return false;
  out->controller = nullptr;
  out->robot = &p->robot;
  out->description = "SocketCAN " + interface;
  out->storage = p;
  return true;
}

}  // namespace hqpctl::sim
