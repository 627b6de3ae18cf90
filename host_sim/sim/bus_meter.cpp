#include "host_sim/sim/bus_meter.h"

#include <algorithm>

#include "hal/can/can_timing.h"

namespace hqpctl::sim {
namespace {
hal::TimedFrame timed(const hal::CanFrame& f) {
  hal::TimedFrame t;
  t.key = hal::can_arbitration_key(f);
  t.bits = hal::can_frame_bits_worst(f);
  return t;
}
}  // namespace

double BusMeter::end_cycle() {
  double load = -1.0;
  if (!first_) {
    // Commands at the cycle's start; each reply after its command; other frames (IMU set,
    // foreign frames) at the start too: the IMU samples at the cycle boundary.
    std::vector<hal::TimedFrame> w;
    w.reserve(sent_prev_.size() + received_.size());
    for (const hal::CanFrame& f : sent_prev_) w.push_back(timed(f));
    for (const hal::CanFrame& f : received_) {
      if (f.error()) continue;  // the controller's own error report, not a frame on the wire
      hal::TimedFrame t = timed(f);
      if (!f.extended() && f.id == reply_id_ && f.len > 0) {
        for (std::size_t c = 0; c < sent_prev_.size(); ++c) {
          if (!sent_prev_[c].extended() && sent_prev_[c].id == f.data[0]) t.after = static_cast<int>(c);
        }
      }
      w.push_back(t);
    }
    const std::int64_t busy = hal::schedule_can_frames(w.data(), static_cast<int>(w.size()), bitrate_);
    load = static_cast<double>(std::max<std::int64_t>(busy, 0)) / static_cast<double>(period_ns_);
    last_late_ = 0;
    for (const hal::TimedFrame& t : w) last_late_ += t.done_ns > period_ns_ ? 1 : 0;
    late_frames_ += last_late_;
    cycles_with_late_ += last_late_ > 0 ? 1 : 0;
    frames_max_ = std::max(frames_max_, static_cast<int>(w.size()));
    loads_.push_back(load);
  }
  first_ = false;
  sent_prev_.swap(sent_);
  sent_.clear();
  received_.clear();
  return load;
}

BusLoadStats BusMeter::stats() const {
  BusLoadStats s;
  s.bitrate = bitrate_;
  s.cycles = static_cast<long long>(loads_.size());
  if (!loads_.empty()) {
    std::vector<double> v = loads_;
    std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
    s.load_median = v[v.size() / 2];
    s.load_max = *std::max_element(loads_.begin(), loads_.end());
  }
  s.cycles_with_late = cycles_with_late_;
  s.late_frames = late_frames_;
  s.frames_per_cycle_max = frames_max_;
  return s;
}

}  // namespace hqpctl::sim
