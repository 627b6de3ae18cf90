// The firmware console's number formatting (firmware/target/console.cpp), checked on the
// host against the C library: integers and hex exactly as printf prints them; scientific
// notation exactly for values whose decimal form is short, and otherwise parsed back with
// strtod and compared with the value (the formatter scales by powers of ten in the scalar's
// own precision, so its last digit may differ from printf's correctly rounded one).
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <random>
#include <string>

#include "CppUTest/TestHarness.h"
#include "fake_semihosting.h"
#include "firmware/target/console.h"

namespace {

using hqpctl::firmware::Console;

template <typename F>
std::string format(F&& write) {
  hqpctl::test::take_console_output();
  {
    Console out;
    write(out);
  }  // the destructor flushes
  return hqpctl::test::take_console_output();
}

std::string printf_e(double v, int digits) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*e", digits - 1, v);
  return buffer;
}

}  // namespace

TEST_GROUP(FirmwareConsole){};

TEST(FirmwareConsole, IntegersMatchPrintf) {
  const std::int64_t values[] = {0,
                                 1,
                                 -1,
                                 9,
                                 10,
                                 42,
                                 -1234567890123LL,
                                 std::numeric_limits<std::int64_t>::max(),
                                 std::numeric_limits<std::int64_t>::min()};
  for (std::int64_t v : values) {
    char expected[32];
    std::snprintf(expected, sizeof expected, "%" PRId64, v);
    STRCMP_EQUAL(expected, format([&](Console& c) { c.integer(v); }).c_str());
  }
  char expected[32];
  std::snprintf(expected, sizeof expected, "%" PRIu64, std::numeric_limits<std::uint64_t>::max());
  STRCMP_EQUAL(expected,
               format([](Console& c) { c.unsigned_integer(std::numeric_limits<std::uint64_t>::max()); }).c_str());
}

TEST(FirmwareConsole, HexMatchesPrintf) {
  const std::uint32_t values[] = {0u, 1u, 0xABCDEFu, 0xFFFFFFFFu, 0x20000000u};
  for (std::uint32_t v : values) {
    char expected[16];
    std::snprintf(expected, sizeof expected, "0x%08" PRIx32, v);
    STRCMP_EQUAL(expected, format([&](Console& c) { c.hex(v); }).c_str());
  }
}

TEST(FirmwareConsole, ShortDecimalsMatchPrintfExactly) {
  const double values[] = {0.0,   1.0,  -1.0,   0.25,      1.5,      -10.625, 3.375,
                           100.0, 1e20, -1e-20, 2398.4159, 749250.0, 0.5,     12345.0};
  for (double v : values) {
    for (int digits : {8, 12}) {  // more digits than any of the values has: no rounding ties
      STRCMP_EQUAL(printf_e(v, digits).c_str(), format([&](Console& c) { c.scalar(v, digits); }).c_str());
    }
  }
  STRCMP_EQUAL(printf_e(0.25, 8).c_str(), format([](Console& c) { c.scalar(0.25f, 8); }).c_str());
}

// Documented difference: an exact tie rounds half up here, half to even in glibc's printf.
TEST(FirmwareConsole, TiesRoundHalfUp) {
  STRCMP_EQUAL("3e-01", format([](Console& c) { c.scalar(0.25, 1); }).c_str());
  STRCMP_EQUAL("-1.063e+01", format([](Console& c) { c.scalar(-10.625, 4); }).c_str());
  STRCMP_EQUAL("1.0e+01", format([](Console& c) { c.scalar(9.96, 2); }).c_str());  // carry
}

TEST(FirmwareConsole, NonFiniteValues) {
  STRCMP_EQUAL("nan", format([](Console& c) { c.scalar(std::nan("")); }).c_str());
  STRCMP_EQUAL("inf", format([](Console& c) { c.scalar(HUGE_VAL); }).c_str());
  STRCMP_EQUAL("-inf", format([](Console& c) { c.scalar(-HUGE_VALF); }).c_str());
}

// Random values over the whole exponent range: the printed text, read back, must be the
// value to within one unit of the last printed digit (double, 12 digits) or two (float,
// 7 digits: float scaling loses a little more).
TEST(FirmwareConsole, RandomValuesReadBackWithinLastDigit) {
  std::mt19937_64 rng(20261214);
  std::uniform_real_distribution<double> mantissa(1.0, 10.0);
  std::uniform_int_distribution<int> exponent(-300, 300);
  std::uniform_int_distribution<int> exponent_f(-35, 35);
  int checked = 0;
  for (int i = 0; i < 5000; ++i) {
    const double v = (i % 2 ? -1.0 : 1.0) * mantissa(rng) * std::pow(10.0, exponent(rng));
    const std::string text = format([&](Console& c) { c.scalar(v, 12); });
    const double back = std::strtod(text.c_str(), nullptr);
    const double tolerance = std::fabs(v) * 1e-11;
    if (std::fabs(back - v) > tolerance) FAIL(("double " + printf_e(v, 17) + " printed as " + text).c_str());
    const float f = static_cast<float>(mantissa(rng) * std::pow(10.0, exponent_f(rng)));
    const std::string text_f = format([&](Console& c) { c.scalar(f, 7); });
    const double back_f = std::strtod(text_f.c_str(), nullptr);
    if (std::fabs(back_f - static_cast<double>(f)) > static_cast<double>(f) * 2e-6)
      FAIL(("float " + printf_e(static_cast<double>(f), 9) + " printed as " + text_f).c_str());
    checked += 2;
  }
  LONGS_EQUAL(10000, checked);
}

TEST(FirmwareConsole, LongLinesAreNotTruncated) {
  const std::string text = format([](Console& c) {
    for (int i = 0; i < 100; ++i) c.text("0123456789");
  });
  LONGS_EQUAL(1000, static_cast<long>(text.size()));
}
