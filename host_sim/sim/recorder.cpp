#include "host_sim/sim/recorder.h"

namespace hqpctl::sim {

namespace replay = firmware::replay;

RecordingBus::~RecordingBus() { close(); }

bool RecordingBus::open(const std::string& path, const replay::Header& header) {
  file_ = std::fopen(path.c_str(), "wb");
  if (file_ == nullptr) return false;
  header_ = header;
  header_.cycles = 0;
  std::uint8_t h[replay::kHeaderBytes];
  replay::encode_header(header_, h);
  ok_ = std::fwrite(h, 1, sizeof(h), file_) == sizeof(h);
  return ok_;
}

void RecordingBus::end_cycle(std::uint8_t mode, std::uint8_t phase, std::uint32_t faults) {
  if (file_ != nullptr && ok_) {
    replay::CycleHeader c;
    c.mode = mode;
    c.phase = phase;
    c.received = static_cast<std::uint16_t>(received_.size());
    c.sent = static_cast<std::uint16_t>(sent_.size());
    c.faults = faults;
    std::uint8_t h[replay::kCycleHeaderBytes];
    replay::encode_cycle_header(c, h);
    ok_ = ok_ && std::fwrite(h, 1, sizeof(h), file_) == sizeof(h);
    std::uint8_t f[replay::kFrameBytes];
    for (const std::vector<hal::CanFrame>* v : {&received_, &sent_}) {
      for (const hal::CanFrame& frame : *v) {
        replay::encode_frame(frame, f);
        ok_ = ok_ && std::fwrite(f, 1, sizeof(f), file_) == sizeof(f);
      }
    }
    ++header_.cycles;
  }
  received_.clear();
  sent_.clear();
}

bool RecordingBus::close() {
  if (file_ == nullptr) return ok_;
  std::uint8_t h[replay::kHeaderBytes];
  replay::encode_header(header_, h);
  ok_ = ok_ && std::fseek(file_, 0, SEEK_SET) == 0 && std::fwrite(h, 1, sizeof(h), file_) == sizeof(h);
  ok_ = std::fclose(file_) == 0 && ok_;
  file_ = nullptr;
  return ok_;
}

}  // namespace hqpctl::sim
