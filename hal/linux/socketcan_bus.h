#pragma once
// SocketCanBus: the CanBus on a Linux SocketCAN interface (can0, vcan0, ...). Host only.
//
//   SocketCanBus bus;
//   SocketCanOptions opt;                 // filters, error frames, TX retry bound
//   if (bus.open("vcan0", opt) != SocketCanOpenStatus::kOk) ...;
//   bus.send(frame);                      // never blocks (see below)
//   bus.receive(frame, 1000);             // waits at most 1 ms (poll)
//
// - PF_CAN raw socket, non-blocking, bound to the interface by name.
// - CAN_RAW_FILTER from options.filters (kernel-side filtering: drive ids only);
//   CAN_RAW_ERR_FILTER for bus-off, controller (warning/passive/active) and restart error frames,
//   mapped to state(): bus-off -> kBusOff, passive -> kErrorPassive, warning -> kErrorWarning,
//   "back to error active"/restarted -> kErrorActive. Error frames are counted, never returned.
// - Receive timestamps: SO_TIMESTAMPNS (CLOCK_REALTIME, ns) into CanFrame::timestamp_ns; compare
//   with SocketCanBus::clock_ns().
// - send(): one non-blocking write. A full TX queue (ENOBUFS from the qdisc, e.g. the default
//   txqueuelen of 10 on a real controller) or a full socket buffer (EAGAIN) is retried at most
//   options.tx_retries times, waiting tx_retry_wait_us each; then kTxFull. Worst case of send():
//   tx_retries * tx_retry_wait_us plus tx_retries + 1 syscalls. Never an unbounded block.
// - ENETDOWN (interface down) -> kLinkDown from send/receive, state() kLinkDown, counted.
//   While down, every send/receive first checks the link (one SIOCGIFFLAGS ioctl) and returns
//   kLinkDown at once if it is still down; when it is up again the bus recovers by itself
//   (re-binding if the interface was re-created with a new index) and counts link_recoveries.
// No heap (fixed filter table); not copyable; closes its socket on destruction.
#include <cstddef>
#include <cstdint>

#include "hal/can/can_bus.h"
#include "hal/can/can_filter.h"

namespace hqpctl::hal {

struct SocketCanOptions {
  static constexpr std::size_t kMaxFilters = 32;
  CanFilterList filters{};              // copied by open(); empty = receive everything
  bool error_frames = true;             // subscribe to error frames (state tracking)
  bool receive_own = false;             // CAN_RAW_RECV_OWN_MSGS: see our own frames
  std::uint32_t tx_retries = 2;         // retries after ENOBUFS/EAGAIN before kTxFull
  std::uint32_t tx_retry_wait_us = 50;  // wait before each retry
};

enum class SocketCanOpenStatus : std::uint8_t {
  kOk = 0,
  kNoCanSupport = 1,     // socket(PF_CAN) failed: kernel without CAN (EAFNOSUPPORT)
  kNoSuchInterface = 2,  // unknown interface name
  kBadArgument = 3,      // name too long, too many filters
  kSocketError = 4,      // setsockopt/bind failed (errno in last_errno())
};

class SocketCanBus final : public CanBus {
 public:
  SocketCanBus() = default;
  ~SocketCanBus() { close(); }
  SocketCanBus(const SocketCanBus&) = delete;
  SocketCanBus& operator=(const SocketCanBus&) = delete;

  SocketCanOpenStatus open(const char* ifname, const SocketCanOptions& options = SocketCanOptions{});
  void close();
  bool is_open() const { return fd_ >= 0; }

  TxStatus send(const CanFrame& frame) override;
  RxStatus receive(CanFrame& out, std::uint32_t timeout_us) override;
  BusState state() const override { return state_; }
  BusCounters counters() const override { return counters_; }

  /// Re-checks the interface (SIOCGIFFLAGS); recovers from kLinkDown when it is up. True if up.
  bool check_link();
  /// The clock of CanFrame::timestamp_ns (CLOCK_REALTIME), for reply ages.
  static std::int64_t clock_ns();
  int last_errno() const { return last_errno_; }
  int fd() const { return fd_; }

 private:
  SocketCanOpenStatus open_socket();
  void set_state(BusState s);
  void handle_error_frame(std::uint32_t can_id, const std::uint8_t* data);
  void mark_link_down();

  int fd_ = -1;
  int ifindex_ = 0;
  char ifname_[16] = {};
  CanFilter filters_[SocketCanOptions::kMaxFilters] = {};
  std::size_t filter_count_ = 0;
  SocketCanOptions options_{};
  BusState state_ = BusState::kLinkDown;
  BusCounters counters_{};
  int last_errno_ = 0;
};

}  // namespace hqpctl::hal
