#pragma once
// Processor in the loop: the controller runs as the fw_control image inside QEMU (Cortex-M7
// double or Cortex-M4F float) and the robot side (SimRobot: MuJoCo plant, simulated drives, IMU
// stand-in) here. QEMU's CMSDK UART 0 is a unix-socket chardev; CAN frames cross it in SLCAN
// framing (hal/can/slcan.h), lockstep frames included (lockstep.h: the image plays the
// controller's role). Host only.
//
// QemuController starts qemu-system-arm with the image (its parent-death signal is SIGKILL:
// a killed hqp_sim leaves no QEMU behind), accepts the UART's connection (bounded wait), and
// at the end sends the SLCAN close command "C" and waits (bounded) for QEMU's exit status, the
// image's verdict (firmware/control_task/image/exit_codes.h); otherwise, on an error or a
// silent image, it kills QEMU and reaps it (destructor).
#include <sys/types.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "hal/can/can_bus.h"
#include "hal/can/slcan.h"

namespace hqpctl::sim {

// A named emulated target: "qemu-m7" (mps2-an500, double) or "qemu-m4f" (mps2-an386, float).
struct PilTarget {
  std::string name;
  std::string machine;      // QEMU -M
  std::string image;        // fw_control.elf of that cross build (compiled-in default)
  std::string description;  // for the summary
};
bool find_pil_target(const std::string& name, PilTarget* out);
std::vector<std::string> pil_target_names();

struct PilOptions {
  PilTarget target;
  std::string image;  // empty: target.image
  std::string qemu = "qemu-system-arm";
  // QEMU -icount, "off" for none. Without it the image's instruction counts are host time, but
  // QEMU runs it faster (-icount re-translates the code around each UART register access); with
  // it the image polls the UART (wfi=0) and QEMU should run with sleep=off (measured fastest).
  std::string icount = "off";
  std::string extra_image_args;            // appended to the image's -append options ("key=value ...")
  std::uint32_t start_timeout_ms = 10000;  // QEMU to connect the UART
};

// CanBus over a byte stream (socket) in SLCAN framing. receive() waits at most timeout_us.
class SlcanStreamBus final : public hal::CanBus {
 public:
  explicit SlcanStreamBus(int fd) : fd_(fd) {}
  hal::TxStatus send(const hal::CanFrame& frame) override;
  hal::RxStatus receive(hal::CanFrame& out, std::uint32_t timeout_us) override;
  hal::BusState state() const override { return hal::BusState::kErrorActive; }
  hal::BusCounters counters() const override { return counters_; }
  // Writes one SLCAN command line ("C": close).
  bool send_command(const char* command);
  std::uint32_t decode_errors() const { return decoder_.errors(); }
  bool eof() const { return eof_; }

 private:
  int fd_;
  hal::SlcanDecoder decoder_;
  unsigned char buf_[4096] = {};
  std::size_t have_ = 0, pos_ = 0;
  bool eof_ = false;
  hal::BusCounters counters_{};
};

class QemuController {
 public:
  QemuController() = default;
  QemuController(const QemuController&) = delete;
  QemuController& operator=(const QemuController&) = delete;
  ~QemuController();

  bool start(const PilOptions& options, std::string* error);
  hal::CanBus& bus() { return *bus_; }
  // The close command, then QEMU's exit status within timeout_ms (false with *error on a
  // timeout: QEMU killed).
  bool finish(std::uint32_t timeout_ms, int* exit_status, std::string* error);
  // What QEMU and the image printed (the image's console: run header, counters, verdict).
  std::string output() const;
  std::string command_line() const { return command_; }
  pid_t pid() const { return pid_; }  // -1 once reaped

 private:
  void kill_and_reap();

  PilOptions opt_;
  std::string dir_, socket_path_, log_path_, command_, output_;
  int listen_fd_ = -1, fd_ = -1;
  pid_t pid_ = -1;
  std::unique_ptr<SlcanStreamBus> bus_;
};

}  // namespace hqpctl::sim
