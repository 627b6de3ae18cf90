// Deepest stack use since reset, from the pattern the reset handler paints on the stack.
#pragma once

#include <cstddef>
#include <cstdint>

namespace hqpctl::firmware {

inline constexpr std::uint32_t kStackPaint = 0x5AFE57ACu;

// Bytes of the stack that have been written since reset (high-water mark), and the usable
// size (without the MPU guard).
std::size_t stack_high_water();
std::size_t stack_size();

}  // namespace hqpctl::firmware
