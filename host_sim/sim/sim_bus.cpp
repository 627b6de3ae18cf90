#include "host_sim/sim/sim_bus.h"

#include "hal/can/loopback_bus.h"

namespace hqpctl::sim {
namespace {

// Room for two cycles of traffic (12 commands + SYNC or 12 replies + 7 IMU + STEP_DONE).
constexpr std::size_t kQueue = 256;

struct LoopbackPair {
  hal::LoopbackHub hub;
  hal::LoopbackBus<kQueue> controller{hub};
  hal::LoopbackBus<kQueue> robot{hub};
};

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
  *error = "SocketCAN (" + interface + ") is not available in this build";
  return false;
}

bool open_robot_bus(const std::string& interface, SimBuses* out, std::string* error) {
  (void)out;
  *error = "SocketCAN (" + interface + ") is not available in this build";
  return false;
}

}  // namespace hqpctl::sim
