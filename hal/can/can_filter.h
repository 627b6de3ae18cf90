#pragma once
// Acceptance filters with SocketCAN's semantics (so the same table configures CAN_RAW_FILTER,
// a loopback port, or an MCU peripheral): a frame passes a filter when
// (frame.id & mask) == (filter.id & mask) and the id format (standard/extended) matches.
// An empty list accepts everything.
#include <cstddef>
#include <cstdint>

#include "hal/can/can_frame.h"

namespace hqpctl::hal {

struct CanFilter {
  std::uint32_t id = 0;
  std::uint32_t mask = CanFrame::kStandardIdMask;
  bool extended = false;
};

/// Non-owning view of a filter table (the table lives in the caller's fixed storage).
struct CanFilterList {
  const CanFilter* items = nullptr;
  std::size_t count = 0;
};

constexpr bool filter_matches(const CanFilter& f, const CanFrame& frame) {
  return f.extended == frame.extended() && (frame.id & f.mask) == (f.id & f.mask);
}

constexpr bool filters_accept(CanFilterList list, const CanFrame& frame) {
  if (list.count == 0) return true;
  for (std::size_t i = 0; i < list.count; ++i) {
    if (filter_matches(list.items[i], frame)) return true;
  }
  return false;
}

}  // namespace hqpctl::hal
