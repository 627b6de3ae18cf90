#pragma once
// Samples of float32 values as sets of classic CAN frames with consecutive IDs from `base_id`,
// and the two the control loop reads:
//   - the base state (CanImuReceiver): 13 numbers (position, quaternion, linear velocity in
//     the world frame, angular velocity in the base frame) in 7 frames — the simulation's
//     ground truth, an IMU/estimator node's output;
//   - an IMU's raw sample (CanImuSensorReceiver): gyroscope and accelerometer, 6 numbers in 4
//     frames — what core/estimation's base estimator runs on.
// Layout of a sample of V values (CanSampleLayout<V>):
//   bytes [0, 4V)           the values, little-endian float32, two per frame
//   zero padding to 8 (frames) x 8 bytes, the last 4 bytes being
//   bytes [B-4, B-2)        u16 sample counter (+1 per sample)
//   bytes [B-2, B)          u16 CRC-16/CCITT-FALSE (poly 0x1021, init 0xFFFF) of bytes [0, B-2)
// (the base state: 52 value bytes + counter + CRC = 56 bytes = 7 frames, no padding).
//
// A set becomes a sample only whole and only once:
//   - its frames arrive in ID order (frame 0 starts a set; any other out-of-order frame drops
//     the set being collected), so a lost frame never lets two samples mix; a frame received
//     twice in a row with the same data is one frame (CAN's double reception);
//   - its CRC matches, which catches the one mix the order rule cannot see (exactly one set's
//     worth of consecutive frames lost between frame k of one sample and frame k+1 of the next)
//     and corrupted payloads (a 16-bit check: an undetected mix needs that loss pattern and a
//     CRC collision, probability 2^-16);
//   - its counter differs from the last accepted sample's (a resent sample is not fresh);
//   - its values are finite.
// Each rejection is counted (torn(), repeated(), malformed()).
//
// Why on the bus: the simulation sends its base state this way, so the controller reads every
// measurement from CAN on every bus (loopback, vcan0, a separate sim_drives process) through
// one code path, and the same seed gives the same log on each. float32 keeps 1e-7 relative
// precision: ~0.1 µm at 1 m.
#include <cstdint>
#include <cstring>

#include "firmware/control_loop/robot_state.h"
#include "hal/can/can_frame.h"

namespace hqpctl::firmware {

template <int V>
struct CanSampleLayout {
  static_assert(V > 0 && 4 * V + 4 <= 8 * 32, "a sample of 1..62 values");
  static constexpr int kBytes = (4 * V + 4 + 7) / 8 * 8;
  static constexpr int kFrames = kBytes / 8;
  static constexpr int kCounterOffset = kBytes - 4;
  static constexpr int kCrcOffset = kBytes - 2;
};

inline constexpr int kBaseStateValues = 13;
inline constexpr int kImuSensorValues = 6;
inline constexpr int kImuFrames = CanSampleLayout<kBaseStateValues>::kFrames;        // 7
inline constexpr int kImuSensorFrames = CanSampleLayout<kImuSensorValues>::kFrames;  // 4
inline constexpr std::uint32_t kDefaultImuBaseId = 0x090;
inline constexpr std::uint32_t kDefaultImuSensorBaseId = 0x0A0;

namespace detail {
inline void put_f32(std::uint8_t* p, float v) { std::memcpy(p, &v, 4); }  // target and host are LE
inline float get_f32(const std::uint8_t* p) {
  float v;
  std::memcpy(&v, p, 4);
  return v;
}

inline std::uint16_t crc16_ccitt(const std::uint8_t* p, int n) {
  // Nibble table: 32 bytes of flash, ~12 instructions per byte (a bitwise loop costs ~40).
  static constexpr std::uint16_t kNibble[16] = {0x0000, 0x1021, 0x2042, 0x3063, 0x4084, 0x50A5, 0x60C6, 0x70E7,
                                                0x8108, 0x9129, 0xA14A, 0xB16B, 0xC18C, 0xD1AD, 0xE1CE, 0xF1EF};
  std::uint16_t crc = 0xFFFF;
  for (int i = 0; i < n; ++i) {
    crc = static_cast<std::uint16_t>((crc << 4) ^ kNibble[((crc >> 12) ^ (p[i] >> 4)) & 0x0Fu]);
    crc = static_cast<std::uint16_t>((crc << 4) ^ kNibble[((crc >> 12) ^ (p[i] & 0x0Fu)) & 0x0Fu]);
  }
  return crc;
}
}  // namespace detail

/// The frames of one sample of V values.
template <int V>
void encode_sample(const float (&v)[V], std::uint32_t counter, std::uint32_t base_id,
                   hal::CanFrame (&out)[CanSampleLayout<V>::kFrames]) {
  using L = CanSampleLayout<V>;
  std::uint8_t bytes[L::kBytes] = {};
  for (int k = 0; k < V; ++k) detail::put_f32(bytes + 4 * k, v[k]);
  bytes[L::kCounterOffset] = static_cast<std::uint8_t>(counter & 0xFFu);
  bytes[L::kCounterOffset + 1] = static_cast<std::uint8_t>((counter >> 8) & 0xFFu);
  const std::uint16_t crc = detail::crc16_ccitt(bytes, L::kCrcOffset);
  bytes[L::kCrcOffset] = static_cast<std::uint8_t>(crc & 0xFFu);
  bytes[L::kCrcOffset + 1] = static_cast<std::uint8_t>(crc >> 8);
  for (int i = 0; i < L::kFrames; ++i) {
    hal::CanFrame& f = out[i];
    f = hal::CanFrame{};
    f.id = base_id + static_cast<std::uint32_t>(i);
    f.len = 8;
    std::memcpy(f.data, bytes + 8 * i, 8);
  }
}

/// Collects the frames of samples of V values (rules above). samples() counts published ones.
template <int V>
class CanSampleReceiver {
 public:
  using Layout = CanSampleLayout<V>;
  explicit CanSampleReceiver(std::uint32_t base_id) : base_id_(base_id) {}

  // True when the frame belongs to the sample's ids (consumed), false otherwise. Error frames
  // are the bus's; a remote frame on one of the ids carries no data (consumed, counted).
  bool accept(const hal::CanFrame& f) {
    if (f.extended() || f.error() || f.id < base_id_ || f.id >= base_id_ + Layout::kFrames) return false;
    if (f.len != 8 || f.remote()) {
      ++malformed_;  // not the set's data: a short frame's successor then arrives out of order
      return true;
    }
    const int i = static_cast<int>(f.id - base_id_);
    if (i < 0 || i >= Layout::kFrames) return false;  // implied by the id test; states it for the compiler
    if (next_ > 0 && i == next_ - 1 && std::memcmp(bytes_ + 8 * i, f.data, 8) == 0) {
      return true;  // CAN's double reception (a retransmission the receiver already had)
    }
    if (i == 0) {
      if (next_ > 0) ++torn_;  // an incomplete set is given up
      next_ = 0;
    } else if (i != next_) {
      if (next_ > 0) ++torn_;  // a frame of this set was lost (or came out of order)
      next_ = -1;
      return true;
    }
    std::memcpy(bytes_ + 8 * i, f.data, 8);
    next_ = i + 1;
    if (next_ == Layout::kFrames) {
      next_ = -1;
      finish_set();
    }
    return true;
  }

  const float* values() const { return values_; }     ///< the last sample's
  std::uint32_t counter() const { return counter_; }  ///< the last sample's (16 bits)
  std::uint32_t samples() const { return samples_; }
  std::uint32_t malformed() const { return malformed_; }  ///< short/remote frames, non-finite sets
  std::uint32_t torn() const { return torn_; }            ///< incomplete, out-of-order or CRC-failed sets
  std::uint32_t repeated() const { return repeated_; }    ///< whole sets with the last sample's counter

 private:
  void finish_set() {
    const std::uint16_t crc =
        static_cast<std::uint16_t>(bytes_[Layout::kCrcOffset] | (bytes_[Layout::kCrcOffset + 1] << 8));
    if (crc != detail::crc16_ccitt(bytes_, Layout::kCrcOffset)) {
      ++torn_;
      return;
    }
    const std::uint32_t c =
        static_cast<std::uint32_t>(bytes_[Layout::kCounterOffset] | (bytes_[Layout::kCounterOffset + 1] << 8));
    if (samples_ > 0 && c == counter_) {
      ++repeated_;
      return;
    }
    float v[V];
    bool finite = true;
    for (int k = 0; k < V; ++k) {
      v[k] = detail::get_f32(bytes_ + 4 * k);
      finite = finite && v[k] == v[k] && v[k] - v[k] == 0.0f;
    }
    if (!finite) {
      ++malformed_;
      return;
    }
    std::memcpy(values_, v, sizeof(v));
    counter_ = c;
    ++samples_;
  }

  std::uint32_t base_id_;
  std::uint8_t bytes_[Layout::kBytes] = {};
  int next_ = -1;  // the frame index the set expects next; -1: waiting for frame 0
  float values_[V] = {};
  std::uint32_t counter_ = 0;
  std::uint32_t samples_ = 0;
  std::uint32_t malformed_ = 0;
  std::uint32_t torn_ = 0;
  std::uint32_t repeated_ = 0;
};

// ---- the base state (13 values) ----

template <typename Scalar>
void encode_imu(const BaseMeasurement<Scalar>& b, std::uint32_t counter, std::uint32_t base_id,
                hal::CanFrame (&out)[kImuFrames]) {
  float v[kBaseStateValues];
  for (int k = 0; k < 3; ++k) v[k] = static_cast<float>(b.position[static_cast<std::size_t>(k)]);
  for (int k = 0; k < 4; ++k) v[3 + k] = static_cast<float>(b.quat_wxyz[static_cast<std::size_t>(k)]);
  for (int k = 0; k < 3; ++k) v[7 + k] = static_cast<float>(b.linear_vel_world[static_cast<std::size_t>(k)]);
  for (int k = 0; k < 3; ++k) v[10 + k] = static_cast<float>(b.angular_vel_body[static_cast<std::size_t>(k)]);
  encode_sample<kBaseStateValues>(v, counter, base_id, out);
}

template <typename Scalar>
class CanImuReceiver : public CanSampleReceiver<kBaseStateValues> {
 public:
  explicit CanImuReceiver(std::uint32_t base_id = kDefaultImuBaseId) : CanSampleReceiver(base_id) {}
  bool accept(const hal::CanFrame& f) {
    const bool mine = CanSampleReceiver::accept(f);
    if (samples() != converted_) {
      converted_ = samples();
      const float* v = values();
      for (int k = 0; k < 3; ++k) last_.position[static_cast<std::size_t>(k)] = Scalar(v[k]);
      for (int k = 0; k < 4; ++k) last_.quat_wxyz[static_cast<std::size_t>(k)] = Scalar(v[3 + k]);
      for (int k = 0; k < 3; ++k) last_.linear_vel_world[static_cast<std::size_t>(k)] = Scalar(v[7 + k]);
      for (int k = 0; k < 3; ++k) last_.angular_vel_body[static_cast<std::size_t>(k)] = Scalar(v[10 + k]);
    }
    return mine;
  }
  const BaseMeasurement<Scalar>& last() const { return last_; }

 private:
  std::uint32_t converted_ = 0;
  BaseMeasurement<Scalar> last_{};
};

// ---- an IMU's raw sample (6 values: gyroscope, accelerometer) ----

template <typename Scalar>
void encode_imu_sensor(const ImuSample<Scalar>& s, std::uint32_t counter, std::uint32_t base_id,
                       hal::CanFrame (&out)[kImuSensorFrames]) {
  float v[kImuSensorValues];
  for (int k = 0; k < 3; ++k) v[k] = static_cast<float>(s.gyro[static_cast<std::size_t>(k)]);
  for (int k = 0; k < 3; ++k) v[3 + k] = static_cast<float>(s.accel[static_cast<std::size_t>(k)]);
  encode_sample<kImuSensorValues>(v, counter, base_id, out);
}

template <typename Scalar>
class CanImuSensorReceiver : public CanSampleReceiver<kImuSensorValues> {
 public:
  explicit CanImuSensorReceiver(std::uint32_t base_id = kDefaultImuSensorBaseId) : CanSampleReceiver(base_id) {}
  bool accept(const hal::CanFrame& f) {
    const bool mine = CanSampleReceiver::accept(f);
    if (samples() != converted_) {
      converted_ = samples();
      for (int k = 0; k < 3; ++k) last_.gyro[static_cast<std::size_t>(k)] = Scalar(values()[k]);
      for (int k = 0; k < 3; ++k) last_.accel[static_cast<std::size_t>(k)] = Scalar(values()[3 + k]);
    }
    return mine;
  }
  const ImuSample<Scalar>& last() const { return last_; }

 private:
  std::uint32_t converted_ = 0;
  ImuSample<Scalar> last_{};
};

}  // namespace hqpctl::firmware
