// Line-buffered text output over semihosting, with number formatting that needs no heap.
// Why not printf: newlib-nano's printf allocates (its stdio buffers come from malloc and its
// float conversion uses dtoa's heap bigints), and the images prove "no heap at all" by
// trapping malloc and _sbrk. This formatter uses a fixed buffer on the object.
#pragma once

#include <cstddef>
#include <cstdint>

namespace hqpctl::firmware {

class Console {
 public:
  Console() = default;
  Console(const Console&) = delete;
  Console& operator=(const Console&) = delete;
  ~Console() { flush(); }

  Console& text(const char* s);
  Console& character(char c);
  Console& integer(std::int64_t v);
  Console& unsigned_integer(std::uint64_t v);
  Console& hex(std::uint32_t v);  // 0x%08x
  // Scientific notation with `digits` significant digits (1..17), e.g. -1.0625000e+01;
  // exact ties round half up (printf: half to even).
  // NaN and Inf print as "nan", "inf", "-inf". Formatting is done in the scalar's own
  // precision (float or double), so the last digit of a float may be off by one.
  Console& scalar(float v, int digits = 8);
  Console& scalar(double v, int digits = 12);
  Console& newline();
  void flush();

 private:
  static constexpr std::size_t kCapacity = 160;  // one line of a report; longer lines wrap
  char buffer_[kCapacity + 1] = {};
  std::size_t length_ = 0;
};

}  // namespace hqpctl::firmware
