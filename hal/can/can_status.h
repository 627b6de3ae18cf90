#pragma once
// Status values of every CAN bus: errors are values, never exceptions.
#include <cstdint>

namespace hqpctl::hal {

/// Result of CanBus::send. Only kOk means the frame was queued for transmission.
enum class TxStatus : std::uint8_t {
  kOk = 0,
  kTxFull = 1,        // transmit queue full after the bus's bounded retry (ENOBUFS)
  kBusOff = 2,        // controller is bus-off: nothing can be sent until it recovers
  kLinkDown = 3,      // interface down / not open (ENETDOWN)
  kInvalidFrame = 4,  // id out of range, len > 8, or an error frame
  kIoError = 5,       // any other OS or driver error (counted)
};

/// Result of CanBus::receive. Only kOk fills the output frame.
enum class RxStatus : std::uint8_t {
  kOk = 0,
  kTimeout = 1,   // nothing arrived within the timeout (also: timeout 0 and queue empty)
  kLinkDown = 2,  // interface down / not open
  kIoError = 3,
};

/// Error state of the controller (ISO 11898 fault confinement) plus the link state.
enum class BusState : std::uint8_t {
  kErrorActive = 0,   // normal
  kErrorWarning = 1,  // an error counter passed 96: still working
  kErrorPassive = 2,  // an error counter passed 127: still working, degraded
  kBusOff = 3,        // TEC passed 255: the controller left the bus
  kLinkDown = 4,      // interface administratively down or closed
};

constexpr bool can_transmit(BusState s) { return s != BusState::kBusOff && s != BusState::kLinkDown; }

/// Counters every bus keeps. Monotonic; wrap at 2^32.
struct BusCounters {
  std::uint32_t tx_frames = 0;         // frames accepted by send()
  std::uint32_t tx_full = 0;           // send() calls that gave kTxFull
  std::uint32_t tx_retries = 0;        // retries inside send() after a full queue
  std::uint32_t tx_errors = 0;         // send() calls that gave kBusOff/kLinkDown/kIoError/kInvalid
  std::uint32_t rx_frames = 0;         // data/remote frames delivered by receive()
  std::uint32_t rx_overflow = 0;       // frames lost because a receive queue was full
  std::uint32_t rx_filtered = 0;       // frames dropped by the acceptance filter (software filters)
  std::uint32_t error_frames = 0;      // error frames seen (mapped to BusState)
  std::uint32_t bus_off_events = 0;    // transitions into kBusOff
  std::uint32_t link_down_events = 0;  // transitions into kLinkDown
  std::uint32_t link_recoveries = 0;   // transitions out of kLinkDown / kBusOff
};

}  // namespace hqpctl::hal
