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

Nanos readClock(clockid_t clock) noexcept {
  timespec t{};
  clock_gettime(clock, &t);
  return static_cast<Nanos>(t.tv_sec) * kNanosPerSecond + t.tv_nsec;
}

// Frames per sendmmsg / recvmmsg call: a cycle's 8 or 7 frames, or a
// recorder's burst; the buffers live on the stack (no allocation).
constexpr std::size_t kMaxBatch = 64;
constexpr std::size_t kControlBytes =
    CMSG_SPACE(sizeof(timeval)) + CMSG_SPACE(sizeof(std::uint32_t));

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
  if (options.interface.empty() || options.interface.size() >= IFNAMSIZ) {
    return BusErrc::interface_not_found;
  }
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
  // The kernel's count of frames dropped for a full receive queue comes with
  // every frame (SO_RXQ_OVFL): a recorder can prove it lost none.
  if (::setsockopt(fd, SOL_SOCKET, SO_RXQ_OVFL, &on, sizeof on) < 0) {
    const std::error_code ec = lastError();
    ::close(fd);
    return ec;
  }
  if (options.receive_buffer_bytes > 0) {
    const int bytes = options.receive_buffer_bytes;
    if (::setsockopt(fd, SOL_SOCKET, SO_RCVBUFFORCE, &bytes, sizeof bytes) < 0 &&
        ::setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &bytes, sizeof bytes) < 0) {
      const std::error_code ec = lastError();
      ::close(fd);
      return ec;
    }
  }
  if (options.receive_timeout > 0) {
    timeval tv{};
    tv.tv_sec = static_cast<time_t>(options.receive_timeout / kNanosPerSecond);
    tv.tv_usec = static_cast<suseconds_t>((options.receive_timeout % kNanosPerSecond) / 1000);
    if (::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv) < 0) {
      const std::error_code ec = lastError();
      ::close(fd);
      return ec;
    }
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
  batches_since_offset_ = kOffsetRefresh;
  last_drop_count_ = 0;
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

std::error_code SocketCanBus::sendBatch(std::span<const Frame> frames, std::size_t& sent) noexcept {
  sent = 0;
  if (fd_ < 0) return BusErrc::closed;
  if (state_.load(std::memory_order_relaxed) == ControllerState::bus_off) {
    counters_.send_errors.fetch_add(frames.size(), std::memory_order_relaxed);
    return BusErrc::bus_off;
  }
  can_frame raw[kMaxBatch];
  iovec iov[kMaxBatch];
  mmsghdr msgs[kMaxBatch];
  bool retried_enobufs = false;
  while (sent < frames.size()) {
    // Stage the valid frames that follow; an invalid one ends the batch.
    std::size_t n = 0;
    while (n < kMaxBatch && sent + n < frames.size() && isValid(frames[sent + n])) {
      const Frame& f = frames[sent + n];
      raw[n] = can_frame{};
      raw[n].can_id = f.id | (f.extended ? CAN_EFF_FLAG : 0U) | (f.rtr ? CAN_RTR_FLAG : 0U);
      raw[n].len = f.dlc;
      std::memcpy(raw[n].data, f.data.data(), f.dlc);
      iov[n] = {&raw[n], sizeof(can_frame)};
      msgs[n] = mmsghdr{};
      msgs[n].msg_hdr.msg_iov = &iov[n];
      msgs[n].msg_hdr.msg_iovlen = 1;
      ++n;
    }
    if (n == 0) {
      counters_.send_errors.fetch_add(1, std::memory_order_relaxed);
      return BusErrc::invalid_frame;
    }
    std::size_t done = 0;
    while (done < n) {
      const int r = ::sendmmsg(fd_, msgs + done, static_cast<unsigned>(n - done), 0);
      if (r > 0) {
        done += static_cast<std::size_t>(r);
        sent += static_cast<std::size_t>(r);
        counters_.sent.fetch_add(static_cast<std::uint64_t>(r), std::memory_order_relaxed);
        continue;
      }
      if (r < 0 && errno == EINTR) continue;
      if (r < 0 && errno == ENOBUFS) {
        // As in send(): one short wait for transmit-queue room, then give up.
        counters_.enobufs.fetch_add(1, std::memory_order_relaxed);
        if (!retried_enobufs) {
          retried_enobufs = true;
          pollfd p{fd_, POLLOUT, 0};
          ::poll(&p, 1, toPollTimeoutMs(options_.enobufs_wait));
          continue;
        }
        counters_.send_errors.fetch_add(1, std::memory_order_relaxed);
        return BusErrc::tx_buffer_full;
      }
      counters_.send_errors.fetch_add(1, std::memory_order_relaxed);
      return r < 0 ? lastError() : make_error_code(BusErrc::tx_buffer_full);
    }
  }
  return {};
}

std::error_code SocketCanBus::waitReadable(Nanos timeout) noexcept {
  pollfd p{fd_, POLLIN, 0};
  timespec ts{};
  if (timeout > 0) {
    ts.tv_sec = timeout / kNanosPerSecond;
    ts.tv_nsec = timeout % kNanosPerSecond;
  }
  for (;;) {
    // ppoll: a nanosecond timeout (poll's milliseconds would stretch a
    // 1.5 ms TPDO wait to 2 ms).
    const int r = ::ppoll(&p, 1, timeout < 0 ? nullptr : &ts, nullptr);
    if (r < 0 && errno == EINTR) continue;
    if (r < 0) return lastError();
    if (r == 0) return BusErrc::timeout;
    return {};
  }
}

Nanos SocketCanBus::realtimeOffset() noexcept {
  if (++batches_since_offset_ >= kOffsetRefresh) {
    batches_since_offset_ = 0;
    const Nanos mono = monotonicNow();
    realtime_offset_ = readClock(CLOCK_REALTIME) - mono;
  }
  return realtime_offset_;
}

std::error_code SocketCanBus::decode(const void* raw_frame, std::size_t length, void* header,
                                     Frame& out) noexcept {
  if (length != sizeof(can_frame)) return BusErrc::invalid_frame;  // CAN FD not used
  can_frame raw{};
  std::memcpy(&raw, raw_frame, sizeof raw);
  auto* msg = static_cast<msghdr*>(header);
  out = Frame{};
  bool stamped = false;
  for (cmsghdr* c = CMSG_FIRSTHDR(msg); c != nullptr; c = CMSG_NXTHDR(msg, c)) {
    if (c->cmsg_level != SOL_SOCKET) continue;
    if (c->cmsg_type == SO_TIMESTAMP) {
      timeval tv{};
      std::memcpy(&tv, CMSG_DATA(c), sizeof tv);
      out.timestamp = static_cast<Nanos>(tv.tv_sec) * kNanosPerSecond + tv.tv_usec * 1000;
      stamped = true;
    } else if (c->cmsg_type == SO_RXQ_OVFL) {
      std::uint32_t drops = 0;
      std::memcpy(&drops, CMSG_DATA(c), sizeof drops);
      if (drops != last_drop_count_) {
        counters_.dropped.fetch_add(drops - last_drop_count_, std::memory_order_relaxed);
        last_drop_count_ = drops;
      }
    }
  }
  if (!stamped) {
    out.timestamp = options_.realtime_timestamps ? readClock(CLOCK_REALTIME) : monotonicNow();
  } else if (!options_.realtime_timestamps) {
    // SO_TIMESTAMP stamps with CLOCK_REALTIME; shift into our monotonic clock.
    out.timestamp -= realtimeOffset();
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

std::error_code SocketCanBus::receiveBatch(std::span<Frame> out, Nanos timeout,
                                           std::size_t& count) noexcept {
  count = 0;
  if (fd_ < 0) return BusErrc::closed;
  if (out.empty()) return BusErrc::timeout;
  // A poll (timeout 0) is one recvmmsg; a wait is one ppoll and one recvmmsg.
  if (timeout != 0) {
    if (const std::error_code ec = waitReadable(timeout)) return ec;
  }
  return receiveInto(out, MSG_DONTWAIT, count);
}

std::error_code SocketCanBus::receiveBlocking(std::span<Frame> out, std::size_t& count) noexcept {
  count = 0;
  if (fd_ < 0) return BusErrc::closed;
  if (out.empty()) return BusErrc::timeout;
  // MSG_WAITFORONE: block for the first frame only, then take what is queued.
  return receiveInto(out, MSG_WAITFORONE, count);
}

std::error_code SocketCanBus::receiveInto(std::span<Frame> out, int flags,
                                          std::size_t& count) noexcept {
  const std::size_t n = out.size() < kMaxBatch ? out.size() : kMaxBatch;
  can_frame raw[kMaxBatch];
  iovec iov[kMaxBatch];
  alignas(cmsghdr) char control[kMaxBatch][kControlBytes];
  mmsghdr msgs[kMaxBatch];
  for (std::size_t i = 0; i < n; ++i) {
    iov[i] = {&raw[i], sizeof(can_frame)};
    msgs[i] = mmsghdr{};
    msgs[i].msg_hdr.msg_iov = &iov[i];
    msgs[i].msg_hdr.msg_iovlen = 1;
    msgs[i].msg_hdr.msg_control = control[i];
    msgs[i].msg_hdr.msg_controllen = kControlBytes;
  }
  // EINTR (a signal during a blocking wait) counts as a timeout, so the
  // caller sees its stop flag now rather than after the socket timeout.
  const int r = ::recvmmsg(fd_, msgs, static_cast<unsigned>(n), flags, nullptr);
  if (r < 0) {
    return errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR
               ? make_error_code(BusErrc::timeout)
               : lastError();
  }
  if (r == 0) return BusErrc::timeout;
  std::error_code result;
  for (std::size_t i = 0; i < static_cast<std::size_t>(r); ++i) {
    const std::error_code ec = decode(&raw[i], msgs[i].msg_len, &msgs[i].msg_hdr, out[count]);
    if (ec == BusErrc::invalid_frame) continue;  // not ours to deliver
    if (ec && result != BusErrc::bus_off) result = ec;
    ++count;
  }
  if (count == 0) return BusErrc::invalid_frame;
  return result;
}

std::error_code SocketCanBus::receive(Frame& out, Nanos timeout) noexcept {
  std::size_t count = 0;
  return receiveBatch({&out, 1}, timeout, count);
}

void SocketCanBus::noteErrorFrame(const Frame& f) noexcept {
  counters_.error_frames.fetch_add(1, std::memory_order_relaxed);
  if (f.id & CAN_ERR_BUSOFF) {
    if (state_.exchange(ControllerState::bus_off) != ControllerState::bus_off) {
      counters_.bus_off.fetch_add(1, std::memory_order_relaxed);
    }
    return;
  }
  if (f.id & CAN_ERR_RESTARTED) {
    state_.store(ControllerState::active, std::memory_order_relaxed);
    return;
  }
  if ((f.id & CAN_ERR_CRTL) && f.dlc > 1) {
    const std::uint8_t ctrl = f.data[1];
    if (ctrl & (CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE)) {
      state_.store(ControllerState::passive, std::memory_order_relaxed);
    } else if (ctrl & (CAN_ERR_CRTL_RX_WARNING | CAN_ERR_CRTL_TX_WARNING)) {
      state_.store(ControllerState::warning, std::memory_order_relaxed);
    } else if (ctrl & CAN_ERR_CRTL_ACTIVE) {
      state_.store(ControllerState::active, std::memory_order_relaxed);
    }
    if (ctrl & (CAN_ERR_CRTL_RX_OVERFLOW | CAN_ERR_CRTL_TX_OVERFLOW)) {
      counters_.dropped.fetch_add(1, std::memory_order_relaxed);
    }
  }
}

int SocketCanBus::receiveBufferBytes() const noexcept {
  int bytes = 0;
  socklen_t len = sizeof bytes;
  if (fd_ < 0 || ::getsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &bytes, &len) < 0) return 0;
  return bytes;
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
