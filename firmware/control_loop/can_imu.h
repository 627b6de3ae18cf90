#pragma once
// The base state as frames of a CAN IMU/estimator node: 13 numbers (position, quaternion,
// linear velocity in the world frame, angular velocity in the base frame) as little-endian
// float32, two per frame, in 7 frames with consecutive IDs from `base_id`. The 7th frame also
// carries a sample counter so a stale or torn set is detected.
//
// Why on the bus: the simulation sends its base state this way, so the controller reads every
// measurement from CAN on every bus (loopback, vcan0, a separate sim_drives process) through
// one code path, and the same seed gives the same log on each. On a robot a CAN IMU would be
// decoded here too. float32 keeps 1e-7 relative precision: ~0.1 µm at 1 m.
#include <cstdint>
#include <cstring>

#include "firmware/control_loop/robot_state.h"
#include "hal/can/can_frame.h"

namespace hqpctl::firmware {

inline constexpr int kImuFrames = 7;
inline constexpr std::uint32_t kDefaultImuBaseId = 0x090;

namespace detail {
inline void put_f32(std::uint8_t* p, float v) { std::memcpy(p, &v, 4); }  // target and host are LE
inline float get_f32(const std::uint8_t* p) {
  float v;
  std::memcpy(&v, p, 4);
  return v;
}
}  // namespace detail

template <typename Scalar>
void encode_imu(const BaseMeasurement<Scalar>& b, std::uint32_t counter, std::uint32_t base_id,
                hal::CanFrame (&out)[kImuFrames]) {
  float v[14];
  for (int k = 0; k < 3; ++k) v[k] = static_cast<float>(b.position[static_cast<std::size_t>(k)]);
  for (int k = 0; k < 4; ++k) v[3 + k] = static_cast<float>(b.quat_wxyz[static_cast<std::size_t>(k)]);
  for (int k = 0; k < 3; ++k) v[7 + k] = static_cast<float>(b.linear_vel_world[static_cast<std::size_t>(k)]);
  for (int k = 0; k < 3; ++k) v[10 + k] = static_cast<float>(b.angular_vel_body[static_cast<std::size_t>(k)]);
  std::uint32_t c = counter;
  std::memcpy(&v[13], &c, 4);
  for (int i = 0; i < kImuFrames; ++i) {
    hal::CanFrame& f = out[i];
    f = hal::CanFrame{};
    f.id = base_id + static_cast<std::uint32_t>(i);
    f.len = 8;
    detail::put_f32(f.data, v[2 * i]);
    detail::put_f32(f.data + 4, v[2 * i + 1]);
  }
}

// Collects the 7 frames of one sample. complete() is true once all 7 arrived with the frame set
// of one counter; a new first frame restarts collection.
template <typename Scalar>
class CanImuReceiver {
 public:
  explicit CanImuReceiver(std::uint32_t base_id = kDefaultImuBaseId) : base_id_(base_id) {}

  // True when the frame belongs to the IMU (consumed), false otherwise. Error frames are the
  // bus's, not the IMU's; a remote frame on an IMU id carries no data (consumed, counted).
  bool accept(const hal::CanFrame& f) {
    if (f.extended() || f.error() || f.id < base_id_ || f.id >= base_id_ + kImuFrames) return false;
    if (f.len != 8 || f.remote()) {
      ++malformed_;
      return true;
    }
    const int i = static_cast<int>(f.id - base_id_);
    if (i == 0) mask_ = 0;
    std::memcpy(&raw_[2 * i], f.data, 8);
    mask_ |= 1u << i;
    if (mask_ == (1u << kImuFrames) - 1u) {
      std::uint32_t c;
      std::memcpy(&c, &raw_[13], 4);
      bool finite = true;
      for (int k = 0; k < 13; ++k) finite = finite && raw_[k] == raw_[k] && raw_[k] - raw_[k] == 0.0f;
      if (!finite) {
        ++malformed_;
      } else {
        for (int k = 0; k < 3; ++k) last_.position[static_cast<std::size_t>(k)] = Scalar(raw_[k]);
        for (int k = 0; k < 4; ++k) last_.quat_wxyz[static_cast<std::size_t>(k)] = Scalar(raw_[3 + k]);
        for (int k = 0; k < 3; ++k) last_.linear_vel_world[static_cast<std::size_t>(k)] = Scalar(raw_[7 + k]);
        for (int k = 0; k < 3; ++k) last_.angular_vel_body[static_cast<std::size_t>(k)] = Scalar(raw_[10 + k]);
        counter_ = c;
        ++samples_;
      }
      mask_ = 0;
    }
    return true;
  }

  const BaseMeasurement<Scalar>& last() const { return last_; }
  std::uint32_t counter() const { return counter_; }
  std::uint32_t samples() const { return samples_; }
  std::uint32_t malformed() const { return malformed_; }

 private:
  std::uint32_t base_id_;
  float raw_[14] = {};
  std::uint32_t mask_ = 0;
  BaseMeasurement<Scalar> last_{};
  std::uint32_t counter_ = 0;
  std::uint32_t samples_ = 0;
  std::uint32_t malformed_ = 0;
};

}  // namespace hqpctl::firmware
