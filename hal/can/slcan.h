#pragma once
// SLCAN: CAN frames as ASCII lines on a serial link, in the framing of Lawicel's CAN232/CANUSB
// that USB-CAN adapters and Linux's slcan driver (slcand, can-utils) use. One line per frame,
// ended by a carriage return (CR, 0x0D):
//
//   t iii l dd..      standard data frame: 3 hex digits of id, 1 digit length 0..8, 2 per byte
//   T iiiiiiii l dd.. extended data frame: 8 hex digits of id
//   r iii l           standard remote frame (no data)
//   R iiiiiiii l      extended remote frame
//
// e.g. id 0x123, bytes 11 22 33: "t1233112233\r". Encoding writes upper-case hex, decoding
// accepts either case. A frame line may carry a 4-digit timestamp after the data (adapters with
// timestamps on, Lawicel's "Z1"): accepted and ignored. Any other line starting with a letter is
// a command (O open, C close, S0..S8 bit rate, V version, ...): the decoder hands it over
// (SlcanEvent::kCommand) and the caller answers CR (done) or BEL (0x07, error), as an adapter
// does. LF is ignored (CR LF line ends work). A line longer than the longest valid one, a bad
// hex digit, a length above 8 or an id beyond its format is an error (kError): the decoder
// drops the line and starts again after the next CR.
//
// Target side: no heap, fixed buffers, O(1) per byte. Used by firmware (the serial link of the
// processor-in-the-loop image) and host_sim (the host end of that link).
#include <cstddef>
#include <cstdint>

#include "hal/can/can_frame.h"

namespace hqpctl::hal {

inline constexpr char kSlcanEnd = '\r';
inline constexpr char kSlcanError = '\a';
// Longest line: 'T', 8 id digits, length digit, 16 data digits, 4 timestamp digits, CR.
inline constexpr std::size_t kSlcanMaxLine = 1 + 8 + 1 + 16 + 4 + 1;

enum class SlcanEncodeStatus : std::uint8_t {
  kOk = 0,
  kInvalidFrame = 1,  // error frame, len > 8, or id beyond its format
  kBufferTooSmall = 2,
};

// Writes the line of `frame` (with its CR) to out; *length = characters written (0 on error).
SlcanEncodeStatus slcan_encode(const CanFrame& frame, char* out, std::size_t capacity, std::size_t* length);

enum class SlcanEvent : std::uint8_t {
  kNone = 0,     // byte consumed, line not complete
  kFrame = 1,    // a frame line ended: the frame is in `frame`
  kCommand = 2,  // a command line ended: command() / command_length()
  kError = 3,    // a malformed line ended (or overflowed): error() says why
  kEmpty = 4,    // an empty line (a lone CR: the adapter's "OK", or a keep-alive)
  kAlarm = 5,    // BEL: the other end's error response
};

enum class SlcanError : std::uint8_t {
  kNone = 0,
  kTooLong = 1,    // more than kSlcanMaxLine - 1 characters before the CR
  kBadHex = 2,     // a non-hex character where a digit belongs
  kBadLength = 3,  // length digit above 8, or the line's size does not match it
  kBadId = 4,      // standard id above 0x7FF or extended id above 0x1FFFFFFF
  kBadChar = 5,    // a line starting with something other than a letter
};

class SlcanDecoder {
 public:
  // Feeds one byte. On kFrame the decoded frame is written to `frame` (timestamp 0).
  SlcanEvent push(std::uint8_t byte, CanFrame& frame);

  const char* command() const { return line_; }  // valid after kCommand, NUL-terminated
  std::size_t command_length() const { return command_length_; }
  SlcanError error() const { return error_; }
  std::uint32_t frames() const { return frames_; }
  std::uint32_t errors() const { return errors_; }

 private:
  SlcanEvent end_line(CanFrame& frame);

  char line_[kSlcanMaxLine + 1] = {};
  std::size_t length_ = 0;
  std::size_t command_length_ = 0;
  bool overflow_ = false;
  SlcanError error_ = SlcanError::kNone;
  std::uint32_t frames_ = 0;
  std::uint32_t errors_ = 0;
};

// Decodes one complete line without its CR (what SlcanDecoder does at the CR). kFrame,
// kCommand, kEmpty or kError (with *error set).
SlcanEvent slcan_decode_line(const char* line, std::size_t length, CanFrame& frame, SlcanError* error);

}  // namespace hqpctl::hal
