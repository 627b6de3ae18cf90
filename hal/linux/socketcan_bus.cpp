#include "hal/linux/socketcan_bus.h"

#include <errno.h>
#include <fcntl.h>
#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include <cstring>

namespace hqpctl::hal {
namespace {

void sleep_us(std::uint32_t us) {
  timespec ts{static_cast<time_t>(us / 1000000u), static_cast<long>(us % 1000000u) * 1000L};
  while (nanosleep(&ts, &ts) != 0 && errno == EINTR) {
  }
}

// Waits for `events` at most timeout_us. >0 ready, 0 timeout, <0 error (revents in *revents).
int wait_fd(int fd, short events, std::uint32_t timeout_us, short* revents) {
  pollfd p{fd, events, 0};
  timespec ts{static_cast<time_t>(timeout_us / 1000000u), static_cast<long>(timeout_us % 1000000u) * 1000L};
  int r;
  do {
    r = ppoll(&p, 1, &ts, nullptr);  // a signal restarts the wait with the remaining time
  } while (r < 0 && errno == EINTR);
  *revents = p.revents;
  return r;
}

// Deadlines use the monotonic clock: a wall-clock step must not stretch a timeout.
std::int64_t monotonic_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

}  // namespace

std::int64_t SocketCanBus::clock_ns() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

SocketCanOpenStatus SocketCanBus::open(const char* ifname, const SocketCanOptions& options) {
  close();
  if (ifname == nullptr || std::strlen(ifname) >= sizeof(ifname_) ||
      options.filters.count > SocketCanOptions::kMaxFilters) {
    return SocketCanOpenStatus::kBadArgument;
  }
  std::strncpy(ifname_, ifname, sizeof(ifname_) - 1);
  options_ = options;
  filter_count_ = options.filters.count;
  for (std::size_t i = 0; i < filter_count_; ++i) filters_[i] = options.filters.items[i];
  options_.filters = CanFilterList{filters_, filter_count_};
  return open_socket();
}

SocketCanOpenStatus SocketCanBus::open_socket() {
  if (fd_ >= 0) {
    ::close(fd_);
    fd_ = -1;
  }
  const int fd = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (fd < 0) {
    last_errno_ = errno;
    return SocketCanOpenStatus::kNoCanSupport;
  }
  const unsigned idx = if_nametoindex(ifname_);
  if (idx == 0) {
    last_errno_ = errno;
    ::close(fd);
    return SocketCanOpenStatus::kNoSuchInterface;
  }
  can_filter kf[SocketCanOptions::kMaxFilters];
  for (std::size_t i = 0; i < filter_count_; ++i) {
    const CanFilter& f = filters_[i];
    kf[i].can_id = f.extended ? ((f.id & CAN_EFF_MASK) | CAN_EFF_FLAG) : (f.id & CAN_SFF_MASK);
    // The mask includes the EFF flag so a standard filter never matches an extended frame
    // (and vice versa); RTR is not in the mask: remote frames pass like data frames.
    kf[i].can_mask = (f.extended ? (f.mask & CAN_EFF_MASK) : (f.mask & CAN_SFF_MASK)) | CAN_EFF_FLAG;
  }
  bool ok = true;
  if (filter_count_ > 0) {
    ok = ok && setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, kf,
                          static_cast<socklen_t>(sizeof(can_filter) * filter_count_)) == 0;
  }
  const can_err_mask_t err_mask =
      options_.error_frames ? (CAN_ERR_BUSOFF | CAN_ERR_CRTL | CAN_ERR_RESTARTED | CAN_ERR_TX_TIMEOUT) : 0;
  ok = ok && setsockopt(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &err_mask, sizeof(err_mask)) == 0;
  const int own = options_.receive_own ? 1 : 0;
  ok = ok && setsockopt(fd, SOL_CAN_RAW, CAN_RAW_RECV_OWN_MSGS, &own, sizeof(own)) == 0;
  const int on = 1;
  ok = ok && setsockopt(fd, SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof(on)) == 0;
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = static_cast<int>(idx);
  ok = ok && bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) == 0;
  if (!ok) {
    last_errno_ = errno;
    ::close(fd);
    return SocketCanOpenStatus::kSocketError;
  }
  fd_ = fd;
  ifindex_ = static_cast<int>(idx);
  state_ = BusState::kErrorActive;
  check_link();  // bound to an interface that is down: report it now, not at the first send
  return SocketCanOpenStatus::kOk;
}

void SocketCanBus::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  state_ = BusState::kLinkDown;
}

void SocketCanBus::set_state(BusState s) {
  if (s == state_) return;
  if (s == BusState::kBusOff) ++counters_.bus_off_events;
  if (s == BusState::kLinkDown) ++counters_.link_down_events;
  if (!can_transmit(state_) && can_transmit(s)) ++counters_.link_recoveries;
  state_ = s;
}

void SocketCanBus::mark_link_down() { set_state(BusState::kLinkDown); }

bool SocketCanBus::check_link() {
  if (fd_ < 0 && ifname_[0] == '\0') return false;
  ifreq ifr{};
  static_assert(sizeof(ifr.ifr_name) == sizeof(ifname_), "both IFNAMSIZ");
  std::memcpy(ifr.ifr_name, ifname_, sizeof(ifname_));
  const int probe = fd_ >= 0 ? fd_ : ::socket(PF_CAN, SOCK_RAW | SOCK_CLOEXEC, CAN_RAW);
  const bool up = probe >= 0 && ioctl(probe, SIOCGIFFLAGS, &ifr) == 0 && (ifr.ifr_flags & IFF_UP) != 0;
  const unsigned idx = up ? if_nametoindex(ifname_) : 0;
  if (probe >= 0 && probe != fd_) ::close(probe);
  if (!up) {
    mark_link_down();
    return false;
  }
  if (fd_ < 0 || static_cast<int>(idx) != ifindex_) {
    // Interface re-created (new index) or socket lost: bind a fresh socket.
    const BusState before = state_;
    if (open_socket() != SocketCanOpenStatus::kOk) {
      state_ = before;
      mark_link_down();
      return false;
    }
    state_ = before;
  }
  if (state_ == BusState::kLinkDown) {
    // Drop what a down link left in the socket's error slot.
    int err = 0;
    socklen_t len = sizeof(err);
    getsockopt(fd_, SOL_SOCKET, SO_ERROR, &err, &len);
    set_state(BusState::kErrorActive);
  }
  return true;
}

TxStatus SocketCanBus::send(const CanFrame& frame) {
  if (!is_valid_for_send(frame)) {
    ++counters_.tx_errors;
    return TxStatus::kInvalidFrame;
  }
  if (state_ == BusState::kLinkDown && !check_link()) {
    ++counters_.tx_errors;
    return TxStatus::kLinkDown;
  }
  can_frame kf{};
  kf.can_id = frame.id;
  if (frame.extended()) kf.can_id |= CAN_EFF_FLAG;
  if (frame.remote()) kf.can_id |= CAN_RTR_FLAG;
  kf.len = frame.len;
  std::memcpy(kf.data, frame.data, frame.len);
  for (std::uint32_t attempt = 0;; ++attempt) {
    const ssize_t n = ::send(fd_, &kf, sizeof(kf), MSG_DONTWAIT);
    if (n == static_cast<ssize_t>(sizeof(kf))) {
      ++counters_.tx_frames;
      if (state_ == BusState::kBusOff) set_state(BusState::kErrorActive);  // it went out: not bus-off
      return TxStatus::kOk;
    }
    const int e = n < 0 ? errno : EIO;
    last_errno_ = e;
    if (e == ENETDOWN || e == ENXIO || e == ENODEV) {
      mark_link_down();
      ++counters_.tx_errors;
      return TxStatus::kLinkDown;
    }
    if (e != ENOBUFS && e != EAGAIN && e != EINTR) {
      ++counters_.tx_errors;
      return TxStatus::kIoError;
    }
    if (attempt >= options_.tx_retries) {
      ++counters_.tx_full;
      return state_ == BusState::kBusOff ? TxStatus::kBusOff : TxStatus::kTxFull;
    }
    ++counters_.tx_retries;
    if (e == EAGAIN) {
      short rev = 0;
      wait_fd(fd_, POLLOUT, options_.tx_retry_wait_us, &rev);  // socket buffer: wait for room
    } else {
      sleep_us(options_.tx_retry_wait_us);  // qdisc full: POLLOUT says nothing about it
    }
  }
}

void SocketCanBus::handle_error_frame(std::uint32_t can_id, const std::uint8_t* data) {
  ++counters_.error_frames;
  if (can_id & CAN_ERR_BUSOFF) {
    set_state(BusState::kBusOff);
    return;
  }
  if (can_id & CAN_ERR_RESTARTED) set_state(BusState::kErrorActive);
  if (can_id & CAN_ERR_CRTL) {
    const std::uint8_t c = data[1];
    if (c & (CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE)) {
      set_state(BusState::kErrorPassive);
    } else if (c & (CAN_ERR_CRTL_RX_WARNING | CAN_ERR_CRTL_TX_WARNING)) {
      set_state(BusState::kErrorWarning);
    } else if (c & CAN_ERR_CRTL_ACTIVE) {
      set_state(BusState::kErrorActive);
    }
  }
}

RxStatus SocketCanBus::receive(CanFrame& out, std::uint32_t timeout_us) {
  if (state_ == BusState::kLinkDown && !check_link()) return RxStatus::kLinkDown;
  std::uint32_t remaining_us = timeout_us;
  const std::int64_t deadline = monotonic_ns() + static_cast<std::int64_t>(timeout_us) * 1000;
  for (;;) {
    can_frame kf{};
    iovec iov{&kf, sizeof(kf)};
    alignas(cmsghdr) char control[CMSG_SPACE(sizeof(timespec))];
    msghdr msg{};
    msg.msg_iov = &iov;
    msg.msg_iovlen = 1;
    msg.msg_control = control;
    msg.msg_controllen = sizeof(control);
    const ssize_t n = recvmsg(fd_, &msg, MSG_DONTWAIT);
    if (n < 0) {
      const int e = errno;
      last_errno_ = e;
      if (e == ENETDOWN || e == ENXIO || e == ENODEV) {
        mark_link_down();
        return RxStatus::kLinkDown;
      }
      if (e != EAGAIN && e != EINTR) return RxStatus::kIoError;
      if (remaining_us == 0) return RxStatus::kTimeout;
      short rev = 0;
      const int r = wait_fd(fd_, POLLIN, remaining_us, &rev);
      if (r < 0) return RxStatus::kIoError;
      if (r == 0) return RxStatus::kTimeout;
      const std::int64_t left = deadline - monotonic_ns();
      remaining_us = left > 0 ? static_cast<std::uint32_t>(left / 1000) : 0;
      continue;  // POLLIN or POLLERR: recvmsg tells which
    }
    if (n != static_cast<ssize_t>(sizeof(kf))) continue;  // CAN FD frame on an FD interface: ignored
    std::int64_t stamp = 0;
    for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c)) {
      if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SCM_TIMESTAMPNS) {
        timespec ts;
        std::memcpy(&ts, CMSG_DATA(c), sizeof(ts));
        stamp = static_cast<std::int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
      }
    }
    if (kf.can_id & CAN_ERR_FLAG) {
      handle_error_frame(kf.can_id & CAN_ERR_MASK, kf.data);
      const std::int64_t left = deadline - monotonic_ns();
      remaining_us = left > 0 ? static_cast<std::uint32_t>(left / 1000) : 0;
      continue;
    }
    CanFrame f;
    f.flags = 0;
    if (kf.can_id & CAN_EFF_FLAG) {
      f.flags |= CanFrame::kExtended;
      f.id = kf.can_id & CAN_EFF_MASK;
    } else {
      f.id = kf.can_id & CAN_SFF_MASK;
    }
    if (kf.can_id & CAN_RTR_FLAG) f.flags |= CanFrame::kRemote;
    f.len = kf.len > CanFrame::kClassicMaxLength ? CanFrame::kClassicMaxLength : kf.len;
    std::memcpy(f.data, kf.data, f.len);
    f.timestamp_ns = stamp;
    out = f;
    ++counters_.rx_frames;
    return RxStatus::kOk;
  }
}

}  // namespace hqpctl::hal
