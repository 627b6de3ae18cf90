#include "firmware/target/console.h"

#include "firmware/target/semihosting.h"

namespace hqpctl::firmware {
namespace {

// Decimal scientific formatting in the precision of T. Normalises v into [1, 10) by
// repeated scaling with powers of ten (bounded: at most ~40 steps for float, ~330 for
// double), then emits digits with rounding on the last one.
template <typename T>
void format_scientific(Console& out, T v, int digits) {
  if (v != v) {
    out.text("nan");
    return;
  }
  if (v < T(0)) {
    out.character('-');
    v = -v;
  }
  if (v > T(0) && v * T(0.5) == v) {  // only infinity is unchanged by halving
    out.text("inf");
    return;
  }
  if (digits < 1) digits = 1;
  if (digits > 17) digits = 17;
  int exponent = 0;
  if (v != T(0)) {
    while (v >= T(1e8)) {
      v /= T(1e8);
      exponent += 8;
    }
    while (v >= T(10)) {
      v /= T(10);
      exponent += 1;
    }
    while (v < T(1e-8)) {
      v *= T(1e8);
      exponent -= 8;
    }
    while (v < T(1)) {
      v *= T(10);
      exponent -= 1;
    }
  }
  // Collect digits, then round half up on the next one.
  char d[18] = {};
  for (int i = 0; i < digits; ++i) {
    int digit = static_cast<int>(v);
    if (digit > 9) digit = 9;
    if (digit < 0) digit = 0;
    d[i] = static_cast<char>(digit);
    v = (v - T(digit)) * T(10);
  }
  if (v >= T(5)) {
    int i = digits - 1;
    while (i >= 0 && d[i] == 9) {
      d[i] = 0;
      --i;
    }
    if (i >= 0) {
      d[i] = static_cast<char>(d[i] + 1);
    } else {  // 9.99.. rounded up to 10.0..
      d[0] = 1;
      for (int k = 1; k < digits; ++k) d[k] = 0;
      exponent += 1;
    }
  }
  out.character(static_cast<char>('0' + d[0]));
  if (digits > 1) {
    out.character('.');
    for (int i = 1; i < digits; ++i) out.character(static_cast<char>('0' + d[i]));
  }
  out.character('e');
  out.character(exponent < 0 ? '-' : '+');
  const int magnitude = exponent < 0 ? -exponent : exponent;
  if (magnitude >= 100) out.character(static_cast<char>('0' + magnitude / 100));
  out.character(static_cast<char>('0' + (magnitude / 10) % 10));
  out.character(static_cast<char>('0' + magnitude % 10));
}

}  // namespace

Console& Console::character(char c) {
  if (length_ == kCapacity) flush();
  buffer_[length_++] = c;
  return *this;
}

Console& Console::text(const char* s) {
  while (*s != '\0') character(*s++);
  return *this;
}

Console& Console::unsigned_integer(std::uint64_t v) {
  char digits[21];
  int n = 0;
  do {
    digits[n++] = static_cast<char>('0' + static_cast<int>(v % 10u));
    v /= 10u;
  } while (v != 0u);
  while (n > 0) character(digits[--n]);
  return *this;
}

Console& Console::integer(std::int64_t v) {
  if (v < 0) {
    character('-');
    // Negate in unsigned arithmetic so INT64_MIN is fine.
    return unsigned_integer(~static_cast<std::uint64_t>(v) + 1u);
  }
  return unsigned_integer(static_cast<std::uint64_t>(v));
}

Console& Console::hex(std::uint32_t v) {
  static const char kDigits[] = "0123456789abcdef";
  text("0x");
  for (int shift = 28; shift >= 0; shift -= 4) character(kDigits[(v >> shift) & 0xFu]);
  return *this;
}

Console& Console::scalar(float v, int digits) {
  format_scientific<float>(*this, v, digits);
  return *this;
}

Console& Console::scalar(double v, int digits) {
  format_scientific<double>(*this, v, digits);
  return *this;
}

Console& Console::newline() {
  character('\n');
  flush();
  return *this;
}

void Console::flush() {
  if (length_ == 0) return;
  buffer_[length_] = '\0';
  semihost_write(buffer_);
  length_ = 0;
}

}  // namespace hqpctl::firmware
