#pragma once
// Records every frame the controller received and sent, per cycle, in the replay format of
// firmware/replay/replay_format.h (`hqp_sim --record FILE`): the fw_control image replays the
// received frames on the Cortex-M and compares its sent frames with these. A CanBus between
// the control loop (and its drivers) and the lockstep bus. Host only.
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "firmware/replay/replay_format.h"
#include "host_sim/sim/tap_bus.h"

namespace hqpctl::sim {

class RecordingBus final : public TapBus {
 public:
  explicit RecordingBus(hal::CanBus& inner) : TapBus(inner) {}
  ~RecordingBus();
  RecordingBus(const RecordingBus&) = delete;
  RecordingBus& operator=(const RecordingBus&) = delete;

  // Starts the file (header with 0 cycles; the count is written by close()). False: cannot write.
  bool open(const std::string& path, const firmware::replay::Header& header);
  // Ends a cycle: writes its frames with the mode the step ran in and what the loop reported.
  void end_cycle(std::uint8_t mode, std::uint8_t phase, std::uint32_t faults);
  bool close();
  bool ok() const { return ok_; }

 private:
  std::FILE* file_ = nullptr;
  firmware::replay::Header header_{};
  bool ok_ = true;
};

}  // namespace hqpctl::sim
