// hal/can/slcan.h against lines written by hand from the Lawicel CAN232/CANUSB framing
// ("t" iii l dd.., "T" iiiiiiii l dd.., "r"/"R" remote, CR-terminated), not produced by the
// encoder under test: encoding, decoding, and the decoder's recovery after a bad line.
#include <cstring>
#include <string>

#include "CppUTest/TestHarness.h"
#include "hal/can/slcan.h"

namespace {

using hqpctl::hal::CanFrame;
using hqpctl::hal::SlcanDecoder;
using hqpctl::hal::SlcanError;
using hqpctl::hal::SlcanEvent;

CanFrame frame(std::uint32_t id, std::uint8_t flags, std::uint8_t len, const char* bytes) {
  CanFrame f;
  f.id = id;
  f.flags = flags;
  f.len = len;
  if (bytes != nullptr) std::memcpy(f.data, bytes, len);
  return f;
}

std::string encode(const CanFrame& f) {
  char buf[hqpctl::hal::kSlcanMaxLine + 1] = {};
  std::size_t n = 0;
  CHECK(hqpctl::hal::slcan_encode(f, buf, sizeof(buf), &n) == hqpctl::hal::SlcanEncodeStatus::kOk);
  return std::string(buf, n);
}

// Feeds a whole string; returns the last event that was not kNone.
SlcanEvent feed(SlcanDecoder& d, const char* s, CanFrame& out) {
  SlcanEvent last = SlcanEvent::kNone;
  for (const char* p = s; *p != '\0'; ++p) {
    const SlcanEvent e = d.push(static_cast<std::uint8_t>(*p), out);
    if (e != SlcanEvent::kNone) last = e;
  }
  return last;
}

}  // namespace

TEST_GROUP(Slcan){};

TEST(Slcan, EncodesTheLawicelLines) {
  STRCMP_EQUAL("t1233112233\r", encode(frame(0x123, 0, 3, "\x11\x22\x33")).c_str());
  STRCMP_EQUAL("T1ABCDEF08DEADBEEF00010203\r",
               encode(frame(0x1ABCDEF0, CanFrame::kExtended, 8, "\xDE\xAD\xBE\xEF\x00\x01\x02\x03")).c_str());
  STRCMP_EQUAL("t7FF0\r", encode(frame(0x7FF, 0, 0, nullptr)).c_str());
  STRCMP_EQUAL("r0012\r", encode(frame(0x001, CanFrame::kRemote, 2, nullptr)).c_str());
  STRCMP_EQUAL("R000000050\r", encode(frame(5, CanFrame::kExtended | CanFrame::kRemote, 0, nullptr)).c_str());
}

TEST(Slcan, RefusesFramesItCannotWrite) {
  char buf[64];
  std::size_t n = 99;
  CHECK(hqpctl::hal::slcan_encode(frame(0x800, 0, 0, nullptr), buf, sizeof(buf), &n) ==
        hqpctl::hal::SlcanEncodeStatus::kInvalidFrame);  // beyond 11 bits
  UNSIGNED_LONGS_EQUAL(0, n);
  CHECK(hqpctl::hal::slcan_encode(frame(1, CanFrame::kError, 0, nullptr), buf, sizeof(buf), &n) ==
        hqpctl::hal::SlcanEncodeStatus::kInvalidFrame);
  CHECK(hqpctl::hal::slcan_encode(frame(0x123, 0, 3, "\x11\x22\x33"), buf, 11, &n) ==
        hqpctl::hal::SlcanEncodeStatus::kBufferTooSmall);  // 12 characters with the CR
}

TEST(Slcan, DecodesFramesInEitherCaseWithOrWithoutTimestamp) {
  SlcanDecoder d;
  CanFrame f;
  CHECK(feed(d, "t1233112233\r", f) == SlcanEvent::kFrame);
  UNSIGNED_LONGS_EQUAL(0x123, f.id);
  UNSIGNED_LONGS_EQUAL(3, f.len);
  UNSIGNED_LONGS_EQUAL(0, f.flags);
  UNSIGNED_LONGS_EQUAL(0x33, f.data[2]);
  CHECK(feed(d, "T1abcdef02beef\r\n", f) == SlcanEvent::kFrame);  // lower case, CR LF
  UNSIGNED_LONGS_EQUAL(0x1ABCDEF0, f.id);
  CHECK(f.extended());
  UNSIGNED_LONGS_EQUAL(0xEF, f.data[1]);
  CHECK(feed(d, "t12320102ABCD\r", f) == SlcanEvent::kFrame);  // 4-digit timestamp after the data
  UNSIGNED_LONGS_EQUAL(2, f.len);
  UNSIGNED_LONGS_EQUAL(0x02, f.data[1]);
  CHECK(feed(d, "r0012\r", f) == SlcanEvent::kFrame);
  CHECK(f.remote());
  UNSIGNED_LONGS_EQUAL(2, f.len);
  UNSIGNED_LONGS_EQUAL(4, d.frames());
}

TEST(Slcan, CommandsEmptyLinesAndAlarms) {
  SlcanDecoder d;
  CanFrame f;
  CHECK(feed(d, "S6\r", f) == SlcanEvent::kCommand);
  STRCMP_EQUAL("S6", d.command());
  UNSIGNED_LONGS_EQUAL(2, d.command_length());
  CHECK(feed(d, "\r", f) == SlcanEvent::kEmpty);
  CHECK(d.push(0x07, f) == SlcanEvent::kAlarm);
}

TEST(Slcan, BadLinesAreErrorsAndTheNextLineDecodes) {
  struct Case {
    const char* line;
    SlcanError error;
  };
  const Case cases[] = {
      {"t12G1AA\r", SlcanError::kBadHex},
      {"t1239\r", SlcanError::kBadLength},
      {"t123311\r", SlcanError::kBadLength},
      {"t8000\r", SlcanError::kBadId},
      {"T200000000\r", SlcanError::kBadId},
      {"1231\r", SlcanError::kBadChar},
      {"T1234567881122334455667788AAAAAAAA\r", SlcanError::kTooLong},
  };
  SlcanDecoder d;
  CanFrame f;
  for (const Case& c : cases) {
    CHECK_TEXT(feed(d, c.line, f) == SlcanEvent::kError, c.line);
    CHECK_TEXT(d.error() == c.error, c.line);
    CHECK(feed(d, "t0011FF\r", f) == SlcanEvent::kFrame);  // recovered at the CR
    UNSIGNED_LONGS_EQUAL(0xFF, f.data[0]);
  }
  UNSIGNED_LONGS_EQUAL(7, d.errors());
}

TEST(Slcan, EncodeThenDecodeIsTheIdentityOverIdsAndLengths) {
  SlcanDecoder d;
  const std::uint32_t ids[] = {0, 1, 0x7FF, 0x800, 0x1FFFFFFF};
  for (std::uint32_t id : ids) {
    for (std::uint8_t len = 0; len <= 8; ++len) {
      const std::uint8_t flags = id > 0x7FF ? CanFrame::kExtended : 0;
      CanFrame in = frame(id, flags, len, "\x01\x23\x45\x67\x89\xAB\xCD\xEF");
      const std::string line = encode(in);
      CanFrame out;
      CHECK(feed(d, line.c_str(), out) == SlcanEvent::kFrame);
      UNSIGNED_LONGS_EQUAL(in.id, out.id);
      UNSIGNED_LONGS_EQUAL(in.len, out.len);
      UNSIGNED_LONGS_EQUAL(in.flags, out.flags);
      MEMCMP_EQUAL(in.data, out.data, len);
    }
  }
}
