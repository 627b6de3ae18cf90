#pragma once
// The two ends of the simulated CAN bus: the controller's and the robot side's. In-process
// loopback (default, deterministic, no OS) or SocketCAN on an interface such as vcan0 (one
// socket per end, so every frame crosses the kernel and `candump vcan0` sees it). Host only.
#include <cstdint>
#include <memory>
#include <string>

#include "hal/can/can_bus.h"

namespace hqpctl::sim {

struct SimBuses {
  hal::CanBus* controller = nullptr;
  hal::CanBus* robot = nullptr;  // null when the robot side runs elsewhere
  std::string description;
  std::shared_ptr<void> storage;  // owns the bus objects
  void (*set_time)(void* storage, std::int64_t ns) = nullptr;
  void set_time_ns(std::int64_t ns) {
    if (set_time) set_time(storage.get(), ns);
  }
};

// interface empty: loopback. with_robot: also open the robot side's end.
bool open_sim_buses(const std::string& interface, bool with_robot, SimBuses* out, std::string* error);
// Just the robot side's end on a SocketCAN interface (sim_drives).
bool open_robot_bus(const std::string& interface, SimBuses* out, std::string* error);

}  // namespace hqpctl::sim
