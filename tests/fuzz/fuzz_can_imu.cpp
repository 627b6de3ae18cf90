// libFuzzer target: firmware/control_loop/can_imu.h, the IMU frames of the base state.
//
// Input: [base id (2 bytes)] then frames: [id offset] [flags] [len] [8 data bytes] ...
// Properties, against a reference receiver written here from the header's description
// (7 frames from base_id, 2 little-endian float32 each, the last frame's bytes 4..8 a u16
// counter and a CRC-16/CCITT-FALSE of the 54 bytes before it; a set is a sample when its 7 frames
// arrived in id order from a frame 0 (a frame repeated at once with the same data counting
// once), its CRC matches, its counter differs from the last
// sample's and its 13 numbers are finite):
//   - accept() consumes exactly the standard-id frames in [base_id, base_id + 7);
//   - a published sample (double and float receivers alike) equals the reference's: same
//     count, same values bit for bit (float -> Scalar), same counter; never NaN or Inf;
//   - remote and error frames never become data;
//   - encode_imu of any finite sample decodes to the same floats and counter.
#include <cstdint>
#include <cstring>

#include "firmware/control_loop/can_imu.h"
#include "fuzz_support.h"

using hqpctl::fuzz::Reader;
using hqpctl::hal::CanFrame;
namespace fw = hqpctl::firmware;

namespace {

std::uint16_t crc16_bitwise(const std::uint8_t* p, int n) {
  std::uint16_t crc = 0xFFFF;
  for (int i = 0; i < n; ++i) {
    crc = static_cast<std::uint16_t>(crc ^ (p[i] << 8));
    for (int b = 0; b < 8; ++b) crc = static_cast<std::uint16_t>((crc & 0x8000u) ? (crc << 1) ^ 0x1021u : crc << 1);
  }
  return crc;
}

struct Reference {
  std::uint32_t base;
  std::uint8_t bytes[56] = {};
  int next = -1;
  float last[13] = {};
  std::uint32_t counter = 0, samples = 0;

  bool ours(const CanFrame& f) const { return !f.extended() && !f.error() && f.id >= base && f.id < base + 7; }
  void accept(const CanFrame& f) {
    if (!ours(f) || f.remote() || f.len != 8) return;
    const int i = static_cast<int>(f.id - base);
    if (next > 0 && i == next - 1 && std::memcmp(&bytes[8 * i], f.data, 8) == 0) return;  // double reception
    if (i != 0 && i != next) {
      next = -1;
      return;
    }
    std::memcpy(&bytes[8 * i], f.data, 8);
    next = i + 1;
    if (next != 7) return;
    next = -1;
    if (crc16_bitwise(bytes, 54) != (bytes[54] | (bytes[55] << 8))) return;
    const std::uint32_t c = static_cast<std::uint32_t>(bytes[52] | (bytes[53] << 8));
    if (samples > 0 && c == counter) return;
    float v[13];
    std::memcpy(v, bytes, sizeof v);
    for (float x : v)
      if (!std::isfinite(x)) return;
    std::memcpy(last, v, sizeof last);
    counter = c;
    ++samples;
  }
};

template <typename Scalar>
void check_same(const fw::CanImuReceiver<Scalar>& r, const Reference& ref) {
  FUZZ_CHECK(r.samples() == ref.samples);
  if (ref.samples == 0) return;
  FUZZ_CHECK(r.counter() == ref.counter);
  const fw::BaseMeasurement<Scalar>& b = r.last();
  Scalar got[13];
  for (int k = 0; k < 3; ++k) got[k] = b.position[static_cast<std::size_t>(k)];
  for (int k = 0; k < 4; ++k) got[3 + k] = b.quat_wxyz[static_cast<std::size_t>(k)];
  for (int k = 0; k < 3; ++k) got[7 + k] = b.linear_vel_world[static_cast<std::size_t>(k)];
  for (int k = 0; k < 3; ++k) got[10 + k] = b.angular_vel_body[static_cast<std::size_t>(k)];
  for (int k = 0; k < 13; ++k) {
    FUZZ_CHECK(std::isfinite(got[k]));
    FUZZ_CHECK(got[k] == static_cast<Scalar>(ref.last[k]));
  }
}

void round_trip(const Reference& ref) {
  // Any finite set the reference published, re-encoded, decodes to the same floats.
  if (ref.samples == 0) return;
  fw::BaseMeasurement<double> b;
  for (int k = 0; k < 3; ++k) b.position[static_cast<std::size_t>(k)] = static_cast<double>(ref.last[k]);
  for (int k = 0; k < 4; ++k) b.quat_wxyz[static_cast<std::size_t>(k)] = static_cast<double>(ref.last[3 + k]);
  for (int k = 0; k < 3; ++k) b.linear_vel_world[static_cast<std::size_t>(k)] = static_cast<double>(ref.last[7 + k]);
  for (int k = 0; k < 3; ++k) b.angular_vel_body[static_cast<std::size_t>(k)] = static_cast<double>(ref.last[10 + k]);
  CanFrame frames[fw::kImuFrames];
  fw::encode_imu(b, ref.counter, ref.base, frames);  // 16-bit counter: ref.counter < 65536
  fw::CanImuReceiver<double> rx(ref.base);
  for (const CanFrame& f : frames) {
    FUZZ_CHECK(f.len == 8 && f.flags == 0);
    FUZZ_CHECK(rx.accept(f));
  }
  FUZZ_CHECK(rx.samples() == 1 && rx.malformed() == 0 && rx.counter() == ref.counter);
  FUZZ_CHECK(rx.last().position[0] == static_cast<double>(ref.last[0]));
  FUZZ_CHECK(rx.last().angular_vel_body[2] == static_cast<double>(ref.last[12]));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Reader in(data, size);
  std::uint32_t base = in.u8();
  base |= static_cast<std::uint32_t>(in.u8() & 0x07u) << 8;
  if (base > 0x7FFu - 6u) base = 0x7FFu - 6u;  // the 7 ids are standard ids
  fw::CanImuReceiver<double> rd(base);
  fw::CanImuReceiver<float> rf(base);
  Reference ref{base};
  while (!in.empty()) {
    CanFrame f;
    f.id = base + in.u8() % 9u - 1u;  // one id below, the 7, one above
    f.flags = in.u8() & (CanFrame::kExtended | CanFrame::kRemote | CanFrame::kError);
    f.len = in.u8() % 10u;
    in.bytes(f.data, 8);
    const bool took_d = rd.accept(f);
    const bool took_f = rf.accept(f);
    FUZZ_CHECK(took_d == took_f);
    FUZZ_CHECK(took_d == ref.ours(f));
    ref.accept(f);
    check_same(rd, ref);
    check_same(rf, ref);
  }
  round_trip(ref);
  return 0;
}
