#include "tt/can/socketcan_bus.hpp"

#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>

namespace tt::can {
namespace {

std::error_code lastError() noexcept {
  return {errno, std::system_category()};
}

int toPollTimeoutMs(Nanos timeout) noexcept {
  if (timeout < 0) return -1;
  // Round up so a 100 us timeout does not become a busy poll of 0 ms.
  return static_cast<int>((timeout + kNanosPerMilli - 1) / kNanosPerMilli);
}

Nanos realtimeToMonotonic(const timeval& tv) noexcept {
  // SO_TIMESTAMP stamps with CLOCK_REALTIME; shift into our monotonic clock
  // with the current offset (the frames are microseconds old).
  timespec rt{};
  clock_gettime(CLOCK_REALTIME, &rt);
  const Nanos rt_now = static_cast<Nanos>(rt.tv_sec) * kNanosPerSecond + rt.tv_nsec;
  const Nanos stamp = static_cast<Nanos>(tv.tv_sec) * kNanosPerSecond + tv.tv_usec * 1000;
  return monotonicNow() - (rt_now - stamp);
}

}  // namespace

SocketCanBus::~SocketCanBus() {
  close();
}

void SocketCanBus::close() noexcept {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

std::error_code SocketCanBus::open(const SocketCanOptions& options) noexcept {
  close();
  options_ = options;
  if (options.interface.empty() || options.interface.size() >= IFNAMSIZ)
    return BusErrc::interface_not_found;
  const int fd = ::socket(PF_CAN, SOCK_RAW | SOCK_CLOEXEC, CAN_RAW);
  if (fd < 0) return lastError();
  ifreq ifr{};
  std::memcpy(ifr.ifr_name, options.interface.c_str(), options.interface.size() + 1);
  if (::ioctl(fd, SIOCGIFINDEX, &ifr) < 0) {
    const std::error_code ec =
        errno == ENODEV ? make_error_code(BusErrc::interface_not_found) : lastError();
    ::close(fd);
    return ec;
  }
  if (options.error_frames) {
    can_err_mask_t mask = CAN_ERR_MASK;
    if (::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &mask, sizeof mask) < 0) {
      const std::error_code ec = lastError();
      ::close(fd);
      return ec;
    }
  }
  const int on = 1;
  if (::setsockopt(fd, SOL_SOCKET, SO_TIMESTAMP, &on, sizeof on) < 0) {
    const std::error_code ec = lastError();
    ::close(fd);
    return ec;
  }
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = ifr.ifr_ifindex;
  if (::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) < 0) {
    const std::error_code ec = lastError();
    ::close(fd);
    return ec;
  }
  fd_ = fd;
  state_.store(ControllerState::active, std::memory_order_relaxed);
  return {};
}

std::error_code SocketCanBus::send(const Frame& frame) noexcept {
  if (fd_ < 0) return BusErrc::closed;
  if (!isValid(frame)) {
    counters_.send_errors.fetch_add(1, std::memory_order_relaxed);
    return BusErrc::invalid_frame;
  }
  if (state_.load(std::memory_order_relaxed) == ControllerState::bus_off) {
    counters_.send_errors.fetch_add(1, std::memory_order_relaxed);
    return BusErrc::bus_off;
  }
  can_frame raw{};
  raw.can_id = frame.id | (frame.extended ? CAN_EFF_FLAG : 0U) | (frame.rtr ? CAN_RTR_FLAG : 0U);
  raw.len = frame.dlc;
  std::memcpy(raw.data, frame.data.data(), frame.dlc);
  for (int attempt = 0; attempt < 2; ++attempt) {
    const ssize_t n = ::write(fd_, &raw, sizeof raw);
    if (n == static_cast<ssize_t>(sizeof raw)) {
      counters_.sent.fetch_add(1, std::memory_order_relaxed);
      return {};
    }
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && errno == ENOBUFS) {
      // The interface queue is full: give the controller one short chance to
      // drain it instead of spinning (POLLOUT on CAN sockets reflects room).
      counters_.enobufs.fetch_add(1, std::memory_order_relaxed);
      if (attempt == 0) {
        pollfd p{fd_, POLLOUT, 0};
        ::poll(&p, 1, toPollTimeoutMs(options_.enobufs_wait));
        continue;
      }
      counters_.send_errors.fetch_add(1, std::memory_order_relaxed);
      return BusErrc::tx_buffer_full;
    }
    counters_.send_errors.fetch_add(1, std::memory_order_relaxed);
    return n < 0 ? lastError() : make_error_code(BusErrc::invalid_frame);
  }
  counters_.send_errors.fetch_add(1, std::memory_order_relaxed);
  return BusErrc::tx_buffer_full;
}

std::error_code SocketCanBus::receive(Frame& out, Nanos timeout) noexcept {
  if (fd_ < 0) return BusErrc::closed;
  pollfd p{fd_, POLLIN, 0};
  for (;;) {
    const int r = ::poll(&p, 1, timeout == 0 ? 0 : toPollTimeoutMs(timeout));
    if (r < 0 && errno == EINTR) continue;
    if (r < 0) return lastError();
    if (r == 0) return BusErrc::timeout;
    break;
  }
  can_frame raw{};
  iovec iov{&raw, sizeof raw};
  alignas(cmsghdr) char control[CMSG_SPACE(sizeof(timeval))];
  msghdr msg{};
  msg.msg_iov = &iov;
  msg.msg_iovlen = 1;
  msg.msg_control = control;
  msg.msg_controllen = sizeof control;
  const ssize_t n = ::recvmsg(fd_, &msg, MSG_DONTWAIT);
  if (n < 0) return errno == EAGAIN ? make_error_code(BusErrc::timeout) : lastError();
  if (n != static_cast<ssize_t>(sizeof raw)) return BusErrc::invalid_frame;  // CAN FD not used
  out = Frame{};
  out.timestamp = monotonicNow();
  for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c)) {
    if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SO_TIMESTAMP) {
      timeval tv{};
      std::memcpy(&tv, CMSG_DATA(c), sizeof tv);
      out.timestamp = realtimeToMonotonic(tv);
    }
  }
  out.extended = (raw.can_id & CAN_EFF_FLAG) != 0;
  out.rtr = (raw.can_id & CAN_RTR_FLAG) != 0;
  out.error = (raw.can_id & CAN_ERR_FLAG) != 0;
  out.id = out.error ? (raw.can_id & CAN_ERR_MASK)
                     : (raw.can_id & (out.extended ? CAN_EFF_MASK : CAN_SFF_MASK));
  out.dlc = raw.len > 8 ? 8 : raw.len;
  std::memcpy(out.data.data(), raw.data, out.dlc);
  if (out.error) {
    noteErrorFrame(out);
    return state_.load(std::memory_order_relaxed) == ControllerState::bus_off
               ? make_error_code(BusErrc::bus_off)
               : make_error_code(BusErrc::error_frame);
  }
  // A data frame arriving means the controller takes part in the bus again.
  ControllerState off = ControllerState::bus_off;
  state_.compare_exchange_strong(off, ControllerState::active, std::memory_order_relaxed);
  counters_.received.fetch_add(1, std::memory_order_relaxed);
  return {};
}

void SocketCanBus::noteErrorFrame(const Frame& f) noexcept {
  counters_.error_frames.fetch_add(1, std::memory_order_relaxed);
  if (f.id & CAN_ERR_BUSOFF) {
    if (state_.exchange(ControllerState::bus_off) != ControllerState::bus_off)
      counters_.bus_off.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  if (f.id & CAN_ERR_RESTARTED) {
    state_.store(ControllerState::active, std::memory_order_relaxed);
    return;
  }
  if ((f.id & CAN_ERR_CRTL) && f.dlc > 1) {
    const std::uint8_t ctrl = f.data[1];
    if (ctrl & (CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE))
      state_.store(ControllerState::passive, std::memory_order_relaxed);
    else if (ctrl & (CAN_ERR_CRTL_RX_WARNING | CAN_ERR_CRTL_TX_WARNING))
      state_.store(ControllerState::warning, std::memory_order_relaxed);
    else if (ctrl & CAN_ERR_CRTL_ACTIVE)
      state_.store(ControllerState::active, std::memory_order_relaxed);
    if (ctrl & (CAN_ERR_CRTL_RX_OVERFLOW | CAN_ERR_CRTL_TX_OVERFLOW))
      counters_.dropped.fetch_add(1, std::memory_order_relaxed);
  }
}

BusStats SocketCanBus::stats() const noexcept {
  BusStats s;
  s.frames_sent = counters_.sent.load(std::memory_order_relaxed);
  s.frames_received = counters_.received.load(std::memory_order_relaxed);
  s.send_errors = counters_.send_errors.load(std::memory_order_relaxed);
  s.tx_buffer_full = counters_.enobufs.load(std::memory_order_relaxed);
  s.rx_dropped = counters_.dropped.load(std::memory_order_relaxed);
  s.error_frames = counters_.error_frames.load(std::memory_order_relaxed);
  s.bus_off_events = counters_.bus_off.load(std::memory_order_relaxed);
  return s;
}

}  // namespace tt::can
