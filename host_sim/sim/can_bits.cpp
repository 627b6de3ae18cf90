#include "host_sim/sim/can_bits.h"

namespace hqpctl::sim {
namespace {

void put(std::uint8_t (&out)[kMaxCanBits], int* n, std::uint32_t value, int width) {
  for (int b = width - 1; b >= 0; --b) out[(*n)++] = static_cast<std::uint8_t>((value >> b) & 1u);
}

std::uint32_t get(const std::uint8_t (&in)[kMaxCanBits], int at, int width) {
  std::uint32_t v = 0;
  for (int b = 0; b < width; ++b) v = (v << 1) | in[at + b];
  return v;
}

// Bits whose flip changes the frame's structure (see the header): SOF, RTR/SRR, IDE, r0/r1, DLC.
bool structural(const hal::CanFrame& f, int bit, const CanBitLayout& l) {
  if (bit == 0) return true;
  if (bit >= l.data_begin - 4 && bit < l.data_begin) return true;  // DLC
  if (!f.extended()) return bit >= 12 && bit <= 14;                // RTR, IDE, r0
  return bit == 12 || bit == 13 || (bit >= 32 && bit <= 34);       // SRR, IDE; RTR, r1, r0
}

}  // namespace

std::uint16_t can_crc15(const std::uint8_t* bits, int n) {
  std::uint32_t crc = 0;
  for (int i = 0; i < n; ++i) {
    const std::uint32_t next = (bits[i] & 1u) ^ ((crc >> 14) & 1u);
    crc = (crc << 1) & 0x7FFFu;
    if (next) crc ^= 0x4599u;
  }
  return static_cast<std::uint16_t>(crc);
}

CanBitLayout can_frame_bits(const hal::CanFrame& f, std::uint8_t (&out)[kMaxCanBits]) {
  CanBitLayout l;
  if (f.remote() || f.error() || f.len > hal::CanFrame::kClassicMaxLength) return l;
  int n = 0;
  out[n++] = 0;  // SOF, dominant
  if (f.extended()) {
    put(out, &n, (f.id >> 18) & 0x7FFu, 11);
    out[n++] = 1;  // SRR
    out[n++] = 1;  // IDE
    put(out, &n, f.id & 0x3FFFFu, 18);
    out[n++] = 0;  // RTR: data frame
    out[n++] = 0;  // r1
    out[n++] = 0;  // r0
  } else {
    put(out, &n, f.id & 0x7FFu, 11);
    out[n++] = 0;  // RTR
    out[n++] = 0;  // IDE
    out[n++] = 0;  // r0
  }
  put(out, &n, f.len, 4);
  l.data_begin = n;
  for (int i = 0; i < f.len; ++i) put(out, &n, f.data[i], 8);
  l.crc_begin = n;
  put(out, &n, can_crc15(out, n), 15);
  l.total = n;
  return l;
}

FlipOutcome flip_bits_at(hal::CanFrame& f, const int* positions, int n) {
  std::uint8_t bits[kMaxCanBits];
  const CanBitLayout l = can_frame_bits(f, bits);
  if (l.total == 0) return FlipOutcome::detected;
  bool form_error = false;
  for (int i = 0; i < n; ++i) {
    if (positions[i] < 0 || positions[i] >= l.total) continue;
    bits[positions[i]] ^= 1u;
    form_error = form_error || structural(f, positions[i], l);
  }
  if (form_error) return FlipOutcome::detected;
  const std::uint16_t received_crc = static_cast<std::uint16_t>(get(bits, l.crc_begin, 15));
  if (can_crc15(bits, l.crc_begin) != received_crc) return FlipOutcome::detected;
  // The CRC matches: identifier and data as the receiver decodes them from the flipped bits.
  if (f.extended()) {
    f.id = (get(bits, 1, 11) << 18) | get(bits, 14, 18);
  } else {
    f.id = get(bits, 1, 11);
  }
  for (int i = 0; i < f.len; ++i) f.data[i] = static_cast<std::uint8_t>(get(bits, l.data_begin + 8 * i, 8));
  return FlipOutcome::undetected;
}

FlipOutcome flip_bits(hal::CanFrame& f, unsigned flips, std::mt19937_64& rng) {
  std::uint8_t bits[kMaxCanBits];
  const CanBitLayout l = can_frame_bits(f, bits);
  if (l.total == 0) return FlipOutcome::detected;
  // `flips` distinct positions: a partial Fisher-Yates shuffle of the bit indices.
  int idx[kMaxCanBits];
  for (int i = 0; i < l.total; ++i) idx[i] = i;
  const int k = static_cast<int>(flips) < l.total ? static_cast<int>(flips) : l.total;
  for (int i = 0; i < k; ++i) {
    std::uniform_int_distribution<int> pick(i, l.total - 1);
    const int j = pick(rng);
    const int t = idx[i];
    idx[i] = idx[j];
    idx[j] = t;
  }
  return flip_bits_at(f, idx, k);
}

}  // namespace hqpctl::sim
