#pragma once
// One CAN frame as every bus of hqpctl passes it around: identifier (11-bit standard or 29-bit
// extended), length, payload, flags, receive timestamp. Plain data, no heap, trivially copyable,
// so it can sit in ISR ring buffers and be memcpy'd.
//
// CAN FD later: `kCapacity` becomes 64 and FLAG_FD / FLAG_BRS are added; `len` is already a byte
// count (not a DLC code), so code that uses `len` keeps working.
#include <cstddef>
#include <cstdint>

namespace hqpctl::hal {

struct CanFrame {
  static constexpr std::uint8_t kCapacity = 8;          // payload bytes this struct can hold
  static constexpr std::uint8_t kClassicMaxLength = 8;  // classic CAN
  static constexpr std::uint32_t kStandardIdMask = 0x7FFu;
  static constexpr std::uint32_t kExtendedIdMask = 0x1FFFFFFFu;

  // Flag bits in `flags`.
  static constexpr std::uint8_t kExtended = 0x01;  // 29-bit identifier
  static constexpr std::uint8_t kRemote = 0x02;    // remote transmission request (no payload)
  static constexpr std::uint8_t kError = 0x04;     // error frame (only reported, never sent)

  std::uint32_t id = 0;    // identifier without flag bits
  std::uint8_t len = 0;    // payload bytes, 0..kClassicMaxLength
  std::uint8_t flags = 0;  // kExtended | kRemote | kError
  std::uint8_t data[kCapacity] = {};
  std::int64_t timestamp_ns = 0;  // receive time on the bus's clock; 0 = unknown

  constexpr bool extended() const { return (flags & kExtended) != 0; }
  constexpr bool remote() const { return (flags & kRemote) != 0; }
  constexpr bool error() const { return (flags & kError) != 0; }
};

/// A frame is sendable when its id fits its format, len <= 8 and it is not an error frame.
constexpr bool is_valid_for_send(const CanFrame& f) {
  if (f.error() || f.len > CanFrame::kClassicMaxLength) return false;
  const std::uint32_t mask = f.extended() ? CanFrame::kExtendedIdMask : CanFrame::kStandardIdMask;
  return (f.id & ~mask) == 0;
}

/// Builds a standard-id data frame from up to 8 bytes (extra bytes are ignored).
inline CanFrame make_frame(std::uint32_t id, const std::uint8_t* bytes, std::size_t n, bool extended = false) {
  CanFrame f;
  f.id = id;
  f.flags = extended ? CanFrame::kExtended : 0;
  f.len = static_cast<std::uint8_t>(n > CanFrame::kClassicMaxLength ? CanFrame::kClassicMaxLength : n);
  for (std::size_t i = 0; i < f.len; ++i) f.data[i] = bytes[i];
  return f;
}

/// Same identifier, format, length and bytes (timestamps are ignored).
constexpr bool same_frame(const CanFrame& a, const CanFrame& b) {
  if (a.id != b.id || a.len != b.len || a.flags != b.flags) return false;
  for (std::uint8_t i = 0; i < a.len && i < CanFrame::kCapacity; ++i) {
    if (a.data[i] != b.data[i]) return false;
  }
  return true;
}

}  // namespace hqpctl::hal
