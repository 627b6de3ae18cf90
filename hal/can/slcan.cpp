#include "hal/can/slcan.h"

namespace hqpctl::hal {
namespace {

constexpr char kHex[] = "0123456789ABCDEF";

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}

// Parses n hex digits at s into *v; false on a non-hex character.
bool parse_hex(const char* s, std::size_t n, std::uint32_t* v) {
  std::uint32_t r = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const int d = hex_value(s[i]);
    if (d < 0) return false;
    r = (r << 4) | static_cast<std::uint32_t>(d);
  }
  *v = r;
  return true;
}

bool is_letter(char c) { return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z'); }

}  // namespace

SlcanEncodeStatus slcan_encode(const CanFrame& f, char* out, std::size_t capacity, std::size_t* length) {
  *length = 0;
  if (f.error() || f.len > CanFrame::kClassicMaxLength || !is_valid_for_send(f))
    return SlcanEncodeStatus::kInvalidFrame;
  const std::size_t id_digits = f.extended() ? 8 : 3;
  const std::size_t data_digits = f.remote() ? 0 : 2u * f.len;
  const std::size_t n = 1 + id_digits + 1 + data_digits + 1;
  if (capacity < n) return SlcanEncodeStatus::kBufferTooSmall;
  std::size_t p = 0;
  out[p++] = f.remote() ? (f.extended() ? 'R' : 'r') : (f.extended() ? 'T' : 't');
  for (std::size_t i = 0; i < id_digits; ++i) {
    out[p++] = kHex[(f.id >> (4 * (id_digits - 1 - i))) & 0xFu];
  }
  out[p++] = static_cast<char>('0' + f.len);
  for (std::size_t i = 0; i < data_digits / 2; ++i) {
    out[p++] = kHex[f.data[i] >> 4];
    out[p++] = kHex[f.data[i] & 0xFu];
  }
  out[p++] = kSlcanEnd;
  *length = p;
  return SlcanEncodeStatus::kOk;
}

SlcanEvent slcan_decode_line(const char* line, std::size_t length, CanFrame& frame, SlcanError* error) {
  *error = SlcanError::kNone;
  if (length == 0) return SlcanEvent::kEmpty;
  const char kind = line[0];
  if (kind != 't' && kind != 'T' && kind != 'r' && kind != 'R') {
    if (is_letter(kind)) return SlcanEvent::kCommand;
    *error = SlcanError::kBadChar;
    return SlcanEvent::kError;
  }
  const bool extended = kind == 'T' || kind == 'R';
  const bool remote = kind == 'r' || kind == 'R';
  const std::size_t id_digits = extended ? 8 : 3;
  if (length < 1 + id_digits + 1) {
    *error = SlcanError::kBadLength;
    return SlcanEvent::kError;
  }
  std::uint32_t id = 0;
  std::uint32_t len = 0;
  if (!parse_hex(line + 1, id_digits, &id) || !parse_hex(line + 1 + id_digits, 1, &len)) {
    *error = SlcanError::kBadHex;
    return SlcanEvent::kError;
  }
  if (len > CanFrame::kClassicMaxLength) {
    *error = SlcanError::kBadLength;
    return SlcanEvent::kError;
  }
  if (id > (extended ? CanFrame::kExtendedIdMask : CanFrame::kStandardIdMask)) {
    *error = SlcanError::kBadId;
    return SlcanEvent::kError;
  }
  const std::size_t head = 1 + id_digits + 1;
  const std::size_t data_digits = remote ? 0 : 2u * len;
  // Exactly the data, or the data and a 4-digit timestamp (ignored).
  if (length != head + data_digits && length != head + data_digits + 4) {
    *error = SlcanError::kBadLength;
    return SlcanEvent::kError;
  }
  CanFrame f;
  f.id = id;
  f.len = static_cast<std::uint8_t>(len);
  f.flags = static_cast<std::uint8_t>((extended ? CanFrame::kExtended : 0) | (remote ? CanFrame::kRemote : 0));
  for (std::size_t i = 0; i < data_digits / 2; ++i) {
    std::uint32_t b = 0;
    if (!parse_hex(line + head + 2 * i, 2, &b)) {
      *error = SlcanError::kBadHex;
      return SlcanEvent::kError;
    }
    f.data[i] = static_cast<std::uint8_t>(b);
  }
  std::uint32_t stamp = 0;
  if (length == head + data_digits + 4 && !parse_hex(line + head + data_digits, 4, &stamp)) {
    *error = SlcanError::kBadHex;
    return SlcanEvent::kError;
  }
  frame = f;
  return SlcanEvent::kFrame;
}

SlcanEvent SlcanDecoder::end_line(CanFrame& frame) {
  const std::size_t n = length_;
  const bool overflow = overflow_;
  length_ = 0;
  overflow_ = false;
  line_[n] = '\0';
  if (overflow) {
    error_ = SlcanError::kTooLong;
    ++errors_;
    return SlcanEvent::kError;
  }
  const SlcanEvent e = slcan_decode_line(line_, n, frame, &error_);
  if (e == SlcanEvent::kFrame) ++frames_;
  if (e == SlcanEvent::kError) ++errors_;
  if (e == SlcanEvent::kCommand) command_length_ = n;
  return e;
}

SlcanEvent SlcanDecoder::push(std::uint8_t byte, CanFrame& frame) {
  const char c = static_cast<char>(byte);
  if (c == kSlcanEnd) return end_line(frame);
  if (c == '\n') return SlcanEvent::kNone;
  if (c == kSlcanError) {  // the other end's error response; a partial line is dropped
    length_ = 0;
    overflow_ = false;
    return SlcanEvent::kAlarm;
  }
  if (length_ < kSlcanMaxLine - 1) {
    line_[length_++] = c;
  } else {
    overflow_ = true;  // keep consuming until the CR, then report once
  }
  return SlcanEvent::kNone;
}

}  // namespace hqpctl::hal
